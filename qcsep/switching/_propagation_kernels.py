"""Compiled kernels of the exact switching propagator (private; see :mod:`qcsep.switching._propagator`).

A forcing period is sequential scalar work (screening each step's Taylor polynomial of
``Xt - 1``; at a possible switch its critical points, the sign scan, safeguarded Newton, the
re-expansion after the switch) that numpy cannot vectorise: numba compiles it (``cache=True``:
once per checkout, then loaded from ``__pycache__``). The algorithm is the one documented in
:mod:`qcsep.switching._propagator`, step for step.

``S``: a system (:func:`system`): its stacks per mode (full-step exponential (K, 7, 7), its
powers (K, chunk+1, 7, 7), Taylor stack of ``expm(M s h/2)`` (K, 25, 7, 7), Taylor rows of
``Xt - 1`` (K, 25, 7), half-step exponential (K, 7, 7), Taylor rows of every switching function
(K, F, 25, 7)) and the mode table of :class:`qcsep.switching.model.Table` (each mode's ways out:
function, sign, target, whether the field jumps), and the buffers a run works in; the paper's car has
K = 2 modes and F = 1 function. ``rec``: a recorder's arrays
(:class:`RecorderArrays`); ``v`` and ``phi`` are updated in place. ``phi`` (4, 4) is the monodromy of the
mechanical coordinates (Xs, Xu, Xs', Xu'; balanced): the forcing and constant coordinates never depend
on them, so that block evolves alone (:func:`_mechanical_matmul_into`). Status codes: the one table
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

POLYS, EVENTS, STATES = 1, 2, 4  # what a recorder keeps (bit flags)


# The one jit configuration, and the root isolation of a step's polynomial (re-exported: callers read them here).
from qcsep.switching._root_kernels import (  # noqa: E402, F401
    _Q,
    _jit,
    _jit_inline,
    _newton_root,
    _spread,
    critical_points,
    exit_brackets,
    exit_brackets_into,
    horner,
    refine,
    root_scratch,
    trim,
)

# The set-up of a system (its stacks and mode table), the mode of a state, the small matrix products and the
# Taylor constants: their own module, re-exported here where every caller reads the kernels.
from qcsep.switching._system_kernels import (  # noqa: E402, F401
    _D1,
    _FACTORIALS,
    _SCREEN,
    _matmul_into,
    _matvec_into,
    _mechanical_matmul_into,
    build,
    matvec,
    mode_of,
    system,
    step_work,
    table_arrays,
)

_SAMPLES = -np.cos(np.linspace(0.0, math.pi, 9))  # Chebyshev points of a segment, for the extremes
_SAMPLE_POWERS = _SAMPLES[:, None] ** np.arange(_D1)
_FULL_WEIGHTS = np.array([(1.0 - (-1.0) ** (k + 1)) / (k + 1) for k in range(_D1)])  # contact integral, full step


@_jit
def expm_taylor(tm, s):
    """expm(M s h/2) for |s| <= 1 from the mode's Taylor stack ``tm`` (25, 7, 7): :func:`expm_taylor_into` a new array."""
    out = np.zeros((7, 7))
    expm_taylor_into(tm, s, out)
    return out


@_jit_inline
def expm_taylor_into(tm, s, out):
    """``out`` = expm(M s h/2) for |s| <= 1 from the mode's Taylor stack ``tm`` (25, 7, 7).

    Only entries that can be nonzero are summed: the forcing (4, 5) and constant (6) coordinates
    never depend on the mechanical ones (:mod:`qcsep.switching.model`), so rows 4-5 reach only
    columns 4-5 and row 6 is (0, ..., 0, 1). Each entry is the sum over k of s^k tm[k] in order of
    k, kept in a local variable (a row at a time) rather than in the output array: the same sums,
    about twice as fast (the compiler cannot keep array entries in registers). Four calls per switch.
    The entries that are always zero are not written: ``out`` starts as zeros and is only ever written
    by this function (the step's buffers are reused from step to step without an allocation).
    """
    powers = np.empty(_D1)
    p = 1.0
    for k in range(_D1):
        powers[k] = p
        p *= s
    for i in range(4):
        a0 = a1 = a2 = a3 = a4 = a5 = a6 = 0.0
        for k in range(_D1):
            pk = powers[k]
            a0 += pk * tm[k, i, 0]
            a1 += pk * tm[k, i, 1]
            a2 += pk * tm[k, i, 2]
            a3 += pk * tm[k, i, 3]
            a4 += pk * tm[k, i, 4]
            a5 += pk * tm[k, i, 5]
            a6 += pk * tm[k, i, 6]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5], out[i, 6] = a0, a1, a2, a3, a4, a5, a6
    b0 = b1 = b2 = b3 = 0.0
    for k in range(_D1):
        pk = powers[k]
        b0 += pk * tm[k, 4, 4]
        b1 += pk * tm[k, 4, 5]
        b2 += pk * tm[k, 5, 4]
        b3 += pk * tm[k, 5, 5]
    out[4, 4], out[4, 5], out[5, 4], out[5, 5] = b0, b1, b2, b3
    out[6, 6] = 1.0
    return out


@_jit_inline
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


@_jit_inline
def add_segment(rec, a, spread, hi, w, mode, load, load_sign):
    """Fold a recorded polynomial of Xt - 1 (on s in [-1, hi], half width w) into the run's measures.

    In contact (``mode`` 0) the integral of the tyre load's polynomial ``load_sign * load`` (exact from
    the coefficients): the paper's car integrates Xt - 1 itself (``load`` is ``a``), a damped tyre minus
    its force function, (Xt - 1) + eta_t Xt', so that minus alpha^2 times the integral is the impulse
    of the tyre force either way. And the three best of nine
    Chebyshev samples for the max and for the min (refined at the end, :func:`extremes`). A segment
    whose bound ``|q - q0| <= spread = sum |q_k|, k >= 1`` cannot beat the samples kept is skipped.
    """
    if mode == 0:
        total = 0.0
        if hi == 1.0:  # a full step: the weights (1 - (-1)^(k+1)) / (k+1)
            for k in range(_D1):
                total += load[k] * _FULL_WEIGHTS[k]
        else:
            hp, mp = hi, -1.0
            for k in range(_D1):
                total += load[k] * ((hp - mp) / (k + 1))
                hp *= hi
                mp = -mp
        rec.contact[0] += w * (load_sign * total)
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
def _recorded(f, flags, load):
    """Does a run with these ``flags`` record function f's coefficients in full? A run that records
    polynomials records the gap's (f = 0) and the tyre load's."""
    return (flags & POLYS) != 0 and (f == 0 or f == load)


@_jit
def _needed(f, mode, ex_fn, n_ex, flags, load):
    """Does a step in ``mode`` read function f's coefficients? Its ways out do, and the recorded ones (:func:`_recorded`)."""
    if _recorded(f, flags, load):
        return True
    for e in range(n_ex[mode]):
        if ex_fn[mode, e] == f:
            return True
    return False


@_jit
def _needed_coefficients(XR, mode, v_mid, s, out, ex_fn, n_ex, flags, load):
    """``out[f]``: the Taylor coefficients, on a segment of half width s h/2 about its midpoint, of the
    switching functions f a step in ``mode`` reads (:func:`_needed`); the other rows are left as they are."""
    for f in range(XR.shape[1]):
        if _needed(f, mode, ex_fn, n_ex, flags, load):
            _matvec_into(XR[mode, f], v_mid, out[f])
            p = 1.0
            for k in range(_D1):
                out[f, k] *= p
                p *= s


@_jit
def _signed(sign, a, out):
    """out = sign * a (sign +-1: exact), in a buffer instead of a new array."""
    for k in range(a.size):
        out[k] = sign * a[k]
    return out


@_jit_inline
def _exits_of(ex_fn, ex_sign, n_ex, A, mode, crossed, brs, nbs, ptr, roots, scratch):
    """The exit brackets of every way out of ``mode`` on a segment (coefficients ``A``); CANCEL or OK.

    ``crossed``: the function the segment starts on (just crossed; -1 for none). Its exit is looked
    for with ``at_switch``: an excursion below rounding cancels the switch that led here.
    ``scratch``: the buffers of root isolation (:func:`root_scratch`).
    """
    for e in range(n_ex[mode]):
        f = ex_fn[mode, e]
        status, nb = exit_brackets_into(_signed(ex_sign[mode, e], A[f], scratch[_Q, : A.shape[1]]), f == crossed, brs[e], scratch)
        if status == CANCEL:
            return CANCEL
        nbs[e], ptr[e], roots[e] = nb, 0, math.nan
    return OK


@_jit
def _saltation(MB, XN, old, new, f, v_sw, phi):
    """phi <- (I + (F_new - F_old) n^T / (n^T F_old)) phi: the monodromy across a switch where the field jumps.

    On the mechanical block ``phi`` (4, 4): the fields differ only in mechanical rows, and the
    forcing rows of the full monodromy are zero in its mechanical columns.
    """
    fo = matvec(MB[old], v_sw)
    fn = matvec(MB[new], v_sw)
    rate = 0.0
    for i in range(7):
        rate += XN[f, i] * fo[i]
    for j in range(4):
        proj = 0.0
        for i in range(4):
            proj += XN[f, i] * phi[i, j]
        proj /= rate
        for i in range(4):
            phi[i, j] += (fn[i] - fo[i]) * proj


@_jit
def _propagate(S, v, mode, n_steps, t0, phi, use_phi, rec, flags, h, hh, chunk, partial, as_periods, count, period, each_phi, phis, vs, v_start):
    """Propagate ``n_steps`` full steps from grid time ``t0``, or with ``as_periods`` ``count`` forcing
    periods of ``n_steps`` steps each (:func:`run_periods`); returns (mode, status, periods done).
    ``partial`` > 0: instead one step of that length (<= h) from ``t0`` (any time), switches included.

    Steps are screened in windows of ``chunk``: the state is carried from one step's midpoint to
    the next (``ES``) and a step is proved switch-free when, for every way out of the mode, its
    function's polynomial has a constant term that outweighs the sum of the others' moduli; the
    proved steps are jumped over with one power of the step's exponential.

    The first unproved step (and a partial one) is taken with its switches: the earliest exit of any
    function wins; a switch whose new mode would leave at once by rounding is cancelled and the next
    candidate tried; more than MAX_SWITCHES_PER_STEP in one step (chattering on a switching surface)
    is reported as TOO_MANY, not looped on. That step is written here, not in a function of its own:
    numba counts a reference (an atomic operation) for every array a call is given, the system's and
    the recorder's included, and a step with a possible switch comes several times a period. For the
    same reason the periods of a run are looped over here: the system's and the recorder's arrays are
    taken once per run, not once per period.
    """
    ES, P, T, R, E, XR, ex_fn, ex_sign, ex_to, n_ex = S[0], S[1], S[2], S[3], S[4], S[5], S[6], S[7], S[8], S[9]
    ex_jump, MB, XN, TF, LF, LS = S[10], S[11], S[12], S[13], S[14], S[15]
    time, ev_t, ev_m, counts = rec.time, rec.ev_t, rec.ev_m, rec.counts
    n_fn = XR.shape[1]
    C = np.empty((n_fn, _D1))
    w = np.empty(7)
    w_next = np.empty(7)
    # A way out whose full coefficients the run does not record first tries a cheaper proof: the first
    # _SCREEN coefficients exactly, the rest bounded by their rows' 1-norms times max |w|. It proves a
    # step only where the full test would (the factor 1 + 1e-12 covers that test's rounding, ~1e-14);
    # elsewhere the full coefficients decide, as before. Far from a switch that is a quarter of the
    # screening's work. A run that records polynomials needs the gap's and the tyre load's in full.
    AA, BR, NB, RT, PH, RS, VB, EB = S[17]  # the system's work buffers (system, step_work): a run allocates none
    failed = 0
    tails = S[16]  # per mode and way out: the 1-norm of the Taylor rows past _SCREEN (set up once, in system)
    gap_is_exit, load_is_exit = False, False
    t = t0
    for p in range(count if as_periods else 1):
        if as_periods and each_phi:
            phi[:, :] = 0.0
            for i in range(4):
                phi[i, i] = 1.0
        j = 0
        while j < n_steps:
            if partial > 0.0:  # one step of its own length: no screening
                length, k = 1, 0
                hw = 0.5 * partial
                e_hw, v_mid = EB[0], VB[0]
                expm_taylor_into(T[mode], hw / hh, e_hw)
                _matvec_into(e_hw, v, v_mid)  # the step's midpoint state: its coefficients and the step below
                _needed_coefficients(XR, mode, v_mid, hw / hh, C, ex_fn, n_ex, flags, LF)
            else:
                length = min(chunk, n_steps - j)
                em, es = E[mode], ES[mode]
                gap_is_exit, load_is_exit = False, False
                for e in range(n_ex[mode]):
                    gap_is_exit = gap_is_exit or ex_fn[mode, e] == 0
                    load_is_exit = load_is_exit or ex_fn[mode, e] == LF
                n_exits = n_ex[mode]
                f0 = ex_fn[mode, 0]
                rm0, sign0, tail0, c_first = XR[mode, f0], ex_sign[mode, 0], tails[mode, 0], C[f0]
                cheap0 = not _recorded(f0, flags, LF)
                _matvec_into(em, v, w)  # the state at the first step's midpoint
                k = length
                for i in range(length):
                    if i:  # on to the next step's midpoint
                        _matvec_into(es, w, w_next)
                        w[:] = w_next
                    big = 0.0
                    for q in range(7):
                        big = max(big, abs(w[q]))
                    # The first way out (the paper's car has only it), with its row hoisted out of the loop: no
                    # array is rebound inside the loop (each rebinding costs numba's reference counting).
                    free = True
                    proved = False
                    if cheap0:
                        head, c0 = 0.0, 0.0
                        for kk in range(_SCREEN):
                            acc = 0.0
                            for q in range(7):
                                acc += rm0[kk, q] * w[q]
                            if kk:
                                head += abs(acc)
                            else:
                                c0 = acc
                        proved = sign0 * c0 - (head + tail0 * big) * (1.0 + 1e-12) > 0.0
                    failed = f0
                    if not proved:
                        _matvec_into(rm0, w, c_first)
                        free = not sign0 * c_first[0] - _spread(c_first) <= 0.0
                    # The other ways out (suspension parts), indexed in place for the same reason.
                    for e in range(1, n_exits):
                        if not free:
                            break
                        f, sign = ex_fn[mode, e], ex_sign[mode, e]
                        if not _recorded(f, flags, LF):
                            head, c0 = 0.0, 0.0
                            for kk in range(_SCREEN):
                                acc = 0.0
                                for q in range(7):
                                    acc += XR[mode, f, kk, q] * w[q]
                                if kk:
                                    head += abs(acc)
                                else:
                                    c0 = acc
                            if sign * c0 - (head + tails[mode, e] * big) * (1.0 + 1e-12) > 0.0:
                                continue
                        for kk in range(_D1):
                            acc = 0.0
                            for q in range(7):
                                acc += XR[mode, f, kk, q] * w[q]
                            C[f, kk] = acc
                        spread = 0.0
                        for kk in range(1, _D1):
                            spread += abs(C[f, kk])
                        free = not sign * C[f, 0] - spread <= 0.0
                        failed = f
                    if not free:
                        k = i
                        break
                    if flags & POLYS:
                        if not gap_is_exit:
                            _matvec_into(R[mode], w, C[0])
                        if LF and TF[mode] == 0 and not load_is_exit:
                            _matvec_into(XR[mode, LF], w, C[LF])
                        add_segment(rec, C[0], _spread(C[0]), 1.0, hh, TF[mode], C[LF], LS)
                if k:
                    if flags & STATES:
                        for i in range(k):
                            _matvec_into(P[mode, i], v, w_next)
                            if not _add_state(rec, t + (j + i) * h, w_next, mode):
                                return mode, OVERFLOW, p
                    time[TF[mode]] += k * h
                    pk = P[mode, k]
                    _matvec_into(pk, v, w_next)
                    v[:] = w_next
                    if use_phi:
                        _mechanical_matmul_into(pk, phi, PH)
                        phi[:, :] = PH
                    j += k
                if k == length:
                    continue
                if flags & STATES:
                    if not _add_state(rec, t + j * h, v, mode):
                        return mode, OVERFLOW, p
                for f in range(n_fn):  # the other functions the unproved step reads, from the same midpoint state
                    if f != failed and _needed(f, mode, ex_fn, n_ex, flags, LF):
                        _matvec_into(XR[mode, f], w, C[f])
                hw = hh
                e_hw, v_mid = E[mode], VB[0]
                _matvec_into(e_hw, v, v_mid)
            # The step of half width hw (its half-step exponential e_hw, its midpoint state v_mid, its functions'
            # coefficients C), from t_start.
            t_start = t + j * h
            t_end = t_start + 2 * hw
            center = t_start + hw
            AA[0] = C
            cur = 0
            # (the table's arrays, not S, go to the helpers: a call copies and reference-counts every array it is given)
            _exits_of(ex_fn, ex_sign, n_ex, AA[0], mode, -1, BR[0], NB[0, 0], NB[0, 1], RT[0], RS)
            e_hw2, v_mid2 = e_hw, v_mid  # (typed before the loop)
            # The next segment's midpoint state and exponential go to the slot the current segment does not use
            # (the segment starts in slot 0: VB[0], and EB[0] or the system's own E[mode]).
            slot = 1
            v_sw, e_u = VB[2], EB[2]
            done = False
            for _ in range(MAX_SWITCHES_PER_STEP):
                accepted = False
                A, nbs, ptr, roots, brs = AA[cur], NB[cur, 0], NB[cur, 1], RT[cur], BR[cur]
                nxt = 1 - cur
                while True:
                    best, u = -1, math.inf  # the earliest candidate exit not yet rejected
                    for e in range(n_ex[mode]):
                        if ptr[e] < nbs[e]:
                            if math.isnan(roots[e]):
                                roots[e] = refine(
                                    _signed(ex_sign[mode, e], A[ex_fn[mode, e]], RS[_Q, : A.shape[1]]), brs[e, ptr[e], 0], brs[e, ptr[e], 1]
                                )
                            if roots[e] < u:
                                best, u = e, roots[e]
                    if best < 0:
                        break
                    f, new = ex_fn[mode, best], ex_to[mode, best]
                    t_sw = center + u * hw
                    expm_taylor_into(T[mode], (u * hw) / hh, e_u)
                    _matvec_into(e_u, v_mid, v_sw)
                    hw2 = 0.5 * (t_end - t_sw)
                    at_end = not hw2 > 1e-15 * h
                    if not at_end:
                        e_hw2, v_mid2 = EB[slot], VB[slot]
                        expm_taylor_into(T[new], hw2 / hh, e_hw2)
                        _matvec_into(e_hw2, v_sw, v_mid2)
                        _needed_coefficients(XR, new, v_mid2, hw2 / hh, AA[nxt], ex_fn, n_ex, flags, LF)
                        if _exits_of(ex_fn, ex_sign, n_ex, AA[nxt], new, f, BR[nxt], NB[nxt, 0], NB[nxt, 1], RT[nxt], RS) == CANCEL:
                            ptr[best] += 1  # excursion below rounding: stay in this mode, try the next candidate
                            roots[best] = math.nan
                            continue
                    # accept the switch
                    if flags & EVENTS:
                        i = counts[0]
                        if i >= ev_t.size:
                            return mode, OVERFLOW, p
                        ev_t[i], ev_m[i] = t_sw, mode
                        counts[0] = i + 1
                    if flags & POLYS:
                        add_segment(rec, A[0], _spread(A[0]), u, hw, TF[mode], A[LF], LS)
                    if flags & STATES:
                        if not _add_state(rec, t_sw, v_sw, new):
                            return mode, OVERFLOW, p
                    time[TF[mode]] += t_sw - (center - hw)
                    if use_phi:
                        _mechanical_matmul_into(e_hw, phi, PH)
                        _mechanical_matmul_into(e_u, PH, phi)
                        if ex_jump[mode, best]:
                            _saltation(MB, XN, mode, new, f, v_sw, phi)
                    mode = new
                    if at_end:  # the switch is at the end of the step
                        v[:] = v_sw
                        done = True
                        break
                    hw, e_hw, v_mid, center = hw2, e_hw2, v_mid2, t_sw + hw2
                    slot = 1 - slot
                    cur = nxt
                    accepted = True
                    break
                if done:
                    break
                if not accepted:
                    if flags & POLYS:
                        add_segment(rec, A[0], _spread(A[0]), 1.0, hw, TF[mode], A[LF], LS)
                    time[TF[mode]] += 2 * hw
                    _matvec_into(e_hw, v_mid, w_next)
                    v[:] = w_next
                    if use_phi:
                        _mechanical_matmul_into(e_hw, phi, PH)
                        _mechanical_matmul_into(e_hw, PH, phi)
                    done = True
                    break
            if not done:
                return mode, TOO_MANY, p
            j += 1
        if as_periods:  # the period's end: the forcing states reset exactly, the sample and monodromy kept
            v[4:] = v_start[4:]
            vs[p, :] = v
            if each_phi:
                phis[p] = phi
            t += period
    return mode, OK, count if as_periods else 1


@_jit
def run_steps(S, v, mode, n_steps, t0, phi, use_phi, rec, flags, h, hh, chunk, partial):
    """Propagate ``n_steps`` full steps from grid time ``t0``; returns (mode, status). ``partial`` > 0:
    instead one step of that length (<= h) from ``t0`` (any time), switches included (:func:`_propagate`)."""
    mode, status, _ = _propagate(
        S, v, mode, n_steps, t0, phi, use_phi, rec, flags, h, hh, chunk, partial, False, 1, 0.0, False, np.empty((0, 4, 4)), np.empty((0, 7)), v
    )
    return mode, status


@_jit_inline
def run_periods(S, v, mode, count, t0, period, n, phi, use_phi, each_phi, phis, vs, v_start, rec, flags, h, hh, chunk):
    """``count`` forcing periods of ``n`` steps from phase 0; the forcing states are reset after each.

    ``vs[p]`` receives the state after period p; with ``each_phi`` the monodromy starts from the
    identity every period and ``phis[p]`` receives it (else ``phi`` accumulates over the run).
    Returns (mode, status, periods done). The loop over the periods is :func:`_propagate`'s.
    """
    return _propagate(S, v, mode, n, t0, phi, use_phi, rec, flags, h, hh, chunk, 0.0, True, count, period, each_phi, phis, vs, v_start)


@_jit
def partial_step(S, v, mode, t_start, length, phi, use_phi, rec, flags, h, hh):
    """Propagate ``0 < length <= h`` from ``t_start`` (not a grid time), switches included."""
    return run_steps(S, v, mode, 1, t_start, phi, use_phi, rec, flags, h, hh, 1, length)


@_jit
def add_segments(rec, coeffs, hh, mode):
    """:func:`add_segment` for each row of ``coeffs`` (k, 25): switch-free full steps of half width ``hh``.

    ``mode``: 0 in contact (the contact integral counts them), 1 without tyre force."""
    for i in range(coeffs.shape[0]):
        add_segment(rec, coeffs[i], _spread(coeffs[i]), 1.0, hh, mode, coeffs[i], 1.0)
