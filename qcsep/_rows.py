"""The batched row engine of :func:`qcsep.atlas`: many frequency sweeps advanced together (private).

A block of the atlas is a few r-rows (one alpha each) at one (eps, xi), swept up and down in r.
Every row is a *lane*: a sweep of :func:`qcsep.frequency_sweep` with its own continuation state
(the state it ended in, its last period-1 orbits for the predictor). At each step of r all lanes
advance together: one compiled call (:func:`_advance`) loops over the lanes and, for each, builds
its system, runs Newton shooting on the 1-period map with the exact monodromy from the *first*
seed that :func:`qcsep._orbits.settle` would try (the predictor if there is one, else the start
itself), verifies the orbit with the rules of :mod:`qcsep._orbits` (absolute closure <= tol, the
mean tire force identity, the Floquet multipliers) and checks that the motion reaches it (the
rule of :func:`qcsep._orbits._follows`). That is exactly the case where ``settle`` returns at its
first try with a period-1 orbit. Every other lane (another seed needed, a longer period, a motion
that does not follow, chaos, a numerical failure) is computed for that r by the scalar path,
``qcsep.nonlinear._steady`` with the same start and predictor, so every lane equals its
``frequency_sweep`` to rounding.

What batching removes is the Python work per r: a ``_System``, recorders, the Newton loop and the
checks, each a few dozen microseconds, per steady state.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import scipy.linalg.lapack

from qcsep import _kernels
from qcsep._orbits import STABILITY_MARGIN, _FOLLOW_MAX_BLOCKS, _NEWTON_ITER, linear_steady_start
from qcsep._propagator import _CHUNK, _MIN_STEPS, _TAU, MAX_STEPS_PER_PERIOD, _System
from qcsep.nonlinear import WINDOW, _steady
from qcsep.suspension import Suspension

_jit = numba.njit(cache=True, nogil=True)

#: Lane outcomes of :func:`_advance`.
ACCEPTED, SCALAR = 0, 1
_TOL, _MAX_PERIODS, _MAX_MULTIPLE = 1e-10, 2000, 8  # frequency_sweep's defaults


@_jit
def _solve4(a, b):
    """x with a x = b (4x4), Gaussian elimination with partial pivoting; ok False for a zero pivot."""
    m = a.copy()
    x = b.copy()
    for k in range(4):
        p = k
        for i in range(k + 1, 4):
            if abs(m[i, k]) > abs(m[p, k]):
                p = i
        if m[p, k] == 0.0:
            return x, False
        if p != k:
            for j in range(4):
                m[k, j], m[p, j] = m[p, j], m[k, j]
            x[k], x[p] = x[p], x[k]
        for i in range(k + 1, 4):
            f = m[i, k] / m[k, k]
            for j in range(k, 4):
                m[i, j] -= f * m[k, j]
            x[i] -= f * x[k]
    for k in range(3, -1, -1):
        acc = x[k]
        for j in range(k + 1, 4):
            acc -= m[k, j] * x[j]
        x[k] = acc / m[k, k]
    return x, True


@_jit
def _advance(mats, scale, r, y0, a2, eps, z0, seed, tol, out):
    """One r-step of every lane: the fast path of ``settle`` (first seed, period 1) or SCALAR.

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
    plain = (np.zeros(2), ev_t, ev_m, st_t, st_z, st_m, np.zeros(2, dtype=np.int64), np.full(6, -np.inf),
             np.zeros((6, 25)), np.ones(6), np.zeros(6), np.zeros(1), rec_scale)
    phis = np.empty((0, 7, 7))
    vs = np.empty((1, 7))
    phi = np.empty((7, 7))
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
        bound = 1e6 * (1.0 + y0) * max(1.0, r[lane])
        # -- Newton shooting (qcsep._orbits._newton, n = 1)
        v = v_start.copy()
        for i in range(4):
            v[i] = seed[lane, i] / sc[i]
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
            _, status, _ = _kernels.run_periods(S, v_end, mode0, 1, 0.0, period, n, phi, True, False, phis, vs,
                                                v_start, rec, 1, h, hh, chunk)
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
            dv, ok = _solve4(jm, -res)
            if not ok:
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
            continue
        # -- verification (qcsep._orbits._verified): the mean tire force, the multipliers
        mean_force = -a2[lane] * contact[0] / period
        if not abs(mean_force - a2[lane]) <= (1.0 + eps[lane]) * closure / period + 1e-9 * a2[lane]:
            continue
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
        # -- does the motion from z0 reach it? (qcsep._orbits._follows)
        e0 = z0[lane] - z
        d0 = np.abs(e0).max()
        if mmax > 1.0 + STABILITY_MARGIN:
            continue  # unstable
        reached = d0 <= 100 * tol
        if not reached:
            if not mmax < 1.0 - STABILITY_MARGIN:
                continue  # neutral, and the start is not on it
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
                w[i] = z0[lane, i] / sc[i]
            acc = 0.0
            for i in range(7):
                acc += row[i] * w[i]
            mode = 0 if acc < 0.0 else 1
            for k in range(1, count + 1):
                if not reached:
                    break
                mode, status, _ = _kernels.run_periods(S, w, mode, 1, 0.0, period, n, phi, False, False, phis, vs,
                                                       v_start, plain, 0, h, hh, chunk)
                if status != _kernels.OK:
                    reached = False
                    break
                dev = 0.0
                for i in range(4):
                    dev = max(dev, abs(w[i] * sc[i] - z[i] - predicted[k, i]))
                if not dev <= theta * d0 + 10 * tol:
                    reached = False
        if not reached:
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


class _Lane:
    """The continuation state of one sweep (what ``frequency_sweep`` carries from one r to the next)."""

    __slots__ = ("susp", "z", "history", "last_flight", "last_n")

    def __init__(self, susp: Suspension):
        self.susp, self.z, self.history, self.last_flight, self.last_n = susp, None, [], None, None

    def start_and_guess(self, ri: float):
        """(start, predictor or None) at ``ri``: frequency_sweep's rule."""
        if self.z is None:
            from qcsep.nonlinear import _SWEEP_START_ADVICE

            self.z = linear_steady_start(self.susp, ri, _SWEEP_START_ADVICE)
            return self.z, None
        guess = None
        if self.last_n == 1:  # frequency_sweep: history[-1][1] is z
            if self.last_flight == 0.0:
                try:
                    guess = linear_steady_start(self.susp, ri)
                except ValueError:
                    guess = None
            elif len(self.history) >= 2:
                (r1, z1), (r2, z2) = self.history[-2:]
                guess = z2 + (z2 - z1) * (ri - r2) / (r2 - r1)
        return self.z, guess

    def done(self, ri: float, z: np.ndarray, n, flight: float) -> None:
        self.z, self.last_n, self.last_flight = z, n, flight
        self.history = [*self.history[-1:], (ri, z)] if n == 1 else []


def sweep_lanes(eps: float, xi: float, alpha: np.ndarray, r_paths: np.ndarray, y0: float) -> dict[str, np.ndarray]:
    """Sweeps of lanes ``alpha[l]`` along ``r_paths[l]`` (L, K), all advanced one r at a time.

    Returns arrays (L, K) in path order: max_xt, flight_fraction, period (NaN: none), converged,
    kind (strings of :attr:`qcsep.Sweep.kind`). Equal to ``frequency_sweep`` of each lane.
    """
    lanes, steps = r_paths.shape
    cars = [Suspension(float(a), eps, xi, y0) for a in alpha]
    state = [_Lane(c) for c in cars]
    out = dict(max_xt=np.empty((lanes, steps)), flight_fraction=np.empty((lanes, steps)), period=np.empty((lanes, steps)),
               converged=np.empty((lanes, steps), dtype=bool), kind=np.empty((lanes, steps), dtype="<U14"))
    a2 = np.asarray(alpha, float) ** 2
    eps_l = np.full(lanes, float(eps))
    window = WINDOW if xi > 0 else _MAX_MULTIPLE
    for k in range(steps):
        rk = np.ascontiguousarray(r_paths[:, k], dtype=float)
        z0 = np.empty((lanes, 4))
        seed = np.empty((lanes, 4))
        guesses = []
        for lane, st in enumerate(state):
            z, guess = st.start_and_guess(float(rk[lane]))
            z0[lane] = z
            seed[lane] = z if guess is None else guess
            guesses.append(guess)
        mats = _mode_matrices(np.asarray(alpha, float), eps, xi, y0, rk)
        scale = np.stack([scipy.linalg.lapack.dgebal(np.abs(m[0]) + np.abs(m[1]), scale=1, permute=0)[3] for m in mats])
        res = _advance(mats, scale, rk, float(y0), a2, eps_l, z0, seed, _TOL, np.empty((lanes, 8)))
        for lane, st in enumerate(state):
            ri = float(rk[lane])
            if res[lane, 0] == ACCEPTED:
                z = res[lane, 1:5].copy()
                max_xt, flight, n, conv, kind = res[lane, 5], res[lane, 6], 1, True, "periodic"
            else:
                ss = _steady(_System(cars[lane], ri), z0[lane], _TOL, _MAX_PERIODS, _MAX_MULTIPLE, guesses[lane], window)
                z, max_xt, flight, n, conv, kind = ss.state, ss.max_xt, ss.flight_fraction, ss.period_multiple, ss.converged, ss.kind
            st.done(ri, z, n, flight)
            out["max_xt"][lane, k] = max_xt
            out["flight_fraction"][lane, k] = flight
            out["period"][lane, k] = np.nan if n is None else n
            out["converged"][lane, k] = conv
            out["kind"][lane, k] = kind
    return out
