"""Exact switching response of the quarter car: contact (eqs. 1+2) and flight (eqs. 1+3).

The public face of the switching model: :func:`simulate` (a time response), :func:`steady_state`
(the response the motion from a start settles on), :func:`frequency_sweep` (Fig. 2's solid curve,
continuing one branch) and :func:`poincare_samples` (a bifurcation diagram). Every steady response at
one r, coexisting ones included, is :func:`qcsep.attractors`.

* The propagator (:mod:`qcsep.switching._propagator`) is exact between switches (matrix exponentials of the
  linear phases) and locates every lift-off and touch-down to ~1e-15 in time, however short the flight.
* A steady state is a *verified* periodic orbit (:mod:`qcsep.switching._orbit_search`): it re-closes under the
  propagator to an absolute tolerance in static deflections, satisfies the period-average identity
  mean tire force = alpha^2 (the road carries the weight; derived from eqs. 1-3 in
  ``_orbits._mean_tire_force``), has its Floquet multipliers classified, has the minimal period,
  and is one that the motion from the given start is *seen* to reach. Anything else is reported as
  not converged, with its kind (quasi-periodic, chaotic or unconverged).

Time is the paper's nondimensional time ``tau`` (``t`` below), the road is
``Y = y0 cos(r t)`` and displacements are in static tire deflections (see
:class:`qcsep.Suspension`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, NamedTuple
from collections.abc import Sequence

import numpy as np

from qcsep.switching import _orbit_search as _orbits
from qcsep.switching._orbit_search import check_limits, check_r, check_r_values, initial_state, progress_bar
from qcsep._result_plots import PlotsResponse, PlotsSteadyState, PlotsSweep
from qcsep.switching._propagator import _MIN_STEPS, MAX_STEPS_PER_PERIOD, _Recorder, _System, flight_time
from qcsep._validate import check_integer, check_real
from qcsep.switching.attractors import follow_motion
from qcsep.linear import relative_amplitude
from qcsep.suspension import Suspension, check_suspension

__all__ = [
    "simulate",
    "steady_state",
    "frequency_sweep",
    "poincare_samples",
    "Response",
    "SteadyState",
    "Sweep",
    "PoincareSamples",
    "SwitchEvent",
    "MAX_SAMPLES",
    "MAX_STEPS_PER_PERIOD",
    "MAX_PERIODS",
    "TOL_MAX",
    "WINDOW",
]

#: Largest number of stored samples (time points including switch instants, or Poincare samples)
#: of one call. A :class:`Response` holds 8 float64 arrays and a bool array, 65 bytes a sample:
#: 130 MB at the limit; a run at the limit peaks ~160 MB above the imports (measured by
#: tests/test_nonlinear.py in a subprocess).
MAX_SAMPLES = 2_000_000
#: Largest number of forcing periods integrated by one call.
MAX_PERIODS = 1_000_000
#: Largest shooting tolerance ``tol`` (absolute, in static deflections).
TOL_MAX = _orbits.TOL_MAX
#: Periods over which a response that is not periodic is measured and classified.
WINDOW = _orbits.WINDOW


InitialState = Literal["steady", "rest"] | Sequence[float] | np.ndarray


class SwitchEvent(NamedTuple):
    """A switch at ``time``: ``kind`` is ``"lift-off"`` or ``"touch-down"`` (the tyre's load), or with
    suspension parts one of :meth:`qcsep.switching.model.Table.describe`'s words ("bump stop on", ...)."""

    time: float
    kind: str


@dataclass(frozen=True)
class Response(PlotsResponse):
    """A time response of the switching quarter car.

    Attributes
    ----------
    car : Suspension
    r : float
        Frequency ratio of the road.
    t : numpy.ndarray
        Nondimensional time tau = omega_s * t (the paper's t); a uniform grid of
        ``samples_per_period`` (or more) points per forcing period, with every switch
        instant inserted.
    xs, xu : numpy.ndarray
        Sprung (body) and unsprung (wheel) displacements from static equilibrium, in
        static tire deflections.
    vs, vu : numpy.ndarray
        Their velocities d/dtau.
    y : numpy.ndarray
        Road profile y0 cos(r tau).
    xt : numpy.ndarray
        Relative tire displacement Xt = Xu - Y (eq. 4); the tire is compressed while
        Xt < 1 and off the road while Xt > 1.
    tire_force : numpy.ndarray
        Road-on-tire force alpha^2 max(0, 1 - Xt): alpha^2 is the static load (the weight of
        the quarter car), 0 in flight; it never pulls.
    contact : numpy.ndarray of bool
        True where the tire touches the road (at a switch instant: the state after it).
    events : list of SwitchEvent
        Every lift-off and touch-down, in time order.
    final_state : numpy.ndarray
        (Xs, Xu, Xs', Xu') at the last time, to continue a run.
    """

    car: Suspension
    r: float
    t: np.ndarray
    xs: np.ndarray
    xu: np.ndarray
    vs: np.ndarray
    vu: np.ndarray
    y: np.ndarray
    xt: np.ndarray
    tire_force: np.ndarray
    contact: np.ndarray
    events: list[SwitchEvent] = field(repr=False)
    final_state: np.ndarray = field(repr=False)

    @property
    def flight_fraction(self) -> float:
        """Share of the simulated time spent in flight."""
        return flight_time(self.events, self.t[0], self.t[-1], not bool(self.contact[0])) / (self.t[-1] - self.t[0])

    @property
    def flight_intervals(self) -> list[tuple[float, float]]:
        """(start, end) in tau of every flight in the window, from the switch events.

        A flight under way at the first or last sample is cut at the window's edge.

        Examples
        --------
        >>> resp = simulate(Suspension(6, 4, 0.4), r=6.0, periods=2)
        >>> resp.flight_intervals[0][0] == resp.events[0].time
        True
        """
        t0, t1 = float(self.t[0]), float(self.t[-1])
        intervals, since = [], (t0 if not bool(self.contact[0]) else None)
        for ev in self.events:
            if ev.kind == "lift-off":
                since = ev.time
            elif ev.kind == "touch-down" and since is not None:
                intervals.append((since, ev.time))
                since = None
        if since is not None:
            intervals.append((since, t1))
        return intervals


@dataclass(frozen=True)
class SteadyState(PlotsSteadyState):
    """The steady (post-transient) response at one frequency ratio.

    Attributes
    ----------
    r : float
        Frequency ratio.
    max_xt : float
        Largest relative tire displacement over the steady orbit. Directly comparable with
        the linear y0 |Xt/Y0| (eq. 5): the two agree while the wheel stays on the road, and
        max_xt > 1 means the wheel leaves it.
    min_xt : float
        Smallest Xt (largest tire compression) over the orbit.
    amplitude : float
        Half peak-to-peak of Xt, (max_xt - min_xt) / 2: the nonlinear analogue of y0 |Xt/Y0|.
    flight_fraction : float
        Share of the orbit's duration with the tire off the road (0 = always in contact).
    min_tire_force : float
        Smallest road-on-tire force alpha^2 max(0, 1 - max_xt) over the orbit, in the same
        units as the static load alpha^2; 0 whenever the wheel lifts off. With tyre damping
        NaN where the wheel stays on the road (the damper's share of the force is not measured).
    period_multiple : int or None
        The orbit's *minimal* period in forcing periods (1 = the road's period); None when the
        motion reached no periodic orbit of period <= ``max_multiple`` within ``max_periods``.
        The measures are then taken over a window of ``WINDOW`` periods after them.
    converged : bool
        Whether the motion from the start reached a verified periodic orbit: it re-closes to the
        absolute tolerance, satisfies the mean-force identity, and attracts (or, for xi = 0, is
        neutral and the start lies on it).
    state : numpy.ndarray
        (Xs, Xu, Xs', Xu') at tau = 0 (mod the forcing period): on the orbit, or where the
        motion was at the end when it did not converge.
    periods_integrated : int
        Forcing periods computed (integration, shooting and checks: a cost measure).
    max_multiplier : float
        Largest Floquet multiplier modulus of the orbit (< 1: attracting); NaN if not converged.
    kind : str
        "periodic" (converged), "quasi-periodic" or "chaotic" (classified by the largest Lyapunov
        exponent, see :mod:`qcsep.switching.attractors`), or "unconverged" (none of these within the limits).
    stability : str or None
        "attracting" or "neutral" (xi = 0) for a converged orbit, else None.
    lyapunov : float
        Largest Lyapunov exponent per forcing period: log(max_multiplier) / period_multiple for an
        orbit, measured over the window otherwise.
    """

    r: float
    max_xt: float
    min_xt: float
    amplitude: float
    flight_fraction: float
    min_tire_force: float
    period_multiple: int | None
    converged: bool
    state: np.ndarray = field(repr=False)
    periods_integrated: int = field(repr=False)
    max_multiplier: float = field(repr=False)
    kind: str = "periodic"
    stability: str | None = field(default="attracting", repr=False)
    lyapunov: float = field(default=math.nan, repr=False)
    #: The car (set by :func:`steady_state`), so that the result can draw itself.
    car: Suspension | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class Sweep(PlotsSweep):
    """Steady states over a sweep of frequency ratios (the solid curve of Fig. 2).

    Attributes
    ----------
    r : numpy.ndarray
        Frequency ratios in the order they were swept.
    max_xt, min_xt, amplitude, flight_fraction, min_tire_force : numpy.ndarray
        The :class:`SteadyState` measures over ``r``.
    period_multiple : numpy.ndarray of float
        1.0, 2.0, ... or NaN where no periodic orbit was found.
    converged : numpy.ndarray of bool
    kind : numpy.ndarray of str
        Per r: "periodic", "quasi-periodic", "chaotic" or "unconverged" (see :class:`SteadyState`);
        a figure should mark the last three instead of drawing their max_xt as a steady value.
    state : numpy.ndarray (n, 4)
        Per r, :attr:`SteadyState.state`: on the orbit, or where the motion was.
    linear_max_xt : numpy.ndarray
        y0 |Xt/Y0| of the in-contact linear model (eq. 5, the dotted curve of Fig. 2).
    direction : str
        ``"up"`` or ``"down"``.
    """

    r: np.ndarray
    max_xt: np.ndarray
    min_xt: np.ndarray
    amplitude: np.ndarray
    flight_fraction: np.ndarray
    min_tire_force: np.ndarray
    period_multiple: np.ndarray
    converged: np.ndarray
    linear_max_xt: np.ndarray
    direction: str
    kind: np.ndarray | None = field(default=None)
    state: np.ndarray | None = field(default=None, repr=False)
    #: The car (set by :func:`frequency_sweep`), so that the result can draw itself.
    car: Suspension | None = field(default=None, repr=False, compare=False)


class PoincareSamples(NamedTuple):
    """Xt sampled once per forcing period (at tau = 0 mod T) after the transient.

    ``xt[i]`` holds the samples at ``r[i]``: one repeated value for a period-1 orbit, n values
    for a period-n orbit, a cloud for a non-periodic response.
    """

    r: np.ndarray
    xt: np.ndarray


def simulate(car: Suspension, r: float, *, periods: float = 20, initial: InitialState = "steady", samples_per_period: int = 128) -> Response:
    """Time response of the switching quarter car under the road Y = y0 cos(r tau).

    Parameters
    ----------
    car : Suspension
    r : float
        Frequency ratio omega / omega_s (angular), > 0.
    periods : float, default 20
        Duration in forcing periods T = 2 pi / r, > 0; any positive span is honoured exactly
        (the last, partial step is propagated exactly too).
    initial : {"steady", "rest"} or array_like of 4 floats, default "steady"
        State at tau = 0: ``"steady"`` is the linear (in-contact) steady state, so below the
        separation point the response is exactly the linear one from the start (a tyre damper
        keeps it linear and is included; a bump stop or a rebound damper is not, for them it is
        the start of the car without them);
        ``"rest"`` is static equilibrium (the start-up transient may lift the wheel even
        below the separation point); or (Xs, Xu, Xs', Xu').
    samples_per_period : int, default 128
        Output points per period (at least; stiff cars need more internal steps, and every
        step end is output), in [1, MAX_STEPS_PER_PERIOD]. Switch instants are added.

    Returns
    -------
    Response

    Raises
    ------
    ValueError
        For invalid parameters, or when the output would exceed ``MAX_SAMPLES`` samples
        (grid points plus switch instants).
    TypeError
        When ``car`` is not a :class:`qcsep.Suspension`.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> below = simulate(car, r=3.0, periods=2)
    >>> below.events, bool(below.contact.all())
    ([], True)
    >>> above = simulate(car, r=6.0, periods=5)
    >>> above.events[0].kind, round(above.events[0].time, 6)
    ('lift-off', 0.162884)
    >>> bool(above.tire_force.min() >= 0.0)
    True
    """
    susp = check_suspension(car)
    r = check_r(r, "a time response")
    periods = check_real("periods", periods, lower=0.0, upper=MAX_PERIODS, inclusive=False)
    spp = check_integer("samples_per_period", samples_per_period, 1, MAX_STEPS_PER_PERIOD)
    z0 = initial_state(susp, r, initial)
    sys = _System(susp, r, min_steps=max(_MIN_STEPS, spp))
    n_steps = periods * sys.n
    if n_steps + 1 > MAX_SAMPLES:
        raise ValueError(
            f"periods * steps per period = {periods:g} * {sys.n} = {n_steps:.3g} samples exceeds "
            f"MAX_SAMPLES = {MAX_SAMPLES}; use fewer periods or samples_per_period"
        )
    tt, zs, modes, raw_events, v = sys.record(z0, periods, MAX_SAMPLES)
    table = sys.table
    contact = table.in_contact[modes]
    # Each switch's new mode is the next one's old mode, the last one's the mode the run ends in.
    after = [old for _, old in raw_events[1:]] + [int(modes[-1])]
    events = [SwitchEvent(ts, table.describe(old, new)) for (ts, old), new in zip(raw_events, after)]
    y = susp.y0 * np.cos(r * tt)  # exact road, not the propagated cos state
    xt = zs[1] - y
    if sys.has_parts:
        # The tyre pushes with alpha^2 ((1 - Xt) - eta_t Xt') in contact and not at all otherwise (no-pull).
        eta = susp.tyre_damping
        rate = zs[3] + susp.y0 * r * np.sin(r * tt)  # Xt' = Xu' - Y'
        force = np.where(contact, susp.alpha**2 * np.maximum(0.0, (1.0 - xt) - eta * rate), 0.0)
    else:
        force = susp.alpha**2 * np.maximum(0.0, 1.0 - xt)
    return Response(
        car=susp,
        r=r,
        t=tt,
        xs=zs[0],
        xu=zs[1],
        vs=zs[2],
        vu=zs[3],
        y=y,
        xt=xt,
        tire_force=force,
        contact=contact,
        events=events,
        final_state=sys.to_physical(v),
    )


def _steady(sys: _System, z0: np.ndarray, tol: float, max_periods: int, max_multiple: int, guess=None, window=WINDOW) -> SteadyState:
    """The steady state the motion from the physical start z0 reaches; ``guess`` only seeds shooting."""
    return SteadyState(**follow_motion(sys, z0, tol, max_periods, max_multiple, guess, window), car=sys.susp)


def steady_state(
    car: Suspension, r: float, *, initial: InitialState = "steady", tol: float = 1e-10, max_periods: int = 2000, max_multiple: int = 64
) -> SteadyState:
    """The steady response that the motion from ``initial`` settles on, at one frequency ratio.

    The motion is integrated period by period (the Poincare map); Newton shooting with the exact
    monodromy matrix is tried from it at periods 0, 1, 2, 4, 8, ... for n = 1 and for the n <=
    ``max_multiple`` at which the samples nearly repeat. A solution is accepted only if it is
    verified (re-closes to ``tol`` in absolute terms, mean tire force = alpha^2, minimal period)
    *and* the motion is seen to reach it: it is followed, keeping to the orbit's Floquet
    prediction all the way, until its Poincare sample is within 100 tol of the orbit (or has closed
    in on it by 1e-3, or is inside a neighbourhood where it provably converges to it), so a start is assigned to the orbit its own motion reaches and a start on
    one of several coexisting orbits stays on its own.

    At xi = 0 nothing is damped: an orbit whose multipliers lie on the unit circle (neutral) is
    reported when the start lies on it; any other start never settles (``converged`` False,
    after one classification window, not ``max_periods``).

    Parameters
    ----------
    car : Suspension
    r : float
        Frequency ratio, > 0.
    initial : {"steady", "rest"} or array_like of 4 floats, default "steady"
        Start at tau = 0 (see :func:`simulate`); with several coexisting responses it picks one.
    tol : float, default 1e-10
        Absolute Poincare-section tolerance, in (0, 1e-6]: |P^n(z) - z| <= tol (max norm) in static
        deflections (positions) and static deflections per unit tau (velocities).
    max_periods : int, default 2000
        Forcing periods the motion is followed before it is declared not converged. The search
        stops earlier when a window of ``WINDOW`` periods (taken once a damped transient would
        have decayed by e^8, i.e. after ``8 r / (2 pi xi)`` periods, then after every doubling) classifies the motion as quasi-periodic or chaotic: a sweep need not pay
        2000 periods for every chaotic r. (A periodic orbit reached only after a chaotic
        transient longer than that is then reported as chaotic.)
    max_multiple : int, default 64
        Longest period searched for: the motion's Poincare samples are checked for a recurrence after
        up to this many periods, and Newton shooting is run at the period they repeat after.

    Returns
    -------
    SteadyState

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> below = steady_state(car, 3.0)  # in contact: the linear response, eq. (5)
    >>> round(below.max_xt, 6), below.flight_fraction, below.period_multiple, below.kind
    (0.450104, 0.0, 1, 'periodic')
    >>> above = steady_state(car, 6.0)  # beyond the separation point r = 4.39574
    >>> round(above.max_xt, 4), round(above.flight_fraction, 4), above.min_tire_force
    (2.0351, 0.3845, 0.0)
    """
    susp = check_suspension(car)
    r = check_r(r, "a nonlinear steady state")
    tol, max_periods, max_multiple = check_limits(tol, max_periods, max_multiple, MAX_PERIODS)
    z0 = initial_state(susp, r, initial)
    return _steady(_System(susp, r), z0, tol, max_periods, max_multiple)


def frequency_sweep(
    car: Suspension,
    r,
    *,
    direction: Literal["up", "down"] = "up",
    tol: float = 1e-10,
    max_periods: int = 2000,
    max_multiple: int = 64,
    progress: bool | None = None,
) -> Sweep:
    """Nonlinear steady states over frequency ratios, each continuing the branch of the previous one.

    The first frequency starts from the linear steady state; every later one starts from the
    state the previous frequency ended in (its orbit, or where its motion was), as in a slow
    physical sweep, and :func:`steady_state`'s rule applies: the orbit reported is the one the
    motion from there reaches. (A predictor along the branch seeds the shooting, and is accepted
    only on that condition.) Coexisting responses therefore show up as a difference between an
    ``"up"`` and a ``"down"`` sweep (hysteresis); :func:`qcsep.attractors` lists them all at one r.

    At xi = 0 a point whose start is not on an (undamped, neutral) orbit is ``"unconverged"``,
    measured over ``UNDAMPED_SWEEP_WINDOW`` (8) periods without classification (that costs seconds per r for
    undamped chattering flight; :func:`steady_state` classifies one r).

    Parameters
    ----------
    car : Suspension
    r : array_like
        Frequency ratios, > 0; sorted ascending (``"up"``) or descending (``"down"``) first.
    direction : {"up", "down"}
    tol, max_periods, max_multiple
        As in :func:`steady_state`.
    progress : bool or None
        Progress bar (tqdm) for sweeps lasting more than 2 s; False hides it.

    Returns
    -------
    Sweep
        In sweep order, with the linear y0 |Xt/Y0| for comparison and the ``kind`` of each point.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> sweep = frequency_sweep(car, [3.0, 4.0, 5.0, 6.0])
    >>> sweep.flight_fraction.round(3).tolist()
    [0.0, 0.0, 0.329, 0.385]
    >>> bool(np.abs(sweep.max_xt - sweep.linear_max_xt)[:2].max() < 1e-9)  # in contact: linear
    True
    >>> sweep.max_xt.round(3).tolist(), sweep.kind.tolist()
    ([0.45, 0.796, 1.621, 2.035], ['periodic', 'periodic', 'periodic', 'periodic'])
    """
    susp = check_suspension(car)
    r = check_r_values(r, MAX_SAMPLES)
    if not isinstance(direction, str) or direction not in ("up", "down"):  # np.array(["up"]) == "up" is truthy
        raise ValueError(f"direction must be 'up' or 'down'; got {direction!r}")
    r = np.sort(r) if direction == "up" else np.sort(r)[::-1]
    tol, max_periods, max_multiple = check_limits(tol, max_periods, max_multiple, MAX_PERIODS)
    from qcsep.switching.lanes import sweep_lanes  # (numba: loaded on first use)

    # The sweep is one lane of the batched row engine: the atlas's rows are the same computation.
    res = sweep_lanes(susp.eps, susp.xi, np.array([susp.alpha]), r[None, :], susp.y0, tol, max_periods, max_multiple, progress, susp.parts)
    names = ("max_xt", "min_xt", "amplitude", "flight_fraction", "min_tire_force")
    return Sweep(
        r=r,
        period_multiple=res["period"][0],
        converged=res["converged"][0],
        linear_max_xt=susp.y0 * relative_amplitude(susp, r),
        direction=direction,
        kind=res["kind"][0],
        state=res["state"][0],
        car=susp,
        **{name: res[name][0] for name in names},
    )


def poincare_samples(
    car: Suspension, r, *, transient: int = 200, samples: int = 64, initial: InitialState = "steady", progress: bool | None = None
) -> PoincareSamples:
    """Xt once per forcing period after a transient, for a bifurcation diagram.

    The r values are visited in the given order, each starting from the previous one's
    last state (the first from ``initial``), so the diagram follows one branch as a slow
    sweep would.

    Parameters
    ----------
    car : Suspension
    r : array_like
        Frequency ratios, > 0, in sweep order.
    transient : int, default 200
        Forcing periods discarded at each r.
    samples : int, default 64
        Periods sampled at each r (Xt at tau = 0 mod T).
    initial : {"steady", "rest"} or array_like of 4 floats
        Start of the first r.
    progress : bool or None
        Progress bar for runs lasting more than 2 s; False hides it.

    Returns
    -------
    PoincareSamples
        ``r`` (n,) and ``xt`` (n, samples).

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> ps = poincare_samples(car, [3.0, 6.0], transient=100, samples=4)
    >>> bool(np.ptp(ps.xt, axis=1).max() < 1e-9)  # period-1 responses: one point each
    True
    """
    susp = check_suspension(car)
    r = check_r_values(r, MAX_SAMPLES)
    transient = check_integer("transient", transient, 0)
    samples = check_integer("samples", samples, 1)
    if r.size * samples > MAX_SAMPLES:
        raise ValueError(f"len(r) * samples = {r.size * samples} exceeds MAX_SAMPLES = {MAX_SAMPLES}")
    if r.size * (transient + samples) > MAX_PERIODS:
        raise ValueError(f"len(r) * (transient + samples) = {r.size * (transient + samples)} periods exceeds MAX_PERIODS = {MAX_PERIODS}")
    xt = np.empty((r.size, samples))
    z = initial_state(susp, float(r[0]), initial)
    for i, ri in enumerate(progress_bar(r, r.size, "Poincare samples", progress)):
        sys = _System(susp, float(ri))
        v = sys.to_balanced(z)
        mode = sys.mode_of(v)
        if transient:
            v, mode, _, _, _ = sys.periods(v, mode, transient, _Recorder())
        v, mode, _, vs, _ = sys.periods(v, mode, samples, _Recorder())
        xt[i] = vs @ sys.row + 1.0
        z = sys.to_physical(v)
    return PoincareSamples(r=r, xt=xt)
