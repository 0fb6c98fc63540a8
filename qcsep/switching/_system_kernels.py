"""Set-up of the switching engine's system tuple and the mode of a state (compiled, private).

:func:`build` turns a car's balanced mode matrices into the stacks the propagation kernels step with
(:mod:`qcsep.switching._propagation_kernels`, which re-exports everything here), :func:`system` adds the mode
table of :class:`qcsep.switching.model.Table`, and :func:`mode_of` reads a state's mode from that table; also the
small matrix products and the Taylor constants every kernel uses.
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.switching._root_kernels import _jit, root_scratch

_D1 = 25  # Taylor coefficients per polynomial (degree 24)
_SCREEN = 6  # coefficients computed exactly by the cheap switch-free proof of run_steps
_FACTORIALS = np.array([float(math.factorial(k)) for k in range(_D1)])


@_jit
def _matvec_into(a, x, out):
    """out = a @ x, each entry summed over j in order from +0.0.

    A state of the system (7 entries) is read once into local variables, which the compiler keeps in
    registers for every row (the same sums, written out); other sizes (the 4x4 monodromy) loop.
    """
    if x.size == 7:
        x0, x1, x2, x3, x4, x5, x6 = x[0], x[1], x[2], x[3], x[4], x[5], x[6]
        for i in range(a.shape[0]):
            acc = 0.0
            acc += a[i, 0] * x0
            acc += a[i, 1] * x1
            acc += a[i, 2] * x2
            acc += a[i, 3] * x3
            acc += a[i, 4] * x4
            acc += a[i, 5] * x5
            acc += a[i, 6] * x6
            out[i] = acc
        return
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
def _matmul_into(a, b, out):
    """out = a @ b for C-contiguous (7, 7) arrays (out not aliasing a or b): the products of :func:`build`.

    A row at a time in local sums (the compiler keeps them in registers, not array entries), each entry
    summed over k in order, and a zero ``a[i, k]`` skipped: its products are zeros, and adding a zero
    leaves a sum that starts at +0.0 unchanged (it is never -0.0), so the numbers are those of the plain
    triple loop. The mode matrices and their powers are zero outside the mechanical rows and the
    forcing block (:mod:`qcsep.switching.model`): about half the terms.
    """
    for i in range(7):
        c0 = c1 = c2 = c3 = c4 = c5 = c6 = 0.0
        for k in range(7):
            aik = a[i, k]
            if aik != 0.0:
                c0 += aik * b[k, 0]
                c1 += aik * b[k, 1]
                c2 += aik * b[k, 2]
                c3 += aik * b[k, 3]
                c4 += aik * b[k, 4]
                c5 += aik * b[k, 5]
                c6 += aik * b[k, 6]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3], out[i, 4], out[i, 5], out[i, 6] = c0, c1, c2, c3, c4, c5, c6


@_jit
def _mechanical_matmul_into(a, b, out):
    """out = a[:4, :4] @ b for the (4, 4) monodromy ``b`` of the mechanical coordinates (out not aliasing b).

    The forcing and constant coordinates of a mode matrix never depend on the mechanical ones
    (:mod:`qcsep.switching.model`), so every exponential is block upper triangular and the mechanical
    block of a product is the product of the blocks: the terms left out are exact zeros, and the
    sums are the same numbers as the full 7x7 product's.
    """
    for i in range(4):
        c0 = c1 = c2 = c3 = 0.0  # (local sums: the compiler keeps them in registers, not array entries)
        for k in range(4):
            aik = a[i, k]
            c0 += aik * b[k, 0]
            c1 += aik * b[k, 1]
            c2 += aik * b[k, 2]
            c3 += aik * b[k, 3]
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = c0, c1, c2, c3


@_jit
def build(mats, rows, hh, chunk):
    """The stacks ``(ES, P, T, R, E, XR)`` of a system from its balanced mode matrices (K, 7, 7).

    ``rows`` (F, 7): the balanced switching functions (row 0 the gap Xt - 1). ``T[m, k] = (M h/2)^k / k!``:
    with ``||M h/2||_1 <= 1.5`` the degree-24 Taylor sum is ``expm(M h/2)`` to rounding (remainder
    < 2e-21). ``ES = expm(M h)`` (a full step) and ``P[m, j] = ES^j``; ``XR[m, f, k] = rows[f] T[m, k]``,
    ``R = XR[:, 0]`` (the gap's). :func:`system` adds the mode table.
    """
    n_modes, n_fn = mats.shape[0], rows.shape[0]
    T = np.empty((n_modes, _D1, 7, 7))
    XR = np.empty((n_modes, n_fn, _D1, 7))
    E = np.zeros((n_modes, 7, 7))
    P = np.empty((n_modes, chunk + 1, 7, 7))
    ES = np.empty((n_modes, 7, 7))
    power = np.empty((7, 7))
    for m in range(n_modes):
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
            for f in range(n_fn):
                for col in range(7):
                    acc = 0.0
                    for i in range(7):
                        acc += rows[f, i] * T[m, k, i, col]
                    XR[m, f, k, col] = acc
        _matmul_into(E[m], E[m], ES[m])
        P[m, 0] = 0.0
        for i in range(7):
            P[m, 0, i, i] = 1.0
        for j in range(1, chunk + 1):
            _matmul_into(P[m, j - 1], ES[m], P[m, j])
    R = XR[:, 0].copy()
    return ES, P, T, R, E, XR


@_jit
def step_work(n_fn, width):
    """The buffers the step of :func:`qcsep.switching._propagation_kernels.run_steps` works in, for ``n_fn``
    switching functions and up to ``width`` ways out of a mode: two slots (the segment's and the next one's
    after a switch) of the functions' coefficients, the exits' brackets, their counts and next candidates,
    their roots; a (4, 4) product of the monodromy; the buffers of root isolation; two slots of a segment's
    midpoint state and one of the state at a switch (3, 7); two slots of a segment's half-step exponential
    and one of the exponential to a switch (3, 7, 7: zeros, written by ``expm_taylor_into`` only).
    """
    return (
        np.empty((2, n_fn, _D1)),
        np.empty((2, width, _D1 + 1, 2)),
        np.zeros((2, 2, width), dtype=np.int64),
        np.empty((2, width)),
        np.empty((4, 4)),
        root_scratch(_D1),
        np.empty((3, 7)),
        np.zeros((3, 7, 7)),
    )


@_jit
def system(mats, rows, exits, hh, chunk):
    """The kernels' system tuple ``S``: :func:`build`'s stacks and the mode table.

    ``S = (ES, P, T, R, E, XR, exit function, exit sign, exit target, exit count, exit jump, balanced
    mode matrices, balanced rows, time slot, load function, load sign, screening tails, work buffers)``; ``mats``
    (K, 7, 7) and ``rows`` (F, 7) balanced,
    ``exits`` the table's arrays (:func:`table_arrays`). The time slot of a mode is 0 while the tyre
    carries load and 1 otherwise (``rec.time``: time in contact, time without tyre force).

    The work buffers (:func:`step_work`) are the system's own, so that a run of the propagator allocates
    none (every array numba allocates is also reference-counted, atomically, and a run is one period):
    one run at a time may use a system, as every caller does (each builds its own).
    """
    ex_fn, ex_sign, ex_to, n_ex, ex_jump, slots, load, load_sign = exits
    ES, P, T, R, E, XR = build(mats, rows, hh, chunk)
    tails = np.zeros(ex_fn.shape)  # for run_steps' cheap proof: sum over k >= _SCREEN of |row_k|_1 per exit
    for m in range(n_ex.size):
        for e in range(n_ex[m]):
            f = ex_fn[m, e]
            for k in range(_SCREEN, _D1):
                for i in range(7):
                    tails[m, e] += abs(XR[m, f, k, i])
    work = step_work(rows.shape[0], ex_fn.shape[1])
    return ES, P, T, R, E, XR, ex_fn, ex_sign, ex_to, n_ex, ex_jump, mats, rows, slots, load, load_sign, tails, work


def table_arrays(table):
    """The arrays of a :class:`qcsep.switching.model.Table` that :func:`system` takes (its exits, time slots)."""
    slots = np.where(table.in_contact, 0, 1).astype(np.int64)
    # The tyre load the contact integral follows: Xt - 1 itself, or minus a damped tyre's force function.
    load = table.functions.index("tyre force") if "tyre force" in table.functions else 0
    return (table.exit_function, table.exit_sign, table.exit_target, table.exit_count, table.exit_jump, slots, load, -1.0 if load else 1.0)


@_jit
def mode_of(S, v):
    """The mode of the balanced state ``v``: the one whose every way out has its function on the inside.

    Each factor of a mode (tyre, bump stop, damper) is decided by the signs of its functions; a function
    exactly at 0 leaves the choice to the first mode it allows, from which the motion switches at once
    if it moves to the other side (an exit at the segment's start). The paper's car keeps its rule:
    contact while Xt - 1 < 0.
    """
    XN, ex_fn, ex_sign, n_ex = S[12], S[6], S[7], S[9]
    n_modes = n_ex.size
    values = np.empty(XN.shape[0])
    _matvec_into(XN, v, values)
    if n_modes == 2 and XN.shape[0] == 1:
        return 0 if values[0] < 0.0 else 1
    for strict in range(2):
        for m in range(n_modes):
            inside = True
            for e in range(n_ex[m]):
                q = ex_sign[m, e] * values[ex_fn[m, e]]
                if q < 0.0 or (strict == 0 and q == 0.0):
                    inside = False
                    break
            if inside:
                return m
    return 0  # (not reached: every state is inside some mode, at worst on its boundary)
