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
   arrive: it is integrated, and accepted once it lies in the orbit's linear neighbourhood, i.e.
   over the next m n periods it follows the Floquet (linearised) prediction and contracts
   (:func:`_follows`). A Newton solution near some other orbit is never reported for it.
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
STABILITY_MARGIN = 1e-7  # |multiplier| within 1 +- this is "neutral" (undamped orbits: exactly 1)
_FOLLOW_MAX_BLOCKS = 8  # at most this many orbit periods to watch the motion settle in
_NEWTON_ITER = 8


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
    phi, vs = np.empty((7, 7)), np.empty((n, 7))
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
    if status == 3:
        raise RuntimeError(f"more than 64 switches in one step at r = {sys.r:g}")
    if status:
        return None, None, None, None, math.inf, used
    return v, phi, rec, sys.to_physical(vs), closure, used


def _verified(sys: _System, v, phi, rec, states, closure: float, n: int) -> _Orbit | None:
    """The orbit if it passes the period-average identity; its multipliers classified."""
    scale = sys.scale[:4]
    mean_force = _mean_tire_force(sys, rec, n)
    a2, eps = sys.susp.alpha**2, sys.susp.eps
    if not abs(mean_force - a2) <= (1.0 + eps) * closure / (n * sys.period) + 1e-9 * a2:
        return None  # not an orbit of eqs. (1)-(3): a rounding-dominated or non-physical iterate
    jac = phi[:4, :4] * scale[:, None] / scale[None, :]
    mult = np.linalg.eigvals(jac)
    mmax = float(np.abs(mult).max())
    if mmax < 1.0 - STABILITY_MARGIN:
        stability = "attracting"
    elif mmax <= 1.0 + STABILITY_MARGIN:
        stability = "neutral"
    else:
        stability = "unstable"
    z = v[:4] * scale
    points = np.vstack([z[None, :], states[:-1]])
    return _Orbit(n, v, z, jac, mult, mmax, stability, closure, mean_force, points, rec)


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


def _follows(sys: _System, v: np.ndarray, mode: int, orbit: _Orbit, tol: float):
    """Does the motion from ``v`` (phase 0) reach ``orbit``? It is integrated to find out.

    Never for an unstable orbit. Accepted at once when the start is on the orbit (within 100 tol:
    the only way to reach a neutral orbit of an undamped car). Otherwise, for an attracting
    orbit, the motion is watched for m orbit periods, with m the smallest count (<= 8) after which
    the linear (Floquet) prediction ``J^m e0`` of the deviation has halved (or 8): it must follow
    that prediction to within ``theta |e0|`` at every step and end contracted, where
    ``theta = (1 - |J^m e0| / |e0|) / 2``. Then the motion is inside the orbit's linear neighbourhood
    and is attracted. Returns (ok, v, mode, states seen, periods used).
    """
    e0 = sys.to_physical(v) - orbit.z
    d0 = float(np.abs(e0).max())
    if orbit.stability == "unstable":
        return False, v, mode, np.empty((0, 4)), 0  # rounding alone carries any motion off it
    if d0 <= 100 * tol:
        return True, v, mode, np.empty((0, 4)), 0
    if orbit.stability != "attracting":
        return False, v, mode, np.empty((0, 4)), 0
    predicted = [e0]
    for _ in range(_FOLLOW_MAX_BLOCKS):
        predicted.append(orbit.jacobian @ predicted[-1])
        if float(np.abs(predicted[-1]).max()) <= 0.5 * d0:
            break
    m = len(predicted) - 1
    theta = 0.5 * (1.0 - float(np.abs(predicted[-1]).max()) / d0)
    seen = np.empty((m * orbit.n, 4))
    ok = theta > 0.0
    for j in range(1, m + 1):
        v, mode, _, vs, _ = sys.periods(v, mode, orbit.n, _Recorder())
        seen[(j - 1) * orbit.n : j * orbit.n] = sys.to_physical(vs)
        dev = float(np.abs(seen[j * orbit.n - 1] - orbit.z - predicted[j]).max())
        if not dev <= theta * d0 + 10 * tol:
            ok = False
            seen = seen[: j * orbit.n]
            break
    return ok, v, mode, seen, seen.shape[0]


def _recurrence(history: list[np.ndarray], max_multiple: int) -> int | None:
    """The smallest n in 2..max_multiple at which the Poincare samples nearly repeat (better than n = 1)."""
    k = len(history) - 1
    if k < 2:
        return None
    last = history[-1]
    d = [float(np.abs(last - history[-1 - n]).max()) for n in range(1, min(max_multiple, k) + 1)]
    best = min(d)
    if best >= 0.25 * d[0]:
        return None  # n = 1 is as good as any: no evidence of a longer period
    return next(n for n, dn in enumerate(d, start=1) if dn <= 2.0 * best)


def settle(
    sys: _System,
    z0: np.ndarray,
    tol: float,
    max_periods: int,
    max_multiple: int,
    guess: np.ndarray | None = None,
    known: list | None = None,
    clouds: list | None = None,
):
    """Follow the motion from ``z0`` (phase 0) until it reaches a verified periodic orbit.

    Newton shooting is tried from the current state at periods 0, 1, 2, 4, 8, ... (for n = 1, and
    for the n <= ``max_multiple`` at which the samples nearly repeat), and from ``guess`` (a
    predictor, e.g. from a sweep) at the start; a solution is accepted only if the motion is seen
    to reach it (:func:`_follows`). ``known``: (index, orbit) pairs of attracting orbits found
    before, tried first; ``clouds``: (index, KD-tree, radius, scale) of non-periodic attractors found
    before: 16 periods in a row on one of them count as reaching it.

    Returns (orbit, an index from ``known`` / ``clouds``, or None; v, mode, Poincare samples from
    z0 on, periods integrated, periods used in total).
    """
    v = sys.to_balanced(np.asarray(z0, float))
    mode = sys.mode_of(v)
    history = [sys.to_physical(v)]
    used = k = next_try = 0
    hits = [0] * len(clouds or ())
    while True:
        if k >= next_try:
            for j, orbit in known or ():
                w = history[-1]
                dist = np.abs(orbit.points - w).max(axis=1)
                i = int(np.argmin(dist))
                if dist[i] > 0.1 * (1.0 + float(np.abs(orbit.z).max())):
                    continue
                skip = (orbit.n - i) % orbit.n  # to the phase of the orbit's first point
                if skip:
                    v, mode, _, vs, _ = sys.periods(v, mode, skip, _Recorder())
                    history.extend(sys.to_physical(vs))
                    k += skip
                    used += skip
                ok, v, mode, seen, cost = _follows(sys, v, mode, orbit, tol)
                used += cost
                k += cost
                history.extend(seen)
                if ok:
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
                ok, v, mode, seen, cost = _follows(sys, v, mode, orbit, tol)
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
    max_xt, min_xt = hi + 1.0, lo + 1.0
    a2 = sys.susp.alpha**2
    return dict(
        max_xt=max_xt,
        min_xt=min_xt,
        amplitude=0.5 * (max_xt - min_xt),
        flight_fraction=min(1.0, max(0.0, float(rec.time[_FLIGHT]) / (n_periods * sys.period))),
        min_tire_force=a2 * max(0.0, -hi),
    )


def linear_steady_start(susp: Suspension, r: float, advice: str = "use initial='rest' or a state array") -> np.ndarray:
    """(Xs, Xu, Xs', Xu') of the in-contact linear steady state at tau = 0 (complex amplitudes).

    ``advice`` finishes the message at an undamped resonance: what the *calling* function allows instead.
    """
    try:
        zs, zu = steady_state_amplitudes(susp, r)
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
