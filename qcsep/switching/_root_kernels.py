"""Root isolation of a step's Taylor polynomial (compiled, private; used by :mod:`qcsep.switching._propagation_kernels`).

At a possible switch the propagator needs every exit of ``q(s) = sign (Xt - 1)`` from ``{q > 0}`` on the
step ``s in [-1, 1]``: the real critical points of q bound its monotone pieces, the sign scan at them
brackets each exit, and safeguarded Newton refines it to rounding. Also the one jit configuration of
the engine, :data:`_jit`, which every compiled module imports from here.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from qcsep.switching.contracts import CANCEL, OK

#: The one jit configuration of the engine (cache: compiled once per checkout, then loaded from __pycache__).
_jit = numba.njit(cache=True, nogil=True)


@_jit
def horner(c, n, x):
    """Value and derivative of sum c[k] x^k over the first n coefficients."""
    f = 0.0
    df = 0.0
    for i in range(n - 1, -1, -1):
        df = df * x + f
        f = f * x + c[i]
    return f, df


@_jit
def trim(q, n):
    """Length of q[:n] without the trailing coefficients that cannot matter on [-1, 1] (at least 1)."""
    big = 0.0
    for i in range(n):
        big = max(big, abs(q[i]))
    threshold = 1e-17 * max(big, 1e-300)
    for i in range(n - 1, -1, -1):
        if abs(q[i]) > threshold:
            return i + 1
    return 1


@_jit
def _taylor_shift(p, n, c, r, out):
    """Coefficients of p(c + r t) in t, p = p[:n] (the classic O(n^2) shift, then the scaling).

    Pass i of the shift is ``out[j] += c * out[j + 1]`` for j = n-2 down to i. Two passes go down the
    coefficients together, each pass's running value kept in a local variable: the same operations
    on the same operands (the second pass at j needs the first's value at j and its own at j + 1),
    but two dependency chains in registers instead of one through memory, ~4x faster.
    """
    for i in range(n):
        out[i] = p[i]
    i = 0
    while i < n - 1:
        if i + 1 < n - 1:  # passes i and i + 1
            first = out[n - 1]
            second = first
            for j in range(n - 2, i, -1):
                first = out[j] + c * first
                second = first + c * second
                out[j] = second
            out[i] = out[i] + c * first  # pass i's last coefficient (pass i + 1 stops at i + 1)
            i += 2
        else:  # the last pass alone
            first = out[n - 1]
            for j in range(n - 2, i - 1, -1):
                first = out[j] + c * first
                out[j] = first
            i += 1
    scale = 1.0
    for j in range(n):
        out[j] *= scale
        scale *= r


#: Critical points one subdivision keeps, at most; its stack of pieces.
_MAX_POINTS, _STACK = 256, 64


@_jit
def root_scratch(n):
    """The buffers root isolation works in, for polynomials of up to ``n`` coefficients.

    A caller that isolates roots often (every step with a possible switch) allocates them once
    (:func:`qcsep.switching._propagation_kernels.step_work`) and passes them to
    :func:`critical_points_into` and :func:`exit_brackets_into`: a signed copy of the polynomial,
    its derivative, a re-expanded piece and its negation, the points, the subdivision's stack, the
    sign scan's points and values.
    """
    return (
        np.empty(n),
        np.empty(max(n - 1, 1)),
        np.empty(max(n - 1, 1)),
        np.empty(max(n - 1, 1)),
        np.empty(_MAX_POINTS),
        np.empty(_STACK),
        np.empty(_STACK),
        np.empty(_STACK, dtype=np.int64),
        np.empty(_MAX_POINTS + 2),
        np.empty(_MAX_POINTS + 2),
    )


@_jit
def critical_points(q, n):
    """(points, count): sorted points in (-1, 1) including every real critical point of q[:n].

    Between two consecutive real critical points q is monotone, so its values there and at the
    ends decide every sign change. The roots of q' are isolated by subdividing [-1, 1]: on a
    piece where q' (re-expanded about the piece's centre) has a dominant constant term it has
    no root; where q'' does, q' is monotone and its one root (if the ends differ in sign) is
    found by safeguarded Newton; other pieces are halved, down to 2^-30, where the centre is
    taken (an extra point only refines the sign scan). (:func:`critical_points_into` in fresh buffers.)
    """
    scratch = root_scratch(n)
    count = critical_points_into(q, n, scratch)
    return scratch[4], count


@_jit
def critical_points_into(q, n, scratch):
    """:func:`critical_points` into ``scratch[4]`` (the buffers of :func:`root_scratch`); returns the count."""
    dq_buf, e_buf, neg_buf, pts, stack_c, stack_r, stack_d = scratch[1], scratch[2], scratch[3], scratch[4], scratch[5], scratch[6], scratch[7]
    for i in range(1, n):
        dq_buf[i - 1] = q[i] * i
    dq = dq_buf[: max(n - 1, 1)]
    m = trim(dq, n - 1) if n > 1 else 1
    count = 0
    if m < 2:
        return 0
    e = e_buf[:m]
    neg = neg_buf[:m]
    stack_c[0], stack_r[0], stack_d[0] = 0.0, 1.0, 0
    top = 1
    while top > 0 and count < pts.size:
        top -= 1
        c, r, depth = stack_c[top], stack_r[top], stack_d[top]
        if depth:
            _taylor_shift(dq, m, c, r, e)
        else:  # the whole step: shifting by 0 and scaling by 1 change no coefficient
            e[:] = dq[:m]
        if abs(e[0]) > _spread(e):
            continue  # q' keeps its sign on this piece
        slope = 0.0
        for j in range(2, m):
            slope += abs(e[j]) * j
        if abs(e[1]) > slope:  # q' is monotone here: at most one root
            fa = horner(e, m, -1.0)[0]
            fb = horner(e, m, 1.0)[0]
            if fa > 0.0 >= fb:
                t = _newton_root(e, m, -1.0, 1.0)
            elif fa <= 0.0 < fb:
                for j in range(m):
                    neg[j] = -e[j]
                t = _newton_root(neg, m, -1.0, 1.0)
            else:
                continue
            x = c + r * t
        elif depth >= 30 or top + 2 > stack_c.size:
            x = c
        else:
            half = 0.5 * r
            stack_c[top], stack_r[top], stack_d[top] = c + half, half, depth + 1  # right piece, popped second
            stack_c[top + 1], stack_r[top + 1], stack_d[top + 1] = c - half, half, depth + 1
            top += 2
            continue
        if -1.0 < x < 1.0:
            pts[count] = x
            count += 1
    for i in range(1, count):  # sorted in place (insertion: a handful of points)
        x = pts[i]
        j = i - 1
        while j >= 0 and pts[j] > x:
            pts[j + 1] = pts[j]
            j -= 1
        pts[j + 1] = x
    return count


@_jit
def exit_brackets(q, at_switch):
    """(status, brackets (m, 2), m): every exit from {q > 0} on [-1, 1], in order, q(a) > 0 >= q(b).

    ``at_switch``: the segment starts at a switch, where q(-1) = 0 and q must first rise; if it
    does not (the previous excursion was below rounding), the status is CANCEL.
    (:func:`exit_brackets_into` in fresh buffers.)
    """
    out = np.empty((_MAX_POINTS + 1, 2))
    status, nb = exit_brackets_into(q, at_switch, out, root_scratch(q.size))
    return status, out[:nb].copy(), nb


@_jit
def exit_brackets_into(q, at_switch, out, scratch):
    """:func:`exit_brackets` into ``out`` (rows of (a, b)) with the buffers of :func:`root_scratch`; (status, count)."""
    n = q.size
    if q[0] - _spread(q) > 0.0:
        return OK, 0
    weighted = 0.0
    for i in range(2, n):
        weighted += abs(q[i]) * i
    xs_buf = scratch[8]
    if abs(q[1]) > weighted:  # q' keeps its sign: q is monotone
        m = 2
        xs_buf[0], xs_buf[1] = -1.0, 1.0
    else:
        count = critical_points_into(q, n, scratch)
        pts = scratch[4]
        xs_buf[0], xs_buf[count + 1] = -1.0, 1.0
        for i in range(count):
            xs_buf[i + 1] = pts[i]
        m = count + 2
    xs = xs_buf[:m]
    vals = scratch[9][:m]
    if at_switch:  # q(-1) = 0 there: not evaluated
        vals[0] = math.inf
        for i in range(1, m):
            vals[i] = horner(q, n, xs[i])[0]
        if vals[1] <= 0.0:
            return CANCEL, 0
    else:
        for i in range(m):
            vals[i] = horner(q, n, xs[i])[0]
        if vals[0] <= 0.0:
            out[0, 0] = out[0, 1] = -1.0
            return OK, 1
    nb = 0
    for i in range(1, m):
        if vals[i] <= 0.0 < vals[i - 1]:
            if nb >= out.shape[0]:
                raise ValueError("more exits in one step than the bracket buffer holds")
            out[nb, 0], out[nb, 1] = xs[i - 1], xs[i]
            nb += 1
    return OK, nb


@_jit
def refine(q, a, b):
    """Root of q in [a, b] with q(a) > 0 >= q(b): Newton safeguarded by bisection."""
    if a == b:
        return a
    return _newton_root(q, trim(q, q.size), a, b)


@_jit
def _newton_root(q, n, a, b):
    """:func:`refine` on q[:n]."""
    fa = horner(q, n, a)[0]
    fb = horner(q, n, b)[0]
    x = a + (b - a) * fa / (fa - fb) if fa - fb > 0 else 0.5 * (a + b)
    for _ in range(200):
        f, df = horner(q, n, x)
        if f > 0.0:
            a = x
        else:
            b = x
        if f == 0.0:
            return x
        step = f / df if df != 0.0 else math.inf
        # Converged when Newton's step is below two units in the last place (tested before the
        # bracket test: a step that rounds to nothing lands on the bracket's end).
        if abs(step) <= 4.5e-16 * max(0.5, abs(x)):
            return min(max(x - step, a), b)
        x_new = x - step
        if not (a < x_new < b):
            x_new = 0.5 * (a + b)
        if b - a <= 4.5e-16 * max(0.5, abs(x)):
            return x_new
        x = x_new
    return x


@_jit
def _spread(a):
    """sum |a_k| for k >= 1: the bound of |q(s) - q(0)| on [-1, 1]."""
    total = 0.0
    for k in range(1, a.size):
        total += abs(a[k])
    return total
