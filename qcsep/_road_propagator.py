"""Exact switching response of the quarter car to a sampled road, linear between samples.

:func:`simulate_road` and its :class:`RoadResponse` (both re-exported by :mod:`qcsep.road`),
and the engine behind them, which works in the paper's nondimensional variables (time tau = omega_s t, displacements in static tire deflections delta, see
:class:`qcsep.Suspension`), eqs. (1)-(3) with the road Y(tau) piecewise linear.

Why it is exact: on each road interval the road is Y_k + S_k (tau - tau_k), so the state
``(Xs, Xu, Xs', Xu', Y, S, 1)`` obeys ``w' = M w`` in either contact state, and one step is
``expm(M h)``, the same matrix on every interval (uniform sampling). Only the slope S changes
from one interval to the next. Hence a run of ``c`` steps in one contact state is a linear map
of the start state and of the road samples: block starts follow one 4x4 recursion, and the
states inside all blocks of a window come from one matrix product (a block lower-triangular
Toeplitz matrix of the impulse responses).

Why no switch is missed: within a step the gap ``Xt - 1 = Xu - Y - 1`` is a Taylor polynomial
(degree 24, about the step's midpoint) whose coefficients are a fixed linear map of the step's
start state; the step is short enough (``||M h / 2||_1 <= 1.5`` after balancing, sub-steps if
needed) that the truncation is below 1e-20. A step is *proved* switch-free when the constant
coefficient outweighs the sum of the others' moduli; every other step goes to the switch
finder of :mod:`qcsep.nonlinear` (critical points from companion-matrix eigenvalues, then
safeguarded Newton), so a flight is found however short it is, as long as the tire rises
above ``Xt = 1`` by more than rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import scipy.linalg

from qcsep._validate import check_instance, check_real

# The switch finder is shared with the sinusoidal propagator. Its home moves to
# qcsep._propagator when qcsep/nonlinear.py is split; this is the only import to change.
from qcsep.nonlinear import _CANCEL, _exit_brackets, _refine
from qcsep.suspension import Suspension

if TYPE_CHECKING:
    from qcsep.dimensional import QuarterCar
    from qcsep.road import RoadProfile

CONTACT, FLIGHT = 0, 1
_SIGN = (-1.0, 1.0)  # q = sign * (Xt - 1) is > 0 inside the current mode
_DEGREE = 24
_TAU = 1.5  # ||M_balanced h / 2||_1 <= _TAU: Taylor truncation <= 1.5^25 / 25! ~ 1e-21
_FACTORIALS = np.array([math.factorial(k) for k in range(_DEGREE + 1)], dtype=float)
_KPOW = np.arange(_DEGREE + 1, dtype=float)
_BLOCK = 32  # steps per block of the exact free run
_WINDOWS = (32, 128, 512, 2048, 8192)  # steps screened at once: grows while they are switch-free
_MAX_SWITCHES_PER_STEP = 64


def substeps_needed(susp: Suspension, h: float) -> int:
    """Sub-steps per road interval of length ``h`` (tau) that keep ``||M h_sub / 2||_1 <= 1.5``."""
    mats, _ = _balanced_matrices(susp)
    norm = max(np.abs(m).sum(axis=0).max() for m in mats)
    return max(1, math.ceil(norm * h / (2.0 * _TAU)))


def _matrices(susp: Suspension) -> list[np.ndarray]:
    a2, eps, xi = susp.alpha**2, susp.eps, susp.xi
    mats = []
    for mode in (CONTACT, FLIGHT):
        m = np.zeros((7, 7))
        m[0, 2] = m[1, 3] = 1.0
        m[2, :4] = [-1.0, 1.0, -2 * xi, 2 * xi]  # eq. (1)
        m[3, :4] = [eps, -eps, 2 * eps * xi, -2 * eps * xi]
        if mode == CONTACT:  # eq. (2): the tire pushes with alpha^2 (Y - Xu)
            m[3, 1] -= a2
            m[3, 4] = a2
        else:  # eq. (3): no tire force, the static preload (gravity) remains
            m[3, 6] = -a2
        m[4, 5] = 1.0  # Y' = S; S' = 0 within an interval
        mats.append(m)
    return mats


def _balanced_matrices(susp: Suspension):
    mats = _matrices(susp)
    # One diagonal scaling (powers of 2, exact) for both modes keeps the norms near the
    # spectral radius, so the Taylor bound allows steps as long as accuracy does.
    _, (scale, _) = scipy.linalg.matrix_balance(np.abs(mats[0]) + np.abs(mats[1]), permute=False, separate=True)
    return [m * scale[None, :] / scale[:, None] for m in mats], scale


class RoadSystem:
    """Everything precomputed for one car and one step length ``h`` (tau)."""

    def __init__(self, susp: Suspension, h: float):
        mats, scale = _balanced_matrices(susp)
        self.h, self.hh = h, 0.5 * h
        row = np.array([0.0, 1.0, 0.0, 0.0, -1.0, 0.0, -1.0])  # Xt - 1 = Xu - Y - 1
        d, d_inv = scale, 1.0 / scale
        self.taylor, self.rows, self.e_half, self.gap_map, self.powers, self.inner, self.across = [], [], [], [], [], [], []
        c = _BLOCK
        for m in mats:
            mh = m * self.hh
            s = np.empty((_DEGREE + 1, 7, 7))
            s[0] = np.eye(7)
            for k in range(1, _DEGREE + 1):
                s[k] = s[k - 1] @ mh
            s /= _FACTORIALS[:, None, None]
            s = s * d[None, :, None] * d_inv[None, None, :]  # back to physical coordinates
            e_half = s.sum(axis=0)  # the Taylor sum is expm(M h / 2) to rounding (||M h/2|| <= 1.5)
            rows = row @ s  # (degree + 1, 7): Taylor coefficients of Xt - 1 about a midpoint
            e_step = e_half @ e_half
            a, b = e_step[:4, :4], e_step[:4, 4:]  # z -> A z + B (Y, S, 1)
            p = np.empty((c + 1, 4, 4))
            p[0] = np.eye(4)
            for j in range(1, c + 1):
                p[j] = a @ p[j - 1]
            # Within a block, Z[j] = A^j z0 + sum_{i<j} A^(j-1-i) B u_i: a block lower-triangular
            # Toeplitz matrix, rows (j, state), columns (i, input); row j = c is the block's end.
            kernel = p[:c] @ b  # (c, 4, 3)
            toeplitz = np.zeros((c + 1, 4, c, 3))
            for j in range(1, c + 1):
                toeplitz[j, :, :j, :] = kernel[j - 1 :: -1].transpose(1, 0, 2)
            toeplitz = toeplitz.reshape(c + 1, 4, 3 * c)
            self.taylor.append(s.reshape(_DEGREE + 1, 49))
            self.rows.append(rows)
            self.e_half.append(e_half)
            self.gap_map.append(rows @ e_half)  # (degree + 1, 7): coefficients from a step's start
            self.powers.append(p)
            self.inner.append(toeplitz[:c].reshape(4 * c, 3 * c).T.copy())  # (3c, 4c): u_block @ inner
            self.across.append(toeplitz[c].T.copy())  # (3c, 4): the block's end

    def expm_taylor(self, mode: int, x: float) -> np.ndarray:
        """expm(M x) for |x| <= h / 2, from the Taylor stack."""
        return ((x / self.hh) ** _KPOW @ self.taylor[mode]).reshape(7, 7)

    def run(self, z0: np.ndarray, road: np.ndarray, slope: np.ndarray, progress=None):
        """Propagate from ``z0`` over ``slope.size`` steps; ``road`` holds Y at the step starts
        and the end (``slope.size + 1`` values).

        Returns (Z, modes, events): the state (Xs, Xu, Xs', Xu') and the contact state at
        every step start and at the end, and a list of (tau, old_mode) switches, tau measured
        from the first sample.
        """
        n = slope.size
        out = np.empty((n + 1, 4))
        modes = np.empty(n + 1, dtype=np.int8)
        events: list[tuple[float, int]] = []
        # Inputs per step (Y, S, 1), padded by zeros to whole blocks past the end (states
        # there are never used: a state depends only on the inputs before it).
        inputs = np.zeros((n + _WINDOWS[-1] + _BLOCK, 3))
        inputs[:n] = np.column_stack([road[:n], slope, np.ones(n)])
        z = np.asarray(z0, dtype=float)
        mode = CONTACT if z[1] - road[0] - 1.0 < 0.0 else FLIGHT
        rung = 0
        k = 0
        while k < n:
            w = min(_WINDOWS[rung], n - k)
            zs = self._free_run(mode, z, inputs[k : k + w + _BLOCK], w)  # states at steps k .. k + w
            g = self.gap_map[mode]
            coef = zs[:w] @ g[:, :4].T + inputs[k : k + w] @ g[:, 4:].T  # (w, degree + 1)
            margin = _SIGN[mode] * coef[:, 0] - np.abs(coef[:, 1:]).sum(axis=1)
            bad = np.flatnonzero(margin <= 0.0)
            done = int(bad[0]) if bad.size else w
            out[k : k + done] = zs[:done]
            modes[k : k + done] = mode
            k += done
            if done < w:  # step k may hold switches: handle it exactly
                out[k] = zs[done]
                modes[k] = mode
                v = np.concatenate([zs[done], inputs[k]])
                v, mode = self._step(v, mode, k * self.h, events)
                z = v[:4]
                k += 1
                rung = 0
            else:
                z = zs[done]
                rung = min(rung + 1, len(_WINDOWS) - 1)
            if progress is not None:
                progress.update(done + (done < w))
        out[n] = z
        modes[n] = mode
        return out, modes, events

    def _free_run(self, mode: int, z: np.ndarray, inputs: np.ndarray, w: int) -> np.ndarray:
        """States at steps 0..w of a run that stays in ``mode``, from ``z`` (block by block).

        The block starts follow one 4x4 recursion; the states inside every block then come
        from one matrix product over all blocks (cost per step independent of the window).
        """
        c = _BLOCK
        nb = w // c + 1
        u = inputs[: nb * c].reshape(nb, 3 * c)
        drive = u @ self.across[mode]  # (nb, 4): the inputs' share of each block's end
        pc = self.powers[mode][c]
        starts = np.empty((nb, 4))
        for b in range(nb):
            starts[b] = z
            z = pc @ z + drive[b]
        zs = np.einsum("jrs,bs->bjr", self.powers[mode][:c], starts) + (u @ self.inner[mode]).reshape(nb, c, 4)
        return zs.reshape(nb * c, 4)[: w + 1]

    def _step(self, v: np.ndarray, mode: int, t_start: float, events: list):
        """One step that may hold switches, each located as a root of the gap polynomial."""
        t_end = t_start + self.h
        hw = self.hh
        e_hw = self.e_half[mode]
        v_mid = e_hw @ v
        center = t_start + hw
        a = self.rows[mode] @ v_mid
        brackets = _exit_brackets(_SIGN[mode] * a, False)
        if brackets == _CANCEL:  # only a segment that starts at a switch can be cancelled
            brackets = []
        for _ in range(_MAX_SWITCHES_PER_STEP):
            for lo, hi in brackets:
                u = _refine(_SIGN[mode] * a, lo, hi)
                t_sw = center + u * hw
                v_sw = self.expm_taylor(mode, u * hw) @ v_mid
                new = 1 - mode
                hw2 = 0.5 * (t_end - t_sw)
                if hw2 <= 1e-15 * self.h:  # the switch is at the end of the step
                    events.append((t_sw, mode))
                    return v_sw, new
                e_hw2 = self.expm_taylor(new, hw2)
                v_mid2 = e_hw2 @ v_sw
                a2 = (self.rows[new] @ v_mid2) * (hw2 / self.hh) ** _KPOW
                br2 = _exit_brackets(_SIGN[new] * a2, True)
                if br2 == _CANCEL:
                    continue  # the new mode would end at once: an excursion below rounding
                events.append((t_sw, mode))
                mode, hw, e_hw, v_mid, center, a, brackets = new, hw2, e_hw2, v_mid2, t_sw + hw2, a2, br2
                break
            else:
                return e_hw @ v_mid, mode
        raise RuntimeError(f"more than {_MAX_SWITCHES_PER_STEP} switches in one road interval")


# --------------------------------------------------------------------------- the response

_KMH = 3.6
#: The wheel-hop period must hold at least this many road samples, so that the linear
#: interpolation between samples (a low-pass of sinc^2 shape) keeps 95 % of the road's
#: spectrum near wheel hop: sinc^2(pi / 8) = 0.95.
MIN_SAMPLES_PER_WHEEL_HOP = 8


class RoadEvent(NamedTuple):
    """A change of contact state: ``kind`` is ``"lift-off"`` or ``"touch-down"``."""

    time_s: float
    x_m: float
    kind: str


@dataclass(frozen=True)
class RoadResponse:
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
            elif since is not None:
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
        return self.lift_offs / (self.duration_s * self.speed_kmh / _KMH / 1e3)


def _check_sampling(car: QuarterCar, profile: RoadProfile, speed: float) -> float:
    steps = np.diff(profile.x_m)
    dx = profile.dx_m
    if np.abs(steps - dx).max() > 1e-6 * dx:
        raise ValueError(
            f"profile.x_m must be uniformly spaced (steps from {steps.min():g} to {steps.max():g} m); "
            "resample the profile first"
        )
    f_hop = car.wheel_hop_frequency_hz
    dx_max = speed / _KMH / (MIN_SAMPLES_PER_WHEEL_HOP * f_hop)
    if dx > dx_max:
        raise ValueError(
            f"profile dx = {dx:g} m is too coarse for speed_kmh = {speed:g}: the wheel-hop frequency "
            f"{f_hop:.3g} Hz needs at least {MIN_SAMPLES_PER_WHEEL_HOP} road samples per period, "
            f"dx <= v / ({MIN_SAMPLES_PER_WHEEL_HOP} f_hop) = {dx_max:.3g} m (or drive faster than "
            f"{dx * MIN_SAMPLES_PER_WHEEL_HOP * f_hop * _KMH:.3g} km/h)"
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
    car: QuarterCar,
    profile: RoadProfile,
    speed_kmh: float,
    transient_s: float | None = None,
    progress: bool | None = None,
) -> RoadResponse:
    """The exact switching response of a quarter car driven over a road at constant speed.

    Eqs. (1)-(3) with the road linear between its samples: each road interval is one exact
    propagation with ramp forcing (the road height and slope are carried as extra states of a
    matrix exponential), in contact with the tire force kt (y - xu + delta) and in flight
    with none. Every lift-off and touch-down is located as a root of the gap, however short
    the flight (see :mod:`qcsep._road_propagator`). Long stiff intervals are split into equal
    sub-steps (exact too: the road is linear on each), and the output then has their times.

    The car starts from rest in static equilibrium on the first sample, Xs = Xu = y(0).

    Parameters
    ----------
    car : QuarterCar
    profile : RoadProfile
        Uniformly sampled, fine enough for the speed: at least
        ``MIN_SAMPLES_PER_WHEEL_HOP`` = 8 samples per wheel-hop period, dx <= v / (8 f_hop).
    speed_kmh : float
        Constant speed in km/h, > 0.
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
    from qcsep.dimensional import QuarterCar
    from qcsep.road import RoadProfile  # here: qcsep.road imports this module

    car = check_instance("car", car, QuarterCar, hint="use qcsep.preset(name) or qcsep.QuarterCar(...)")
    profile = check_instance("profile", profile, RoadProfile, hint="use qcsep.iso8608_profile(...) or RoadProfile(x_m, height_m)")
    speed = check_real("speed_kmh", speed_kmh, lower=0.0, inclusive=False, unit="km/h")
    dx = _check_sampling(car, profile, speed)
    susp, scales = car.nondimensional(), car.scales
    v = speed / _KMH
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
        states, modes, switches = system.run(z0, road, slope, bar)
    finally:
        if bar is not None:
            bar.close()
    tau = np.arange(road.size) * system.h
    t_sw = np.array([ts for ts, _ in switches])
    after = np.array([1 - old for _, old in switches], dtype=np.int8)
    order = np.argsort(np.concatenate([tau, t_sw]), kind="stable")
    t_all = np.concatenate([tau, t_sw])[order] / scales.omega_s
    road_all = np.concatenate([road, np.interp(t_sw, tau, road)])[order]
    wheel_all = np.concatenate([states[:, 1], np.interp(t_sw, tau, road) + 1.0])[order]
    contact = np.concatenate([modes, after])[order] == CONTACT
    static_load = (car.ms + car.mu) * car.g
    force = static_load * np.maximum(0.0, 1.0 - (wheel_all - road_all))
    force[~contact] = 0.0
    x0 = float(profile.x_m[0])
    events = [
        RoadEvent(ts / scales.omega_s, x0 + v * ts / scales.omega_s, "lift-off" if old == CONTACT else "touch-down")
        for ts, old in switches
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
    # tqdm shows nothing for runs shorter than `delay` seconds: a slider redraw stays silent.
    from tqdm.auto import tqdm

    return tqdm(total=total, desc="road", unit="step", delay=0.0 if progress else 2.0, leave=False)
