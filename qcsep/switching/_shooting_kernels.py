"""Compiled loops of the steady-state search (private): Newton shooting, the Lyapunov sum.

They drive the propagator's kernels (:mod:`qcsep.switching._propagation_kernels`) for :mod:`qcsep.switching._orbit_search` and
:mod:`qcsep.switching.attractors`; compiled with numba for the same reason (per-iterate work on 4x4 and
7x7 matrices, where numpy's call overhead is most of the cost).
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.switching._certificates import (  # noqa: F401 (re-exported: the certificates the rule uses)
    CERT_SHARE,
    CONTACT_SHARE,
    GAIN_POWERS,
    _balanced_deviation,
    _certified,
    contact_gain,
    hopping_radius,
)
from qcsep.switching._propagation_kernels import NOT_CONVERGED, OK, POLYS, TOO_MANY, _jit, matvec, mode_of, run_periods, status_message  # noqa: F401 (re-exported)


@_jit
def lyapunov_sum(phis, settle_in):
    """Sum of log growth of a tangent vector (start (0.5, ...)) over periods >= settle_in, renormalised each period."""
    u = np.full(4, 0.5)
    total = 0.0
    for i in range(phis.shape[0]):
        w = np.empty(4)
        for a in range(4):
            acc = 0.0
            for b in range(4):
                acc += phis[i, a, b] * u[b]
            w[a] = acc
        norm = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3])
        if i >= settle_in:
            total += math.log(norm)
        u = w / norm
    return total


#: Newton records an iterate's measures when the closure before it is below this (see :func:`newton`).
RECORD_BELOW = 1e-4


@_jit
def _clear(rec):
    """Empty a recorder's measures (times, counts, kept extremes, contact integral)."""
    rec.time[:] = 0.0
    rec.counts[:] = 0
    rec.top_val[:] = -math.inf
    rec.contact[0] = 0.0


@_jit
def _iterate(S, v, n, period, steps, phi, use_phi, vs, v_start, rec, flags, h, hh, chunk):
    """One Newton iterate's run: n periods from ``v`` (a copy; returned with the status), the recorder cleared first."""
    _clear(rec)
    w = v.copy()
    _, status, _ = run_periods(
        S, w, mode_of(S, v), n, 0.0, period, steps, phi, use_phi, False, np.empty((0, 4, 4)), vs, v_start, rec, flags, h, hh, chunk
    )
    return w, status


@_jit
def newton(S, v, n, tol, bound, scale, row, max_iter, period, steps, phi, vs, v_start, rec, h, hh, chunk):
    """Newton shooting for a fixed point of the n-period map (the loop of :func:`qcsep.switching._orbit_search._newton`).

    Each iterate runs n periods with its monodromy into ``phi`` and its states into ``vs``; the run that
    converges leaves its measures in ``rec`` (cleared first). Returns (status: OK, NOT_CONVERGED or
    TOO_MANY of the status table; closure; periods used); ``v`` holds the converged iterate.

    The measures (the recorded polynomials of the contact integral and the extremes) are recorded on an
    iterate only when the closure before it was below ``RECORD_BELOW``, where it may be the last; one
    that converges without them is run once more to record them. What a run records never changes the
    motion it computes (the cheaper switch-free proof of :func:`run_steps` proves only what the full
    test would), so the numbers are the same; the iterates that miss save the recording's cost.
    """
    used, best, worse = 0, math.inf, 0
    record = False
    for _ in range(max_iter):
        size = 0.0
        for i in range(4):
            size = max(size, abs(v[i] * scale[i])) if math.isfinite(v[i]) else math.inf
        if not size <= bound:
            return NOT_CONVERGED, math.inf, used
        phi[:, :] = 0.0
        for i in range(4):
            phi[i, i] = 1.0
        w, status = _iterate(S, v, n, period, steps, phi, True, vs, v_start, rec, POLYS if record else 0, h, hh, chunk)
        if status != OK:
            return status, math.inf, used
        used += n
        res = np.empty(4)
        closure = 0.0
        for i in range(4):
            res[i] = w[i] - v[i]
            closure = max(closure, abs(res[i] * scale[i])) if math.isfinite(res[i]) else math.inf
        if not math.isfinite(closure):
            return NOT_CONVERGED, math.inf, used
        if closure <= tol:
            if not record:  # converged on an iterate run without its measures: the same run again, recording them
                w, status = _iterate(S, v, n, period, steps, np.empty((4, 4)), False, vs, v_start, rec, POLYS, h, hh, chunk)
                if status != OK:
                    return status, math.inf, used
            return 0, closure, used
        record = closure <= RECORD_BELOW
        worse = worse + 1 if closure >= best else 0
        best = min(best, closure)
        if worse >= 2:  # not converging: stop paying for it
            break
        a = phi.copy()  # solve (phi - I) dv = -res, partial pivoting as LAPACK's gesv
        for i in range(4):
            a[i, i] -= 1.0
        b = -res
        for col in range(4):
            p = col
            for i in range(col + 1, 4):
                if abs(a[i, col]) > abs(a[p, col]):
                    p = i
            if a[p, col] == 0.0:
                return NOT_CONVERGED, math.inf, used  # singular
            if p != col:
                for j in range(4):
                    a[col, j], a[p, j] = a[p, j], a[col, j]
                b[col], b[p] = b[p], b[col]
            for i in range(col + 1, 4):
                f = a[i, col] / a[col, col]
                for j in range(col, 4):
                    a[i, j] -= f * a[col, j]
                b[i] -= f * b[col]
        for i in range(3, -1, -1):
            acc = b[i]
            for j in range(i + 1, 4):
                acc -= a[i, j] * b[j]
            b[i] = acc / a[i, i]
        for i in range(4):
            if not math.isfinite(b[i]):
                return NOT_CONVERGED, math.inf, used
        for i in range(4):
            v[i] += b[i]
    return NOT_CONVERGED, math.inf, used


# -- the orbit rules, once: verification and "the motion reaches this orbit" (used by the scalar
#    search in qcsep.switching._orbit_search and by the atlas lanes in qcsep.switching.lanes alike)

#: |multiplier| within 1 +- this is "neutral" (undamped orbits: exactly 1).
STABILITY_MARGIN = 1e-7
#: Orbit stabilities, as the kernels return them (the names: :data:`STABILITY_NAMES`).
ATTRACTING, NEUTRAL, UNSTABLE = 0, 1, 2
STABILITY_NAMES = ("attracting", "neutral", "unstable")
#: A motion has reached an orbit when its Poincare sample is within this many ``tol`` of the orbit's
#: point (the closure Newton stops at is ``tol``; 100 tol leaves room for the orbit's own rounding).
REACH_FACTOR = 100.0
#: ... or when it has closed in on the orbit by this factor, following the orbit's linear prediction all
#: the way (then it is deep in the orbit's linear neighbourhood, where the prediction's remainder only
#: shrinks relative to the deviation: it is attracted). At low damping this saves most of the approach.
CLOSE_IN = 1e-3
#: Orbit periods per group of the Floquet check, at most.
FOLLOW_MAX_BLOCKS = 8


@_jit
def verify(phi, scale, contact_integral, period, n, a2, eps, closure):
    """(ok, physical 4x4 monodromy, multipliers, largest modulus, stability) of a converged Newton iterate.

    ``ok``: the period-average identity holds (mean tire force = alpha^2, to the bound the closure
    allows; see :func:`qcsep.switching._orbit_search._mean_tire_force`). The multipliers are the eigenvalues of the
    n-period monodromy in physical coordinates.
    """
    jac = np.empty((4, 4))
    for i in range(4):
        for j in range(4):
            jac[i, j] = phi[i, j] * scale[i] / scale[j]
    mean_force = -a2 * contact_integral / (n * period)
    ok = abs(mean_force - a2) <= (1.0 + eps) * closure / (n * period) + 1e-9 * a2
    mult = np.linalg.eigvals(jac.astype(np.complex128))
    mmax = 0.0
    for k in range(4):
        mmax = max(mmax, abs(mult[k]))
    if mmax < 1.0 - STABILITY_MARGIN:
        stability = ATTRACTING
    elif mmax <= 1.0 + STABILITY_MARGIN:
        stability = NEUTRAL
    else:
        stability = UNSTABLE
    return ok, jac, mult, mmax, stability, mean_force


@_jit
def _deviation(w, scale, z):
    d = 0.0
    for i in range(4):
        d = max(d, abs(w[i] * scale[i] - z[i]))
    return d


@_jit
def reaches(S, w, mode, z, jac, n, mmax, tol, budget, scale, period, steps, v_start, plain, h, hh, chunk, seen):
    """Does the motion from ``w`` (balanced, at the phase of the orbit's point ``z``) reach the orbit?

    The rule, the same for every caller: never an unstable orbit (rounding alone carries any motion
    off it); a start within ``REACH_FACTOR tol`` of ``z`` is on it (the only way to reach a neutral
    orbit of an undamped car). Otherwise, for an attracting orbit of ``n`` periods, the motion is
    integrated orbit period by orbit period until its sample is within ``REACH_FACTOR tol`` of ``z``
    or ``CLOSE_IN`` times its first deviation, and all the way it must follow the linear (Floquet)
    prediction of its deviation: in groups of m orbit periods (m: the smallest count <=
    FOLLOW_MAX_BLOCKS after which the prediction ``J^m e0`` of the start's deviation has halved), the deviation after k <= m blocks is within
    ``theta |e_g| + 10 tol`` of ``J^k e_g``, e_g the deviation at the group's start and
    ``theta = (1 - rho^m) / 2`` (rho: the largest multiplier modulus). A motion that breaks this, or
    has not arrived within ``budget`` periods, has not reached the orbit (it may reach it later:
    callers look again). An orbit that never leaves the road is reached as soon as the deviation is
    small enough to provably keep the motion in contact (:func:`contact_gain`): there the motion is
    linear and its deviation is exactly ``J^p e``, so it converges; this certificate replaces the
    watching of the last ~``log(CLOSE_IN) / log(rho)`` periods, most of the cost at low damping. An
    orbit that leaves the road is reached as soon as the deviation is inside the ball where its period
    map provably contracts (:func:`qcsep.switching._certificates.hopping_radius`: the map's remainder
    bounded from the orbit's distance to Xt = 1 and its slope there, in a norm adapted to the monodromy;
    accepted at :data:`CERT_SHARE` of the radius, the slack also covering the orbit point's own error
    of up to ``REACH_FACTOR tol``).

    ``w`` and ``mode`` advance in place (w is the state where the motion was left); ``seen`` (>= budget,
    7) receives the samples after every period. Returns (reached, mode, periods integrated, status).
    """
    reach = REACH_FACTOR * tol
    d0 = _deviation(w, scale, z)
    if mmax > 1.0 + STABILITY_MARGIN:
        return False, mode, 0, OK
    if d0 <= reach:
        return True, mode, 0, OK
    if not mmax < 1.0 - STABILITY_MARGIN:
        return False, mode, 0, OK
    # An orbit that never leaves the road: a small enough deviation provably stays in contact, where the
    # motion is linear and converges at the orbit's own rate (contact_gain); no need to watch it close in.
    # Both certificates are written for the paper's car (one switching function, two modes): with a
    # suspension part they stand down and the motion is followed.
    paper = S[0].shape[0] == 2 and S[5].shape[1] == 1
    gain = contact_gain(S, z, jac, n, scale, v_start, steps) if paper else math.inf
    if gain * _balanced_deviation(w, scale, z) <= CONTACT_SHARE:
        return True, mode, 0, OK
    # An orbit that leaves the road: a deviation inside the ball where its period map provably contracts
    # (hopping_radius) converges to it; no need to watch it close in either.
    radius, p0, lam, slack = 0.0, 0, 1.0, 0.0
    powers = np.empty((GAIN_POWERS + 1, 4, 4))
    if paper and not gain < math.inf:
        spent0, spent1 = plain.time[0], plain.time[1]
        radius, p0, lam, big_k = hopping_radius(S, z, n, mmax, scale, v_start, steps, period, h, hh, plain, powers)
        plain.time[0], plain.time[1] = spent0, spent1
        low = min(min(scale[0], scale[1]), min(scale[2], scale[3]))
        slack = big_k * reach / low  # the orbit point's own error (within reach of the orbit), in the adapted norm
        if _certified(radius, powers, p0, lam, slack, w, scale, z):
            return True, mode, 0, OK
    e = np.empty(4)
    for i in range(4):
        e[i] = w[i] * scale[i] - z[i]
    m = FOLLOW_MAX_BLOCKS
    for k in range(1, FOLLOW_MAX_BLOCKS + 1):
        e = matvec(jac, e)
        if np.abs(e).max() <= 0.5 * d0:
            m = k
            break
    theta = 0.5 * (1.0 - mmax**m)
    phi = np.empty((4, 4))
    phis = np.empty((0, 4, 4))
    group = np.empty(4)  # the deviation at the group's start
    predicted = np.empty(4)
    for i in range(4):
        group[i] = w[i] * scale[i] - z[i]
        predicted[i] = group[i]
    size = d0
    used, blocks = 0, 0
    while used + n <= budget:
        mode, status, _ = run_periods(
            S, w, mode, n, 0.0, period, steps, phi, False, False, phis, seen[used : used + n], v_start, plain, 0, h, hh, chunk
        )
        if status != OK:
            return False, mode, used, status
        used += n
        blocks += 1
        predicted = matvec(jac, predicted)
        dev = 0.0
        for i in range(4):
            dev = max(dev, abs(w[i] * scale[i] - z[i] - predicted[i]))
        if not dev <= theta * size + 10.0 * tol:
            return False, mode, used, OK  # not (or no longer) in the orbit's linear neighbourhood
        d = _deviation(w, scale, z)
        if d <= reach or d <= CLOSE_IN * d0 or gain * _balanced_deviation(w, scale, z) <= CONTACT_SHARE:
            return True, mode, used, OK
        if _certified(radius, powers, p0, lam, slack, w, scale, z):
            return True, mode, used, OK
        if blocks % m == 0:  # a new group: predict from where the motion is
            for i in range(4):
                group[i] = w[i] * scale[i] - z[i]
                predicted[i] = group[i]
            size = d
    return False, mode, used, OK
