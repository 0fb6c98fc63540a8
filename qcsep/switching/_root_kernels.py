"""Root isolation of a step's Taylor polynomial (compiled, private; used by :mod:`qcsep.switching._propagation_kernels`).

At a possible switch the propagator needs every exit of ``q(s) = sign (Xt - 1)`` from ``{q > 0}`` on the
step ``s in [-1, 1]``: the real critical points of q bound its monotone pieces, the sign scan at them
brackets each exit, and safeguarded Newton refines it to rounding. Also the one jit configuration of
the engine, :data:`_jit` (and :data:`_jit_inline`, the same inlined), which every compiled module imports from here.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from qcsep.switching.contracts import CANCEL, OK

#: The one jit configuration of the engine (cache: compiled once per checkout, then loaded from __pycache__).
_jit = numba.njit(cache=True, nogil=True)
#: The same configuration (the same two options), for helpers called at every step or every possible switch
#: (the recorded measures, the exponential into a buffer, the exits and their brackets): inlined into their
#: callers at numba's IR level, because a call of its own counts a reference (atomically) to every array it is given.
_jit_inline = numba.njit(cache=True, nogil=True, inline="always")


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


#: The rows of :func:`root_scratch`: a signed copy of the polynomial, its derivative, a re-expanded
#: piece and its negation, the points, the subdivision's stack (centres, half widths, depths), the
#: sign scan's points and values.
_Q, _DQ, _PIECE, _NEG, _POINTS, _STACK_C, _STACK_R, _STACK_D, _XS, _VALS = range(10)


@_jit
def root_scratch(n):
    """The buffers root isolation works in, for polynomials of up to ``n`` coefficients: one (10, width)
    array, its rows named by ``_Q`` ... ``_VALS``.

    A caller that isolates roots often (every step with a possible switch) allocates it once
    (:func:`qcsep.switching._system_kernels.step_work`) and passes it to
    :func:`critical_points_into` and :func:`exit_brackets_into`. One array, not a tuple of ten: numba
    counts a reference to every array a call is given (an atomic operation each), and these are
    called at every possible switch.
    """
    return np.empty((10, max(n, _MAX_POINTS + 2)))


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
    return scratch[_POINTS, :_MAX_POINTS].copy(), count


@_jit
def critical_points_into(q, n, scratch):
    """:func:`critical_points` into the row ``_POINTS`` of ``scratch`` (:func:`root_scratch`); returns the count."""
    dq, e, neg = scratch[_DQ], scratch[_PIECE], scratch[_NEG]  # rows passed on to the polynomial helpers
    for i in range(1, n):
        dq[i - 1] = q[i] * i
    m = trim(dq, n - 1) if n > 1 else 1
    count = 0
    if m < 2:
        return 0
    scratch[_STACK_C, 0], scratch[_STACK_R, 0], scratch[_STACK_D, 0] = 0.0, 1.0, 0.0
    top = 1
    while top > 0 and count < _MAX_POINTS:
        top -= 1
        c, r, depth = scratch[_STACK_C, top], scratch[_STACK_R, top], scratch[_STACK_D, top]
        if depth:
            _taylor_shift(dq, m, c, r, e)
        else:  # the whole step: shifting by 0 and scaling by 1 change no coefficient
            for j in range(m):
                e[j] = dq[j]
        if abs(e[0]) > _spread_to(e, m):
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
        elif depth >= 30 or top + 2 > _STACK:
            x = c
        else:
            half = 0.5 * r
            # right piece, popped second (depths are small integers, exact as floats)
            scratch[_STACK_C, top], scratch[_STACK_R, top], scratch[_STACK_D, top] = c + half, half, depth + 1.0
            scratch[_STACK_C, top + 1], scratch[_STACK_R, top + 1], scratch[_STACK_D, top + 1] = c - half, half, depth + 1.0
            top += 2
            continue
        if -1.0 < x < 1.0:
            scratch[_POINTS, count] = x
            count += 1
    for i in range(1, count):  # sorted in place (insertion: a handful of points)
        x = scratch[_POINTS, i]
        j = i - 1
        while j >= 0 and scratch[_POINTS, j] > x:
            scratch[_POINTS, j + 1] = scratch[_POINTS, j]
            j -= 1
        scratch[_POINTS, j + 1] = x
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


@_jit_inline
def exit_brackets_into(q, at_switch, out, scratch):
    """:func:`exit_brackets` into ``out`` (rows of (a, b)) with the buffers of :func:`root_scratch`; (status, count)."""
    n = q.size
    if q[0] - _spread(q) > 0.0:
        return OK, 0
    weighted = 0.0
    for i in range(2, n):
        weighted += abs(q[i]) * i
    if abs(q[1]) > weighted:  # q' keeps its sign: q is monotone
        m = 2
        scratch[_XS, 0], scratch[_XS, 1] = -1.0, 1.0
    else:
        count = critical_points_into(q, n, scratch)
        scratch[_XS, 0], scratch[_XS, count + 1] = -1.0, 1.0
        for i in range(count):
            scratch[_XS, i + 1] = scratch[_POINTS, i]
        m = count + 2
    if at_switch:  # q(-1) = 0 there: not evaluated
        scratch[_VALS, 0] = math.inf
        for i in range(1, m):
            scratch[_VALS, i] = horner(q, n, scratch[_XS, i])[0]
        if scratch[_VALS, 1] <= 0.0:
            return CANCEL, 0
    else:
        for i in range(m):
            scratch[_VALS, i] = horner(q, n, scratch[_XS, i])[0]
        if scratch[_VALS, 0] <= 0.0:
            out[0, 0] = out[0, 1] = -1.0
            return OK, 1
    nb = 0
    for i in range(1, m):
        if scratch[_VALS, i] <= 0.0 < scratch[_VALS, i - 1]:
            if nb >= out.shape[0]:
                raise ValueError("more exits in one step than the bracket buffer holds")
            out[nb, 0], out[nb, 1] = scratch[_XS, i - 1], scratch[_XS, i]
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
    return _spread_to(a, a.size)


@_jit
def _spread_to(a, n):
    """:func:`_spread` of a[:n]."""
    total = 0.0
    for k in range(1, n):
        total += abs(a[k])
    return total
