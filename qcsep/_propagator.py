"""The exact switching propagator of the quarter car (eqs. 1-3): private machinery of :mod:`qcsep.nonlinear`.

The unsprung equation carries ``alpha^2 * min(Xt, 1)`` with ``Xt = Xu - Y``: in contact
(``Xt < 1``) the tire pushes with ``alpha^2 (1 - Xt)``; in flight it carries nothing and only
gravity (the constant ``alpha^2``) acts. The vector field is continuous at ``Xt = 1``: there is
no impact, and the saltation matrix of a switch is the identity, so the Jacobian of a run
(``phi``) is the plain product of the matrix exponentials of its pieces.

How it is computed (no step-size controller anywhere):

* Between switches the motion is linear with harmonic (contact) or constant (flight) forcing.
  The state ``(Xs, Xu, Xs', Xu', cos r tau, sin r tau, 1)`` carries the forcing, so each phase
  is ``w' = M w`` and propagates *exactly* with the matrix exponential ``expm(M h)``,
  computed once per frequency ratio for a fixed step ``h = T / N``.
* Within a step, ``Xt - 1`` is a Taylor polynomial (degree 24, about the step's midpoint)
  whose coefficients are a fixed linear map of the state; the step is chosen so that the
  truncation error is below 1e-18. A step is *proved* switch-free when the polynomial's
  constant term outweighs the sum of the others (vectorised over 64 steps at once);
  otherwise the polynomial's critical points are found (companion-matrix eigenvalues),
  so a flight is found however short it is, as long as the tire rises above ``Xt = 1`` by
  more than rounding (~1e-16). Each switch is then located by safeguarded Newton on
  that polynomial to ~1e-15 in time.

States inside a :class:`_System` are *balanced* (one exact power-of-2 scaling per
coordinate); :meth:`_System.to_balanced` and :meth:`_System.to_physical` convert.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg

from qcsep.suspension import Suspension

#: Largest number of internal steps per forcing period (reached only for r below ~1e-4,
#: where one forcing period spans millions of wheel-hop oscillations).
MAX_STEPS_PER_PERIOD = 1_000_000

_DEGREE = 24  # Taylor degree of Xt within a step
_TAU = 1.5  # ||M_balanced||_1 * h / 2 <= _TAU: truncation <= 1.5^25 / 25! ~ 1e-21
_MIN_STEPS = 16  # steps per forcing period, at least
_CHUNK = 64  # steps screened by one vectorised product
_CONTACT, _FLIGHT = 0, 1
_SIGN = (-1.0, 1.0)  # q = sign * (Xt - 1) is > 0 inside the current mode
_CANCEL = "cancel"
_K_FROM_2 = np.arange(2, _DEGREE + 1)  # the powers k >= 2, for the monotonicity test
_ALTERNATING = np.array([(-1.0) ** k for k in range(_DEGREE + 1)])  # q(-x) = sum (-1)^k q_k x^k
_FACTORIALS = np.array([math.factorial(k) for k in range(_DEGREE + 1)], dtype=float)
_MAX_SWITCHES_PER_STEP = 64


def _horner(c: list[float], x: float) -> tuple[float, float]:
    """Value and derivative of sum c[k] x^k."""
    f = 0.0
    df = 0.0
    for ck in reversed(c):
        df = df * x + f
        f = f * x + ck
    return f, df


def _value(c: list[float], x: float, q: np.ndarray) -> float:
    """``_horner(c, x)[0]`` for ``c = q.tolist()``, bit for bit, without the loop at x = +-1.

    At x = 1 Horner's rule adds the coefficients from the highest down; at x = -1 it does the
    same with the odd ones negated (negation is exact, and ``fl(c - f) = -fl(f - c)``). The
    bracket scans evaluate mostly there, so this saves most of their Python loops.
    """
    if x == 1.0:
        return sum(reversed(c))
    if x == -1.0:
        return sum(reversed((q * _ALTERNATING[: q.size]).tolist()))
    return _horner(c, x)[0]


def _trim(q: np.ndarray) -> np.ndarray:
    """Drop trailing coefficients that cannot matter on [-1, 1]."""
    mag = np.abs(q)
    big = (mag > 1e-17 * max(mag.max(), 1e-300))[::-1]
    last = int(big.argmax())  # from the end: the highest coefficient that matters
    return q[: q.size - last] if big[last] else q[:1]


def _critical_points(q: np.ndarray) -> list[float]:
    """Sorted points in (-1, 1) including every real critical point of the polynomial q.

    Real parts of nearly real complex roots are included too: extra points only refine
    the sign scan, they can never hide a root.
    """
    dq = _trim(q[1:] * np.arange(1, q.size))
    n = dq.size - 1
    if n < 1:
        return []
    if n == 1:
        roots = np.array([-dq[0] / dq[1]])
    else:
        comp = np.zeros((n, n))
        comp[0, :] = -dq[-2::-1] / dq[-1]
        comp[np.arange(1, n), np.arange(n - 1)] = 1.0
        roots = np.linalg.eigvals(comp)
    keep = (np.abs(roots.imag) < 0.5) & (roots.real > -1.0) & (roots.real < 1.0)
    return sorted(roots.real[keep].tolist())


def _exit_brackets(q: np.ndarray, at_switch: bool):
    """Brackets (a, b), q(a) > 0 >= q(b), of every exit from {q > 0} on [-1, 1], in order.

    ``at_switch``: the segment starts at a switch, where q(-1) = 0 and q must first rise;
    if it does not (the previous excursion was below rounding), return ``_CANCEL``.
    """
    q1 = q[1:]
    if q[0] - np.abs(q1).sum() > 0.0:
        return []
    if abs(q[1]) > float(np.abs(q[2:]) @ _K_FROM_2[: q.size - 2]):
        xs = [-1.0, 1.0]  # q' keeps its sign: q is monotone
    else:
        xs = [-1.0, *_critical_points(q), 1.0]
    c = q.tolist()
    if at_switch:  # q(-1) = 0 there: not evaluated
        vals = [math.inf] + [_value(c, x, q) for x in xs[1:]]
        if vals[1] <= 0.0:
            return _CANCEL
    else:
        vals = [_value(c, x, q) for x in xs]
        if vals[0] <= 0.0:
            return [(-1.0, -1.0)]
    return [(xs[i - 1], xs[i]) for i in range(1, len(xs)) if vals[i] <= 0.0 < vals[i - 1]]


def _refine(q: np.ndarray, a: float, b: float) -> float:
    """Root of q in [a, b] with q(a) > 0 >= q(b): Newton safeguarded by bisection."""
    if a == b:
        return a
    q = _trim(q)
    c = q.tolist()
    fa = _value(c, a, q)
    fb = _value(c, b, q)
    x = a + (b - a) * fa / (fa - fb) if fa - fb > 0 else 0.5 * (a + b)
    for _ in range(200):
        f, df = _horner(c, x)
        if f > 0.0:
            a = x
        else:
            b = x
        if f == 0.0:
            return x
        step = f / df if df != 0.0 else math.inf
        # Converged when Newton's step is below two units in the last place. (Tested before the
        # bracket test: a step that rounds to nothing lands on the bracket's end, and bisecting
        # from there costs 50 more evaluations for nothing.)
        if abs(step) <= 4.5e-16 * max(0.5, abs(x)):
            return min(max(x - step, a), b)
        x_new = x - step
        if not (a < x_new < b):
            x_new = 0.5 * (a + b)
        if b - a <= 4.5e-16 * max(0.5, abs(x)):
            return x_new
        x = x_new
    return x


class _System:
    """Everything precomputed for one (suspension, r): matrices, Taylor maps, step stacks."""

    def __init__(self, susp: Suspension, r: float, min_steps: int = _MIN_STEPS):
        a2, eps, xi, y0 = susp.alpha**2, susp.eps, susp.xi, susp.y0
        self.susp, self.r = susp, r
        mats = []
        for mode in (_CONTACT, _FLIGHT):
            m = np.zeros((7, 7))
            m[0, 2] = m[1, 3] = 1.0
            m[2, :4] = [-1.0, 1.0, -2 * xi, 2 * xi]  # eq. (1)
            m[3, :4] = [eps, -eps, 2 * eps * xi, -2 * eps * xi]
            if mode == _CONTACT:  # eq. (2): + alpha^2 (Xu - Y)
                m[3, 1] -= a2
                m[3, 4] = a2 * y0
            else:  # eq. (3): + alpha^2
                m[3, 6] = -a2
            m[4, 5], m[5, 4] = -r, r  # (cos, sin)' = r (-sin, cos)
            mats.append(m)
        # One diagonal scaling (powers of 2, exact) for both modes keeps the norms near the
        # spectral radius, so the step can be as long as accuracy allows.
        _, (scale, _) = scipy.linalg.matrix_balance(np.abs(mats[0]) + np.abs(mats[1]), permute=False, separate=True)
        self.scale = scale
        mats = [m * scale[None, :] / scale[:, None] for m in mats]
        norm = max(np.abs(m).sum(axis=0).max() for m in mats)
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
        row = np.array([0.0, 1.0, 0.0, 0.0, -y0, 0.0, -1.0]) * scale  # Xt - 1
        self.row = row
        self.v_period_start = np.array([0, 0, 0, 0, 1.0, 0.0, 1.0]) / scale
        self.chunk = min(_CHUNK, n)
        self.taylor, self.rows, self.e_half, self.powers, self.g = [], [], [], [], []
        for m in mats:
            mh = m * hh
            s = np.empty((_DEGREE + 1, 7, 7))
            s[0] = np.eye(7)
            for k in range(1, _DEGREE + 1):
                s[k] = s[k - 1] @ mh
            s /= _FACTORIALS[:, None, None]
            # ||mh||_1 <= _TAU, so the degree-24 Taylor sum *is* expm(mh) to rounding
            # (remainder < 2e-21); scipy.linalg.expm costs ~8 ms per 7x7 call here.
            e_half = s.sum(axis=0)
            rows = row @ s  # (degree + 1, 7): coefficients of Xt - 1 about a midpoint
            e_step = e_half @ e_half
            p = np.empty((self.chunk + 1, 7, 7))
            p[0] = np.eye(7)
            filled = 1
            while filled < self.chunk + 1:  # E^j by doubling: a few batched products
                take = min(filled, self.chunk + 1 - filled)
                p[filled : filled + take] = (p[filled - 1] @ e_step) @ p[:take]
                filled += take
            g = np.matmul(rows @ e_half, p[: self.chunk]).reshape(-1, 7)
            self.taylor.append(s.reshape(_DEGREE + 1, 49))
            self.rows.append(rows)
            self.e_half.append(e_half)
            self.powers.append(p)
            self.g.append(g)
        self.kpow = np.arange(_DEGREE + 1, dtype=float)

    # -- helpers in balanced coordinates
    def expm_taylor(self, mode: int, x: float) -> np.ndarray:
        """expm(M x) for |x| <= h/2, from the Taylor stack."""
        return ((x / self.hh) ** self.kpow @ self.taylor[mode]).reshape(7, 7)

    def to_balanced(self, z: np.ndarray) -> np.ndarray:
        v = self.v_period_start.copy()
        v[:4] = z / self.scale[:4]
        return v

    def to_physical(self, v: np.ndarray) -> np.ndarray:
        return v[..., :4] * self.scale[:4]

    def mode_of(self, v: np.ndarray) -> int:
        return _CONTACT if float(self.row @ v) < 0.0 else _FLIGHT

    # -- the integrator
    def run(self, v: np.ndarray, mode: int, n_steps: int, t0: float, rec: _Recorder, phi: np.ndarray | None):
        """Propagate ``n_steps`` full steps from grid time ``t0``; returns (v, mode, phi)."""
        h, chunk = self.h, self.chunk
        j = 0
        while j < n_steps:
            length = min(chunk, n_steps - j)
            c = (self.g[mode][: length * (_DEGREE + 1)] @ v).reshape(length, _DEGREE + 1)
            sign = _SIGN[mode]
            margin = sign * c[:, 0] - np.abs(c[:, 1:]).sum(axis=1)
            bad = margin <= 0.0
            k = int(bad.argmax())  # the first step not proved switch-free (argmax: no index array)
            if not bad[k]:
                k = length
            if k:
                if rec.states:
                    rec.add_grid(t0 + (j + np.arange(k)) * h, self.powers[mode][:k] @ v, mode)
                if rec.polys:
                    rec.full.append(c[:k])
                    rec.full_modes.append(mode)
                rec.time[mode] += k * h
                pk = self.powers[mode][k]
                v = pk @ v
                if phi is not None:
                    phi = pk @ phi
                j += k
            if k < length:
                if rec.states:
                    rec.add_grid(np.array([t0 + j * h]), v[None, :], mode)
                v, mode, phi = self._step(v, mode, t0 + j * h, c[k], rec, phi)
                j += 1
        return v, mode, phi

    def partial_step(self, v, mode, t_start: float, length: float, rec: _Recorder, phi):
        """Propagate ``0 < length <= h`` from ``t_start`` (not a grid time), switches included."""
        hw = 0.5 * length
        e_hw = self.expm_taylor(mode, hw)
        coeffs = (self.rows[mode] @ (e_hw @ v)) * (hw / self.hh) ** self.kpow
        return self._step(v, mode, t_start, coeffs, rec, phi, hw=hw, e_hw=e_hw)

    def _step(self, v, mode, t_start, coeffs, rec, phi, hw: float | None = None, e_hw: np.ndarray | None = None):
        """One step (a full one unless ``hw``, its half length, is given) with its switches, handled exactly."""
        if hw is None:
            hw, e_hw = self.hh, self.e_half[mode]
        t_end = t_start + 2 * hw
        v_mid = e_hw @ v
        center = t_start + hw
        a = coeffs
        at_switch = False
        brackets = _exit_brackets(_SIGN[mode] * a, False)
        for _ in range(_MAX_SWITCHES_PER_STEP):
            accepted = False
            if brackets == _CANCEL:  # cannot happen for a segment not starting at a switch
                brackets = []
            for lo, hi in brackets:
                u = _refine(_SIGN[mode] * a, lo, hi)
                t_sw = center + u * hw
                e_u = self.expm_taylor(mode, u * hw)
                v_sw = e_u @ v_mid
                new = 1 - mode
                hw2 = 0.5 * (t_end - t_sw)
                if hw2 > 1e-15 * self.h:
                    e_hw2 = self.expm_taylor(new, hw2)
                    v_mid2 = e_hw2 @ v_sw
                    a2 = (self.rows[new] @ v_mid2) * (hw2 / self.hh) ** self.kpow
                    br2 = _exit_brackets(_SIGN[new] * a2, True)
                    if br2 == _CANCEL:
                        continue  # excursion below rounding: stay in this mode
                else:
                    e_hw2 = v_mid2 = a2 = br2 = None
                # accept the switch
                rec.event(t_sw, mode)
                if rec.polys:
                    rec.part.append((a, u, hw, mode))
                if rec.states:
                    rec.add_grid(np.array([t_sw]), v_sw[None, :], new)
                rec.time[mode] += t_sw - (center - hw)
                if phi is not None:
                    phi = e_u @ (e_hw @ phi)
                mode = new
                if e_hw2 is None:  # the switch is at the end of the step
                    return v_sw, mode, phi
                hw, e_hw, v_mid, center, a, at_switch, brackets = hw2, e_hw2, v_mid2, t_sw + hw2, a2, True, br2
                accepted = True
                break
            if not accepted:
                if rec.polys:
                    rec.part.append((a, 1.0, hw, mode))
                rec.time[mode] += 2 * hw
                v_end = e_hw @ v_mid
                if phi is not None:
                    phi = e_hw @ (e_hw @ phi)
                return v_end, mode, phi
        raise RuntimeError(f"more than {_MAX_SWITCHES_PER_STEP} switches in one step at r = {self.r:g}")

    def record(self, z0: np.ndarray, periods: float, limit: int):
        """Every grid point and switch instant over exactly ``periods`` forcing periods from z0.

        Returns (t, states (4, k), contact (k,) bool, events [(time, old mode)], v at the end);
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
        for _ in range(full_periods):
            v, mode, _ = self.period_map(v, mode, rec, None, t0=t)
            t += self.period
        if rest_steps:
            v, mode, _ = self.run(v, mode, rest_steps, t, rec, None)
            t += rest_steps * self.h
        if last > 1e-12 * self.h:
            rec.add_grid(np.array([t]), v[None, :], mode)
            v, mode, _ = self.partial_step(v, mode, t, last, rec, None)
        t = span
        rec.add_grid(np.array([t]), v[None, :], mode)
        count = rec.count
        tt = rec.t[:count].copy() if count < rec.t.size else rec.t
        zs = rec.z[:, :count].copy() if count < rec.z.shape[1] else rec.z
        contact = rec.modes[:count] == _CONTACT
        return tt, zs, contact, rec.events, v

    def period_map(self, v: np.ndarray, mode: int, rec: _Recorder, phi: np.ndarray | None, t0: float = 0.0):
        """One forcing period from phase 0; the forcing states are reset exactly at the end."""
        v, mode, phi = self.run(v, mode, self.n, t0, rec, phi)
        v = v.copy()
        v[4:] = self.v_period_start[4:]
        return v, mode, phi


class _Recorder:
    """What a run keeps: events, per-mode time, and optionally polynomials or states.

    ``states``: the physical (Xs, Xu, Xs', Xu') at every grid time and switch instant, written into
    buffers allocated once for ``capacity`` samples (grown if switches need more, but never past
    ``limit``: a run that would store more raises ``ValueError``). Allocated pages that are never
    written cost no memory, so a generous capacity is free.
    """

    __slots__ = ("states", "polys", "events", "time", "full", "full_modes", "part", "count", "limit", "scale", "t", "z", "modes")

    def __init__(self, states: bool = False, polys: bool = False, *, capacity: int = 0, limit: int = 0, scale=None):
        self.states, self.polys = states, polys
        self.events: list[tuple[float, int]] = []
        self.time = [0.0, 0.0]
        self.full: list[np.ndarray] = []
        self.full_modes: list[int] = []
        self.part: list[tuple[np.ndarray, float, float, int]] = []
        self.count, self.limit, self.scale = 0, limit, scale
        if states:
            self.t = np.empty(capacity)
            self.z = np.empty((4, capacity))
            self.modes = np.empty(capacity, dtype=np.int8)

    def event(self, t: float, old_mode: int) -> None:
        self.events.append((t, old_mode))

    def add_grid(self, t: np.ndarray, v: np.ndarray, mode: int) -> None:
        """Store samples at times ``t`` (k,) of the balanced states ``v`` (k, 7)."""
        start, k = self.count, t.size
        if start + k > self.t.size:
            if start + k > self.limit:
                raise ValueError(
                    f"the response needs more than MAX_SAMPLES = {self.limit} samples (grid points plus "
                    f"{len(self.events)} switch instants so far); use fewer periods or samples_per_period"
                )
            size = min(self.limit, max(start + k, int(1.25 * self.t.size) + 64))
            self.t = np.resize(self.t, size)
            self.z = np.concatenate([self.z, np.empty((4, size - self.z.shape[1]))], axis=1)
            self.modes = np.resize(self.modes, size)
        self.t[start : start + k] = t
        self.z[:, start : start + k] = (v[:, :4] * self.scale).T
        self.modes[start : start + k] = mode
        self.count = start + k

    def contact_integral(self, hh: float) -> float:
        """Integral of (Xt - 1) over the recorded time in contact (``polys`` runs), exactly from the polynomials.

        With ``q(s) = sum c_k s^k`` on a segment of half width ``w`` that starts at s = -1 and ends at
        ``u``, the integral is ``w * sum c_k (u^(k+1) - (-1)^(k+1)) / (k+1)``; full steps have ``w = hh``.
        """
        total = 0.0
        k1 = _KPOW + 1.0
        if self.full:
            contact = [c for c, m in zip(self.full, self.full_modes) if m == _CONTACT]
            if contact:
                weights = (1.0 - (-1.0) ** k1) / k1  # u = 1: 2 / (k+1) for even k, 0 for odd
                total += hh * float(np.concatenate(contact).sum(axis=0) @ weights)
        for a, u, hw, mode in self.part:
            if mode == _CONTACT:
                total += hw * float(a @ ((u**k1 - (-1.0) ** k1) / k1))
        return total

    def extremes(self) -> tuple[float, float]:
        """Max and min of Xt - 1 over the recorded polynomials.

        Every segment is sampled at 9 Chebyshev points; the best few samples are refined by
        Newton steps on p' (vectorised), so the extremes are exact to rounding.
        """
        coeffs, vals, highs = [], [], []
        if self.full:
            full = np.concatenate(self.full)
            coeffs.append(full)
            vals.append(full @ _SAMPLE_POWERS_T)
            highs.append(np.ones(full.shape[0]))
        if self.part:
            part = np.array([p[0] for p in self.part])
            hi = np.array([p[1] for p in self.part])
            # The sample grid depends on the segment's end only, and most partial segments end
            # at their step's end (u = 1): the powers (slow for negative bases) once per end.
            ends, which = np.unique(hi, return_inverse=True)
            grid = -1.0 + (ends[:, None] + 1.0) * (_SAMPLES + 1.0) / 2.0
            coeffs.append(part)
            vals.append(np.einsum("sik,sk->si", (grid[:, :, None] ** _KPOW)[which.ravel()], part))
            highs.append(hi)
        coeffs, vals, highs = np.concatenate(coeffs), np.concatenate(vals), np.concatenate(highs)
        n_s = _SAMPLES.size
        flat = vals.ravel()
        order = np.argsort(flat)
        idx = np.concatenate([order[-3:], order[:3]])  # best samples for the max, then the min
        sign = np.repeat([1.0, -1.0], 3)
        seg, col = np.divmod(idx, n_s)
        a, hi = coeffs[seg], highs[seg]
        u = np.minimum(-1.0 + (hi + 1.0) * (_SAMPLES[col] + 1.0) / 2.0, hi)
        best = sign * flat[idx]
        da = a[:, 1:] * _KPOW[1:]
        dda = da[:, 1:] * _KPOW[1:-1]
        for _ in range(5):  # Newton on p' = 0 where p is concave (for a max; convex for a min)
            up = u[:, None] ** _KPOW[:-1]
            d1 = np.einsum("ij,ij->i", da, up)
            d2 = np.einsum("ij,ij->i", dda, up[:, :-1])
            ok = sign * d2 < 0
            u = np.where(ok, np.minimum(np.maximum(u - d1 / np.where(ok, d2, 1.0), -1.0), hi), u)
        pts = np.stack([u, hi, -np.ones_like(u)])  # refined point and the segment's ends
        vals_pts = np.einsum("sk,psk->ps", a, pts[:, :, None] ** _KPOW)
        best = np.maximum(best, (sign * vals_pts).max(axis=0))
        return float(best[:3].max()), float(-best[3:].max())


_SAMPLES = -np.cos(np.linspace(0.0, math.pi, 9))
_KPOW = np.arange(_DEGREE + 1, dtype=float)
_SAMPLE_POWERS = _SAMPLES[:, None] ** _KPOW
_SAMPLE_POWERS_T = np.ascontiguousarray(_SAMPLE_POWERS.T)  # (a transposed view makes the product ~30x slower)


def flight_time(events, t_start: float, t_end: float, start_in_flight: bool) -> float:
    total, since, flying = 0.0, t_start, start_in_flight
    for ev in events:
        if flying:
            total += ev.time - since
        since, flying = ev.time, not flying
    if flying:
        total += t_end - since
    return total
