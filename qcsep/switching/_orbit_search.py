"""Periodic orbits of the switching quarter car: Newton shooting, verification, and the motion that reaches them.

Private machinery shared by :mod:`qcsep.switching.responses` (``steady_state``, ``frequency_sweep``) and
:mod:`qcsep.switching.attractors`. Three rules make a reported orbit trustworthy:

1. **Verified.** Newton shooting on the n-period Poincare map stops only when the orbit re-closes
   under the exact propagator to an *absolute* tolerance in the model's units (static tire
   deflections, and deflections per unit tau for velocities): an iterate thrown to 1e17 cannot pass
   a test relative to its own size. The orbit must also satisfy the period-average identity
   (see :func:`_mean_tire_force`), and its Floquet multipliers are classified as attracting,
   neutral or unstable. Iterates beyond :func:`_state_bound` are rejected as diverging.
2. **Minimal.** An orbit found for n periods is reduced to the smallest divisor of n that closes.
3. **Reached.** An orbit is reported for a start only when the motion from that start is seen to
   arrive: it is integrated until its Poincare sample is within ``REACH_FACTOR tol`` of the orbit
   (or has closed in on it by ``CLOSE_IN`` = 1e-3), following the Floquet (linearised) prediction
   of its deviation all the way (:func:`_follows`, the rule :func:`qcsep.switching._shooting_kernels.reaches`).
   For an orbit that never leaves the road this ends as soon as the deviation provably keeps the
   motion in contact, where it is linear and converges (:func:`qcsep.switching._certificates.contact_gain`);
   for one that leaves it, as soon as the deviation is inside a ball where the period map provably
   contracts (:func:`qcsep.switching._certificates.hopping_radius`). A Newton solution near some other orbit is never reported for it.

The rules are compiled once (:mod:`qcsep.switching._shooting_kernels`: ``newton``, ``verify``, ``reaches``) and
called by this module and by the atlas lanes (:mod:`qcsep.switching.lanes`) alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from qcsep.switching._propagator import _FLIGHT, _Recorder, _System
from qcsep._validate import NONLINEAR_R_MAX, check_integer, check_real, check_real_array
from qcsep.linear import UndampedResonanceError, steady_state_amplitudes
from qcsep.suspension import Suspension

TOL_MAX = 1e-6  # a looser shooting tolerance would let visibly wrong orbits pass
STABILITY_MARGIN = 1e-7  # |multiplier| within 1 +- this is "neutral" (qcsep.switching._shooting_kernels.STABILITY_MARGIN)
_NEWTON_ITER = 8
#: Periods over which a response that is not periodic is measured and classified (qcsep.WINDOW).
WINDOW = 256
#: Periods over which an undamped sweep point that did not start on an orbit is measured (it never
#: settles; classifying its chattering flight would cost a WINDOW of periods, seconds, per r).
UNDAMPED_SWEEP_WINDOW = 8
_SWEEP_START_ADVICE = (
    "frequency_sweep starts from the linear steady state at its first r: begin the sweep at an r off "
    "the undamped in-contact resonances, or use xi > 0"
)


def sweep_window(xi: float, max_multiple: int) -> int:
    """The window a sweep measures a non-periodic point over: WINDOW, or UNDAMPED_SWEEP_WINDOW at xi = 0."""
    return WINDOW if xi > 0 else UNDAMPED_SWEEP_WINDOW


def check_tol(tol) -> float:
    """The shooting tolerance: a float in (0, TOL_MAX]; the message says the range."""
    tol = check_real("tol", tol, lower=0.0, upper=TOL_MAX, inclusive=False)
    return tol


def _state_bound(sys: _System) -> float:
    """Largest |Xs|, |Xu|, |Xs'|, |Xu'| considered physical: beyond it an iterate is diverging.

    Real orbits stay within a few hundred road amplitudes even at resonance with xi = 0.005;
    a million is far out, and shooting there cannot meet an absolute tolerance anyway.
    """
    return 1e6 * (1.0 + sys.susp.y0) * max(1.0, sys.r)


@dataclass
class _Orbit:
    """A verified periodic orbit: ``n`` forcing periods (minimal), state ``z`` at phase 0."""

    n: int
    v: np.ndarray  # balanced state at tau = 0
    z: np.ndarray  # physical (Xs, Xu, Xs', Xu') at tau = 0
    jacobian: np.ndarray  # physical 4x4 monodromy matrix of the n-period map
    multipliers: np.ndarray
    max_multiplier: float
    stability: str  # "attracting", "neutral" or "unstable"
    closure: float  # max |P^n(z) - z|, absolute
    mean_tire_force: float  # over the orbit, in the units of the static load alpha^2
    points: np.ndarray  # (n, 4): the orbit's Poincare points, z first
    rec: _Recorder  # polynomials of Xt over the n periods (for the measures)

    @property
    def lyapunov(self) -> float:
        """Largest Lyapunov exponent per forcing period: log of the largest multiplier over n."""
        return math.log(self.max_multiplier) / self.n if self.max_multiplier > 0 else -math.inf


def _mean_tire_force(sys: _System, rec: _Recorder, n: int) -> float:
    """Mean road-on-tire force over n periods, from the recorded Xt polynomials.

    The identity it must satisfy on any periodic orbit: add eq. (1) to eq. (2)/eps (or (3)/eps in
    flight). The spring and damper forces cancel and ``Xs'' + Xu''/eps = -(alpha^2/eps) min(Xt, 1)``.
    Averaged over a period of the orbit the accelerations average to zero (the velocities return),
    so the mean of ``min(Xt, 1)`` is 0, i.e. the mean tire force ``alpha^2 (1 - min(Xt, 1))``
    equals ``alpha^2``, the static load: on average the road carries the car's weight. If the
    velocities return only to within ``d``, the mean force is off by at most ``(1 + eps) d / (n T)``.
    """
    a2 = sys.susp.alpha**2
    return -a2 * rec.contact_integral(sys.hh) / (n * sys.period)


def _newton(sys: _System, v: np.ndarray, n: int, tol: float):
    """Newton shooting for a fixed point of the n-period map (compiled: :func:`qcsep.switching._shooting_kernels.newton`).

    Up to _NEWTON_ITER iterates, each run n periods with its monodromy; it stops when the closure
    ``max |P^n(z) - z|`` (absolute, physical) is <= tol, or fails: an iterate beyond the physical
    bound (:func:`_state_bound`) or not finite, a singular Jacobian, or two iterates in a row that
    do not improve the closure (not converging: stop paying for it).
    Returns (v, phi, rec, states, closure, periods used); ``v`` is None when it fails.
    """
    from qcsep.switching import _shooting_kernels as _orbit_kernels  # (numba: loaded on first use, see qcsep.switching._propagator._LazyKernels)

    rec = _Recorder(polys=True, events=False)
    v = np.array(v, dtype=float)
    phi, vs = np.empty((4, 4)), np.empty((n, 7))
    status, closure, used = _orbit_kernels.newton(
        sys.stacks,
        v,
        n,
        tol,
        _state_bound(sys),
        sys.scale[:4],
        sys.row,
        _NEWTON_ITER,
        sys.period,
        sys.n,
        phi,
        vs,
        sys.v_period_start,
        rec.arrays,
        sys.h,
        sys.hh,
        sys.chunk,
    )
    if status == _orbit_kernels.TOO_MANY:
        raise RuntimeError(f"{_orbit_kernels.status_message(status)} at r = {sys.r:g}")
    if status:
        return None, None, None, None, math.inf, used
    return v, phi, rec, sys.to_physical(vs), closure, used


def _verified(sys: _System, v, phi, rec, states, closure: float, n: int) -> _Orbit | None:
    """The orbit if it passes the period-average identity; its multipliers classified.

    The rule is :func:`qcsep.switching._shooting_kernels.verify`, the one the atlas lanes apply too.
    """
    from qcsep.switching import _shooting_kernels as _orbit_kernels

    scale = sys.scale[:4]
    ok, jac, mult, mmax, stability, mean_force = _orbit_kernels.verify(
        phi, sys.scale, rec.contact_integral(sys.hh), sys.period, n, sys.susp.alpha**2, sys.susp.eps, closure
    )
    if not ok:
        return None  # not an orbit of eqs. (1)-(3): a rounding-dominated or non-physical iterate
    z = v[:4] * scale
    points = np.vstack([z[None, :], states[:-1]])
    return _Orbit(n, v, z, jac, mult, float(mmax), _orbit_kernels.STABILITY_NAMES[stability], closure, float(mean_force), points, rec)


def polish(sys: _System, v: np.ndarray, n: int, tol: float) -> tuple[_Orbit | None, int]:
    """A verified orbit of minimal period dividing n, by Newton shooting from ``v``; and the periods used."""
    v, phi, rec, states, closure, used = _newton(sys, v, n, tol)
    if v is None:
        return None, used
    orbit = _verified(sys, v, phi, rec, states, closure, n)
    if orbit is None:
        return None, used
    z = orbit.z
    for m in range(1, n):
        if n % m or float(np.abs(states[m - 1] - z).max()) > max(1e-7, 10 * tol):
            continue
        # The orbit closes after m < n periods already: polish it as a period-m orbit.
        vm, phim, recm, statesm, closm, more = _newton(sys, v, m, tol)
        used += more
        if vm is not None:
            small = _verified(sys, vm, phim, recm, statesm, closm, m)
            if small is not None:
                return small, used
    return orbit, used


def _follows(sys: _System, v: np.ndarray, mode: int, orbit: _Orbit, tol: float, budget: int):
    """Does the motion from ``v`` (at the phase of ``orbit.z``) reach ``orbit``? It is integrated to find out.

    The rule is :func:`qcsep.switching._shooting_kernels.reaches` (the atlas lanes apply the same): the motion is
    followed until its Poincare sample is within ``REACH_FACTOR tol`` of the orbit (or 1e-3 of its
    first deviation, or is provably in the orbit's basin: the certificates of
    :mod:`qcsep.switching._certificates`), following the orbit's linear (Floquet) prediction all the way; never an unstable orbit, and a neutral one only
    when the start lies on it. At most ``budget`` periods. Returns (ok, v, mode, states seen, periods used).
    """
    from qcsep.switching import _shooting_kernels as _orbit_kernels

    w = np.array(v, dtype=float)
    seen = np.empty((max(budget, 0) + orbit.n, 7))
    ok, mode, used, status = _orbit_kernels.reaches(
        sys.stacks,
        w,
        mode,
        orbit.z,
        orbit.jacobian,
        orbit.n,
        orbit.max_multiplier,
        tol,
        budget,
        sys.scale,
        sys.period,
        sys.n,
        sys.v_period_start,
        _Recorder().arrays,
        sys.h,
        sys.hh,
        sys.chunk,
        seen,
    )
    if status != _orbit_kernels.OK:
        raise RuntimeError(f"{_orbit_kernels.status_message(status)} at r = {sys.r:g}")
    return bool(ok), w, mode, sys.to_physical(seen[:used]), int(used)


def _follow_budget(max_periods: int, k: int, n: int) -> int:
    """Periods a motion may be followed towards an orbit of n periods: what is left of ``max_periods``,
    but at least FOLLOW_MAX_BLOCKS orbit periods (the Floquet check needs them)."""
    from qcsep.switching._shooting_kernels import FOLLOW_MAX_BLOCKS

    return max(max_periods - k, FOLLOW_MAX_BLOCKS * n)


def _recurrence(history: list[np.ndarray], max_multiple: int) -> int | None:
    """The smallest n in 2..max_multiple at which the Poincare samples nearly repeat (better than n = 1)."""
    k = len(history) - 1
    if k < 2:
        return None
    lags = min(max_multiple, k)
    recent = np.array(history[-1 - lags :])  # one array op for all lags (was a Python loop over up to 64)
    d = np.abs(recent[-1] - recent[-2::-1]).max(axis=1)  # d[n - 1]: distance to the sample n periods back
    best = float(d.min())
    if best >= 0.25 * float(d[0]):
        return None  # n = 1 is as good as any: no evidence of a longer period
    return int(np.argmax(d <= 2.0 * best)) + 1


def reach_known(sys: _System, v: np.ndarray, mode: int, known, tol: float, budget: int):
    """The first of ``known`` ((index, orbit) pairs) that the motion from ``v`` (phase 0) reaches.

    An orbit is tried when the motion's sample is near one of its points (within 0.1 (1 + |z|)): the
    motion is taken to the phase of the orbit's first point and followed (:func:`_follows`, at most
    ``budget`` periods, at least the Floquet check's). Returns (index or None, v, mode, samples seen
    (k, 4), periods integrated).
    """
    seen_all = [np.empty((0, 4))]
    k = 0
    for j, orbit in known:
        w = sys.to_physical(v)
        dist = np.abs(orbit.points - w).max(axis=1)
        i = int(np.argmin(dist))
        if dist[i] > 0.1 * (1.0 + float(np.abs(orbit.z).max())):
            continue
        skip = (orbit.n - i) % orbit.n  # to the phase of the orbit's first point
        if skip:
            v, mode, _, vs, _ = sys.periods(v, mode, skip, _Recorder())
            seen_all.append(sys.to_physical(vs))
            k += skip
        ok, v, mode, seen, cost = _follows(sys, v, mode, orbit, tol, _follow_budget(budget, k, orbit.n))
        seen_all.append(seen)
        k += cost
        if ok:
            return j, v, mode, np.concatenate(seen_all), k
    return None, v, mode, np.concatenate(seen_all), k


def settle(
    sys: _System,
    z0: np.ndarray,
    tol: float,
    max_periods: int,
    max_multiple: int,
    guess: np.ndarray | None = None,
    known: list | None = None,
    clouds: list | None = None,
    follow_limit: int | None = None,
    resume: tuple | None = None,
):
    """Follow the motion from ``z0`` (phase 0) until it reaches a verified periodic orbit.

    Newton shooting is tried from the current state at periods 0, 1, 2, 4, 8, ... (for n = 1, and
    for the n <= ``max_multiple`` at which the samples nearly repeat), and from ``guess`` (a
    predictor, e.g. from a sweep) at the start; a solution is accepted only if the motion is seen
    to reach it (:func:`_follows`). ``known``: (index, orbit) pairs of attracting orbits found
    before, tried first; ``clouds``: (index, KD-tree, radius, scale) of non-periodic attractors found
    before: 16 periods in a row on one of them count as reaching it. ``follow_limit`` (default
    ``max_periods``): the periods a motion may be followed towards an orbit it is seen to approach
    (the follow may run past ``max_periods``: waiting for a transient and watching an approach are
    different limits). ``resume``: (v, mode, samples, k, Newton periods) where a first try that
    followed the motion for k > 0 periods without reaching its orbit left it (the atlas lanes make
    that try in compiled code with the same seeds, rules and budget); the search goes on from
    there, as it would after making that try itself. ``samples`` (m, 4) are the last m of the k
    samples, m >= min(k, max_multiple + 1): all that the recurrence test looks at (the returned
    samples then start with z0 and these m).

    Returns (orbit, an index from ``known`` / ``clouds``, or None; v, mode, Poincare samples from
    z0 on, periods integrated, periods used in total).
    """
    v = sys.to_balanced(np.asarray(z0, float))
    mode = sys.mode_of(v)
    history = [sys.to_physical(v)]
    used = k = next_try = 0
    hits = [0] * len(clouds or ())
    if resume is not None:  # the first try was made (and failed after following the motion)
        v, mode, seen, k, shots = resume
        history.extend(seen)
        used = shots + k
        next_try = max(k + 1, 2 * k)
    while True:
        if k >= next_try:
            limit = max_periods if follow_limit is None else follow_limit
            j, v, mode, seen, cost = reach_known(sys, v, mode, known or (), tol, limit - k)
            history.extend(seen)
            k += cost
            used += cost
            if j is not None:
                return j, v, mode, np.array(history), k, used
            # Evidence first: a repeat the samples show, then a predictor, then the plain n = 1.
            seeds = []
            n_rep = _recurrence(history, max_multiple)
            if n_rep is not None:
                seeds.append((n_rep, v))
            if k == 0 and guess is not None:
                seeds.append((1, sys.to_balanced(np.asarray(guess, float))))
            seeds.append((1, v))
            for n, seed in seeds:
                orbit, cost = polish(sys, seed, n, tol)
                used += cost
                if orbit is None or orbit.n > max_multiple:
                    continue
                ok, v, mode, seen, cost = _follows(sys, v, mode, orbit, tol, _follow_budget(limit, k, orbit.n))
                used += cost
                k += cost
                history.extend(seen)
                if ok:
                    return orbit, v, mode, np.array(history), k, used
                if cost:
                    break  # the motion moved on: look again at the next try
            next_try = max(k + 1, 2 * k)
        if k >= max_periods:
            return None, v, mode, np.array(history), k, used
        if not clouds:  # nothing to check between tries: the periods up to the next one at once
            count = min(next_try, max_periods) - k
            v, mode, _, vs, _ = sys.periods(v, mode, count, _Recorder())
            k += count
            used += count
            history.extend(sys.to_physical(vs))
            continue
        v, mode, _ = sys.period_map(v, mode, _Recorder(), None)
        k += 1
        used += 1
        history.append(sys.to_physical(v))
        for c, (j, tree, radius, scale) in enumerate(clouds):
            d, _ = tree.query(history[-1] / scale)
            hits[c] = hits[c] + 1 if d <= radius else 0
            if hits[c] >= 16:
                return j, v, mode, np.array(history), k, used


def measures(sys: _System, rec: _Recorder, n_periods: int) -> dict:
    """max Xt, min Xt, half peak-to-peak, flight fraction and smallest tire force over a recorded run."""
    hi, lo = rec.extremes()
    return sweep_measures(hi, lo, float(rec.time[_FLIGHT]), n_periods * sys.period, sys.susp.alpha**2, sys.susp.tyre_damping)


def sweep_measures(hi: float, lo: float, flight_time: float, duration: float, a2: float, tyre_damping: float = 0.0) -> dict:
    """The measures of :func:`measures` from the max and min of Xt - 1 and the time in flight (one formula for all callers).

    The least tyre force is alpha^2 (1 - max Xt) for the paper's tyre. A damped tyre's force also has
    its damper's share, -alpha^2 eta_t Xt', which the extremes of Xt do not give: it is 0 where the
    wheel leaves the road and NaN (not measured) where it stays on it. Floats; the same formula on
    arrays (many lanes at once) is :func:`sweep_measures_of_lanes`.
    """
    m = sweep_measures_of_lanes(hi, lo, flight_time, duration, a2, tyre_damping)
    return {name: float(value) for name, value in m.items()}


def sweep_measures_of_lanes(hi, lo, flight_time, duration, a2, tyre_damping: float = 0.0) -> dict:
    """:func:`sweep_measures` elementwise on arrays (L,) of lanes: a dict of arrays (the formula itself)."""
    hi, lo, flight_time = np.asarray(hi, dtype=float), np.asarray(lo, dtype=float), np.asarray(flight_time, dtype=float)
    max_xt, min_xt = hi + 1.0, lo + 1.0
    if tyre_damping > 0.0:
        least = np.where(flight_time > 0.0, 0.0, math.nan)
    else:
        least = a2 * np.fmax(0.0, -hi)  # fmax / fmin: as Python's max(0.0, x) / min(1.0, x), NaN never wins
    return dict(
        max_xt=max_xt,
        min_xt=min_xt,
        amplitude=0.5 * (max_xt - min_xt),
        flight_fraction=np.fmin(1.0, np.fmax(0.0, flight_time / duration)),
        min_tire_force=least,
    )


def linear_steady_start(susp: Suspension, r: float, advice: str = "use initial='rest' or a state array") -> np.ndarray:
    """(Xs, Xu, Xs', Xu') of the in-contact linear steady state at tau = 0 (complex amplitudes).

    ``advice`` finishes the message at an undamped resonance: what the *calling* function allows instead.
    A tyre damper keeps the in-contact car linear: its tyre is the complex stiffness alpha^2 (1 + i eta_t r)
    (as in the sweep's seed, :func:`qcsep.switching.lanes._linear_starts`). A bump stop and a rebound damper
    do not: for them this is the car's linear start without them, a start, not its steady state.
    """
    eta = susp.tyre_damping
    if eta > 0.0:
        d = 1.0 + 2j * susp.xi * r
        tyre = susp.alpha**2 * (1.0 + 1j * eta * r)
        mat = np.array([[d - r * r, -d], [-susp.eps * d, susp.eps * d + tyre - r * r]])
        zs, zu = np.linalg.solve(mat, np.array([0.0, tyre * susp.y0]))  # never singular: the tyre damps
        return np.array([zs.real, zu.real, -r * zs.imag, -r * zu.imag])
    try:
        zs, zu = steady_state_amplitudes(susp.replace(bump_stop_stiffness=0.0, rebound_ratio=1.0) if susp.has_parts else susp, r)
    except UndampedResonanceError as exc:
        raise UndampedResonanceError(f"{exc}; {advice}") from None
    return np.array([zs.real, zu.real, -r * zs.imag, -r * zu.imag])


def initial_state(susp: Suspension, r: float, initial) -> np.ndarray:
    """The start (Xs, Xu, Xs', Xu') named by ``initial``: "steady", "rest" or 4 numbers."""
    if isinstance(initial, str):
        if initial == "steady":
            return linear_steady_start(susp, r)
        if initial == "rest":
            return np.zeros(4)
        raise ValueError(f"initial must be 'steady', 'rest' or an array (Xs, Xu, Xs', Xu'); got {initial!r}")
    z = np.asarray(initial)
    if z.shape != (4,) or z.dtype.kind not in "iuf" or not np.all(np.isfinite(z)):
        raise ValueError(f"initial state must be 4 finite real numbers (Xs, Xu, Xs', Xu'); got {initial!r}")
    return z.astype(float)


def check_r(r, what: str) -> float:
    """A frequency ratio r > 0 (r = 0 is legal in the linear model, not for a periodic forcing)."""
    r = check_real("r", r, lower=0.0, upper=NONLINEAR_R_MAX)
    if r == 0:
        raise ValueError(f"r must be a finite real number > 0 for {what}; got 0.0")
    return r


def check_limits(tol, max_periods, max_multiple, periods_limit: int) -> tuple[float, int, int]:
    """The search limits of steady_state and frequency_sweep, each checked against its range."""
    return (check_tol(tol), check_integer("max_periods", max_periods, 1, periods_limit), check_integer("max_multiple", max_multiple, 1, 64))


def check_r_values(r_values, max_count: int) -> np.ndarray:
    """A non-empty 1-d array of frequency ratios > 0, at most ``max_count`` of them."""
    r = check_real_array("r", r_values, lower=0.0, upper=NONLINEAR_R_MAX)
    if r.ndim != 1 or r.size == 0:
        raise ValueError(f"r_values must be a non-empty 1-d array of frequency ratios; got shape {r.shape}")
    if np.any(r == 0):
        raise ValueError("r must be a finite real number > 0 for a nonlinear response; got 0.0")
    if r.size > max_count:
        raise ValueError(f"at most MAX_SAMPLES = {max_count} frequency ratios; got {r.size}")
    return r


def progress_bar(iterable, total: int, desc: str, progress: bool | None):
    """tqdm over ``iterable`` (``progress``: True shows it at once, None after 2 s, False never)."""
    from qcsep._progress import progress_bar as policy  # the one progress-bar policy

    return policy(iterable, total=total, desc=desc, progress=progress)
