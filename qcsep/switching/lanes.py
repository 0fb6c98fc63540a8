"""The batched row engine: many frequency sweeps advanced together (private).

:func:`qcsep.frequency_sweep` is :func:`sweep_lanes` with one lane, and a block of :func:`qcsep.atlas`
(a few r-rows, one alpha each, at one (eps, xi), swept up and down in r) is the same function with a
lane per row and direction. Each lane has its own continuation state (the state it ended in, its
last period-1 orbits for the predictor). At each step of r all lanes advance together: one compiled
call (:func:`_advance`) loops over the lanes and, for each, builds its system and tries the *first*
seed that :func:`qcsep.switching._orbit_search.settle` would try (the predictor if there is one, else the start
itself), with the orbit rules of :mod:`qcsep.switching._shooting_kernels` called, not copied: Newton shooting on
the 1-period map, verification (absolute closure <= tol, the mean tire force identity, the Floquet
multipliers) and "the motion reaches it". That is exactly the case where ``settle`` returns at its
first try with a period-1 orbit. Every other lane (another seed needed, a longer period, a motion
that does not reach the orbit, chaos, a numerical failure) is computed for that r by the scalar path,
``qcsep.switching.attractors.follow_motion`` (what ``steady_state`` calls) with the same start and predictor. Lanes never share state, so an atlas
row equals its ``frequency_sweep`` bit for bit, by construction.

What batching removes is the Python work per r: a ``_System``, recorders, the Newton loop and the
checks, each a few dozen microseconds, per steady state.
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.switching import _propagation_kernels as _kernels
from qcsep.switching._shooting_kernels import ATTRACTING, NEUTRAL, REACH_FACTOR, newton, reaches, verify
from qcsep.switching._orbit_search import _NEWTON_ITER, _SWEEP_START_ADVICE, linear_steady_start, progress_bar, sweep_measures_of_lanes, sweep_window
from qcsep.switching._propagator import _CHUNK, _MIN_STEPS, _TAU, MAX_STEPS_PER_PERIOD, _System
from qcsep.switching.attractors import first_look
from qcsep.switching.attractors import follow_motion as _steady  # the scalar path: the fields of a SteadyState
from qcsep.suspension import Suspension
from qcsep.switching.model import PHASE_ZERO, balancing, car_table, gap_row, mode_matrices, table

_jit = _kernels._jit  # the one jit configuration

#: Lane outcomes of :func:`_advance`.
ACCEPTED, SCALAR, NEXT = 0, 1, 2


@_jit
def _shoot(S, sc, row, v_start, period, n, h, hh, chunk, r, y0, a2, eps, z0, seed, tol, budget, rec, plain, seen, left):
    """One seed of ``settle`` at n = 1: (ACCEPTED, orbit, max and min of Xt - 1, time in flight), NEXT or SCALAR.

    The rules are those of the scalar search, called, not copied: Newton shooting
    (:func:`qcsep.switching._shooting_kernels.newton`), verification (:func:`~qcsep.switching._shooting_kernels.verify`) and
    "the motion reaches it" (:func:`~qcsep.switching._shooting_kernels.reaches`). NEXT: no verified orbit, or one
    the rule rejects without integrating (unstable, or neutral with the start off it): ``settle``
    goes on to its next seed. SCALAR: the motion was integrated and did not reach the orbit.

    Also returned: (periods Newton used, periods the motion was followed, the mode it was left in);
    ``left`` (7,) receives the balanced state it was left in and ``seen`` its samples after every
    period, so that the scalar path can go on from there instead of repeating the same follow.
    """
    z = np.zeros(4)
    v = v_start.copy()
    for i in range(4):
        v[i] = seed[i] / sc[i]
    phi = np.empty((4, 4))
    vs = np.empty((1, 7))
    bound = 1e6 * (1.0 + y0) * max(1.0, r)  # qcsep.switching._orbit_search._state_bound
    status, closure, shot = newton(S, v, 1, tol, bound, sc[:4], row, _NEWTON_ITER, period, n, phi, vs, v_start, rec, h, hh, chunk)
    if status != _kernels.OK:
        return (SCALAR if status == _kernels.TOO_MANY else NEXT), z, 0.0, 0.0, 0.0, shot, 0, 0
    ok, jac, _, mmax, stability, _ = verify(phi, sc, rec.contact[0], period, 1, a2, eps, closure)
    if not ok:
        return NEXT, z, 0.0, 0.0, 0.0, shot, 0, 0
    for i in range(4):
        z[i] = v[i] * sc[i]
    hi, lo = _kernels.extremes(rec.top_val, rec.top_coef, rec.top_hi, rec.top_u)
    flight = rec.time[1]
    w = v_start.copy()
    d0 = 0.0
    for i in range(4):
        w[i] = z0[i] / sc[i]
        d0 = max(d0, abs(z0[i] - z[i]))
    if stability != ATTRACTING and not (stability == NEUTRAL and d0 <= REACH_FACTOR * tol):
        return NEXT, z, 0.0, 0.0, 0.0, shot, 0, 0  # the rule's answer without integrating: settle tries its next seed
    reached, mode, used, status = reaches(
        S, w, _kernels.mode_of(S, w), z, jac, 1, mmax, tol, budget, sc, period, n, v_start, plain, h, hh, chunk, seen
    )
    if status != _kernels.OK:
        return SCALAR, z, 0.0, 0.0, 0.0, shot, 0, 0  # a numerical failure: the scalar path reports it
    if not reached:
        left[:] = w
        return SCALAR, z, 0.0, 0.0, 0.0, shot, used, mode  # followed and not arrived: settle looks again later
    return ACCEPTED, z, hi, lo, flight, shot, used, mode


@_jit
def _advance(mats, scale, rows, phase_zero, exits, r, y0, a2, eps, z0, seed, has_guess, tol, budget, out, kept, left):
    """One r-step of every lane: the fast path of ``settle`` (its first try, period 1) or SCALAR.

    ``mats`` (L, K, 7, 7) unbalanced mode matrices, ``rows`` (L, F, 7) the model's switching functions (row 0
    the gap Xt - 1) and
    ``phase_zero`` (7,) its period start (unbalanced, :mod:`qcsep.switching.model`), ``exits`` the mode table's
    arrays (:func:`qcsep.switching._propagation_kernels.table_arrays`), ``scale`` (L, 7) their balancing (LAPACK
    gebal, as in ``_System``); ``z0`` the physical starts, ``seed`` the first Newton seed (L, 4);
    ``budget`` (L,) the periods the motion may be followed towards an orbit. ``out`` (L, 12): status,
    then for an accepted lane the orbit's (Xs, Xu, Xs', Xu') at phase 0, max and min of Xt - 1,
    the time in flight and the period; for every lane the periods Newton used (9), and for a SCALAR
    lane whose motion was followed and did not reach the orbit, the periods followed (10, else 0)
    and the mode it was left in (11), with its balanced state in ``left`` (L, 7) and its last
    ``kept.shape[1]`` samples (or all, if fewer) in ``kept`` (L, K, 7): where ``settle``'s first try
    left it (settle's recurrence test looks at the last ``max_multiple + 1`` samples only).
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
    top_coef = np.zeros((6, 25))
    top_hi = np.ones(6)
    top_u = np.zeros(6)
    contact = np.zeros(1)
    rec_scale = np.ones(4)
    rec = _kernels.RecorderArrays(rec_time, ev_t, ev_m, st_t, st_z, st_m, counts, top_val, top_coef, top_hi, top_u, contact, rec_scale)
    plain = _kernels.RecorderArrays(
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
    seen = np.empty((budget.max() + 1, 7))
    for lane in range(lanes):
        out[lane, 0] = SCALAR
        out[lane, 9:12] = 0.0
        sc = scale[lane]
        m = np.empty((mats.shape[1], 7, 7))
        norm = 0.0
        for mode in range(mats.shape[1]):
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
        balanced_rows = rows[lane] * sc  # the model's switching functions and period start (qcsep.switching.model), balanced
        row = balanced_rows[0]
        v_start = phase_zero / sc
        chunk = min(_CHUNK, n)
        S = _kernels.system(m, balanced_rows, exits, hh, chunk)
        # settle's seeds at its first try: the predictor (if there is one), then the start itself
        shots = 0
        for attempt in range(2 if has_guess[lane] else 1):
            start = seed[lane] if attempt == 0 else z0[lane]
            code, z, hi, lo, flight, shot, used, mode_left = _shoot(
                S,
                sc,
                row,
                v_start,
                period,
                n,
                h,
                hh,
                chunk,
                r[lane],
                y0,
                a2[lane],
                eps[lane],
                z0[lane],
                start,
                tol,
                budget[lane],
                rec,
                plain,
                seen,
                left[lane],
            )
            shots += shot
            if code != NEXT:
                break
        out[lane, 9] = shots
        if code != ACCEPTED:
            out[lane, 10] = used
            out[lane, 11] = mode_left
            last = min(used, kept.shape[1])
            kept[lane, :last] = seen[used - last : used]
            continue
        out[lane, 0] = ACCEPTED
        out[lane, 1:5] = z
        out[lane, 5] = hi
        out[lane, 6] = lo
        out[lane, 7] = flight
        out[lane, 8] = period
    return out


@_jit
def _linear_starts(alpha, eps, xi, y0, r, eta):
    """``linear_steady_start`` of every lane (L, 4), and where it exists (False at an undamped resonance).

    ``eta``: the tyre damping (its force is linear in contact, alpha^2 (1 + i eta r) per unit Xt); the
    other parts only seed the shooting here (bump damping, no stop).
    """
    lanes = r.size
    out = np.zeros((lanes, 4))
    ok = np.zeros(lanes, dtype=np.bool_)
    mat = np.empty((2, 2), dtype=np.complex128)
    rhs = np.zeros(2, dtype=np.complex128)
    for lane in range(lanes):
        a2, rl = alpha[lane] ** 2, r[lane]
        d = 1.0 + 2j * xi * rl
        mat[0, 0], mat[0, 1] = d - rl * rl, -d
        tyre = a2 if eta == 0.0 else a2 * (1.0 + 1j * eta * rl)
        mat[1, 0], mat[1, 1] = -eps * d, eps * d + tyre - rl * rl
        big = max(max(abs(mat[0, 0]), abs(mat[0, 1])), max(abs(mat[1, 0]), abs(mat[1, 1])))
        if not abs(mat[0, 0] * mat[1, 1] - mat[0, 1] * mat[1, 0]) > 1e-14 * big**2:
            continue
        ok[lane] = True
        rhs[1] = tyre * y0
        amp = np.linalg.solve(mat, rhs)  # LAPACK gesv, as linear.steady_state_amplitudes
        zs, zu = amp[0], amp[1]
        out[lane, 0], out[lane, 1], out[lane, 2], out[lane, 3] = zs.real, zu.real, -rl * zs.imag, -rl * zu.imag
    return out, ok


def sweep_lanes(
    eps: float,
    xi: float,
    alpha: np.ndarray,
    r_paths: np.ndarray,
    y0: float,
    tol: float = 1e-10,
    max_periods: int = 2000,
    max_multiple: int = 64,
    progress: bool | None = False,
    parts: dict | None = None,
) -> dict[str, np.ndarray]:
    """Sweeps of lanes ``alpha[l]`` along ``r_paths[l]`` (L, K), all advanced one r at a time.

    ``parts``: the suspension parts of every lane (keywords of :class:`qcsep.Suspension`; none: the paper's car).

    Returns arrays (L, K) in path order: max_xt, min_xt, amplitude, flight_fraction, min_tire_force,
    period (NaN: none), converged, kind (strings of :attr:`qcsep.Sweep.kind`) and state (L, K, 4).
    :func:`qcsep.frequency_sweep` is this function with one lane, so every lane *is* its
    ``frequency_sweep``. The continuation state of each lane is the state it ended in, and its
    last two period-1 orbits (the predictor's history).
    """
    alpha = np.asarray(alpha, dtype=float)
    lanes, steps = r_paths.shape
    parts = dict(parts or {})
    cars = [Suspension(float(a), eps, xi, y0, **parts) for a in alpha]
    # The mode table's structure depends only on which parts there are: one for every lane.
    structure = table(1.0, 1.0, 0.0, 1.0, 1.0, **parts)
    with_parts = len(structure.modes) > 2
    shape = (lanes, steps)
    out = {name: np.empty(shape) for name in ("max_xt", "min_xt", "amplitude", "flight_fraction", "min_tire_force", "period")}
    out.update(converged=np.empty(shape, dtype=bool), kind=np.empty(shape, dtype="<U14"), state=np.empty((lanes, steps, 4)))
    a2 = alpha**2
    eps_l = np.full(lanes, float(eps))
    paper_rows = np.ascontiguousarray(np.broadcast_to(gap_row(float(y0)), (lanes, 1, 7)))  # the paper's car: the gap alone
    exits = _kernels.table_arrays(structure)
    eta = float(parts.get("tyre_damping", 0.0))
    window = sweep_window(xi, max_multiple)
    z = np.empty((lanes, 4))
    hist_r, hist_z, hist_len = np.empty((lanes, 2)), np.empty((lanes, 2, 4)), np.zeros(lanes, dtype=int)
    last_n, last_flight = np.zeros(lanes, dtype=int), np.zeros(lanes)  # last_n 0: no period found
    res = np.empty((lanes, 12))
    left = np.empty((lanes, 7))
    kept = np.empty((lanes, max_multiple + 1, 7))  # what settle's recurrence test needs of a handed-over follow
    for k in progress_bar(range(steps), steps, "frequency sweep", progress):
        rk = np.ascontiguousarray(r_paths[:, k], dtype=float)
        linear, exists = _linear_starts(alpha, float(eps), float(xi), float(y0), rk, eta)
        has_guess = np.zeros(lanes, dtype=bool)
        guess = np.empty((lanes, 4))
        if k == 0:
            for lane in np.flatnonzero(~exists):  # frequency_sweep's error at an undamped resonance
                linear_steady_start(cars[lane], float(rk[lane]), _SWEEP_START_ADVICE)
            z[:] = linear
        else:
            # The predictor after a period-1 orbit: the linear orbit while the branch is in contact,
            # else the secant through the last two orbits.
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
        if with_parts:
            tables = [car_table(car, float(rl)) for car, rl in zip(cars, rk)]
            mats, rows = np.stack([t.mats for t in tables]), np.stack([t.rows for t in tables])
        else:
            mats, rows = mode_matrices(alpha, eps, xi, y0, rk), paper_rows
        scale = balancing(mats)
        # The first try of settle follows the motion towards an orbit for at most what follow_motion allows.
        budget = np.array([max(first_look(xi, float(rl), max_periods, window)[1], 8) for rl in rk], dtype=np.int64)
        _advance(
            mats, scale, np.ascontiguousarray(rows), PHASE_ZERO, exits, rk, float(y0), a2, eps_l, z0, seed, has_guess, tol, budget, res, kept, left
        )
        fast = res[:, 0] == ACCEPTED
        n_k = np.where(fast, 1, 0)
        slow = np.flatnonzero(~fast)
        if slow.size < lanes:
            at = slice(None) if not slow.size else fast  # every lane accepted (most steps): plain slices
            done = res[at]
            z[at] = done[:, 1:5]
            for name, value in sweep_measures_of_lanes(done[:, 5], done[:, 6], done[:, 7], done[:, 8], a2[at], eta).items():
                out[name][at, k] = value
            out["period"][at, k] = 1.0
            out["converged"][at, k] = True
            out["kind"][at, k] = "periodic"
        for lane in slow:
            sys = _System(cars[lane], float(rk[lane]))
            followed = int(res[lane, 10])
            # Where the lane's follow left the motion is where settle's first try would leave it (the same
            # kernels, seeds and budget): the scalar path goes on from there instead of repeating it.
            last = min(followed, kept.shape[1])
            resume = (
                None if not followed else (left[lane].copy(), int(res[lane, 11]), sys.to_physical(kept[lane, :last]), followed, int(res[lane, 9]))
            )
            ss = _steady(sys, z0[lane], tol, max_periods, max_multiple, guess[lane] if has_guess[lane] else None, window, resume)
            z[lane] = ss["state"]
            n_k[lane] = ss["period_multiple"] or 0
            for name in ("max_xt", "min_xt", "amplitude", "flight_fraction", "min_tire_force"):
                out[name][lane, k] = ss[name]
            out["period"][lane, k] = math.nan if ss["period_multiple"] is None else ss["period_multiple"]
            out["converged"][lane, k] = ss["converged"]
            out["kind"][lane, k] = ss["kind"]
        out["state"][:, k] = z
        last_n, last_flight = n_k, out["flight_fraction"][:, k].copy()
        # history = [*history[-1:], (r, z)] after a period-1 orbit, else []
        one = n_k == 1
        keep = one & (hist_len >= 1)
        hist_r[keep, 0], hist_z[keep, 0] = hist_r[keep, hist_len[keep] - 1], hist_z[keep, hist_len[keep] - 1]
        slot = np.where(keep, 1, 0)
        hist_r[one, slot[one]], hist_z[one, slot[one]] = rk[one], z[one]
        hist_len = np.where(one, slot + 1, 0)
    return out
