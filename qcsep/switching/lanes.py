"""The batched row engine of :func:`qcsep.atlas`: many frequency sweeps advanced together (private).

A block of the atlas is a few r-rows (one alpha each) at one (eps, xi), swept up and down in r.
Every row is a *lane*: a sweep of :func:`qcsep.frequency_sweep` with its own continuation state
(the state it ended in, its last period-1 orbits for the predictor). At each step of r all lanes
advance together: one compiled call (:func:`_advance`) loops over the lanes and, for each, builds
its system, runs Newton shooting on the 1-period map with the exact monodromy from the *first*
seed that :func:`qcsep.switching._orbit_search.settle` would try (the predictor if there is one, else the start
itself), verifies the orbit with the rules of :mod:`qcsep.switching._orbit_search` (absolute closure <= tol, the
mean tire force identity, the Floquet multipliers) and checks that the motion reaches it (the
rule of :func:`qcsep.switching._orbit_search._follows`). That is exactly the case where ``settle`` returns at its
first try with a period-1 orbit. Every other lane (another seed needed, a longer period, a motion
that does not follow, chaos, a numerical failure) is computed for that r by the scalar path,
``qcsep.switching.responses._steady`` with the same start and predictor, so every lane equals its
``frequency_sweep`` to rounding.

What batching removes is the Python work per r: a ``_System``, recorders, the Newton loop and the
checks, each a few dozen microseconds, per steady state.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import scipy.linalg.lapack

from qcsep.switching import _propagation_kernels as _kernels
from qcsep.switching._orbit_search import STABILITY_MARGIN, _FOLLOW_MAX_BLOCKS, _NEWTON_ITER, linear_steady_start
from qcsep.switching._propagator import _CHUNK, _MIN_STEPS, _TAU, MAX_STEPS_PER_PERIOD, _System
from qcsep.switching.responses import WINDOW, _steady
from qcsep.suspension import Suspension

_jit = numba.njit(cache=True, nogil=True)

#: Lane outcomes of :func:`_advance`.
ACCEPTED, SCALAR, NEXT = 0, 1, 2
_TOL, _MAX_PERIODS, _MAX_MULTIPLE = 1e-10, 2000, 8  # frequency_sweep's defaults


@_jit
def _shoot(S, sc, row, v_start, period, n, h, hh, chunk, r, y0, a2, eps, z0, seed, tol, rec, plain):
    """One seed of ``settle`` at n = 1: (ACCEPTED, orbit, max of Xt - 1, time in flight), NEXT or SCALAR.

    NEXT: no verified orbit, or one the motion cannot be seen to reach without integrating it
    (unstable, or neutral with the start off it): ``settle`` goes on to its next seed. SCALAR: the
    motion was integrated and did not follow the orbit.
    """
    rec_time, counts, top_val, top_coef, top_hi, top_u, contact = rec[0], rec[6], rec[7], rec[8], rec[9], rec[10], rec[11]
    phis = np.empty((0, 7, 7))
    vs = np.empty((1, 7))
    phi = np.empty((7, 7))
    z = np.zeros(4)
    bound = 1e6 * (1.0 + y0) * max(1.0, r)
    # -- Newton shooting (qcsep.switching._orbit_search._newton, n = 1)
    v = v_start.copy()
    for i in range(4):
        v[i] = seed[i] / sc[i]
    best, worse, found, closure = math.inf, 0, False, math.inf
    for _ in range(_NEWTON_ITER):
        zmax, finite = 0.0, True
        for i in range(4):
            zi = v[i] * sc[i]
            finite = finite and math.isfinite(zi)
            zmax = max(zmax, abs(zi))
        if not (finite and zmax <= bound):
            break
        rec_time[:] = 0.0
        counts[:] = 0
        top_val[:] = -np.inf
        top_coef[:, :] = 0.0
        top_hi[:] = 1.0
        top_u[:] = 0.0
        contact[0] = 0.0
        phi[:, :] = 0.0
        for i in range(7):
            phi[i, i] = 1.0
        v_end = v.copy()
        acc = 0.0
        for i in range(7):
            acc += row[i] * v_end[i]
        mode0 = 0 if acc < 0.0 else 1
        _, status, _ = _kernels.run_periods(S, v_end, mode0, 1, 0.0, period, n, phi, True, False, phis, vs, v_start, rec, 1, h, hh, chunk)
        if status != _kernels.OK:
            break
        res = np.empty(4)
        closure = 0.0
        for i in range(4):
            res[i] = v_end[i] - v[i]
            closure = max(closure, abs(res[i] * sc[i])) if math.isfinite(res[i] * sc[i]) else math.inf
        if not math.isfinite(closure):
            break
        if closure <= tol:
            found = True
            break
        worse = worse + 1 if closure >= best else 0
        best = min(best, closure)
        if worse >= 2:
            break
        jm = np.empty((4, 4))
        for i in range(4):
            for j in range(4):
                jm[i, j] = phi[i, j] - (1.0 if i == j else 0.0)
        try:
            dv = np.linalg.solve(jm, -res)  # LAPACK gesv, as numpy's in _orbits._newton
        except Exception:  # a singular Jacobian
            break
        good = True
        for i in range(4):
            good = good and math.isfinite(dv[i])
        if not good:
            break
        v = v.copy()
        for i in range(4):
            v[i] += dv[i]
    if not found:
        return NEXT, z, 0.0, 0.0
    # -- verification (qcsep.switching._orbit_search._verified): the mean tire force, the multipliers
    mean_force = -a2 * contact[0] / period
    if not abs(mean_force - a2) <= (1.0 + eps) * closure / period + 1e-9 * a2:
        return NEXT, z, 0.0, 0.0
    jac = np.empty((4, 4))
    for i in range(4):
        for j in range(4):
            jac[i, j] = phi[i, j] * sc[i] / sc[j]
    mmax = np.abs(np.linalg.eigvals(jac.astype(np.complex128))).max()
    z = np.empty(4)
    for i in range(4):
        z[i] = v[i] * sc[i]
    hi, lo = _kernels.extremes(top_val, top_coef, top_hi, top_u)
    flight = rec_time[1]
    # -- does the motion from z0 reach it? (qcsep.switching._orbit_search._follows)
    e0 = z0 - z
    d0 = np.abs(e0).max()
    if mmax > 1.0 + STABILITY_MARGIN:
        return NEXT, z, 0.0, 0.0  # unstable: rounding carries any motion off it
    reached = d0 <= 100 * tol
    if not reached:
        if not mmax < 1.0 - STABILITY_MARGIN:
            return NEXT, z, 0.0, 0.0  # neutral, and the start is not on it
        predicted = np.empty((_FOLLOW_MAX_BLOCKS + 1, 4))
        predicted[0] = e0
        count = 0
        for k in range(1, _FOLLOW_MAX_BLOCKS + 1):
            for i in range(4):
                acc = 0.0
                for j in range(4):
                    acc += jac[i, j] * predicted[k - 1, j]
                predicted[k, i] = acc
            count = k
            if np.abs(predicted[k]).max() <= 0.5 * d0:
                break
        theta = 0.5 * (1.0 - np.abs(predicted[count]).max() / d0)
        reached = theta > 0.0
        w = v_start.copy()
        for i in range(4):
            w[i] = z0[i] / sc[i]
        acc = 0.0
        for i in range(7):
            acc += row[i] * w[i]
        mode = 0 if acc < 0.0 else 1
        for k in range(1, count + 1):
            if not reached:
                break
            mode, status, _ = _kernels.run_periods(S, w, mode, 1, 0.0, period, n, phi, False, False, phis, vs, v_start, plain, 0, h, hh, chunk)
            if status != _kernels.OK:
                reached = False
                break
            dev = 0.0
            for i in range(4):
                dev = max(dev, abs(w[i] * sc[i] - z[i] - predicted[k, i]))
            if not dev <= theta * d0 + 10 * tol:
                reached = False
    if not reached:
        return SCALAR, z, 0.0, 0.0  # the motion was followed and did not arrive: settle looks again later
    return ACCEPTED, z, hi, flight


@_jit
def _advance(mats, scale, r, y0, a2, eps, z0, seed, has_guess, tol, out):
    """One r-step of every lane: the fast path of ``settle`` (its first try, period 1) or SCALAR.

    ``mats`` (L, 2, 7, 7) unbalanced mode matrices, ``scale`` (L, 7) their balancing (LAPACK
    gebal, as in ``_System``); ``z0`` the physical starts, ``seed`` the first Newton seed (L, 4).
    ``out`` (L, 8): status, then for an accepted lane the orbit's (Xs, Xu, Xs', Xu') at phase 0,
    max Xt and the flight fraction.
    """
    lanes = mats.shape[0]
    rec_time = np.zeros(2)
    ev_t = np.empty(0)
    ev_m = np.empty(0, dtype=np.int64)
    st_t = np.empty(0)
    st_z = np.empty((4, 0))
    st_m = np.empty(0, dtype=np.int8)
    counts = np.zeros(2, dtype=np.int64)
    top_val = np.empty(6)
    top_coef = np.empty((6, 25))
    top_hi = np.empty(6)
    top_u = np.empty(6)
    contact = np.zeros(1)
    rec_scale = np.ones(4)
    rec = (rec_time, ev_t, ev_m, st_t, st_z, st_m, counts, top_val, top_coef, top_hi, top_u, contact, rec_scale)
    plain = (
        np.zeros(2),
        ev_t,
        ev_m,
        st_t,
        st_z,
        st_m,
        np.zeros(2, dtype=np.int64),
        np.full(6, -np.inf),
        np.zeros((6, 25)),
        np.ones(6),
        np.zeros(6),
        np.zeros(1),
        rec_scale,
    )
    for lane in range(lanes):
        out[lane, 0] = SCALAR
        sc = scale[lane]
        m = np.empty((2, 7, 7))
        norm = 0.0
        for mode in range(2):
            for j in range(7):
                col = 0.0
                for i in range(7):
                    m[mode, i, j] = mats[lane, mode, i, j] * sc[j] / sc[i]
                    col += abs(m[mode, i, j])
                norm = max(norm, col)
        period = 2 * math.pi / r[lane]
        steps = period * norm / (2 * _TAU)
        if not steps <= MAX_STEPS_PER_PERIOD:
            continue
        n = max(_MIN_STEPS, math.ceil(steps))
        h = period / n
        hh = 0.5 * h
        row = np.array([0.0, 1.0, 0.0, 0.0, -y0, 0.0, -1.0]) * sc
        v_start = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0]) / sc
        chunk = min(_CHUNK, n)
        S = _kernels.build(m, row, hh, chunk)
        z = np.zeros(4)
        code, z, hi, flight = _shoot(
            S, sc, row, v_start, period, n, h, hh, chunk, r[lane], y0, a2[lane], eps[lane], z0[lane], seed[lane], tol, rec, plain
        )
        if code == NEXT and has_guess[lane]:  # settle's second seed: the start itself
            code, z, hi, flight = _shoot(
                S, sc, row, v_start, period, n, h, hh, chunk, r[lane], y0, a2[lane], eps[lane], z0[lane], z0[lane], tol, rec, plain
            )
        if code != ACCEPTED:
            continue
        out[lane, 0] = ACCEPTED
        out[lane, 1:5] = z
        out[lane, 5] = hi + 1.0
        out[lane, 6] = min(1.0, max(0.0, flight / period))
    return out


def _mode_matrices(alpha: np.ndarray, eps: float, xi: float, y0: float, r: np.ndarray) -> np.ndarray:
    """The (unbalanced) mode matrices of ``_System`` for each lane: (L, 2, 7, 7)."""
    lanes = alpha.size
    mats = np.zeros((lanes, 2, 7, 7))
    a2 = alpha**2
    mats[:, :, 0, 2] = mats[:, :, 1, 3] = 1.0
    mats[:, :, 2, :4] = [-1.0, 1.0, -2 * xi, 2 * xi]
    mats[:, :, 3, :4] = [eps, -eps, 2 * eps * xi, -2 * eps * xi]
    mats[:, 0, 3, 1] -= a2
    mats[:, 0, 3, 4] = a2 * y0
    mats[:, 1, 3, 6] = -a2
    mats[:, :, 4, 5] = -r[:, None]
    mats[:, :, 5, 4] = r[:, None]
    return mats


@_jit
def _linear_starts(alpha, eps, xi, y0, r):
    """``linear_steady_start`` of every lane (L, 4), and where it exists (False at an undamped resonance)."""
    lanes = r.size
    out = np.zeros((lanes, 4))
    ok = np.zeros(lanes, dtype=np.bool_)
    mat = np.empty((2, 2), dtype=np.complex128)
    rhs = np.zeros(2, dtype=np.complex128)
    for lane in range(lanes):
        a2, rl = alpha[lane] ** 2, r[lane]
        d = 1.0 + 2j * xi * rl
        mat[0, 0], mat[0, 1] = d - rl * rl, -d
        mat[1, 0], mat[1, 1] = -eps * d, eps * d + a2 - rl * rl
        big = max(max(abs(mat[0, 0]), abs(mat[0, 1])), max(abs(mat[1, 0]), abs(mat[1, 1])))
        if not abs(mat[0, 0] * mat[1, 1] - mat[0, 1] * mat[1, 0]) > 1e-14 * big**2:
            continue
        ok[lane] = True
        rhs[1] = a2 * y0
        amp = np.linalg.solve(mat, rhs)  # LAPACK gesv, as linear.steady_state_amplitudes
        zs, zu = amp[0], amp[1]
        out[lane, 0], out[lane, 1], out[lane, 2], out[lane, 3] = zs.real, zu.real, -rl * zs.imag, -rl * zu.imag
    return out, ok


def sweep_lanes(eps: float, xi: float, alpha: np.ndarray, r_paths: np.ndarray, y0: float) -> dict[str, np.ndarray]:
    """Sweeps of lanes ``alpha[l]`` along ``r_paths[l]`` (L, K), all advanced one r at a time.

    Returns arrays (L, K) in path order: max_xt, flight_fraction, period (NaN: none), converged,
    kind (strings of :attr:`qcsep.Sweep.kind`), each equal to the lane's ``frequency_sweep``.
    The continuation state of each lane is what ``frequency_sweep`` carries from one r to the
    next: the state it ended in, and its last two period-1 orbits (the predictor's history).
    """
    alpha = np.asarray(alpha, dtype=float)
    lanes, steps = r_paths.shape
    cars = [Suspension(float(a), eps, xi, y0) for a in alpha]
    out = dict(
        max_xt=np.empty((lanes, steps)),
        flight_fraction=np.empty((lanes, steps)),
        period=np.empty((lanes, steps)),
        converged=np.empty((lanes, steps), dtype=bool),
        kind=np.empty((lanes, steps), dtype="<U14"),
    )
    a2 = alpha**2
    eps_l = np.full(lanes, float(eps))
    window = WINDOW if xi > 0 else _MAX_MULTIPLE
    z = np.empty((lanes, 4))
    hist_r, hist_z, hist_len = np.empty((lanes, 2)), np.empty((lanes, 2, 4)), np.zeros(lanes, dtype=int)
    last_n, last_flight = np.zeros(lanes, dtype=int), np.zeros(lanes)  # last_n 0: no period found
    res = np.empty((lanes, 8))
    for k in range(steps):
        rk = np.ascontiguousarray(r_paths[:, k], dtype=float)
        linear, exists = _linear_starts(alpha, float(eps), float(xi), float(y0), rk)
        has_guess = np.zeros(lanes, dtype=bool)
        guess = np.empty((lanes, 4))
        if k == 0:
            for lane in np.flatnonzero(~exists):  # frequency_sweep's error at an undamped resonance
                from qcsep.switching.responses import _SWEEP_START_ADVICE

                linear_steady_start(cars[lane], float(rk[lane]), _SWEEP_START_ADVICE)
            z[:] = linear
        else:
            # The predictor of frequency_sweep, after a period-1 orbit: the linear orbit while the
            # branch is in contact, else the secant through the last two orbits.
            after = last_n == 1
            use_linear = after & (last_flight == 0.0)
            secant = after & ~use_linear & (hist_len >= 2)
            has_guess = (use_linear & exists) | secant
            guess[use_linear] = linear[use_linear]
            if secant.any():
                r1, r2 = hist_r[secant, 0][:, None], hist_r[secant, 1][:, None]
                z1, z2 = hist_z[secant, 0], hist_z[secant, 1]
                guess[secant] = z2 + (z2 - z1) * (rk[secant][:, None] - r2) / (r2 - r1)
        z0 = z.copy()
        seed = np.where(has_guess[:, None], guess, z0)
        mats = _mode_matrices(alpha, eps, xi, y0, rk)
        # LAPACK's balancing, as in _System (a compiled call would need numba to compile it in every
        # process, ~4 s: its address cannot go into the on-disk cache).
        absm = np.abs(mats[:, 0]) + np.abs(mats[:, 1])
        scale = np.stack([scipy.linalg.lapack.dgebal(m, scale=1, permute=0)[3] for m in absm])
        _advance(mats, scale, rk, float(y0), a2, eps_l, z0, seed, has_guess, _TOL, res)
        fast = res[:, 0] == ACCEPTED
        n_k = np.where(fast, 1, 0)
        z[fast] = res[fast, 1:5]
        out["max_xt"][:, k] = res[:, 5]
        out["flight_fraction"][:, k] = res[:, 6]
        out["period"][:, k] = 1.0
        out["converged"][:, k] = True
        out["kind"][:, k] = "periodic"
        for lane in np.flatnonzero(~fast):
            ss = _steady(
                _System(cars[lane], float(rk[lane])), z0[lane], _TOL, _MAX_PERIODS, _MAX_MULTIPLE, guess[lane] if has_guess[lane] else None, window
            )
            z[lane] = ss.state
            n_k[lane] = ss.period_multiple or 0
            out["max_xt"][lane, k] = ss.max_xt
            out["flight_fraction"][lane, k] = ss.flight_fraction
            out["period"][lane, k] = math.nan if ss.period_multiple is None else ss.period_multiple
            out["converged"][lane, k] = ss.converged
            out["kind"][lane, k] = ss.kind
        last_n, last_flight = n_k, out["flight_fraction"][:, k].copy()
        # history = [*history[-1:], (r, z)] after a period-1 orbit, else []
        one = n_k == 1
        keep = one & (hist_len >= 1)
        hist_r[keep, 0], hist_z[keep, 0] = hist_r[keep, hist_len[keep] - 1], hist_z[keep, hist_len[keep] - 1]
        slot = np.where(keep, 1, 0)
        hist_r[one, slot[one]], hist_z[one, slot[one]] = rk[one], z[one]
        hist_len = np.where(one, slot + 1, 0)
    return out
