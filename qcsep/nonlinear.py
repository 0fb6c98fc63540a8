"""Exact switching response of the quarter car: contact (eqs. 1+2) and flight (eqs. 1+3).

The unsprung equation carries ``alpha^2 * min(Xt, 1)`` with ``Xt = Xu - Y``: in contact
(``Xt < 1``) the tire pushes with ``alpha^2 (1 - Xt)``; in flight it carries nothing and only
gravity (the constant ``alpha^2``) acts. The vector field is continuous at ``Xt = 1``: there is
no impact, and the saltation matrix of a switch is the identity.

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
* The steady state is a fixed point of the once-per-period (Poincare) map, found by Newton
  shooting with the monodromy matrix; it is accepted only if it attracts (Floquet
  multipliers inside the unit circle), otherwise the transient is integrated and the
  Poincare samples are searched for a period-n orbit.

Time is the paper's nondimensional time ``tau`` (``t`` below), the road is
``Y = y0 cos(r t)`` and displacements are in static tire deflections (see
:class:`qcsep.Suspension`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, NamedTuple, Sequence

import numpy as np
import scipy.linalg

from qcsep._validate import check_integer, check_parameter, check_parameter_array, check_real
from qcsep.linear import UndampedResonanceError, relative_amplitude, steady_state_amplitudes
from qcsep.suspension import Suspension

__all__ = [
    "simulate",
    "steady_state",
    "frequency_sweep",
    "poincare_samples",
    "Response",
    "SteadyState",
    "Sweep",
    "PoincareSamples",
    "SwitchEvent",
    "MAX_SAMPLES",
    "MAX_STEPS_PER_PERIOD",
    "MAX_PERIODS",
]

#: Largest number of stored samples (time points, or Poincare samples) of one call.
#: One sample of a :class:`Response` takes about 60 bytes, so the limit is ~120 MB.
MAX_SAMPLES = 2_000_000
#: Largest number of internal steps per forcing period (reached only for r below ~1e-4,
#: where one forcing period spans millions of wheel-hop oscillations).
MAX_STEPS_PER_PERIOD = 1_000_000
#: Largest number of forcing periods integrated by one call.
MAX_PERIODS = 1_000_000

_DEGREE = 24  # Taylor degree of Xt within a step
_TAU = 1.5  # ||M_balanced||_1 * h / 2 <= _TAU: truncation <= 1.5^25 / 25! ~ 1e-21
_MIN_STEPS = 16  # steps per forcing period, at least
_CHUNK = 64  # steps screened by one vectorised product
_CONTACT, _FLIGHT = 0, 1
_SIGN = (-1.0, 1.0)  # q = sign * (Xt - 1) is > 0 inside the current mode
_CANCEL = "cancel"
_FACTORIALS = np.array([math.factorial(k) for k in range(_DEGREE + 1)], dtype=float)
_MAX_SWITCHES_PER_STEP = 64

InitialState = Literal["steady", "rest"] | Sequence[float] | np.ndarray


class SwitchEvent(NamedTuple):
    """A change of contact state: ``kind`` is ``"lift-off"`` or ``"touch-down"`` at ``time``."""

    time: float
    kind: str


@dataclass(frozen=True)
class Response:
    """A time response of the switching quarter car.

    Attributes
    ----------
    suspension : Suspension
    r : float
        Frequency ratio of the road.
    t : numpy.ndarray
        Nondimensional time tau = omega_s * t (the paper's t); a uniform grid of
        ``samples_per_period`` (or more) points per forcing period, with every switch
        instant inserted.
    xs, xu : numpy.ndarray
        Sprung (body) and unsprung (wheel) displacements from static equilibrium, in
        static tire deflections.
    vs, vu : numpy.ndarray
        Their velocities d/dtau.
    y : numpy.ndarray
        Road profile y0 cos(r tau).
    xt : numpy.ndarray
        Relative tire displacement Xt = Xu - Y (eq. 4); the tire is compressed while
        Xt < 1 and off the road while Xt > 1.
    tire_force : numpy.ndarray
        Road-on-tire force alpha^2 max(0, 1 - Xt): alpha^2 is the static load (the weight of
        the quarter car), 0 in flight; it never pulls.
    contact : numpy.ndarray of bool
        True where the tire touches the road (at a switch instant: the state after it).
    events : list of SwitchEvent
        Every lift-off and touch-down, in time order.
    final_state : numpy.ndarray
        (Xs, Xu, Xs', Xu') at the last time, to continue a run.
    """

    suspension: Suspension
    r: float
    t: np.ndarray
    xs: np.ndarray
    xu: np.ndarray
    vs: np.ndarray
    vu: np.ndarray
    y: np.ndarray
    xt: np.ndarray
    tire_force: np.ndarray
    contact: np.ndarray
    events: list[SwitchEvent] = field(repr=False)
    final_state: np.ndarray = field(repr=False)

    @property
    def flight_fraction(self) -> float:
        """Share of the simulated time spent in flight."""
        return _flight_time(self.events, self.t[0], self.t[-1], not bool(self.contact[0])) / (self.t[-1] - self.t[0])

    @property
    def flight_intervals(self) -> list[tuple[float, float]]:
        """(start, end) in tau of every flight in the window, from the switch events.

        A flight under way at the first or last sample is cut at the window's edge.

        Examples
        --------
        >>> resp = simulate(Suspension(6, 4, 0.4), r=6.0, periods=2)
        >>> resp.flight_intervals[0][0] == resp.events[0].time
        True
        """
        t0, t1 = float(self.t[0]), float(self.t[-1])
        intervals, since = [], (t0 if not bool(self.contact[0]) else None)
        for ev in self.events:
            if ev.kind == "lift-off":
                since = ev.time
            elif since is not None:
                intervals.append((since, ev.time))
                since = None
        if since is not None:
            intervals.append((since, t1))
        return intervals


@dataclass(frozen=True)
class SteadyState:
    """The steady (post-transient) response at one frequency ratio.

    Attributes
    ----------
    r : float
        Frequency ratio.
    max_xt : float
        Largest relative tire displacement over the steady orbit. Directly comparable with
        the linear y0 |Xt/Y0| (eq. 5): the two agree while the wheel stays on the road, and
        max_xt > 1 means the wheel leaves it.
    min_xt : float
        Smallest Xt (largest tire compression) over the orbit.
    amplitude : float
        Half peak-to-peak of Xt, (max_xt - min_xt) / 2: the nonlinear analogue of y0 |Xt/Y0|.
    flight_fraction : float
        Share of the orbit's duration with the tire off the road (0 = always in contact).
    min_tire_force : float
        Smallest road-on-tire force alpha^2 max(0, 1 - max_xt) over the orbit, in the same
        units as the static load alpha^2; 0 whenever the wheel lifts off.
    period_multiple : int or None
        The orbit repeats after this many forcing periods (1 = same period as the road);
        None when no periodic orbit was found within ``max_periods`` (a quasi-periodic or
        chaotic response, or a very slow transient). The measures are then taken over the
        last ``max_multiple`` periods.
    converged : bool
        Whether a periodic attracting orbit was found to the tolerance.
    state : numpy.ndarray
        (Xs, Xu, Xs', Xu') on the orbit at tau = 0 (mod the forcing period).
    periods_integrated : int
        Forcing periods integrated to find it (a cost measure).
    max_multiplier : float
        Largest Floquet multiplier modulus of the orbit (< 1: attracting); NaN if not converged.
    """

    r: float
    max_xt: float
    min_xt: float
    amplitude: float
    flight_fraction: float
    min_tire_force: float
    period_multiple: int | None
    converged: bool
    state: np.ndarray = field(repr=False)
    periods_integrated: int = field(repr=False)
    max_multiplier: float = field(repr=False)


@dataclass(frozen=True)
class Sweep:
    """Steady states over a sweep of frequency ratios (the solid curve of Fig. 2).

    Attributes
    ----------
    r : numpy.ndarray
        Frequency ratios in the order they were swept.
    max_xt, min_xt, amplitude, flight_fraction, min_tire_force : numpy.ndarray
        The :class:`SteadyState` measures over ``r``.
    period_multiple : numpy.ndarray of float
        1.0, 2.0, ... or NaN where no periodic orbit was found.
    converged : numpy.ndarray of bool
    linear_max_xt : numpy.ndarray
        y0 |Xt/Y0| of the in-contact linear model (eq. 5, the dotted curve of Fig. 2).
    direction : str
        ``"up"`` or ``"down"``.
    """

    r: np.ndarray
    max_xt: np.ndarray
    min_xt: np.ndarray
    amplitude: np.ndarray
    flight_fraction: np.ndarray
    min_tire_force: np.ndarray
    period_multiple: np.ndarray
    converged: np.ndarray
    linear_max_xt: np.ndarray
    direction: str


class PoincareSamples(NamedTuple):
    """Xt sampled once per forcing period (at tau = 0 mod T) after the transient.

    ``xt[i]`` holds the samples at ``r[i]``: one repeated value for a period-1 orbit, n values
    for a period-n orbit, a cloud for a non-periodic response.
    """

    r: np.ndarray
    xt: np.ndarray


# --------------------------------------------------------------------------- propagation


def _horner(c: list[float], x: float) -> tuple[float, float]:
    """Value and derivative of sum c[k] x^k."""
    f = 0.0
    df = 0.0
    for ck in reversed(c):
        df = df * x + f
        f = f * x + ck
    return f, df


def _trim(q: np.ndarray) -> np.ndarray:
    """Drop trailing coefficients that cannot matter on [-1, 1]."""
    mag = np.abs(q)
    big = np.flatnonzero(mag > 1e-17 * max(mag.max(), 1e-300))
    return q[: big[-1] + 1] if big.size else q[:1]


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
    k = np.arange(2, q.size)
    if abs(q[1]) > float(np.abs(q[2:]) @ k):
        xs = [-1.0, 1.0]  # q' keeps its sign: q is monotone
    else:
        xs = [-1.0, *_critical_points(q), 1.0]
    c = q.tolist()
    vals = [_horner(c, x)[0] for x in xs]
    if at_switch:
        if vals[1] <= 0.0:
            return _CANCEL
        vals[0] = math.inf
    elif vals[0] <= 0.0:
        return [(-1.0, -1.0)]
    return [(xs[i - 1], xs[i]) for i in range(1, len(xs)) if vals[i] <= 0.0 < vals[i - 1]]


def _refine(q: np.ndarray, a: float, b: float) -> float:
    """Root of q in [a, b] with q(a) > 0 >= q(b): Newton safeguarded by bisection."""
    if a == b:
        return a
    c = _trim(q).tolist()
    fa = _horner(c, a)[0]
    fb = _horner(c, b)[0]
    x = a + (b - a) * fa / (fa - fb) if fa - fb > 0 else 0.5 * (a + b)
    for _ in range(200):
        f, df = _horner(c, x)
        if f > 0.0:
            a = x
        else:
            b = x
        step = f / df if df != 0.0 else math.inf
        x_new = x - step
        if not (a < x_new < b):
            x_new = 0.5 * (a + b)
        if abs(x_new - x) <= 1e-16 or b - a <= 1e-16:
            return x_new if f != 0.0 else x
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
        n = max(min_steps, math.ceil(period * norm / (2 * _TAU)))
        if n > MAX_STEPS_PER_PERIOD:
            raise ValueError(
                f"r = {r:g} needs {n} steps per forcing period to resolve the wheel's fast motion; "
                f"the limit is MAX_STEPS_PER_PERIOD = {MAX_STEPS_PER_PERIOD} (use r >= {r * n / MAX_STEPS_PER_PERIOD:.3g})"
            )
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
            bad = np.flatnonzero(margin <= 0.0)
            k = int(bad[0]) if bad.size else length
            if k:
                if rec.states:
                    rec.add_grid(t0 + (j + np.arange(k)) * h, self.powers[mode][:k] @ v, mode)
                if rec.polys:
                    rec.full.append(c[:k])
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

    def _step(self, v, mode, t_start, coeffs, rec, phi):
        """One step containing (possibly) switches, handled exactly."""
        t_end = t_start + self.h
        hw = self.hh
        e_hw = self.e_half[mode]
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
                    rec.part.append((a, u))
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
                    rec.part.append((a, 1.0))
                rec.time[mode] += 2 * hw
                v_end = e_hw @ v_mid
                if phi is not None:
                    phi = e_hw @ (e_hw @ phi)
                return v_end, mode, phi
        raise RuntimeError(f"more than {_MAX_SWITCHES_PER_STEP} switches in one step at r = {self.r:g}")

    def period_map(self, v: np.ndarray, mode: int, rec: _Recorder, phi: np.ndarray | None, t0: float = 0.0):
        """One forcing period from phase 0; the forcing states are reset exactly at the end."""
        v, mode, phi = self.run(v, mode, self.n, t0, rec, phi)
        v = v.copy()
        v[4:] = self.v_period_start[4:]
        return v, mode, phi


class _Recorder:
    """What a run keeps: events, per-mode time, and optionally polynomials or states."""

    __slots__ = ("states", "polys", "events", "time", "full", "part", "t", "v", "modes")

    def __init__(self, states: bool = False, polys: bool = False):
        self.states, self.polys = states, polys
        self.events: list[tuple[float, int]] = []
        self.time = [0.0, 0.0]
        self.full: list[np.ndarray] = []
        self.part: list[tuple[np.ndarray, float]] = []
        self.t: list[np.ndarray] = []
        self.v: list[np.ndarray] = []
        self.modes: list[np.ndarray] = []

    def event(self, t: float, old_mode: int) -> None:
        self.events.append((t, old_mode))

    def add_grid(self, t: np.ndarray, v: np.ndarray, mode: int) -> None:
        self.t.append(t)
        self.v.append(v)
        self.modes.append(np.full(t.size, mode, dtype=np.int8))

    def extremes(self) -> tuple[float, float]:
        """Max and min of Xt - 1 over the recorded polynomials.

        Every segment is sampled at 9 Chebyshev points; the best few samples are refined by
        Newton steps on p' (vectorised), so the extremes are exact to rounding.
        """
        coeffs, vals, highs = [], [], []
        if self.full:
            full = np.concatenate(self.full)
            coeffs.append(full)
            vals.append(full @ _SAMPLE_POWERS.T)
            highs.append(np.ones(full.shape[0]))
        if self.part:
            part = np.array([a for a, _ in self.part])
            hi = np.array([h for _, h in self.part])
            grid = -1.0 + (hi[:, None] + 1.0) * (_SAMPLES + 1.0) / 2.0
            coeffs.append(part)
            vals.append(np.einsum("sik,sk->si", grid[:, :, None] ** _KPOW, part))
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


def _flight_time(events, t_start: float, t_end: float, start_in_flight: bool) -> float:
    total, since, flying = 0.0, t_start, start_in_flight
    for ev in events:
        if flying:
            total += ev.time - since
        since, flying = ev.time, not flying
    if flying:
        total += t_end - since
    return total


# --------------------------------------------------------------------------- public API


def _linear_steady_start(susp: Suspension, r: float) -> np.ndarray:
    """(Xs, Xu, Xs', Xu') of the in-contact linear steady state at tau = 0 (complex amplitudes)."""
    try:
        zs, zu = steady_state_amplitudes(r, susp)
    except UndampedResonanceError as exc:
        raise UndampedResonanceError(f"{exc}; use initial='rest' or a state array") from None
    return np.array([zs.real, zu.real, -r * zs.imag, -r * zu.imag])


def _initial_state(susp: Suspension, r: float, initial) -> np.ndarray:
    if isinstance(initial, str):
        if initial == "steady":
            return _linear_steady_start(susp, r)
        if initial == "rest":
            return np.zeros(4)
        raise ValueError(f"initial must be 'steady', 'rest' or an array (Xs, Xu, Xs', Xu'); got {initial!r}")
    z = np.asarray(initial)
    if z.shape != (4,) or z.dtype.kind not in "iuf" or not np.all(np.isfinite(z)):
        raise ValueError(f"initial state must be 4 finite real numbers (Xs, Xu, Xs', Xu'); got {initial!r}")
    return z.astype(float)


def _check_suspension(suspension) -> Suspension:
    if not isinstance(suspension, Suspension):
        raise ValueError(f"suspension must be a qcsep.Suspension; got {type(suspension).__name__}")
    return suspension


def simulate(
    suspension: Suspension,
    r: float,
    periods: float = 20,
    initial: InitialState = "steady",
    samples_per_period: int = 128,
) -> Response:
    """Time response of the switching quarter car under the road Y = y0 cos(r tau).

    Parameters
    ----------
    suspension : Suspension
    r : float
        Frequency ratio omega / omega_s (angular), > 0.
    periods : float, default 20
        Duration in forcing periods T = 2 pi / r, > 0.
    initial : {"steady", "rest"} or array_like of 4 floats, default "steady"
        State at tau = 0: ``"steady"`` is the linear (in-contact) steady state, so below the
        separation point the response is exactly the linear one from the start;
        ``"rest"`` is static equilibrium (the start-up transient may lift the wheel even
        below the separation point); or (Xs, Xu, Xs', Xu').
    samples_per_period : int, default 128
        Output points per period (at least; stiff cars need more internal steps, and every
        step end is output). Switch instants are added.

    Returns
    -------
    Response

    Raises
    ------
    ValueError
        For invalid parameters, or when the output would exceed ``MAX_SAMPLES`` samples.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> below = simulate(car, r=3.0, periods=2)
    >>> below.events, bool(below.contact.all())
    ([], True)
    >>> above = simulate(car, r=6.0, periods=5)
    >>> above.events[0].kind, round(above.events[0].time, 6)
    ('lift-off', 0.162884)
    >>> bool(above.tire_force.min() >= 0.0)
    True
    """
    susp = _check_suspension(suspension)
    r = check_parameter("r", r)
    if r == 0:
        raise ValueError("r must be a finite real number > 0 for a time response; got 0.0")
    periods = check_real("periods", periods, lower=0.0, inclusive=False)
    spp = check_integer("samples_per_period", samples_per_period, 1)
    z0 = _initial_state(susp, r, initial)
    if periods > MAX_PERIODS:
        raise ValueError(f"periods must be <= MAX_PERIODS = {MAX_PERIODS}; got {periods:g}")
    sys = _System(susp, r, min_steps=max(_MIN_STEPS, spp))
    n_total = periods * sys.n
    if n_total > MAX_SAMPLES:
        raise ValueError(
            f"periods * steps per period = {periods:g} * {sys.n} = {n_total:.3g} samples exceeds "
            f"MAX_SAMPLES = {MAX_SAMPLES}; use fewer periods or samples_per_period"
        )
    rec = _Recorder(states=True)
    v = sys.to_balanced(z0)
    mode = sys.mode_of(v)
    full_periods = int(math.floor(periods))
    t = 0.0
    for _ in range(full_periods):
        v, mode, _ = sys.period_map(v, mode, rec, None, t0=t)
        t += sys.period
    rest_steps = int(round((periods - full_periods) * sys.n))
    if rest_steps:
        v, mode, _ = sys.run(v, mode, rest_steps, t, rec, None)
        t += rest_steps * sys.h
    rec.add_grid(np.array([t]), v[None, :], mode)
    tt = np.concatenate(rec.t)
    w = np.concatenate(rec.v) * sys.scale
    modes = np.concatenate(rec.modes)
    y = susp.y0 * np.cos(r * tt)  # exact road, not the propagated cos state
    xt = w[:, 1] - y
    force = susp.alpha**2 * np.maximum(0.0, 1.0 - xt)
    events = [SwitchEvent(ts, "lift-off" if old == _CONTACT else "touch-down") for ts, old in rec.events]
    return Response(
        suspension=susp,
        r=r,
        t=tt,
        xs=w[:, 0],
        xu=w[:, 1],
        vs=w[:, 2],
        vu=w[:, 3],
        y=y,
        xt=xt,
        tire_force=force,
        contact=modes == _CONTACT,
        events=events,
        final_state=sys.to_physical(v),
    )


def _measures(sys: _System, rec: _Recorder, n_periods: int) -> dict:
    hi, lo = rec.extremes()
    max_xt, min_xt = hi + 1.0, lo + 1.0
    a2 = sys.susp.alpha ** 2
    return dict(
        max_xt=max_xt,
        min_xt=min_xt,
        amplitude=0.5 * (max_xt - min_xt),
        flight_fraction=min(1.0, max(0.0, rec.time[_FLIGHT] / (n_periods * sys.period))),
        min_tire_force=a2 * max(0.0, -hi),
    )


def _run_periods(sys: _System, v, mode, n: int, polys: bool, phi: bool):
    rec = _Recorder(polys=polys)
    p = np.eye(7) if phi else None
    for _ in range(n):
        v, mode, p = sys.period_map(v, mode, rec, p)
    return v, mode, p, rec


def _newton(sys: _System, v, n: int, tol: float, max_iter: int):
    """Newton shooting for a fixed point of the n-period map. Returns (v, rec, phi, ok, periods)."""
    used = 0
    for _ in range(max_iter):
        mode = sys.mode_of(v)
        v_end, _, phi, rec = _run_periods(sys, v, mode, n, True, True)
        used += n
        res = (v_end - v)[:4]
        size = 1.0 + float(np.abs(v[:4] * sys.scale[:4]).max())
        if float(np.abs(res * sys.scale[:4]).max()) <= tol * size:
            return v, rec, phi, True, used
        jac = phi[:4, :4] - np.eye(4)
        try:
            dv = np.linalg.solve(jac, -res)
        except np.linalg.LinAlgError:
            return v, rec, phi, False, used
        if not np.all(np.isfinite(dv)):
            return v, rec, phi, False, used
        v = v.copy()
        v[:4] += dv
    return v, None, None, False, used


def _steady(
    sys: _System, z0: np.ndarray, tol: float, max_periods: int, max_multiple: int, guess: np.ndarray | None = None
) -> SteadyState:
    """Steady state reached from the physical start z0; ``guess`` only seeds Newton shooting."""
    v0 = sys.to_balanced(z0)
    v, rec, phi, ok, used = _newton(sys, v0 if guess is None else sys.to_balanced(guess), 1, tol, 8)
    n_found = 1 if ok else None
    mult = np.nan
    if ok:
        mult = float(np.abs(np.linalg.eigvals(phi[:4, :4])).max())
        ok = mult <= 1.0 + 1e-9
    if not ok:
        # Integrate the transient from the given start; look for a repeating Poincare sample.
        v = v0
        mode = sys.mode_of(v)
        history = [v[:4] * sys.scale[:4]]
        n_found = None
        for k in range(1, max_periods + 1):
            v, mode, _ = sys.period_map(v, mode, _Recorder(), None)
            used += 1
            z = v[:4] * sys.scale[:4]
            history.append(z)
            size = 1.0 + float(np.abs(z).max())
            for n in range(1, min(max_multiple, k) + 1):
                if float(np.abs(z - history[-1 - n]).max()) <= 1e-7 * size:
                    n_found = n
                    break
            if n_found is not None:
                break
        if n_found is not None:
            vp, rec, phi, ok, more = _newton(sys, v, n_found, tol, 6)
            used += more
            if ok:
                v = vp
                mult = float(np.abs(np.linalg.eigvals(phi[:4, :4])).max())
            else:
                n_found = None
        if not ok:
            window = max_multiple
            _, _, _, rec = _run_periods(sys, v, mode, window, True, False)
            used += window
    n_meas = n_found if ok else max_multiple
    meas = _measures(sys, rec, n_meas)
    return SteadyState(
        r=sys.r,
        period_multiple=n_found if ok else None,
        converged=bool(ok),
        state=v[:4] * sys.scale[:4],
        periods_integrated=used,
        max_multiplier=mult if ok else math.nan,
        **meas,
    )


def steady_state(
    suspension: Suspension,
    r: float,
    initial: InitialState = "steady",
    tol: float = 1e-10,
    max_periods: int = 2000,
    max_multiple: int = 8,
) -> SteadyState:
    """The steady response at one frequency ratio, from the once-per-period Poincare map.

    Newton shooting (with the exact monodromy matrix) looks for a period-1 orbit near the
    start; it is kept if it attracts. Otherwise the transient is integrated for up to
    ``max_periods`` periods until the Poincare samples repeat with some period n <=
    ``max_multiple``, and that orbit is polished by Newton.

    At xi = 0 nothing is damped: an orbit whose multipliers lie on the unit circle (neutrally
    stable) is accepted, and a start off every such orbit never settles (``converged`` False).

    Parameters
    ----------
    suspension : Suspension
    r : float
        Frequency ratio, > 0.
    initial : {"steady", "rest"} or array_like of 4 floats, default "steady"
        Start at tau = 0 (see :func:`simulate`); with several coexisting responses it picks one.
    tol : float, default 1e-10
        Poincare-section tolerance: |P(z) - z| <= tol (1 + |z|), max norm.
    max_periods : int, default 2000
        Limit of the transient integration when Newton shooting does not find an attracting orbit.
    max_multiple : int, default 8
        Largest period multiple searched for.

    Returns
    -------
    SteadyState

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> below = steady_state(car, 3.0)  # in contact: the linear response, eq. (5)
    >>> round(below.max_xt, 6), below.flight_fraction, below.period_multiple
    (0.450104, 0.0, 1)
    >>> above = steady_state(car, 6.0)  # beyond the separation point r = 4.39574
    >>> round(above.max_xt, 4), round(above.flight_fraction, 4), above.min_tire_force
    (2.0351, 0.3845, 0.0)
    """
    susp = _check_suspension(suspension)
    r = check_parameter("r", r)
    if r == 0:
        raise ValueError("r must be a finite real number > 0 for a nonlinear steady state; got 0.0")
    tol = check_real("tol", tol, lower=0.0, inclusive=False)
    max_periods = check_integer("max_periods", max_periods, 1)
    max_multiple = check_integer("max_multiple", max_multiple, 1)
    if max_periods > MAX_PERIODS:
        raise ValueError(f"max_periods must be <= MAX_PERIODS = {MAX_PERIODS}; got {max_periods}")
    z0 = _initial_state(susp, r, initial)
    return _steady(_System(susp, r), z0, tol, max_periods, max_multiple)


def _check_r_values(r_values) -> np.ndarray:
    r = check_parameter_array("r", r_values)
    if r.ndim != 1 or r.size == 0:
        raise ValueError(f"r_values must be a non-empty 1-d array of frequency ratios; got shape {r.shape}")
    if np.any(r == 0):
        raise ValueError("r must be a finite real number > 0 for a nonlinear response; got 0.0")
    if r.size > MAX_SAMPLES:
        raise ValueError(f"at most MAX_SAMPLES = {MAX_SAMPLES} frequency ratios; got {r.size}")
    return r


def _progress(iterable, total: int, desc: str, progress: bool | None):
    # tqdm shows nothing for runs shorter than `delay` seconds: a slider redraw stays silent.
    from tqdm.auto import tqdm

    return tqdm(iterable, total=total, desc=desc, delay=0.0 if progress else 2.0, disable=progress is False, leave=False)


def frequency_sweep(
    suspension: Suspension,
    r_values,
    direction: Literal["up", "down"] = "up",
    tol: float = 1e-10,
    max_periods: int = 2000,
    max_multiple: int = 8,
    progress: bool | None = None,
) -> Sweep:
    """Nonlinear steady states over frequency ratios, each continued from the previous one.

    The first frequency starts from the linear steady state; every later one starts from
    the previous frequency's orbit, as in a slow physical sweep. Coexisting responses
    therefore show up as a difference between an ``"up"`` and a ``"down"`` sweep (hysteresis).

    Parameters
    ----------
    suspension : Suspension
    r_values : array_like
        Frequency ratios, > 0; sorted ascending (``"up"``) or descending (``"down"``) first.
    direction : {"up", "down"}
    tol, max_periods, max_multiple
        As in :func:`steady_state`.
    progress : bool or None
        Progress bar (tqdm) for sweeps lasting more than 2 s; False hides it.

    Returns
    -------
    Sweep
        In sweep order, with the linear y0 |Xt/Y0| for comparison.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> sweep = frequency_sweep(car, [3.0, 4.0, 5.0, 6.0])
    >>> sweep.flight_fraction.round(3).tolist()
    [0.0, 0.0, 0.329, 0.385]
    >>> bool(np.abs(sweep.max_xt - sweep.linear_max_xt)[:2].max() < 1e-9)  # in contact: linear
    True
    >>> sweep.max_xt.round(3).tolist(), sweep.linear_max_xt.round(3).tolist()
    ([0.45, 0.796, 1.621, 2.035], [0.45, 0.796, 1.389, 1.999])
    """
    susp = _check_suspension(suspension)
    r = _check_r_values(r_values)
    if direction not in ("up", "down"):
        raise ValueError(f"direction must be 'up' or 'down'; got {direction!r}")
    r = np.sort(r) if direction == "up" else np.sort(r)[::-1]
    tol = check_real("tol", tol, lower=0.0, inclusive=False)
    max_periods = check_integer("max_periods", max_periods, 1)
    max_multiple = check_integer("max_multiple", max_multiple, 1)
    if max_periods > MAX_PERIODS:
        raise ValueError(f"max_periods must be <= MAX_PERIODS = {MAX_PERIODS}; got {max_periods}")
    names = ("max_xt", "min_xt", "amplitude", "flight_fraction", "min_tire_force", "period_multiple")
    out = {name: np.empty(r.size) for name in names}
    converged = np.empty(r.size, dtype=bool)
    z = None
    history: list[tuple[float, np.ndarray]] = []  # recent period-1 orbits, for a predictor
    for i, ri in enumerate(_progress(r, r.size, "frequency sweep", progress)):
        ri = float(ri)
        sys = _System(susp, ri)
        guess = None
        if z is None:
            z = _linear_steady_start(susp, ri)
        elif history and history[-1][1] is z:
            # Newton starts from a prediction along the branch followed so far: the linear
            # orbit while that branch is in contact, else a secant through the last two
            # orbits. The transient fallback still starts from the last state z itself.
            if last.flight_fraction == 0.0:
                try:
                    guess = _linear_steady_start(susp, ri)
                except ValueError:
                    guess = None
            elif len(history) >= 2:
                (r1, z1), (r2, z2) = history[-2:]
                guess = z2 + (z2 - z1) * (ri - r2) / (r2 - r1)
        last = _steady(sys, z, tol, max_periods, max_multiple, guess)
        st = last
        z = st.state
        if st.period_multiple == 1:
            history = [*history[-1:], (ri, z)]
        else:
            history = []
        for name in names[:-1]:
            out[name][i] = getattr(st, name)
        out["period_multiple"][i] = np.nan if st.period_multiple is None else st.period_multiple
        converged[i] = st.converged
    return Sweep(
        r=r,
        converged=converged,
        linear_max_xt=susp.y0 * relative_amplitude(r, susp),
        direction=direction,
        **out,
    )


def poincare_samples(
    suspension: Suspension,
    r_values,
    transient: int = 200,
    samples: int = 64,
    initial: InitialState = "steady",
    progress: bool | None = None,
) -> PoincareSamples:
    """Xt once per forcing period after a transient, for a bifurcation diagram.

    The r values are visited in the given order, each starting from the previous one's
    last state (the first from ``initial``), so the diagram follows one branch as a slow
    sweep would.

    Parameters
    ----------
    suspension : Suspension
    r_values : array_like
        Frequency ratios, > 0, in sweep order.
    transient : int, default 200
        Forcing periods discarded at each r.
    samples : int, default 64
        Periods sampled at each r (Xt at tau = 0 mod T).
    initial : {"steady", "rest"} or array_like of 4 floats
        Start of the first r.
    progress : bool or None
        Progress bar for runs lasting more than 2 s; False hides it.

    Returns
    -------
    PoincareSamples
        ``r`` (n,) and ``xt`` (n, samples).

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> ps = poincare_samples(car, [3.0, 6.0], transient=100, samples=4)
    >>> bool(np.ptp(ps.xt, axis=1).max() < 1e-9)  # period-1 responses: one point each
    True
    """
    susp = _check_suspension(suspension)
    r = _check_r_values(r_values)
    transient = check_integer("transient", transient, 0)
    samples = check_integer("samples", samples, 1)
    if r.size * samples > MAX_SAMPLES:
        raise ValueError(f"len(r_values) * samples = {r.size * samples} exceeds MAX_SAMPLES = {MAX_SAMPLES}")
    if r.size * (transient + samples) > MAX_PERIODS:
        raise ValueError(
            f"len(r_values) * (transient + samples) = {r.size * (transient + samples)} periods exceeds "
            f"MAX_PERIODS = {MAX_PERIODS}"
        )
    xt = np.empty((r.size, samples))
    z = _initial_state(susp, float(r[0]), initial)
    for i, ri in enumerate(_progress(r, r.size, "Poincare samples", progress)):
        sys = _System(susp, float(ri))
        v = sys.to_balanced(z)
        mode = sys.mode_of(v)
        for _ in range(transient):
            v, mode, _ = sys.period_map(v, mode, _Recorder(), None)
        for k in range(samples):
            v, mode, _ = sys.period_map(v, mode, _Recorder(), None)
            xt[i, k] = float(sys.row @ v) + 1.0
        z = sys.to_physical(v)
    return PoincareSamples(r=r, xt=xt)
