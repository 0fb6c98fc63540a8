"""Compiled loops of the steady-state search (private): Newton shooting, the Lyapunov sum.

They drive the propagator's kernels (:mod:`qcsep.switching._propagation_kernels`) for :mod:`qcsep.switching._orbit_search` and
:mod:`qcsep.switching.attractors`; compiled with numba for the same reason (per-iterate work on 4x4 and
7x7 matrices, where numpy's call overhead is most of the cost).
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.switching._propagation_kernels import OK, POLYS, _jit, run_periods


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


@_jit
def newton(S, v, n, tol, bound, scale, row, max_iter, period, steps, phi, vs, v_start, rec, h, hh, chunk):
    """Newton shooting for a fixed point of the n-period map (the loop of :func:`qcsep.switching._orbit_search._newton`).

    Each iterate runs n periods with its monodromy into ``phi``, its states into ``vs`` and its
    measures into ``rec`` (cleared first). Returns (status: 0 converged, 1 failed, 3 too many
    switches; closure; periods used); ``v`` holds the converged iterate.
    """
    used, best, worse = 0, math.inf, 0
    for _ in range(max_iter):
        size = 0.0
        for i in range(4):
            size = max(size, abs(v[i] * scale[i])) if math.isfinite(v[i]) else math.inf
        if not size <= bound:
            return 1, math.inf, used
        rec[0][:] = 0.0
        rec[6][:] = 0
        rec[7][:] = -math.inf
        rec[11][0] = 0.0
        phi[:, :] = 0.0
        for i in range(7):
            phi[i, i] = 1.0
        gap = 0.0
        for i in range(7):
            gap += row[i] * v[i]
        w = v.copy()
        mode, status, _ = run_periods(
            S, w, 0 if gap < 0.0 else 1, n, 0.0, period, steps, phi, True, False, np.empty((0, 7, 7)), vs, v_start, rec, POLYS, h, hh, chunk
        )
        if status != OK:
            return status, math.inf, used
        used += n
        res = np.empty(4)
        closure = 0.0
        for i in range(4):
            res[i] = w[i] - v[i]
            closure = max(closure, abs(res[i] * scale[i])) if math.isfinite(res[i]) else math.inf
        if not math.isfinite(closure):
            return 1, math.inf, used
        if closure <= tol:
            return 0, closure, used
        worse = worse + 1 if closure >= best else 0
        best = min(best, closure)
        if worse >= 2:  # not converging: stop paying for it
            break
        a = phi[:4, :4].copy()  # solve (phi - I) dv = -res, partial pivoting as LAPACK's gesv
        for i in range(4):
            a[i, i] -= 1.0
        b = -res
        for col in range(4):
            p = col
            for i in range(col + 1, 4):
                if abs(a[i, col]) > abs(a[p, col]):
                    p = i
            if a[p, col] == 0.0:
                return 1, math.inf, used  # singular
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
                return 1, math.inf, used
        for i in range(4):
            v[i] += b[i]
    return 1, math.inf, used
