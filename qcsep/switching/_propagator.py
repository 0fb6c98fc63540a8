"""The exact switching propagator of the quarter car (eqs. 1-3): private machinery of :mod:`qcsep.switching.responses`.

The unsprung equation carries ``alpha^2 * min(Xt, 1)`` with ``Xt = Xu - Y``: in contact
(``Xt < 1``) the tire pushes with ``alpha^2 (1 - Xt)``; in flight it carries nothing and only
gravity (the constant ``alpha^2``) acts. The vector field is continuous at ``Xt = 1``: there is
no impact, and the saltation matrix of a switch is the identity, so the Jacobian of a run
(``phi``) is the plain product of the matrix exponentials of its pieces (with the suspension parts,
times a saltation matrix where the field jumps). ``phi`` is the (4, 4) block of the mechanical
coordinates: the forcing coordinates never depend on them, so that block evolves alone.

How it is computed (no step-size controller anywhere):

* Between switches the motion is linear with harmonic (contact) or constant (flight) forcing.
  The state ``(Xs, Xu, Xs', Xu', cos r tau, sin r tau, 1)`` carries the forcing, so each phase
  is ``w' = M w`` and propagates *exactly* with the matrix exponential ``expm(M h)``,
  computed once per frequency ratio for a fixed step ``h = T / N``.
* Within a step, ``Xt - 1`` is a Taylor polynomial (degree 24, about the step's midpoint)
  whose coefficients are a fixed linear map of the state; the step is chosen so that the
  truncation error is below 1e-18. A step is *proved* switch-free when the polynomial's
  constant term outweighs the sum of the others (up to 64 steps are jumped over with one
  power of the step's exponential); otherwise the polynomial's real critical points are
  isolated (subdivision with re-expanded derivatives, each root by safeguarded Newton) and
  the sign scan at them finds every exit, so a flight is found however short it is, as long
  as the tire rises above ``Xt = 1`` by more than rounding (~1e-16). Each switch is then
  located by safeguarded Newton on that polynomial to ~1e-15 in time.

The per-step work is compiled (:mod:`qcsep.switching._propagation_kernels`, numba); this module holds the set-up,
the recorders and the Python interface.

States inside a :class:`_System` are *balanced* (one exact power-of-2 scaling per
coordinate); :meth:`_System.to_balanced` and :meth:`_System.to_physical` convert.
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.suspension import Suspension
from qcsep.switching import model


class _LazyKernels:
    """qcsep.switching._propagation_kernels, imported on first use: ``import qcsep`` does not load numba (~50 MB, ~0.5 s)
    for work that never runs the switching propagator (the linear model, separation maps)."""

    def __getattr__(self, name):
        from qcsep.switching import _propagation_kernels as _kernels

        value = getattr(_kernels, name)
        setattr(self, name, value)  # later lookups are plain attribute hits
        return value


_kernels = _LazyKernels()

#: Largest number of internal steps per forcing period (reached only for r below ~1e-4,
#: where one forcing period spans millions of wheel-hop oscillations).
MAX_STEPS_PER_PERIOD = 1_000_000

_DEGREE = model.DEGREE  # Taylor degree of Xt within a step
_TAU = model.TAU  # ||M_balanced||_1 * h / 2 <= _TAU: truncation <= 1.5^25 / 25! ~ 1e-21
_MIN_STEPS = 16  # steps per forcing period, at least
_CHUNK = 64  # steps screened by one vectorised product
_FLIGHT = model.FLIGHT  # the mode without tyre force of the paper's car (its time slot in a recorder)
_SIGN = (-1.0, 1.0)  # q = sign * (Xt - 1) is > 0 inside the current mode
_CANCEL = "cancel"
_FACTORIALS = model.FACTORIALS
_MAX_SWITCHES_PER_STEP = 64  # qcsep.switching._propagation_kernels.MAX_SWITCHES_PER_STEP


def _exit_brackets(q: np.ndarray, at_switch: bool):
    """Brackets (a, b), q(a) > 0 >= q(b), of every exit from {q > 0} on [-1, 1], in order.

    ``at_switch``: the segment starts at a switch, where q(-1) = 0 and q must first rise;
    if it does not (the previous excursion was below rounding), return ``_CANCEL``.
    (The compiled :func:`qcsep.switching._propagation_kernels.exit_brackets`, for callers outside the kernels.)
    """
    status, brackets, count = _kernels.exit_brackets(np.ascontiguousarray(q, dtype=float), bool(at_switch))
    if status == _kernels.CANCEL:
        return _CANCEL
    return [(float(brackets[i, 0]), float(brackets[i, 1])) for i in range(count)]


def _refine(q: np.ndarray, a: float, b: float) -> float:
    """Root of q in [a, b] with q(a) > 0 >= q(b): Newton safeguarded by bisection (compiled)."""
    return _kernels.refine(np.ascontiguousarray(q, dtype=float), float(a), float(b))


class _System:
    """Everything precomputed for one (suspension, r): matrices, Taylor maps, step stacks."""

    def __init__(self, susp: Suspension, r: float, min_steps: int = _MIN_STEPS):
        self.susp, self.r = susp, r
        # THE model (qcsep.switching.model): its table of modes and switching functions, balanced
        # once for all modes (powers of 2, exact).
        self.table = model.car_table(susp, r)
        mats = self.table.mats
        scale = model.balancing(mats)
        self.scale = scale
        mats = model.balanced(mats, scale)
        norm = float(np.abs(mats).sum(axis=1).max())
        period = 2 * math.pi / r
        steps = period * norm / (2 * _TAU)  # a float first: for r ~ 5e-324 it is inf, and ceil(inf) overflows
        if not steps <= MAX_STEPS_PER_PERIOD:
            # The norm hardly depends on r this small, so this is the smallest r the limit allows.
            r_min = 2 * math.pi * norm / (2 * _TAU * MAX_STEPS_PER_PERIOD)
            raise ValueError(
                f"r must be >= {r_min:.3g} for this suspension: r = {r:g} needs {steps:.3g} steps per forcing "
                f"period to resolve the wheel's fast motion, over MAX_STEPS_PER_PERIOD = {MAX_STEPS_PER_PERIOD}"
            )
        n = max(min_steps, math.ceil(steps))
        self.period, self.n, self.h = period, n, period / n
        hh = 0.5 * self.h
        self.hh = hh
        self.rows = self.table.rows * scale  # the switching functions, balanced; row 0 is Xt - 1
        self.row = self.rows[0]
        self.v_period_start = model.PHASE_ZERO / scale
        self.chunk = min(_CHUNK, n)
        self.has_parts = len(self.table.modes) > 2
        # ||M h/2||_1 <= _TAU, so the degree-24 Taylor sums are the exponentials to rounding
        # (scipy.linalg.expm costs ~8 ms per 7x7 call here); see qcsep.switching._propagation_kernels.build.
        self.stacks = _kernels.system(mats, self.rows, _kernels.table_arrays(self.table), hh, self.chunk)
        self.e_half, self.powers = self.stacks[4], self.stacks[1]  # per mode: e_half[mode], ...

    # -- helpers in balanced coordinates
    def expm_taylor(self, mode: int, x: float) -> np.ndarray:
        """expm(M x) for |x| <= h/2, from the Taylor stack."""
        return _kernels.expm_taylor(self.stacks[2][mode], x / self.hh)

    def to_balanced(self, z: np.ndarray) -> np.ndarray:
        v = self.v_period_start.copy()
        v[:4] = z / self.scale[:4]
        return v

    def to_physical(self, v: np.ndarray) -> np.ndarray:
        return v[..., :4] * self.scale[:4]

    def mode_of(self, v: np.ndarray) -> int:
        """The mode of the balanced state ``v``: the kernels' rule (the paper's car: contact while Xt < 1)."""
        return int(_kernels.mode_of(self.stacks, np.ascontiguousarray(v, dtype=float)))

    # -- the integrator (the compiled kernels of qcsep.switching._propagation_kernels)
    def _call(self, rec: _Recorder, v, phi, kernel):
        """Run ``kernel(v, phi, use_phi)`` on copies; grow the recorder's buffers and repeat if they fill up."""
        use_phi = phi is not None
        saved = rec.save() if rec.flags & (_kernels.EVENTS | _kernels.STATES) else None
        while True:
            v1 = np.array(v, dtype=float)
            p1 = np.array(phi, dtype=float) if use_phi else np.empty((4, 4))
            if p1.shape != (4, 4):
                raise ValueError(f"phi must be the (4, 4) monodromy of the mechanical coordinates, got shape {p1.shape}")
            out = kernel(v1, p1, use_phi)
            status = out[1]
            if status == _kernels.OK:
                return v1, out, p1 if use_phi else None
            if status == _kernels.TOO_MANY:
                raise RuntimeError(f"{_kernels.status_message(status)} at r = {self.r:g}")
            rec.grow()  # (before the restore: the counts say which buffer is full)
            rec.restore(saved)

    def run(self, v: np.ndarray, mode: int, n_steps: int, t0: float, rec: _Recorder, phi: np.ndarray | None):
        """Propagate ``n_steps`` full steps from grid time ``t0``; returns (v, mode, phi)."""

        def kernel(v1, p1, use_phi):
            return _kernels.run_steps(self.stacks, v1, mode, n_steps, t0, p1, use_phi, rec.arrays, rec.flags, self.h, self.hh, self.chunk, 0.0)

        v, out, phi = self._call(rec, v, phi, kernel)
        return v, out[0], phi

    def periods(
        self, v: np.ndarray, mode: int, count: int, rec: _Recorder, phi: np.ndarray | None = None, *, each_phi: bool = False, t0: float = 0.0
    ):
        """``count`` forcing periods from phase 0 (forcing states reset exactly after each).

        Returns (v, mode, phi, states after each period (count, 7) balanced, per-period monodromy
        (count, 4, 4) or None). ``phi`` accumulates over the run, or with ``each_phi`` restarts
        from the identity every period (then each period's matrix is returned).
        """
        vs = np.empty((count, 7))
        phis = np.empty((count if each_phi else 0, 4, 4))
        if each_phi and phi is None:
            phi = np.eye(4)

        def kernel(v1, p1, use_phi):
            return _kernels.run_periods(
                self.stacks,
                v1,
                mode,
                count,
                t0,
                self.period,
                self.n,
                p1,
                use_phi,
                each_phi,
                phis,
                vs,
                self.v_period_start,
                rec.arrays,
                rec.flags,
                self.h,
                self.hh,
                self.chunk,
            )

        v, out, phi = self._call(rec, v, phi, kernel)
        return v, out[0], phi, vs, (phis if each_phi else None)

    def period_map(self, v: np.ndarray, mode: int, rec: _Recorder, phi: np.ndarray | None, t0: float = 0.0):
        """One forcing period from phase 0; the forcing states are reset exactly at the end."""
        v, mode, phi, _, _ = self.periods(v, mode, 1, rec, phi, t0=t0)
        return v, mode, phi

    def partial_step(self, v, mode, t_start: float, length: float, rec: _Recorder, phi):
        """Propagate ``0 < length <= h`` from ``t_start`` (not a grid time), switches included."""

        def kernel(v1, p1, use_phi):
            return _kernels.partial_step(self.stacks, v1, mode, t_start, length, p1, use_phi, rec.arrays, rec.flags, self.h, self.hh)

        v, out, phi = self._call(rec, v, phi, kernel)
        return v, out[0], phi

    def record(self, z0: np.ndarray, periods: float, limit: int):
        """Every grid point and switch instant over exactly ``periods`` forcing periods from z0.

        Returns (t, states (4, k), modes (k,), events [(time, old mode)], v at the end);
        at most ``limit`` samples, or ``ValueError``.
        """
        span = periods * self.period
        n_steps = periods * self.n
        full_periods = int(math.floor(periods))
        rest_steps = int(math.floor((periods - full_periods) * self.n))
        t_grid = full_periods * self.period + rest_steps * self.h
        last = span - t_grid  # the exact remainder, shorter than one step
        if not span > 0.0 or not last > -1e-9 * self.h:
            raise ValueError(f"periods = {periods!r} spans no time that floats can resolve at r = {self.r:g}; use a larger periods")
        # The grid plus a margin for switch instants (pages never written cost nothing).
        capacity = min(limit, int(n_steps) + 2 + 4 * (full_periods + 1))
        rec = _Recorder(states=True, capacity=capacity, limit=limit, scale=self.scale[:4])
        v = self.to_balanced(z0)
        mode = self.mode_of(v)
        t = 0.0
        if full_periods:
            v, mode, _, _, _ = self.periods(v, mode, full_periods, rec)
            for _ in range(full_periods):  # the kernel's own sum of the start times
                t += self.period
        if rest_steps:
            v, mode, _ = self.run(v, mode, rest_steps, t, rec, None)
            t += rest_steps * self.h
        if last > 1e-12 * self.h:
            rec.add_grid(t, v, mode)
            v, mode, _ = self.partial_step(v, mode, t, last, rec, None)
        t = span
        rec.add_grid(t, v, mode)
        count = int(rec.counts[1])
        tt = rec.st_t[:count].copy() if count < rec.st_t.size else rec.st_t
        zs = rec.st_z[:, :count].copy() if count < rec.st_z.shape[1] else rec.st_z
        modes = rec.st_m[:count].astype(np.int64)
        return tt, zs, modes, rec.events, v


class _Recorder:
    """What a run keeps: time per mode, and optionally events, measures of Xt, or states.

    ``polys``: the polynomials of Xt - 1 the run steps through are folded, as the kernels go, into
    the exact contact integral of (Xt - 1) and the best samples for its max and min
    (:meth:`contact_integral`, :meth:`extremes`). ``events`` (default: with ``polys`` or ``states``):
    every switch (time, old mode). ``states``: the balanced state at every grid time and switch
    instant, in buffers allocated for ``capacity`` samples (grown if switches need more, but never
    past ``limit``: a run that would store more raises ``ValueError``). Allocated pages that are
    never written cost no memory, so a generous capacity is free.
    """

    __slots__ = (
        "states",
        "polys",
        "flags",
        "time",
        "ev_t",
        "ev_m",
        "st_t",
        "st_z",
        "st_m",
        "counts",
        "top_val",
        "top_coef",
        "top_hi",
        "top_u",
        "contact",
        "limit",
        "scale",
        "arrays",
    )

    def __init__(self, states: bool = False, polys: bool = False, *, events: bool | None = None, capacity: int = 0, limit: int = 0, scale=None):
        self.states, self.polys = states, polys
        if events is None:
            events = states or polys
        self.flags = (_kernels.POLYS if polys else 0) | (_kernels.EVENTS if events else 0) | (_kernels.STATES if states else 0)
        self.time = np.zeros(2)
        self.counts = np.zeros(2, dtype=np.int64)  # events, states
        self.limit = limit
        if not self.flags:  # a plain run (time per mode only): the kernels write no other buffer
            self.arrays = _kernels.RecorderArrays(self.time, *_NO_BUFFERS[:5], self.counts, *_NO_BUFFERS[5:])
            return
        self.ev_t = np.empty(64 if events else 0)
        self.ev_m = np.empty(self.ev_t.size, dtype=np.int64)
        cap = capacity if states else 0
        self.st_t, self.st_z, self.st_m = np.empty(cap), np.empty((4, cap)), np.empty(cap, dtype=np.int8)
        self.top_val = np.full(6, -np.inf)  # the best samples: 3 for the max of Xt - 1, 3 for the max of 1 - Xt
        self.top_coef = np.zeros((6, _DEGREE + 1))
        self.top_hi = np.ones(6)
        self.top_u = np.zeros(6)
        self.contact = np.zeros(1)
        self.scale = np.ones(4) if scale is None else np.asarray(scale, dtype=float)
        self._pack()

    def _pack(self) -> None:
        self.arrays = _kernels.RecorderArrays(
            self.time,
            self.ev_t,
            self.ev_m,
            self.st_t,
            self.st_z,
            self.st_m,
            self.counts,
            self.top_val,
            self.top_coef,
            self.top_hi,
            self.top_u,
            self.contact,
            self.scale,
        )

    def save(self):
        return [a.copy() for a in (self.time, self.counts, self.top_val, self.top_coef, self.top_hi, self.top_u, self.contact)]

    def restore(self, saved) -> None:
        for a, b in zip((self.time, self.counts, self.top_val, self.top_coef, self.top_hi, self.top_u, self.contact), saved):
            a[...] = b

    def grow(self) -> None:
        """More room in the full buffer(s): events double; states grow by a quarter, up to ``limit``."""
        if self.counts[0] >= self.ev_t.size:
            size = 2 * self.ev_t.size + 64
            self.ev_t, self.ev_m = np.resize(self.ev_t, size), np.resize(self.ev_m, size)
        if self.flags & _kernels.STATES and self.counts[1] >= self.st_t.size:
            self._grow_states(self.counts[1] + 1)
        self._pack()

    def _grow_states(self, needed: int) -> None:
        if needed > self.limit:
            raise ValueError(
                f"the response needs more than MAX_SAMPLES = {self.limit} samples (grid points plus "
                f"{int(self.counts[0])} switch instants so far); use fewer periods or samples_per_period"
            )
        size = min(self.limit, max(needed, int(1.25 * self.st_t.size) + 64))
        self.st_t, self.st_m = np.resize(self.st_t, size), np.resize(self.st_m, size)
        self.st_z = np.concatenate([self.st_z, np.empty((4, size - self.st_z.shape[1]))], axis=1)
        self._pack()

    @property
    def events(self) -> list[tuple[float, int]]:
        """Every switch (time, old mode), in order (none kept by a recorder without ``events``)."""
        if not self.flags & _kernels.EVENTS:
            return []
        n = int(self.counts[0])
        return list(zip(self.ev_t[:n].tolist(), self.ev_m[:n].tolist()))

    def add_grid(self, t: float, v: np.ndarray, mode: int) -> None:
        """Store the physical state of the balanced ``v`` (7,) at time ``t``."""
        i = int(self.counts[1])
        if i >= self.st_t.size:
            self._grow_states(i + 1)
        self.st_t[i], self.st_z[:, i], self.st_m[i] = t, v[:4] * self.scale, mode
        self.counts[1] = i + 1

    def add_free(self, coeffs: np.ndarray, mode: int, hh: float) -> None:
        """Fold the polynomials (k, 25) of k switch-free full steps (half width ``hh``) into the measures."""
        _kernels.add_segments(self.arrays, np.ascontiguousarray(coeffs, dtype=float), hh, mode)

    def contact_integral(self, hh: float | None = None) -> float:
        """Integral of (Xt - 1) over the recorded time in contact (``polys`` runs), exactly from the polynomials.

        With ``q(s) = sum c_k s^k`` on a segment of half width ``w`` that starts at s = -1 and ends at
        ``u``, the integral is ``w * sum c_k (u^(k+1) - (-1)^(k+1)) / (k+1)``, summed as the run goes.
        """
        return float(self.contact[0])

    def extremes(self) -> tuple[float, float]:
        """Max and min of Xt - 1 over the recorded polynomials.

        Every segment that could hold a new extreme is sampled at 9 Chebyshev points; the best three
        samples for each are refined by Newton steps on p', so the extremes are exact to rounding.
        """
        hi, lo = _kernels.extremes(self.top_val, self.top_coef, self.top_hi, self.top_u)
        return float(hi), float(lo)


# The buffers of a plain recorder (never written: its flags are 0), in the order of _Recorder.arrays
# without its own time and counts.
_NO_BUFFERS = (
    np.empty(0),
    np.empty(0, dtype=np.int64),
    np.empty(0),
    np.empty((4, 0)),
    np.empty(0, dtype=np.int8),
    np.full(6, -np.inf),
    np.zeros((6, _DEGREE + 1)),
    np.ones(6),
    np.zeros(6),
    np.zeros(1),
    np.ones(4),
)


def flight_time(events, t_start: float, t_end: float, start_in_flight: bool) -> float:
    """Time without tyre load between ``t_start`` and ``t_end``, from the lift-off and touch-down events
    (the switches of other parts, a bump stop or the damper, do not change it)."""
    total, since, flying = 0.0, t_start, start_in_flight
    for ev in events:
        if ev.kind not in ("lift-off", "touch-down"):
            continue
        if flying:
            total += ev.time - since
        since, flying = ev.time, ev.kind == "lift-off"
    if flying:
        total += t_end - since
    return total
