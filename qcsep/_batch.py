"""The exact switching propagator advanced for many cells at once (the atlas's batched engine).

A *cell* is one car (alpha, eps, xi, y0) at a frequency ratio r shared by the whole batch, so
all cells share the forcing period T and one step h = T / n, with n the largest number of
steps any cell needs (see :class:`qcsep.nonlinear._System`: its Taylor bound on the balanced
matrices fixes n). Each cell keeps its own balanced coordinates, matrices and Taylor stacks;
the batch stacks them into arrays with a leading cell axis, so one numpy call serves every
cell where the scalar propagator makes one call per car.

What each period map does, per window of up to 64 steps, for all cells at once:

1. the Taylor coefficients of Xt - 1 on every step of the window, from each cell's state
   (batched products with the precomputed propagators to each step's midpoint and the
   Taylor rows, of the mode most cells are in; a cell in the other mode takes the scalar
   path of step 4 for this window);
2. the scalar propagator's proof that a step has no switch (the constant coefficient
   outweighs the sum of the others' moduli), for every cell and step;
3. every cell jumps over its proved switch-free steps with one product by E^k (and its
   monodromy matrix with it);
4. only a cell whose window holds a step that may switch hands the rest of that window to
   the scalar propagator (``_System.run``: the exact step routine ``_step`` with its critical
   points, brackets and safeguarded Newton, then its own screening), on a per-cell view of the
   batch's arrays, so switches are located exactly as in the scalar propagator and the cells
   stay in lockstep: one batched product per window, however many switches.

With the same n, a cell's period map and monodromy matrix equal the scalar propagator's to
rounding (tests/test_batch.py). The steady-state search (Newton shooting, continuation along
r) on top of this is not here yet: it follows the steady-state rules of qcsep.nonlinear.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

# The scalar propagator's private pieces, from one place.
from qcsep._propagator import (
    _CHUNK,
    _CONTACT,
    _DEGREE,
    _FACTORIALS,
    _FLIGHT,
    _MIN_STEPS,
    _SIGN,
    _TAU,
    MAX_STEPS_PER_PERIOD,
    _Recorder,
    _System,
)

from qcsep.suspension import Suspension

__all__ = ["BatchSystem"]

_D1 = _DEGREE + 1
_SIGNS = np.array(_SIGN)


def _mode_matrices(alpha, eps, xi, y0, r) -> np.ndarray:
    """(cells, 2, 7, 7): contact (eqs. 1+2) and flight (eqs. 1+3) in the state (Xs, Xu, Xs', Xu', cos, sin, 1)."""
    cells = alpha.size
    a2 = alpha**2
    m = np.zeros((cells, 2, 7, 7))
    m[:, :, 0, 2] = m[:, :, 1, 3] = 1.0
    for mode in (_CONTACT, _FLIGHT):
        m[:, mode, 2, 0], m[:, mode, 2, 1] = -1.0, 1.0  # eq. (1)
        m[:, mode, 2, 2], m[:, mode, 2, 3] = -2 * xi, 2 * xi
        m[:, mode, 3, 0], m[:, mode, 3, 1] = eps, -eps
        m[:, mode, 3, 2], m[:, mode, 3, 3] = 2 * eps * xi, -2 * eps * xi
        m[:, mode, 4, 5], m[:, mode, 5, 4] = -r, r
    m[:, _CONTACT, 3, 1] -= a2  # eq. (2): + alpha^2 (Xu - Y)
    m[:, _CONTACT, 3, 4] = a2 * y0
    m[:, _FLIGHT, 3, 6] = -a2  # eq. (3): + alpha^2
    return m


class BatchSystem:
    """Period maps of many cars at one frequency ratio, in lockstep.

    Parameters
    ----------
    alpha, eps, xi, y0 : array_like
        The cells' parameters, broadcast to one 1-d array each (valid :class:`Suspension` values).
    r : float
        Frequency ratio shared by every cell, > 0.
    min_steps : int
        Least steps per forcing period (the batch uses the largest any cell needs).

    Attributes
    ----------
    n, h : int, float
        Steps per period and the step T / n, common to all cells.
    scale : numpy.ndarray
        (cells, 7) balancing of each cell's coordinates: v = w / scale.

    Examples
    --------
    >>> batch = BatchSystem([2.0, 6.0], 4.0, 0.4, 1.0, r=6.0)
    >>> z0 = np.zeros((2, 4))  # both cars at rest at tau = 0
    >>> v, mode, phi = batch.period_map(batch.to_balanced(z0), batch.mode_of(batch.to_balanced(z0)), monodromy=True)
    >>> batch.to_physical(v).shape, phi.shape
    ((2, 4), (2, 7, 7))
    """

    def __init__(self, alpha, eps, xi, y0, r: float, min_steps: int = _MIN_STEPS):
        alpha, eps, xi, y0 = (a.astype(float).ravel() for a in np.broadcast_arrays(alpha, eps, xi, y0))
        self.parameters = np.stack([alpha, eps, xi, y0], axis=1)  # (cells, 4)
        self.r = r = float(r)
        cells = self.cells = alpha.size
        mats = _mode_matrices(alpha, eps, xi, y0, r)
        # The scalar propagator's balancing, cell by cell: one diagonal scaling for both modes.
        scale = np.empty((cells, 7))
        for c in range(cells):
            _, (scale[c], _) = scipy.linalg.matrix_balance(np.abs(mats[c, 0]) + np.abs(mats[c, 1]), permute=False, separate=True)
        self.scale = scale
        mats = mats * scale[:, None, None, :] / scale[:, None, :, None]
        norm = np.abs(mats).sum(axis=2).max(axis=(1, 2))  # max column sum over both modes
        period = 2 * math.pi / r
        steps = period * norm.max() / (2 * _TAU)
        if not steps <= MAX_STEPS_PER_PERIOD:
            raise ValueError(f"r = {r:g} needs {steps:.3g} steps per forcing period, over MAX_STEPS_PER_PERIOD = {MAX_STEPS_PER_PERIOD}")
        n = max(min_steps, math.ceil(steps))
        self.period, self.n, self.h = period, n, period / n
        self.hh = hh = 0.5 * self.h
        self.chunk = chunk = min(_CHUNK, n)
        self.row = np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0]) * scale  # Xt - 1 ...
        self.row[:, 4] = -y0 * scale[:, 4]  # ... = Xu - y0 cos(r t) - 1
        self.v_period_start = np.array([0, 0, 0, 0, 1.0, 0.0, 1.0]) / scale
        # Taylor stacks of expm(M u h/2), u in [-1, 1], as in _System (same order of products).
        mh = mats * hh
        s = np.empty((cells, 2, _D1, 7, 7))
        s[:, :, 0] = np.eye(7)
        for k in range(1, _D1):
            s[:, :, k] = s[:, :, k - 1] @ mh
        s /= _FACTORIALS[:, None, None]
        self.taylor = s.reshape(cells, 2, _D1, 49)
        self.e_half = e_half = s.sum(axis=2)
        self.rows = np.einsum("cj,cmkjl->cmkl", self.row, s)  # (cells, 2, 25, 7)
        e_step = e_half @ e_half
        self.powers, self.mid = [], []
        for m in (0, 1):  # one contiguous array per mode: products over all cells read views
            p = np.empty((cells, chunk + 1, 7, 7))
            p[:, 0] = np.eye(7)
            filled = 1
            while filled < chunk + 1:  # E^j by doubling, as in _System
                take = min(filled, chunk + 1 - filled)
                p[:, filled : filled + take] = (p[:, filled - 1] @ e_step[:, m])[:, None] @ p[:, :take]
                filled += take
            self.powers.append(p)
            # Propagators from a window's start to the midpoint of its step j, e_half E^j: with
            # them a window's Taylor coefficients are rows @ (mid[j] @ v), equal to the scalar's
            # g[j] @ v (g[j] = rows @ e_half @ E^j) to rounding, in a quarter of its memory.
            self.mid.append((e_half[:, m, None] @ p[:, :chunk]).reshape(cells, chunk * 7, 7))
        self.rows_t = [np.ascontiguousarray(self.rows[:, m].transpose(0, 2, 1)) for m in (0, 1)]  # (cells, 7, 25)
        self.kpow = np.arange(_D1, dtype=float)
        self._views: dict[int, _CellSystem] = {}

    # -- coordinates
    def to_balanced(self, z) -> np.ndarray:
        """(cells, 4) physical states (Xs, Xu, Xs', Xu') at phase 0 -> (cells, 7) balanced."""
        v = self.v_period_start.copy()
        v[:, :4] = np.asarray(z, dtype=float) / self.scale[:, :4]
        return v

    def to_physical(self, v: np.ndarray) -> np.ndarray:
        return v[:, :4] * self.scale[:, :4]

    def mode_of(self, v: np.ndarray) -> np.ndarray:
        return np.where(np.einsum("cj,cj->c", self.row, v) < 0.0, _CONTACT, _FLIGHT)

    def monodromy_physical(self, phi: np.ndarray) -> np.ndarray:
        """(cells, 4, 4) monodromy in physical coordinates from the balanced (cells, 7, 7)."""
        sc = self.scale[:, :4]
        return phi[:, :4, :4] * sc[:, :, None] / sc[:, None, :]

    def cell(self, c: int) -> "_CellSystem":
        """A scalar propagator over cell ``c``'s slice of the batch (shares its arrays)."""
        view = self._views.get(c)
        if view is None:
            view = self._views[c] = _CellSystem(self, c)
        return view

    # -- the integrator
    def run(self, v, mode, n_steps: int, phi=None, recorders=None, t0: float = 0.0):
        """Propagate every cell ``n_steps`` full steps from grid time ``t0``.

        Returns (v, mode, phi, flight_time): states (cells, 7), modes (cells,), monodromy
        factors (cells, 7, 7) or None, and each cell's time in flight during the run.
        ``recorders`` (one :class:`_Recorder` per cell, or None) receive what the scalar
        propagator records (polynomials, events, time per mode).
        """
        v = np.array(v, dtype=float)
        mode = np.array(mode, dtype=np.intp)
        phi = None if phi is None else np.array(phi, dtype=float)
        cells, h = self.cells, self.h
        flight = np.zeros(cells)
        every = np.arange(cells)
        for j0 in range(0, n_steps, self.chunk):
            length = min(self.chunk, n_steps - j0)
            # One product for the mode most cells are in (a view of its maps: no gather); the
            # others take the scalar path for this window. In flight a window nearly always
            # holds a touch-down, which needs the exact step anyway.
            major = _CONTACT if 2 * np.count_nonzero(mode == _CONTACT) >= cells else _FLIGHT
            w = (self.mid[major][:, : length * 7] @ v[:, :, None]).reshape(cells, length, 7)
            c = w @ self.rows_t[major]  # (cells, length, 25)
            margin = _SIGN[major] * c[:, :, 0] - np.abs(c[:, :, 1:]).sum(axis=2)
            bad = margin <= 0.0
            k = np.where(bad.any(axis=1), bad.argmax(axis=1), length)  # proved switch-free steps
            k[mode != major] = 0
            jump = self.powers[major][every, k]
            v = np.einsum("cij,cj->ci", jump, v)
            if phi is not None:
                phi = jump @ phi
            if major == _FLIGHT:
                flight += k * h
            if recorders is not None:
                for cc in np.flatnonzero(k):
                    _record_free(recorders[cc], c[cc, : k[cc]], major, int(k[cc]) * h, self.hh)
            # A cell whose window holds a step that may switch finishes the window with the scalar
            # propagator (its exact step, then its own screening): one batched product per
            # window for all cells, however many switches, and the cells stay in lockstep.
            for cc in np.flatnonzero(k < length):
                rec = _Recorder() if recorders is None else recorders[cc]
                before = rec.time[_FLIGHT]
                out = self.cell(cc).run(v[cc], int(mode[cc]), length - int(k[cc]), t0 + (j0 + k[cc]) * h, rec,
                                        None if phi is None else phi[cc])
                v[cc], mode[cc] = out[0], out[1]
                if phi is not None:
                    phi[cc] = out[2]
                flight[cc] += rec.time[_FLIGHT] - before
        return v, mode, phi, flight

    def period_map(self, v, mode, *, monodromy: bool = False, recorders=None, flight_time: bool = False):
        """One forcing period from phase 0 for every cell; the forcing states are reset exactly.

        Returns (v, mode, phi) with phi the (cells, 7, 7) monodromy (balanced) or None, and the
        flight time per cell as a fourth item when ``flight_time``.
        """
        phi = np.broadcast_to(np.eye(7), (self.cells, 7, 7)) if monodromy else None
        v, mode, phi, flight = self.run(v, mode, self.n, phi, recorders)
        v[:, 4:] = self.v_period_start[:, 4:]
        return (v, mode, phi, flight) if flight_time else (v, mode, phi)


def _record_free(rec: _Recorder, coeffs: np.ndarray, mode: int, duration: float, hh: float) -> None:
    """What ``_System.run`` records for a run of switch-free steps (of half width ``hh``)."""
    if rec.polys:
        rec.add_free(coeffs, mode, hh)
    rec.time[mode] += duration


class _CellSystem(_System):
    """The scalar propagator of one cell, reading the batch's arrays (no precomputation of its own).

    It is a complete ``_System`` (``period_map``, ``_step``, ...), equal to
    ``_System(car, r, min_steps=batch.n)``; the batch calls only its exact ``_step``.
    """

    def __init__(self, batch: BatchSystem, c: int):  # noqa: D107 - no super().__init__: the arrays exist
        self.susp, self.r = Suspension(*batch.parameters[c].tolist()), batch.r
        self.scale = batch.scale[c]
        self.period, self.n, self.h, self.hh, self.chunk = batch.period, batch.n, batch.h, batch.hh, batch.chunk
        self.row = batch.row[c]
        self.v_period_start = batch.v_period_start[c]
        # The scalar's stacks (full step, its powers, Taylor stack, rows, half step) of this cell.
        e_half = np.ascontiguousarray(batch.e_half[c])
        powers = np.ascontiguousarray(np.stack([batch.powers[m][c] for m in (0, 1)]))
        taylor = np.ascontiguousarray(batch.taylor[c].reshape(2, _D1, 7, 7))
        self._set_stacks(e_half @ e_half, powers, taylor, np.ascontiguousarray(batch.rows[c]), e_half)
        self.kpow = batch.kpow
