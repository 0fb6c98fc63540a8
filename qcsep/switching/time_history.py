"""One time response of the switching car and where it came from: the window a figure or an animation shows.

:func:`time_history` only orchestrates :func:`qcsep.steady_state` and :func:`qcsep.simulate`:
which start to simulate from, and what to say when the asked-for start does not exist (an undamped
resonance has no linear steady state) or no periodic steady state was found.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from qcsep._validate import check_instance, check_integer, check_real
from qcsep.linear import UndampedResonanceError
from qcsep.switching.responses import Response, SteadyState, simulate, steady_state
from qcsep.suspension import Suspension

__all__ = ["TIME_INITIAL", "TimeHistory", "time_history"]

#: The starts :func:`time_history` offers.
TIME_INITIAL = ("steady", "rest", "linear")


@dataclass(frozen=True)
class TimeHistory:
    """One computed time response and where it came from (shared by the figure and the animation).

    Attributes
    ----------
    response : qcsep.switching.responses.Response
    initial : str
        What was asked for: ``"steady"``, ``"rest"`` or ``"linear"``.
    start : str
        What was simulated; differs from ``initial`` only at an undamped resonance, where no
        linear steady state exists and the car starts from rest (``note`` says so).
    steady : qcsep.switching.responses.SteadyState or None
        The steady state of the switching model at this r (from the linear steady state for
        ``"steady"`` and ``"linear"``, from rest for ``"rest"``): period multiple, convergence;
        None for a response drawn as it was simulated (``initial == start == "given"``).
    note : str
        "" or why the history is not what was asked for.
    """

    response: Response
    initial: str
    start: str
    steady: SteadyState | None
    note: str

    def flight_intervals(self) -> list[tuple[float, float]]:
        """(start, end) of every flight in the window (:attr:`qcsep.Response.flight_intervals`)."""
        return self.response.flight_intervals


def check_initial(initial) -> str:
    if not isinstance(initial, str) or initial not in TIME_INITIAL:
        raise ValueError(f"initial must be one of {TIME_INITIAL}; got {initial!r}")
    return initial


def check_r_positive(r) -> float:
    # A time response needs a finite forcing period 2 pi / r.
    return check_real("r", r, lower=0.0, inclusive=False)


def check_periods(periods) -> float:
    return check_real("periods", periods, lower=0.0, inclusive=False)


def time_history(suspension: Suspension, r: float, *, periods: float = 4, initial: str = "steady", samples_per_period: int = 128) -> TimeHistory:
    """The time response that :func:`qcsep.plots.time_response_figure` and :func:`qcsep.plots.quarter_car_animation` draw.

    Parameters
    ----------
    suspension : Suspension
        The car.
    r : float
        Frequency ratio, > 0.
    periods : float, default 4
        Window length in forcing periods T = 2π/r, > 0.
    initial : {"steady", "rest", "linear"}
        ``"steady"``: the steady (periodic, if found) response of the switching model, from
        :func:`qcsep.switching.responses.steady_state` started on the linear steady state; the window
        begins at τ = 0 on that orbit. ``"rest"``: from static equilibrium at τ = 0, the
        start-up transient included. ``"linear"``: from the linear (always-in-contact)
        steady state at τ = 0, i.e. ``simulate(initial="steady")``.
    samples_per_period : int, default 128
        Output samples per forcing period, >= 8.

    Returns
    -------
    TimeHistory

    Examples
    --------
    >>> h = time_history(Suspension(6, 4, 0.4), 6.0)
    >>> h.steady.period_multiple, round(float(h.response.flight_fraction), 4)
    (1, 0.3845)
    >>> h.flight_intervals()[0][0] == h.response.events[0].time
    True
    """
    check_instance("suspension", suspension, Suspension)
    r = check_r_positive(r)
    periods = check_periods(periods)
    initial = check_initial(initial)
    spp = check_integer("samples_per_period", samples_per_period, 8)
    start, note = initial, ""
    try:
        steady = steady_state(suspension, r, initial="rest" if initial == "rest" else "steady")
    except UndampedResonanceError:
        # xi = 0 exactly at a resonance of the in-contact car: no linear steady state exists.
        start, note = "rest", "no linear steady state at this undamped resonance: shown from rest"
        steady = steady_state(suspension, r, initial="rest")
    state: np.ndarray | Literal["steady", "rest"]  # simulate() starts from a state vector or from a named start
    if start == "steady":
        if not steady.converged:
            note = f"no periodic steady state found in {steady.periods_integrated} periods: the window starts where the search ended"
        state = steady.state
    else:
        state = "rest" if start == "rest" else "steady"
    response = simulate(suspension, r, periods=periods, initial=state, samples_per_period=spp)
    return TimeHistory(response, initial, start, steady, note)
