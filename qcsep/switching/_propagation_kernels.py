"""Compiled kernels of the exact switching propagator (private; see :mod:`qcsep.switching._propagator`).

A forcing period is sequential scalar work (screening each step's Taylor polynomial of
``Xt - 1``; at a possible switch its critical points, the sign scan, safeguarded Newton, the
re-expansion after the switch) that numpy cannot vectorise: numba compiles it (``cache=True``:
once per checkout, then loaded from ``__pycache__``). The algorithm is the one documented in
:mod:`qcsep.switching._propagator`, step for step.

``S = (ES, P, T, R, E)``: a system's stacks per mode (full-step exponential (2, 7, 7), its
powers (2, chunk+1, 7, 7), Taylor stack of ``expm(M s h/2)`` (2, 25, 7, 7), Taylor rows of
``Xt - 1`` (2, 25, 7), half-step exponential (2, 7, 7)); ``rec``: a recorder's arrays
(:class:`RecorderArrays`); ``v`` and ``phi`` are updated in place. Status codes: the one table
:data:`STATUS_MESSAGES`. Every kernel of the engine is compiled with :data:`_jit`, the one jit
configuration.
"""

from __future__ import annotations

import math

import numpy as np

# The named contracts at the compiled boundary (status table, recorder buffers), in one place; the
# kernels' callers read them from here too.
from qcsep.switching.contracts import (  # noqa: F401
    CANCEL,
    MAX_SWITCHES_PER_STEP,
    NOT_CONVERGED,
    OK,
    OVERFLOW,
    STATUS_MESSAGES,
    TOO_MANY,
    RecorderArrays,
    status_message,
)

_D1 = 25  # Taylor coefficients per polynomial (degree 24)
_SCREEN = 6  # coefficients computed exactly by the cheap switch-free proof of run_steps
POLYS, EVENTS, STATES = 1, 2, 4  # what a recorder keeps (bit flags)


_SAMPLES = -np.cos(np.linspace(0.0, math.pi, 9))  # Chebyshev points of a segment, for the extremes
_SAMPLE_POWERS = _SAMPLES[:, None] ** np.arange(_D1)
_FULL_WEIGHTS = np.array([(1.0 - (-1.0) ** (k + 1)) / (k + 1) for k in range(_D1)])  # contact integral, full step
_FACTORIALS = np.array([float(math.factorial(k)) for k in range(_D1)])

# The one jit configuration, and the root isolation of a step's polynomial (re-exported: callers read them here).
from qcsep.switching._root_kernels import _jit, _newton_root, _spread, critical_points, exit_brackets, horner, refine, trim  # noqa: E402, F401


@_jit
def expm_taylor(tm, s):
    """expm(M s h/2) for |s| <= 1 from the mode's Taylor stack ``tm`` (25, 7, 7).

    Only entries that can be nonzero are summed (the same sums, the same numbers): the forcing (4, 5)
    and constant (6) coordinates never depend on the mechanical ones (:mod:`qcsep.switching.model`),
    so rows 4-5 reach only columns 4-5 and row 6 is (0, ..., 0, 1). Four calls per switch.
    """
    out = np.zeros((7, 7))
    p = 1.0
    for k in range(_D1):
        for i in range(4):
            for j in range(7):
                out[i, j] += p * tm[k, i, j]
        for i in range(4, 6):
            for j in range(4, 6):
                out[i, j] += p * tm[k, i, j]
        p *= s
    out[6, 6] = 1.0
    return out


@_jit
def _matvec_into(a, x, out):
    for i in range(a.shape[0]):
        acc = 0.0
        for j in range(x.size):
            acc += a[i, j] * x[j]
        out[i] = acc


@_jit
def matvec(a, x):
    out = np.empty(a.shape[0])
    _matvec_into(a, x, out)
    return out


@_jit
def matmul(a, b):
    out = np.empty((a.shape[0], b.shape[1]))
    _matmul_into(a, b, out)
    return out


@_jit
def scaled_coefficients(rows, v_mid, s):
    """Taylor coefficients of Xt - 1 in the variable of a segment of half width s h/2 about its midpoint."""
    a = matvec(rows, v_mid)
    p = 1.0
    for k in range(_D1):
        a[k] *= p
        p *= s
    return a


@_jit
def _insert(rec, base, value, a, hi, u):
    """Keep the three best samples (largest ``value``) in slots base..base+2 of the recorder."""
    top_val, top_coef, top_hi, top_u = rec.top_val, rec.top_coef, rec.top_hi, rec.top_u
    worst = base
    for i in range(base + 1, base + 3):
        if top_val[i] < top_val[worst]:
            worst = i
    if value > top_val[worst]:
        top_val[worst] = value
        top_coef[worst, :] = a
        top_hi[worst] = hi
        top_u[worst] = u


@_jit
def add_segment(rec, a, spread, hi, w, mode):
    """Fold a recorded polynomial of Xt - 1 (on s in [-1, hi], half width w) into the run's measures.

    The contact integral of (Xt - 1) (exact from the coefficients) and the three best of nine
    Chebyshev samples for the max and for the min (refined at the end, :func:`extremes`). A segment
    whose bound ``|q - q0| <= spread = sum |q_k|, k >= 1`` cannot beat the samples kept is skipped.
    """
    if mode == 0:
        total = 0.0
        if hi == 1.0:  # a full step: the weights (1 - (-1)^(k+1)) / (k+1)
            for k in range(_D1):
                total += a[k] * _FULL_WEIGHTS[k]
        else:
            hp, mp = hi, -1.0
            for k in range(_D1):
                total += a[k] * ((hp - mp) / (k + 1))
                hp *= hi
                mp = -mp
        rec.contact[0] += w * total
    top_val = rec.top_val
    slack = spread + 1e-12 * (abs(a[0]) + spread)
    need_max = a[0] + slack > min(top_val[0], top_val[1], top_val[2])
    need_min = -a[0] + slack > min(top_val[3], top_val[4], top_val[5])
    if not (need_max or need_min):
        return
    for j in range(_SAMPLES.size):
        u = -1.0 + (hi + 1.0) * (_SAMPLES[j] + 1.0) / 2.0
        if hi == 1.0:  # independent products (the powers of the fixed samples), not a Horner chain
            value = 0.0
            for k in range(_D1):
                value += a[k] * _SAMPLE_POWERS[j, k]
        else:
            value = horner(a, _D1, u)[0]
        u = min(u, hi)
        if need_max:
            _insert(rec, 0, value, a, hi, u)
        if need_min:
            _insert(rec, 3, -value, a, hi, u)


@_jit
def extremes(top_val, top_coef, top_hi, top_u):
    """(max, min) of Xt - 1 over the recorded segments: the kept samples refined by Newton on p'."""
    best = top_val.copy()
    for c in range(6):
        if not math.isfinite(best[c]):
            continue
        sign = 1.0 if c < 3 else -1.0
        a, hi, u = top_coef[c], top_hi[c], top_u[c]
        da = np.empty(_D1 - 1)
        for k in range(_D1 - 1):
            da[k] = a[k + 1] * (k + 1)
        for _ in range(5):  # Newton on p' = 0 where p is concave (for a max; convex for a min)
            d1, d2 = horner(da, _D1 - 1, u)
            if sign * d2 < 0:
                u = min(max(u - d1 / d2, -1.0), hi)
        for x in (u, hi, -1.0):
            best[c] = max(best[c], sign * horner(a, _D1, x)[0])
    return max(best[0], best[1], best[2]), -max(best[3], best[4], best[5])


@_jit
def _add_state(rec, t, v, mode):
    """Store the physical (Xs, Xu, Xs', Xu') of the balanced ``v`` at time ``t``; False if the buffer is full."""
    st_t, st_z, st_m, counts, scale = rec.st_t, rec.st_z, rec.st_m, rec.counts, rec.scale
    i = counts[1]
    if i >= st_t.size:
        return False
    st_t[i] = t
    for r in range(4):
        st_z[r, i] = v[r] * scale[r]
    st_m[i] = mode
    counts[1] = i + 1
    return True


@_jit
def step(S, v, mode, t_start, coeffs, phi, use_phi, hw, e_hw, rec, flags, h, hh):
    """One step (half width ``hw``, half-step exponential ``e_hw``) with its switches; returns (mode, status)."""
    T, R = S[2], S[3]
    time, ev_t, ev_m, counts = rec.time, rec.ev_t, rec.ev_m, rec.counts
    t_end = t_start + 2 * hw
    v_mid = matvec(e_hw, v)
    center = t_start + hw
    a = coeffs.copy()
    sign = -1.0 if mode == 0 else 1.0
    status, brackets, nb = exit_brackets(sign * a, False)
    e_hw2, v_mid2, a2, br2, nb2 = e_hw, v_mid, a, brackets, nb  # (typed before the loop)
    for _ in range(MAX_SWITCHES_PER_STEP):
        accepted = False
        for ib in range(nb):
            u = refine(sign * a, brackets[ib, 0], brackets[ib, 1])
            t_sw = center + u * hw
            e_u = expm_taylor(T[mode], (u * hw) / hh)
            v_sw = matvec(e_u, v_mid)
            new = 1 - mode
            hw2 = 0.5 * (t_end - t_sw)
            at_end = not hw2 > 1e-15 * h
            if not at_end:
                e_hw2 = expm_taylor(T[new], hw2 / hh)
                v_mid2 = matvec(e_hw2, v_sw)
                a2 = scaled_coefficients(R[new], v_mid2, hw2 / hh)
                status2, br2, nb2 = exit_brackets(-sign * a2, True)
                if status2 == CANCEL:
                    continue  # excursion below rounding: stay in this mode
            # accept the switch
            if flags & EVENTS:
                i = counts[0]
                if i >= ev_t.size:
                    return mode, OVERFLOW
                ev_t[i], ev_m[i] = t_sw, mode
                counts[0] = i + 1
            if flags & POLYS:
                add_segment(rec, a, _spread(a), u, hw, mode)
            if flags & STATES:
                if not _add_state(rec, t_sw, v_sw, new):
                    return mode, OVERFLOW
            time[mode] += t_sw - (center - hw)
            if use_phi:
                phi[:, :] = matmul(e_u, matmul(e_hw, phi))
            mode = new
            sign = -sign
            if at_end:  # the switch is at the end of the step
                v[:] = v_sw
                return mode, OK
            hw, e_hw, v_mid, center, a = hw2, e_hw2, v_mid2, t_sw + hw2, a2
            brackets, nb = br2, nb2
            accepted = True
            break
        if not accepted:
            if flags & POLYS:
                add_segment(rec, a, _spread(a), 1.0, hw, mode)
            time[mode] += 2 * hw
            v[:] = matvec(e_hw, v_mid)
            if use_phi:
                phi[:, :] = matmul(e_hw, matmul(e_hw, phi))
            return mode, OK
    return mode, TOO_MANY


@_jit
def run_steps(S, v, mode, n_steps, t0, phi, use_phi, rec, flags, h, hh, chunk):
    """Propagate ``n_steps`` full steps from grid time ``t0``; returns (mode, status).

    Steps are screened in windows of ``chunk``: the state is carried from one step's midpoint to
    the next (``ES``) and a step is proved switch-free when its polynomial's constant term
    outweighs the sum of the others' moduli; the proved steps are
    jumped over with one power of the step's exponential, the first unproved one goes to
    :func:`step`.
    """
    ES, P, R, E = S[0], S[1], S[3], S[4]
    time = rec.time
    c = np.empty(_D1)
    w = np.empty(7)
    w_next = np.empty(7)
    # A run that records no polynomials first tries a cheaper proof: the first _SCREEN coefficients
    # exactly, the rest bounded by their rows' 1-norms times max |w|. It proves a step only where the
    # full test would (the factor 1 + 1e-12 covers that test's rounding, ~1e-14); elsewhere the full
    # coefficients decide, as before. Far from Xt = 1 that is a quarter of the screening's work.
    cheap = not flags & POLYS
    tails = np.zeros(2)
    if cheap:
        for m in range(2):
            for k in range(_SCREEN, _D1):
                for i in range(7):
                    tails[m] += abs(R[m, k, i])
    j = 0
    while j < n_steps:
        length = min(chunk, n_steps - j)
        sign = -1.0 if mode == 0 else 1.0
        em, es, rm = E[mode], ES[mode], R[mode]
        _matvec_into(em, v, w)  # the state at the first step's midpoint
        k = length
        for i in range(length):
            if i:  # on to the next step's midpoint
                _matvec_into(es, w, w_next)
                w[:] = w_next
            if cheap:
                big, head, c0 = 0.0, 0.0, 0.0
                for q in range(7):
                    big = max(big, abs(w[q]))
                for kk in range(_SCREEN):
                    acc = 0.0
                    for q in range(7):
                        acc += rm[kk, q] * w[q]
                    if kk:
                        head += abs(acc)
                    else:
                        c0 = acc
                if sign * c0 - (head + tails[mode] * big) * (1.0 + 1e-12) > 0.0:
                    continue
            _matvec_into(rm, w, c)
            spread = _spread(c)
            if sign * c[0] - spread <= 0.0:
                k = i
                break
            if flags & POLYS:
                add_segment(rec, c, spread, 1.0, hh, mode)
        if k:
            if flags & STATES:
                for i in range(k):
                    if not _add_state(rec, t0 + (j + i) * h, matvec(P[mode, i], v), mode):
                        return mode, OVERFLOW
            time[mode] += k * h
            pk = P[mode, k]
            v[:] = matvec(pk, v)
            if use_phi:
                phi[:, :] = matmul(pk, phi)
            j += k
        if k < length:
            if flags & STATES:
                if not _add_state(rec, t0 + j * h, v, mode):
                    return mode, OVERFLOW
            mode, status = step(S, v, mode, t0 + j * h, c, phi, use_phi, hh, E[mode], rec, flags, h, hh)
            if status != OK:
                return mode, status
            j += 1
    return mode, OK


@_jit
def run_periods(S, v, mode, count, t0, period, n, phi, use_phi, each_phi, phis, vs, v_start, rec, flags, h, hh, chunk):
    """``count`` forcing periods of ``n`` steps from phase 0; the forcing states are reset after each.

    ``vs[p]`` receives the state after period p; with ``each_phi`` the monodromy starts from the
    identity every period and ``phis[p]`` receives it (else ``phi`` accumulates over the run).
    Returns (mode, status, periods done).
    """
    t = t0
    for p in range(count):
        if each_phi:
            phi[:, :] = 0.0
            for i in range(7):
                phi[i, i] = 1.0
        mode, status = run_steps(S, v, mode, n, t, phi, use_phi, rec, flags, h, hh, chunk)
        if status != OK:
            return mode, status, p
        v[4:] = v_start[4:]
        vs[p, :] = v
        if each_phi:
            phis[p] = phi
        t += period
    return mode, OK, count


@_jit
def partial_step(S, v, mode, t_start, length, phi, use_phi, rec, flags, h, hh):
    """Propagate ``0 < length <= h`` from ``t_start`` (not a grid time), switches included."""
    hw = 0.5 * length
    e_hw = expm_taylor(S[2][mode], hw / hh)
    coeffs = scaled_coefficients(S[3][mode], matvec(e_hw, v), hw / hh)
    return step(S, v, mode, t_start, coeffs, phi, use_phi, hw, e_hw, rec, flags, h, hh)


@_jit
def _matmul_into(a, b, out):
    """out = a @ b for C-contiguous 2-d arrays (out not aliasing a or b)."""
    n, m, p = a.shape[0], a.shape[1], b.shape[1]
    for i in range(n):
        for j in range(p):
            out[i, j] = 0.0
        for k in range(m):
            aik = a[i, k]
            for j in range(p):
                out[i, j] += aik * b[k, j]


@_jit
def build(mats, row, hh, chunk):
    """The stacks ``(ES, P, T, R, E)`` of a system from its balanced mode matrices (2, 7, 7).

    ``T[m, k] = (M h/2)^k / k!``: with ``||M h/2||_1 <= 1.5`` the degree-24 Taylor sum is
    ``expm(M h/2)`` to rounding (remainder < 2e-21). ``ES = expm(M h)`` (a full step) and
    ``P[m, j] = ES^j``.
    """
    T = np.empty((2, _D1, 7, 7))
    R = np.empty((2, _D1, 7))
    E = np.zeros((2, 7, 7))
    P = np.empty((2, chunk + 1, 7, 7))
    ES = np.empty((2, 7, 7))
    power = np.empty((7, 7))
    for m in range(2):
        mh = mats[m] * hh
        power[:, :] = 0.0
        for i in range(7):
            power[i, i] = 1.0
        T[m, 0] = power
        for k in range(1, _D1):
            _matmul_into(power, mh, T[m, k])
            power[:, :] = T[m, k]
        for k in range(_D1):
            for i in range(7):
                for j in range(7):
                    T[m, k, i, j] /= _FACTORIALS[k]
                    E[m, i, j] += T[m, k, i, j]
            for col in range(7):
                acc = 0.0
                for i in range(7):
                    acc += row[i] * T[m, k, i, col]
                R[m, k, col] = acc
        _matmul_into(E[m], E[m], ES[m])
        P[m, 0] = 0.0
        for i in range(7):
            P[m, 0, i, i] = 1.0
        for j in range(1, chunk + 1):
            _matmul_into(P[m, j - 1], ES[m], P[m, j])
    return ES, P, T, R, E


@_jit
def add_segments(rec, coeffs, hh, mode):
    """:func:`add_segment` for each row of ``coeffs`` (k, 25): switch-free full steps of half width ``hh``."""
    for i in range(coeffs.shape[0]):
        add_segment(rec, coeffs[i], _spread(coeffs[i]), 1.0, hh, mode)
