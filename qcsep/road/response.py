"""A sampled road profile and the exact switching response of a quarter car driven over it.

:class:`RoadProfile`, :func:`simulate_road` and its :class:`RoadResponse`, all re-exported by
:mod:`qcsep.road`; the propagation itself is :mod:`qcsep.switching.road_propagator`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from threadpoolctl import threadpool_limits

from qcsep._progress import progress_bar
from qcsep._result_plots import PlotsRoadResponse
from qcsep.switching.road_propagator import RoadSystem, substeps_needed
from qcsep._validate import check_instance, check_real, check_real_array
from qcsep.dimensional import KMH_PER_M_PER_S, QuarterCar

__all__ = [
    "MIN_SAMPLES_PER_WHEEL_HOP",
    "SPEED_RANGE_KMH",
    "POSITION_MAX_M",
    "HEIGHT_MAX_M",
    "DX_MIN_M",
    "RoadProfile",
    "RoadEvent",
    "RoadResponse",
    "simulate_road",
]

#: The wheel-hop period must hold at least this many road samples, so that the linear
#: interpolation between samples (a low-pass of sinc^2 shape) keeps 95 % of the road's
#: spectrum near wheel hop: sinc^2(pi / 8) = 0.95.
MIN_SAMPLES_PER_WHEEL_HOP = 8
#: Speeds the road functions take, km/h: from 1 m per hour to 10,000 km/h (the land speed record
#: is 1228 km/h). Far outside, the variances and time steps over- or underflow.
SPEED_RANGE_KMH = (1e-3, 1e4)
#: Largest |position| along a road, m: 25 times round the Earth.
POSITION_MAX_M = 1e9
#: Largest |road height|, m: above any road's altitude.
HEIGHT_MAX_M = 1e4
#: Finest sample spacing :func:`simulate_road` takes, m (a micrometre: far below a tire's
#: contact patch; finer spacings make time steps that underflow).
DX_MIN_M = 1e-6


def check_speed_kmh(speed_kmh, array: bool = False):
    """A speed (or an array of speeds, at least one) in :data:`SPEED_RANGE_KMH`."""
    lo, hi = SPEED_RANGE_KMH
    if not array:
        return check_real("speed_kmh", speed_kmh, lower=lo, upper=hi, unit="km/h")
    speed = check_real_array("speed_kmh", speed_kmh, lower=lo, upper=hi, unit="km/h")
    if speed.size == 0:
        raise ValueError(f"speed_kmh must hold at least one speed in [{lo:g}, {hi:g}] km/h; got an empty array")
    return speed


@dataclass(frozen=True)
class RoadProfile:
    """A road height profile sampled along the road.

    Parameters
    ----------
    x_m : array_like
        Positions along the road in m, strictly increasing (uniformly spaced for
        :func:`simulate_road`).
    height_m : array_like
        Road height at ``x_m`` in m; between samples the road is taken as linear.

    Examples
    --------
    >>> road = RoadProfile([0.0, 0.5, 1.0], [0.0, 0.01, 0.0])
    >>> road.dx_m, road.length_m
    (0.5, 1.0)
    >>> RoadProfile([0.0, 1.0, 1.0], [0.0, 0.0, 0.0])
    Traceback (most recent call last):
    ...
    ValueError: x_m must be strictly increasing; x_m[2] = 1 m follows x_m[1] = 1 m
    """

    x_m: np.ndarray
    height_m: np.ndarray

    def __post_init__(self) -> None:
        x = check_real_array("x_m", self.x_m, lower=-POSITION_MAX_M, upper=POSITION_MAX_M, unit="m")
        h = check_real_array("height_m", self.height_m, lower=-HEIGHT_MAX_M, upper=HEIGHT_MAX_M, unit="m")
        if x.ndim != 1 or x.size < 2:
            raise ValueError(f"x_m must be a 1-d array of at least 2 positions; got shape {x.shape}")
        if h.shape != x.shape:
            raise ValueError(f"height_m must have the shape of x_m {x.shape}; got {h.shape}")
        steps = np.diff(x)
        if not np.all(steps > 0):
            i = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ValueError(f"x_m must be strictly increasing; x_m[{i}] = {x[i]:g} m follows x_m[{i - 1}] = {x[i - 1]:g} m")
        object.__setattr__(self, "x_m", x)
        object.__setattr__(self, "height_m", h)

    @property
    def dx_m(self) -> float:
        """Mean sample spacing in m."""
        return float((self.x_m[-1] - self.x_m[0]) / (self.x_m.size - 1))

    @property
    def length_m(self) -> float:
        """Length from the first to the last sample in m."""
        return float(self.x_m[-1] - self.x_m[0])


class RoadEvent(NamedTuple):
    """A change of contact state: ``kind`` is ``"lift-off"`` or ``"touch-down"``."""

    time_s: float
    x_m: float
    kind: str


@dataclass(frozen=True)
class RoadResponse(PlotsRoadResponse):
    """The exact switching response of a quarter car driven over a road profile.

    Attributes
    ----------
    car : QuarterCar
    speed_kmh : float
    t_s : numpy.ndarray
        Time in s from the first sample: every road sample (or sub-step, see
        :func:`simulate_road`), with the instant of every switch inserted.
    x_m : numpy.ndarray
        Position of the wheel along the road, m (``profile.x_m[0] + v t``).
    road_m, wheel_m : numpy.ndarray
        Road height and wheel displacement (from its static position on a flat road), m.
    tire_force_n : numpy.ndarray
        Road-on-tire force kt (y - xu + delta) clipped at 0 in N: the static load
        (ms + mu) g in equilibrium, 0 in flight; it never pulls.
    contact : numpy.ndarray of bool
        True where the tire touches the road (at a switch: the state after it).
    events : list of RoadEvent
        Every lift-off and touch-down, in time order.
    transient_s : float
        Start of the window of the statistics below: the run starts from rest at static
        equilibrium, and the first ``transient_s`` seconds (the start-up transient) are left
        out of ``flight_fraction``, ``lift_offs``, ``lift_offs_per_km`` and ``airtimes_s``.
    """

    car: QuarterCar
    speed_kmh: float
    t_s: np.ndarray
    x_m: np.ndarray
    road_m: np.ndarray
    wheel_m: np.ndarray
    tire_force_n: np.ndarray
    contact: np.ndarray
    events: list[RoadEvent] = field(repr=False)
    transient_s: float = 0.0

    @property
    def flight_intervals_s(self) -> list[tuple[float, float]]:
        """(lift-off, touch-down) times in s of every flight; one under way at the end is cut there."""
        intervals, since = [], None
        for ev in self.events:
            if ev.kind == "lift-off":
                since = ev.time_s
            elif ev.kind == "touch-down" and since is not None:
                intervals.append((since, ev.time_s))
                since = None
        if since is not None:
            intervals.append((since, float(self.t_s[-1])))
        return intervals

    @property
    def duration_s(self) -> float:
        """Length of the statistics window in s (after the transient)."""
        return float(self.t_s[-1]) - self.transient_s

    @property
    def airtimes_s(self) -> np.ndarray:
        """Duration in s of every flight that lifts off after the transient (the last one cut at the end)."""
        return np.array([b - a for a, b in self.flight_intervals_s if a >= self.transient_s])

    @property
    def flight_fraction(self) -> float:
        """Share of the time after the transient with the wheel off the road."""
        t0 = self.transient_s
        flown = sum(b - max(a, t0) for a, b in self.flight_intervals_s if b > t0)
        return flown / self.duration_s

    @property
    def lift_offs(self) -> int:
        """Number of lift-offs after the transient."""
        return sum(1 for ev in self.events if ev.kind == "lift-off" and ev.time_s >= self.transient_s)

    @property
    def lift_offs_per_km(self) -> float:
        """Lift-offs per km of road after the transient."""
        return self.lift_offs / (self.duration_s * self.speed_kmh / KMH_PER_M_PER_S / 1e3)


def _check_sampling(car: QuarterCar, profile: RoadProfile, speed: float) -> float:
    steps = np.diff(profile.x_m)
    dx = profile.dx_m
    if dx < DX_MIN_M:
        raise ValueError(f"profile dx = {dx:g} m is finer than DX_MIN_M = {DX_MIN_M:g} m; resample the profile coarser")
    if np.abs(steps - dx).max() > 1e-6 * dx:
        raise ValueError(f"profile.x_m must be uniformly spaced (steps from {steps.min():g} to {steps.max():g} m); resample the profile first")
    f_hop = car.wheel_hop_frequency_hz
    dx_max = speed / KMH_PER_M_PER_S / (MIN_SAMPLES_PER_WHEEL_HOP * f_hop)
    if dx > dx_max:
        raise ValueError(
            f"profile dx = {dx:g} m is too coarse for speed_kmh = {speed:g}: the wheel-hop frequency "
            f"{f_hop:.3g} Hz needs at least {MIN_SAMPLES_PER_WHEEL_HOP} road samples per period, "
            f"dx <= v / ({MIN_SAMPLES_PER_WHEEL_HOP} f_hop) = {dx_max:.3g} m (or drive faster than "
            f"{dx * MIN_SAMPLES_PER_WHEEL_HOP * f_hop * KMH_PER_M_PER_S:.3g} km/h)"
        )
    return dx


def _default_transient_s(susp, omega_s: float, duration_s: float) -> float:
    # Three time constants of the slowest in-contact mode (eqs. 1-2), at most half the run;
    # an undamped car never forgets its start, so nothing is discarded then.
    a2, eps, xi = susp.alpha**2, susp.eps, susp.xi
    m = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-1, 1, -2 * xi, 2 * xi], [eps, -eps - a2, 2 * eps * xi, -2 * eps * xi]])
    decay = float(-np.linalg.eigvals(m).real.max())
    if decay <= 1e-12:
        return 0.0
    return min(3.0 / (decay * omega_s), 0.5 * duration_s)


def simulate_road(
    car: QuarterCar, profile: RoadProfile, *, speed_kmh: float, transient_s: float | None = None, progress: bool | None = None
) -> RoadResponse:
    """The exact switching response of a quarter car driven over a road at constant speed.

    Eqs. (1)-(3) with the road linear between its samples: each road interval is one exact
    propagation with ramp forcing (the road height and slope are carried as extra states of a
    matrix exponential), in contact with the tire force kt (y - xu + delta) and in flight
    with none. Every lift-off and touch-down is located as a root of the gap, however short
    the flight (see :mod:`qcsep.switching.road_propagator`). Long stiff intervals are split into equal
    sub-steps (exact too: the road is linear on each), and the output then has their times.

    The car starts from rest in static equilibrium on the first sample, Xs = Xu = y(0).

    Parameters
    ----------
    car : QuarterCar
    profile : RoadProfile
        Uniformly sampled, fine enough for the speed: at least
        ``MIN_SAMPLES_PER_WHEEL_HOP`` = 8 samples per wheel-hop period, dx <= v / (8 f_hop).
    speed_kmh : float
        Constant speed in km/h, in ``SPEED_RANGE_KMH`` (1e-3 to 1e4).
    transient_s : float or None
        Start-up time in s left out of the statistics (not out of the arrays). None: three
        time constants of the slowest in-contact mode (about 1.2 s for the sedan preset), at
        most half the run; 0 for an undamped car. 0 keeps everything.
    progress : bool or None
        Progress bar (tqdm) for runs lasting more than 2 s; True always, False never.

    Returns
    -------
    RoadResponse

    Raises
    ------
    ValueError
        For a non-positive speed, a profile that is not uniformly spaced or too coarse for the
        speed (the message says what the wheel-hop frequency needs), or ``transient_s`` not
        shorter than the run.

    Examples
    --------
    >>> import qcsep
    >>> car = qcsep.preset("sedan")
    >>> rough = qcsep.iso8608_profile("E", length_m=500.0, seed=3)
    >>> response = qcsep.simulate_road(car, rough, speed_kmh=80.0)
    >>> response.lift_offs, round(response.flight_fraction, 4), round(response.lift_offs_per_km, 1)
    (157, 0.1303, 337.2)
    >>> bool(response.tire_force_n.min() >= 0.0), response.events[0].kind
    (True, 'lift-off')
    >>> qcsep.simulate_road(car, rough, speed_kmh=10.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: profile dx = 0.05 m is too coarse for speed_kmh = 10: the wheel-hop frequency 10.7 Hz needs ...
    """
    car = check_instance("car", car, QuarterCar, hint="use qcsep.preset(name) or qcsep.QuarterCar(...)")
    profile = check_instance("profile", profile, RoadProfile, hint="use qcsep.iso8608_profile(...) or RoadProfile(x_m, height_m)")
    speed = check_speed_kmh(speed_kmh)
    dx = _check_sampling(car, profile, speed)
    susp, scales = car.nondimensional(), car.scales
    v = speed / KMH_PER_M_PER_S
    duration = profile.length_m / v
    if transient_s is None:
        transient = _default_transient_s(susp, scales.omega_s, duration)
    else:
        transient = check_real("transient_s", transient_s, lower=0.0, upper=duration, unit="s")
        if transient >= duration:
            raise ValueError(f"transient_s must be shorter than the run ({duration:g} s); got {transient:g}")
    # Nondimensional road (in static tire deflections) on a grid of equal sub-steps.
    h_interval = scales.omega_s * dx / v
    sub = substeps_needed(susp, h_interval)
    road = profile.height_m / scales.delta
    if sub > 1:
        fine = np.arange(road.size * sub - sub + 1) / sub
        road = np.interp(fine, np.arange(road.size), road)
    slope = np.diff(road) / (h_interval / sub)
    system = RoadSystem(susp, h_interval / sub)
    z0 = np.array([road[0], road[0], 0.0, 0.0])
    bar = _progress_bar(slope.size, progress)
    try:
        # The run is a long chain of small matrix products; a multi-threaded BLAS only adds
        # overhead there, and on a shared or oversubscribed machine (Binder, CI) it made the
        # same run 4-6x slower (measured: 10 km of class C in 0.58 s, 0.15 s on one thread).
        with threadpool_limits(limits=1, user_api="blas"):
            states, modes, switches = system.run(z0, road, slope, bar)
    finally:
        if bar is not None:
            bar.close()
    tau = np.arange(road.size) * system.h
    table = system.table
    t_sw = np.array([ts for ts, _, _ in switches])
    z_sw = np.array([z for _, _, z in switches]).reshape(-1, 4)
    # Each switch's new mode is the next one's old mode, the last one's the mode the run ends in.
    olds = [old for _, old, _ in switches]
    after = np.array(olds[1:] + [int(modes[-1])], dtype=np.int64)[: len(olds)]
    order = np.argsort(np.concatenate([tau, t_sw]), kind="stable")
    t_all = np.concatenate([tau, t_sw])[order] / scales.omega_s
    road_all = np.concatenate([road, np.interp(t_sw, tau, road)])[order]
    wheel_all = np.concatenate([states[:, 1], z_sw[:, 1]])[order]
    contact = table.in_contact[np.concatenate([modes.astype(np.int64), after])][order]
    static_load = (car.ms + car.mu) * car.g
    compression = 1.0 - (wheel_all - road_all)
    if susp.tyre_damping > 0.0:  # the no-pull rule on kt delta + ct delta': Xt' = Xu' - Y', Y' the interval's slope
        interval = np.minimum(np.searchsorted(tau, t_sw, side="right") - 1, slope.size - 1)
        rate = np.concatenate([states[:, 3] - np.append(slope, slope[-1]), z_sw[:, 3] - slope[interval]])[order]
        compression = compression - susp.tyre_damping * rate
    force = static_load * np.maximum(0.0, compression)
    force[~contact] = 0.0
    x0 = float(profile.x_m[0])
    events = [
        RoadEvent(ts / scales.omega_s, x0 + v * ts / scales.omega_s, table.describe(old, int(new))) for (ts, old, _), new in zip(switches, after)
    ]
    return RoadResponse(
        car=car,
        speed_kmh=speed,
        t_s=t_all,
        x_m=x0 + v * t_all,
        road_m=road_all * scales.delta,
        wheel_m=wheel_all * scales.delta,
        tire_force_n=force,
        contact=contact,
        events=events,
        transient_s=transient,
    )


def _progress_bar(total: int, progress: bool | None):
    if progress is False:
        return None
    return progress_bar(total=total, desc="road", unit="step", progress=progress)
