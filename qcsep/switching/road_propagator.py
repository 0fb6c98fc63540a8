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

Why no switch is missed: within a step the gap ``Xt - 1 = Xu - Y - 1`` is a Taylor polynomial
(degree 24, about the step's midpoint) whose coefficients are a fixed linear map of the step's
start state; the step is short enough (``||M h / 2||_1 <= 1.5`` after balancing, sub-steps if
needed) that the truncation is below 1e-20. A step is *proved* switch-free when the constant
coefficient outweighs the sum of the others' moduli; every other step goes to the switch
finder of :mod:`qcsep.switching.responses` (critical points from companion-matrix eigenvalues, then
safeguarded Newton), so a flight is found however short it is, as long as the tire rises
above ``Xt = 1`` by more than rounding.
"""

from __future__ import annotations

import math

import numpy as np

# The switch finder is shared with the sinusoidal propagator. Its home moves to
# qcsep.switching._propagator when qcsep/switching/responses.py is split; this is the only import to change.
from qcsep.switching._propagator import _CANCEL, _exit_brackets, _refine
from qcsep.suspension import Suspension
from qcsep.switching import model

CONTACT, FLIGHT = model.CONTACT, model.FLIGHT
_SIGN = (-1.0, 1.0)  # q = sign * (Xt - 1) is > 0 inside the current mode
_DEGREE = model.DEGREE
_TAU = model.TAU  # ||M_balanced h / 2||_1 <= _TAU: Taylor truncation <= 1.5^25 / 25! ~ 1e-21
_FACTORIALS = model.FACTORIALS
_KPOW = np.arange(_DEGREE + 1, dtype=float)
_BLOCK = 32  # steps per block of the exact free run
_TOEPLITZ_BLOCKS = 32  # windows of up to this many blocks take one Toeplitz product
_WINDOWS = (32, 64, 128, 256, 512, 1024, 2048, 4096)  # steps screened at once: doubles while switch-free
_MAX_SWITCHES_PER_STEP = 64


def substeps_needed(susp: Suspension, h: float) -> int:
    """Sub-steps per road interval of length ``h`` (tau) that keep ``||M h_sub / 2||_1 <= 1.5``."""
    mats, _ = _balanced_matrices(susp)
    norm = max(np.abs(m).sum(axis=0).max() for m in mats)
    return max(1, math.ceil(norm * h / (2.0 * _TAU)))


def _matrices(susp: Suspension) -> list[np.ndarray]:
    """THE model's mode matrices (qcsep.switching.model) for the ramp forcing: state (Xs, Xu, Xs', Xu', Y, S, 1)."""
    return list(model.mode_matrices(susp.alpha, susp.eps, susp.xi, susp.y0, forcing="ramp"))


def _balanced_matrices(susp: Suspension):
    mats = _matrices(susp)
    scale = model.balancing(np.array(mats))
    return [m * scale[None, :] / scale[:, None] for m in mats], scale


class RoadSystem:
    """Everything precomputed for one car and one step length ``h`` (tau)."""

    def __init__(self, susp: Suspension, h: float):
        mats, scale = _balanced_matrices(susp)
        self.h, self.hh = h, 0.5 * h
        row = model.gap_row(susp.y0, forcing="ramp")  # Xt - 1 = Xu - Y - 1
        d, d_inv = scale, 1.0 / scale
        self.taylor, self.rows, self.e_half, self.gap_map, self.powers, self.inner, self.across = [], [], [], [], [], [], []
        self.a_t, self.b_t = [], []  # A^T, B^T of one step: z -> A z + B (Y, S, 1)
        c = _BLOCK
        for m in mats:
            mh = m * self.hh
            s = np.empty((_DEGREE + 1, 7, 7))
            s[0] = np.eye(7)
            for k in range(1, _DEGREE + 1):
                s[k] = s[k - 1] @ mh
            s /= _FACTORIALS[:, None, None]
            s = s * d[None, :, None] * d_inv[None, None, :]  # back to physical coordinates
            e_half = s.sum(axis=0)  # the Taylor sum is expm(M h / 2) to rounding (||M h/2|| <= 1.5)
            rows = row @ s  # (degree + 1, 7): Taylor coefficients of Xt - 1 about a midpoint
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
            self.taylor.append(s.reshape(_DEGREE + 1, 49))
            self.rows.append(rows)
            self.e_half.append(e_half)
            self.gap_map.append(rows @ e_half)  # (degree + 1, 7): coefficients from a step's start
            self.powers.append(p)
            self.inner.append(toeplitz[:c].reshape(4 * c, 3 * c).T.copy())  # (3c, 4c): u_block @ inner
            self.across.append(toeplitz[c].T.copy())  # (3c, 4): the block's end
            self.a_t.append(a.T.copy())
            self.b_t.append(b.T.copy())

    def expm_taylor(self, mode: int, x: float) -> np.ndarray:
        """expm(M x) for |x| <= h / 2, from the Taylor stack."""
        return ((x / self.hh) ** _KPOW @ self.taylor[mode]).reshape(7, 7)

    def run(self, z0: np.ndarray, road: np.ndarray, slope: np.ndarray, progress=None):
        """Propagate from ``z0`` over ``slope.size`` steps; ``road`` holds Y at the step starts
        and the end (``slope.size + 1`` values).

        Returns (Z, modes, events): the state (Xs, Xu, Xs', Xu') and the contact state at
        every step start and at the end, and a list of (tau, old_mode) switches, tau measured
        from the first sample.
        """
        n = slope.size
        out = np.empty((n + 1, 4))
        modes = np.empty(n + 1, dtype=np.int8)
        events: list[tuple[float, int]] = []
        # Inputs per step (Y, S, 1), padded by zeros to whole blocks past the end (states
        # there are never used: a state depends only on the inputs before it).
        inputs = np.zeros((n + _WINDOWS[-1] + _BLOCK, 3))
        inputs[:n] = np.column_stack([road[:n], slope, np.ones(n)])
        z = np.asarray(z0, dtype=float)
        mode = CONTACT if z[1] - road[0] - 1.0 < 0.0 else FLIGHT
        rung = 0
        k = 0
        while k < n:
            w = min(_WINDOWS[rung], n - k)
            zs = self._free_run(mode, z, inputs[k : k + w + _BLOCK], w)  # states at steps k .. k + w
            g = self.gap_map[mode]
            coef = zs[:w] @ g[:, :4].T + inputs[k : k + w] @ g[:, 4:].T  # (w, degree + 1)
            margin = _SIGN[mode] * coef[:, 0] - np.abs(coef[:, 1:]).sum(axis=1)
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
        """One step that may hold switches, each located as a root of the gap polynomial."""
        t_end = t_start + self.h
        hw = self.hh
        e_hw = self.e_half[mode]
        v_mid = e_hw @ v
        center = t_start + hw
        a = self.rows[mode] @ v_mid
        brackets = _exit_brackets(_SIGN[mode] * a, False)
        if brackets == _CANCEL:  # only a segment that starts at a switch can be cancelled
            brackets = []
        for _ in range(_MAX_SWITCHES_PER_STEP):
            for lo, hi in brackets:
                u = _refine(_SIGN[mode] * a, lo, hi)
                t_sw = center + u * hw
                v_sw = self.expm_taylor(mode, u * hw) @ v_mid
                new = 1 - mode
                hw2 = 0.5 * (t_end - t_sw)
                if hw2 <= 1e-15 * self.h:  # the switch is at the end of the step
                    events.append((t_sw, mode))
                    return v_sw, new
                e_hw2 = self.expm_taylor(new, hw2)
                v_mid2 = e_hw2 @ v_sw
                a2 = (self.rows[new] @ v_mid2) * (hw2 / self.hh) ** _KPOW
                br2 = _exit_brackets(_SIGN[new] * a2, True)
                if br2 == _CANCEL:
                    continue  # the new mode would end at once: an excursion below rounding
                events.append((t_sw, mode))
                mode, hw, e_hw, v_mid, center, a, brackets = new, hw2, e_hw2, v_mid2, t_sw + hw2, a2, br2
                break
            else:
                return e_hw @ v_mid, mode
        raise RuntimeError(f"more than {_MAX_SWITCHES_PER_STEP} switches in one road interval")
