"""The figures of computed results: what ``Sweep.plot()``, ``Response.plot()``, ``SteadyState.plot()`` and ``RoadResponse.plot()`` return.

Each builds the notebooks' own :class:`LiveFigure` and hands it the result as its first data, so
nothing is computed again until an ``update`` changes the car (then the figure computes as usual).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from qcsep import road
from qcsep.switching import responses as nonlinear
from qcsep._validate import check_instance, check_integer, check_real
from qcsep.dimensional import preset  # noqa: F401  (the examples use it)
from qcsep.switching.responses import Response, Sweep
from qcsep.plots.frequency import FrequencyResponseFigure
from qcsep.plots.road import RoadDriveFigure
from qcsep.plots.time import TimeResponseFigure
from qcsep.suspension import Suspension  # noqa: F401  (the examples use it)
from qcsep.switching.time_history import TimeHistory, check_periods

__all__ = ["figure_of_response", "figure_of_road_response", "figure_of_steady_state", "figure_of_sweep"]


def figure_of_sweep(sweep: Sweep, *, r_max: float | None = None, **kwargs) -> FrequencyResponseFigure:
    """Fig. 2 of a computed :class:`qcsep.Sweep` (what :meth:`qcsep.Sweep.plot` returns): its max Xt, not re-swept.

    Parameters
    ----------
    sweep : Sweep
        From :func:`qcsep.frequency_sweep` (it holds the car).
    r_max : float, optional
        Right end of the r axis; default the sweep's largest r.
    **kwargs
        The other keywords of :func:`frequency_response_figure` but ``nonlinear`` and ``nonlinear_points``.

    Returns
    -------
    FrequencyResponseFigure

    Examples
    --------
    >>> sweep = nonlinear.frequency_sweep(Suspension(6, 4, 0.4), [3.0, 6.0])
    >>> [float(x) for x in figure_of_sweep(sweep).ax.get_xlim()]
    [0.0, 6.0]
    """
    check_instance("sweep", sweep, Sweep)
    if sweep.car is None:
        raise ValueError("sweep holds no car (car is None): make it with qcsep.frequency_sweep, or call frequency_response_figure(car)")
    for name in ("nonlinear", "nonlinear_points", "sweep"):
        if name in kwargs:
            raise TypeError(f"figure_of_sweep() got an unexpected keyword argument {name!r} (the sweep is drawn as computed)")
    r = np.asarray(sweep.r, dtype=float)
    r_max = float(r.max()) if r_max is None else r_max
    return FrequencyResponseFigure(sweep.car, r_max=r_max, nonlinear=True, nonlinear_points=max(r.size, 1), sweep=sweep, **kwargs)


def figure_of_response(response: Response, *, title: bool | str = True, figure: Figure | None = None, figsize=(9.5, 5.6)) -> TimeResponseFigure:
    """The :class:`TimeResponseFigure` of a computed :class:`qcsep.Response` (what :meth:`qcsep.Response.plot` returns).

    Examples
    --------
    >>> from qcsep import simulate
    >>> resp = simulate(Suspension(6, 4, 0.4), 6.0, periods=2)
    >>> figure_of_response(resp).history.response is resp
    True
    """
    check_instance("response", response, Response)
    history = TimeHistory(response, "given", "given", None, "")
    periods = float(response.t[-1] - response.t[0]) * response.r / (2.0 * np.pi)
    return TimeResponseFigure(response.car, response.r, periods=periods, history=history, title=title, figure=figure, figsize=figsize)


def figure_of_steady_state(
    steady: nonlinear.SteadyState,
    periods: float | None = None,
    *,
    samples_per_period: int = 128,
    title: bool | str = True,
    figure: Figure | None = None,
    figsize=(9.5, 5.6),
) -> TimeResponseFigure:
    """The :class:`TimeResponseFigure` of a :class:`qcsep.SteadyState` (what :meth:`qcsep.SteadyState.plot` returns).

    Simulates ``periods`` forcing periods from ``steady.state``; the orbit is not searched again.

    Examples
    --------
    >>> steady = nonlinear.steady_state(Suspension(6, 4, 0.4), 6.0)
    >>> bool(figure_of_steady_state(steady, 2).history.response.t[-1] == 2 * (2 * np.pi / 6.0))
    True
    """
    check_instance("steady", steady, nonlinear.SteadyState)
    if steady.car is None:
        raise ValueError("steady holds no car (car is None): make it with qcsep.steady_state, or call time_response_figure(car, r=...)")
    if periods is None:
        periods = max(4.0, float(steady.period_multiple or 1))
    periods = check_periods(periods)
    spp = check_integer("samples_per_period", samples_per_period, 8)
    response = nonlinear.simulate(steady.car, steady.r, periods=periods, initial=steady.state, samples_per_period=spp)
    note = (
        "" if steady.converged else f"no periodic steady state found in {steady.periods_integrated} periods: the window starts where the search ended"
    )
    history = TimeHistory(response, "steady", "steady", steady, note)
    return TimeResponseFigure(
        steady.car, steady.r, periods=periods, samples_per_period=spp, history=history, title=title, figure=figure, figsize=figsize
    )


def figure_of_road_response(response: road.RoadResponse, *, window_m: float = 60.0, figure=None, figsize=(7.5, 6.0)) -> RoadDriveFigure:
    """The :class:`RoadDriveFigure` of a computed :class:`qcsep.RoadResponse` (what :meth:`qcsep.RoadResponse.plot` returns).

    Draws the response's own road, wheel and tire force (nothing is simulated again) over
    ``window_m`` after the start-up transient; without an ISO class the linear estimates are left out.

    Parameters
    ----------
    response : RoadResponse
    window_m : float, default 60
        Stretch drawn, m, > 0; at most the road's length.
    figure, figsize
        As for :func:`road_drive_figure`.

    Returns
    -------
    RoadDriveFigure
        ``update(road_class=...)`` then simulates a new ISO 8608 road (seed 0 unless given).

    Examples
    --------
    >>> car = preset("sedan")
    >>> drive = road.simulate_road(car, road.iso8608_profile("E", 200.0, seed=1), speed_kmh=80.0)
    >>> fig = figure_of_road_response(drive, window_m=40.0)
    >>> fig.data.response is drive, fig.data.road_class
    (True, None)
    """
    check_instance("response", response, road.RoadResponse)
    length = float(response.x_m[-1] - response.x_m[0])
    window = check_real("window_m", window_m, lower=0.0, inclusive=False, unit="m")
    return RoadDriveFigure(
        response.car, None, response.speed_kmh, length, None, min(window, length), figure=figure, figsize=figsize, response=response
    )
