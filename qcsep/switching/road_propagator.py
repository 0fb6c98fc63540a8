"""Exact switching response of the quarter car to a sampled road, linear between samples.

The engine behind :func:`qcsep.simulate_road` (:mod:`qcsep.road.response`). It works in the
paper's nondimensional variables (time tau = omega_s t, displacements in static tire
deflections delta, see :class:`qcsep.Suspension`): eqs. (1)-(3) with the road Y(tau) piecewise
linear.

Why it is exact: on each road interval the road is Y_k + S_k (tau - tau_k), so the state
``(Xs, Xu, Xs', Xu', Y, S, 1)`` obeys ``w' = M w`` in either contact state, and one step is
``expm(M h)``, the same matrix on every interval (uniform sampling). Only the slope S changes
from one interval to the next. Hence a run of ``c`` steps in one contact state is a linear map
of the start state and of the road samples: block starts follow one 4x4 recursion, and the
states inside all blocks of a window come from one matrix product (a block lower-triangular
Toeplitz matrix of the impulse responses).

Why no switch is missed: within a step every switching function of the model's table (the gap
``Xt - 1 = Xu - Y - 1``, and with suspension parts the tyre force, the bump stop, the damper's
relative velocity) is a Taylor polynomial (degree 24, about the step's midpoint) whose coefficients
are a fixed linear map of the step's start state; the step is short enough (``||M h / 2||_1 <= 1.5``
after balancing, sub-steps if needed) that the truncation is below 1e-20. A step is *proved*
switch-free when, for every way out of the mode, the constant coefficient outweighs the sum of the
others' moduli; every other step goes to the compiled engine's step
(the step of :func:`qcsep.switching._propagation_kernels.run_steps`: critical points, sign scan, safeguarded Newton,
the earliest exit of any function), so a flight is found however short it is, as long as the tire
rises above ``Xt = 1`` by more than rounding.
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.suspension import Suspension
from qcsep.switching import model
from qcsep.switching._propagator import _kernels, _Recorder


_DEGREE = model.DEGREE
_TAU = model.TAU  # ||M_balanced h / 2||_1 <= _TAU: Taylor truncation <= 1.5^25 / 25! ~ 1e-21
_FACTORIALS = model.FACTORIALS
_BLOCK = 32  # steps per block of the exact free run
_TOEPLITZ_BLOCKS = 32  # windows of up to this many blocks take one Toeplitz product
_WINDOWS = (32, 64, 128, 256, 512, 1024, 2048, 4096)  # steps screened at once: doubles while switch-free


def substeps_needed(susp: Suspension, h: float) -> int:
    """Sub-steps per road interval of length ``h`` (tau) that keep ``||M h_sub / 2||_1 <= 1.5``."""
    mats, _, _ = _balanced_matrices(susp)
    norm = max(np.abs(m).sum(axis=0).max() for m in mats)
    return max(1, math.ceil(norm * h / (2.0 * _TAU)))


def _balanced_matrices(susp: Suspension):
    """THE model's table (qcsep.switching.model) for the ramp forcing, state (Xs, Xu, Xs', Xu', Y, S, 1): its
    balanced mode matrices, the balancing, and the table."""
    table = model.car_table(susp, forcing="ramp")
    scale = model.balancing(table.mats)
    return [m * scale[None, :] / scale[:, None] for m in table.mats], scale, table


class RoadSystem:
    """Everything precomputed for one car and one step length ``h`` (tau)."""

    def __init__(self, susp: Suspension, h: float):
        mats, scale, table = _balanced_matrices(susp)
        self.h, self.hh = h, 0.5 * h
        self.table, self.scale = table, scale
        # The switches themselves are the compiled engine's (the step of qcsep.switching._propagation_kernels.run_steps), on the
        # same balanced table: every way out of every mode, the saltation rules and the cancelled switches.
        self.stacks = _kernels.system(np.ascontiguousarray(mats), table.rows * scale, _kernels.table_arrays(table), self.hh, 1)
        d, d_inv = scale, 1.0 / scale
        self.e_half, self.exit_maps, self.powers, self.inner, self.across = [], [], [], [], []
        self.a_t, self.b_t = [], []  # A^T, B^T of one step: z -> A z + B (Y, S, 1)
        c = _BLOCK
        for mode, m in enumerate(mats):
            mh = m * self.hh
            s = np.empty((_DEGREE + 1, 7, 7))
            s[0] = np.eye(7)
            for k in range(1, _DEGREE + 1):
                s[k] = s[k - 1] @ mh
            s /= _FACTORIALS[:, None, None]
            s = s * d[None, :, None] * d_inv[None, None, :]  # back to physical coordinates
            e_half = s.sum(axis=0)  # the Taylor sum is expm(M h / 2) to rounding (||M h/2|| <= 1.5)
            e_step = e_half @ e_half
            a, b = e_step[:4, :4], e_step[:4, 4:]  # z -> A z + B (Y, S, 1)
            p = np.empty((c + 1, 4, 4))
            p[0] = np.eye(4)
            for j in range(1, c + 1):
                p[j] = a @ p[j - 1]
            # Within a block, Z[j] = A^j z0 + sum_{i<j} A^(j-1-i) B u_i: a block lower-triangular
            # Toeplitz matrix, rows (j, state), columns (i, input); row j = c is the block's end.
            kernel = p[:c] @ b  # (c, 4, 3)
            toeplitz: np.ndarray = np.zeros((c + 1, 4, c, 3))  # reshaped to (c + 1, 4, 3c) below
            for j in range(1, c + 1):
                toeplitz[j, :, :j, :] = kernel[j - 1 :: -1].transpose(1, 0, 2)
            toeplitz = toeplitz.reshape(c + 1, 4, 3 * c)
            self.e_half.append(e_half)
            # Per way out of the mode: the Taylor coefficients of its function (signed: > 0 inside the
            # mode) about a step's midpoint, as a map of the step's start state, (degree + 1, 7).
            self.exit_maps.append(
                [table.exit_sign[mode, e] * ((table.rows[table.exit_function[mode, e]] @ s) @ e_half) for e in range(table.exit_count[mode])]
            )
            self.powers.append(p)
            self.inner.append(toeplitz[:c].reshape(4 * c, 3 * c).T.copy())  # (3c, 4c): u_block @ inner
            self.across.append(toeplitz[c].T.copy())  # (3c, 4): the block's end
            self.a_t.append(a.T.copy())
            self.b_t.append(b.T.copy())

    def run(self, z0: np.ndarray, road: np.ndarray, slope: np.ndarray, progress=None):
        """Propagate from ``z0`` over ``slope.size`` steps; ``road`` holds Y at the step starts
        and the end (``slope.size + 1`` values).

        Returns (Z, modes, events): the state (Xs, Xu, Xs', Xu') and the mode at every step start
        and at the end, and a list of (tau, old mode, state (4,) at the switch) switches, tau measured
        from the first sample.
        """
        n = slope.size
        out = np.empty((n + 1, 4))
        modes = np.empty(n + 1, dtype=np.int8)
        events: list[tuple[float, int, np.ndarray]] = []
        # Inputs per step (Y, S, 1), padded by zeros to whole blocks past the end (states
        # there are never used: a state depends only on the inputs before it).
        inputs = np.zeros((n + _WINDOWS[-1] + _BLOCK, 3))
        inputs[:n] = np.column_stack([road[:n], slope, np.ones(n)])
        z = np.asarray(z0, dtype=float)
        mode = int(_kernels.mode_of(self.stacks, np.concatenate([z, inputs[0]]) / self.scale))
        rung = 0
        k = 0
        while k < n:
            w = min(_WINDOWS[rung], n - k)
            zs = self._free_run(mode, z, inputs[k : k + w + _BLOCK], w)  # states at steps k .. k + w
            margin = np.full(w, np.inf)
            for g in self.exit_maps[mode]:  # a step is switch-free when no function can reach 0 in it
                coef = zs[:w] @ g[:, :4].T + inputs[k : k + w] @ g[:, 4:].T  # (w, degree + 1)
                margin = np.minimum(margin, coef[:, 0] - np.abs(coef[:, 1:]).sum(axis=1))
            bad = np.flatnonzero(margin <= 0.0)
            done = int(bad[0]) if bad.size else w
            out[k : k + done] = zs[:done]
            modes[k : k + done] = mode
            k += done
            if done < w:  # step k may hold switches: handle it exactly
                out[k] = zs[done]
                modes[k] = mode
                v = np.concatenate([zs[done], inputs[k]])
                v, mode = self._step(v, mode, k * self.h, events)
                z = v[:4]
                k += 1
                rung = 0
            else:
                z = zs[done]
                rung = min(rung + 1, len(_WINDOWS) - 1)
            if progress is not None:
                progress.update(done + (done < w))
        out[n] = z
        modes[n] = mode
        return out, modes, events

    def _free_run(self, mode: int, z: np.ndarray, inputs: np.ndarray, w: int) -> np.ndarray:
        """States at steps 0..w of a run that stays in ``mode``, from ``z``, block by block.

        The block starts follow one 4x4 recursion. Inside the blocks, a short window takes one
        Toeplitz product; a long one steps all its blocks side by side (32 products of
        (blocks, 4) by 4x4), cheaper than the Toeplitz product's 32x more arithmetic.
        """
        c = _BLOCK
        nb = w // c + 1
        pc = self.powers[mode][c]
        starts = np.empty((nb, 4))
        if nb <= _TOEPLITZ_BLOCKS:
            u = inputs[: nb * c].reshape(nb, 3 * c)
            drive = u @ self.across[mode]  # (nb, 4): the inputs' share of each block's end
            for b in range(nb):
                starts[b] = z
                z = pc @ z + drive[b]
            zs = np.einsum("jrs,bs->bjr", self.powers[mode][:c], starts) + (u @ self.inner[mode]).reshape(nb, c, 4)
            return zs.reshape(nb * c, 4)[: w + 1]
        a_t, forced = self.a_t[mode], inputs[: nb * c].reshape(nb, c, 3) @ self.b_t[mode]  # (nb, c, 4)
        drive = np.zeros((nb, 4))
        for j in range(c):
            drive = drive @ a_t + forced[:, j]
        for b in range(nb):
            starts[b] = z
            z = pc @ z + drive[b]
        zs = np.empty((nb, c, 4))
        current = starts
        for j in range(c):
            zs[:, j] = current
            current = current @ a_t + forced[:, j]
        return zs.reshape(nb * c, 4)[: w + 1]

    def _step(self, v: np.ndarray, mode: int, t_start: float, events: list):
        """One step that may hold switches: the compiled engine's step (every exit located exactly)."""
        rec = _Recorder(states=True, capacity=2 * _kernels.MAX_SWITCHES_PER_STEP, limit=2 * _kernels.MAX_SWITCHES_PER_STEP, scale=self.scale[:4])
        w = v / self.scale
        new, status = _kernels.partial_step(self.stacks, w, mode, t_start, self.h, np.empty((4, 4)), False, rec.arrays, rec.flags, self.h, self.hh)
        if status != _kernels.OK:
            raise RuntimeError(f"{_kernels.status_message(status)} at tau = {t_start:g}")
        for i, (t_sw, old) in enumerate(rec.events):
            events.append((t_sw, old, rec.st_z[:, i].copy()))
        return w * self.scale, int(new)
