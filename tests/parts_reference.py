"""An independent reference for the quarter car with suspension parts: scipy's DOP853, one event per switch.

Written from the equations below with numpy, scipy and math only; it shares no code with the package.

Model
-----
Nondimensional, time tau in units of 1/omega_s, displacements in static tyre deflections, all measured from
static equilibrium. State z = (Xs, Xu, Xs', Xu'), road Y = y0 cos(r t), tyre variable Xt = Xu - Y::

    Xs'' = -(Xs - Xu) + 2 c (Xu' - Xs') + B
    Xu'' = eps (Xs - Xu) - 2 eps c (Xu' - Xs') - eps B + T - alpha^2

* damper: c = xi in compression (v = Xu' - Xs' > 0), c = xi rho in rebound (v < 0), rho = ``rebound_ratio``;
* bump stop: B = kappa (Xu - Xs - gap) while Xu - Xs > gap, else 0 (``bump_stop_stiffness``, ``bump_stop_gap``;
  kappa = 0 or gap = inf: no stop);
* tyre (no pull, as Modelica's ElastoGap): compression delta = 1 - Xt, force F = alpha^2 (delta + eta delta')
  with eta = ``tyre_damping``. CONTACT (delta > 0, F > 0): T = F; COMPRESSED_FREE (delta > 0, F <= 0): T = 0;
  AIRBORNE (delta < 0): T = 0.

Method
------
Between switches the car is one linear ODE ("a piece"), fixed by three labels: the tyre state, the bump stop
("free"/"engaged") and the damper ("compression"/"rebound"). Each piece is integrated by ``solve_ivp``
(DOP853, rtol 1e-12, atol 1e-14, max_step T/64, T = 2 pi / r) with one terminal, direction-restricted event
per switching function that can end it:

=================  =====================================  ====================================
piece label        watched function (direction)           next label
=================  =====================================  ====================================
contact            "tyre force" F (falling)               compressed_free if eta > 0 and delta > 0,
                                                           else airborne (eta = 0: F = alpha^2 delta)
compressed_free    "tyre force" F (rising)                contact
compressed_free    "tyre deflection" delta (falling)      airborne
airborne           "tyre deflection" delta (rising)       contact (F = alpha^2 eta delta' >= 0 there)
free / engaged     "bump stop" Xu - Xs - gap (rise/fall)  engaged / free      (only with a stop)
compression / reb. "damper" Xu' - Xs' (falling/rising)    rebound / compression (only if rho != 1)
=================  =====================================  ====================================

The state is continuous across every switch (only the right-hand side changes). Three guards:

* grazing: solve_ivp only compares signs at step points, so a function that crosses and comes back inside one
  step is missed. After each piece every watched function g and its rate g' (from the piece's own
  right-hand side) are sampled at 8 points per step on the dense output; a sign change between samples, or a
  maximum of direction*g beyond zero between two samples below it (located by brentq on g'), is a switch,
  and the earliest one wins over solve_ivp's event;
* a new piece starts ON the surface just crossed: a crossing of that same function within 1e-10 of the start
  is rounding; the piece is then stepped 1e-9 forward in the same configuration and restarted;
* simultaneous switches: at the winning time every watched function within 1e-12 (F: 1e-12 alpha^2) of zero
  and moving in its watched direction is applied as well.

Event times from solve_ivp (already brentq on the dense output) and from the grazing scan are refined once
more by brentq (xtol 1e-15) on the dense output of the piece.

Energy (per unit body mass, in units of m_s omega_s^2 d_static^2)
-----------------------------------------------------------------
Write the body equation with mass 1 and the wheel equation divided by eps, i.e. wheel mass mu = 1/eps:
with S = -(Xs - Xu) + 2 c v + B (v = Xu' - Xs'), the body feels S and the wheel -S + (T - alpha^2)/eps.
Multiplying by Xs' and Xu' and adding::

    d/dt [Xs'^2/2 + Xu'^2/(2 eps)] = -S v + Xu' (T - alpha^2)/eps
      -S v = -d/dt[(Xs - Xu)^2/2] - 2 c v^2 - d/dt[kappa (Xu - Xs - gap)_+^2 / 2]
      -alpha^2 Xu'/eps = -d/dt[alpha^2 Xu / eps]   (the static tyre load = weight of both masses; the body's
                                                    weight and the spring preload cancel)
      Xu' T/eps = (Xt' + Y') T/eps = Y' T/eps + Xt' T/eps

and Xt' T = -delta' T. With the tyre's stored energy alpha^2 delta_+^2 / (2 eps):

* contact: -delta' T = -alpha^2 delta delta' - alpha^2 eta delta'^2 = -d/dt[alpha^2 delta^2/2] - alpha^2 eta Xt'^2;
* compressed_free: T = 0, yet the stored energy alpha^2 delta^2/(2 eps) falls (delta > 0, delta' < 0): the
  carcass relaxes through its own damper, a loss alpha^2 delta (-delta')/eps = alpha^2 (1 - Xt) Xt'/eps >= 0;
* airborne: T = 0 and delta_+ = 0.

So, with E = Xs'^2/2 + Xu'^2/(2 eps) + (Xs - Xu)^2/2 + kappa (Xu - Xs - gap)_+^2/2 + alpha^2 Xu/eps
+ alpha^2 (1 - Xt)_+^2/(2 eps), over any run::

    road work  W = int Y' T / eps            (the road pushed down by T moves with Y')
    damper     D = int 2 c v^2
    tyre       Dt = int alpha^2 eta Xt'^2/eps (contact) + int alpha^2 (1 - Xt) Xt'/eps (compressed_free)
    W = D + Dt + (E(end) - E(start))

The integrals are Gauss-Legendre (10 nodes) over each step of each piece's dense output. Charging the
compressed_free relaxation to the tyre damper is a choice of bookkeeping (the tyre's stored energy is kept
a function of the state, alpha^2 delta_+^2/(2 eps)); with eta = 0 there is no compressed_free and Dt = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

TYRE_FORCE, TYRE_DEFLECTION, BUMP_STOP, DAMPER = "tyre force", "tyre deflection", "bump stop", "damper"
CONTACT, COMPRESSED_FREE, AIRBORNE = "contact", "compressed_free", "airborne"
FREE, ENGAGED = "free", "engaged"
COMPRESSION, REBOUND = "compression", "rebound"

SKIP = 1e-10  # a crossing of the function just crossed, this close to a piece's start, is rounding
STEP_OVER = 1e-9  # how far such a piece is stepped before it restarts
SIMULTANEOUS = 1e-12  # other functions this close to zero at a switch switch too
SAMPLES_PER_STEP = 8
_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)


@dataclass(frozen=True)
class Car:
    """The parameters read from any object (missing parts: none)."""

    a2: float
    eps: float
    xi: float
    y0: float
    eta: float
    gap: float
    kappa: float
    rho: float

    @property
    def has_stop(self) -> bool:
        return self.kappa != 0.0 and math.isfinite(self.gap)

    @property
    def asymmetric(self) -> bool:
        return self.rho != 1.0


def car_of(params) -> Car:
    return Car(
        a2=float(params.alpha) ** 2,
        eps=float(params.eps),
        xi=float(params.xi),
        y0=float(params.y0),
        eta=float(getattr(params, "tyre_damping", 0.0)),
        gap=float(getattr(params, "bump_stop_gap", math.inf)),
        kappa=float(getattr(params, "bump_stop_stiffness", 0.0)),
        rho=float(getattr(params, "rebound_ratio", 1.0)),
    )


class Mode(NamedTuple):
    tyre: str = CONTACT
    bump: str = FREE
    damper: str = COMPRESSION


def _road(car: Car, r: float, t):
    s, c = np.sin(r * t), np.cos(r * t)
    return car.y0 * c, -car.y0 * r * s, -car.y0 * r * r * c


def _accelerations(car: Car, r: float, mode: Mode, t, z):
    """(Xs'', Xu'', T) of the piece ``mode`` at (t, z); z may be (4,) or (4, k)."""
    xs, xu, vs, vu = z[0], z[1], z[2], z[3]
    v = vu - vs
    c = car.xi if mode.damper == COMPRESSION else car.xi * car.rho
    b = car.kappa * (xu - xs - car.gap) if mode.bump == ENGAGED else 0.0 * xs
    if mode.tyre == CONTACT:
        y, yd, _ = _road(car, r, t)
        tyre = car.a2 * ((1.0 - (xu - y)) - car.eta * (vu - yd))
    else:
        tyre = 0.0 * xs
    acc_s = -(xs - xu) + 2.0 * c * v + b
    acc_u = car.eps * (xs - xu) - 2.0 * car.eps * c * v - car.eps * b + tyre - car.a2
    return acc_s, acc_u, tyre


def rhs(params, r: float, tyre: str = CONTACT, bump: str = FREE, damper: str = COMPRESSION):
    """The right-hand side f(t, z) of one piece (labels as in the table of the module docstring)."""
    return _make_rhs(car_of(params), r, Mode(tyre, bump, damper))


def switching_function(car: Car, r: float, mode: Mode, name: str, t, z):
    """(g, g') of the switching function ``name`` at (t, z) along the piece ``mode``."""
    xs, xu, vs, vu = z[0], z[1], z[2], z[3]
    if name == BUMP_STOP:
        return xu - xs - car.gap, vu - vs
    acc_s, acc_u, _ = _accelerations(car, r, mode, t, z)
    if name == DAMPER:
        return vu - vs, acc_u - acc_s
    y, yd, ydd = _road(car, r, t)
    xt, xtd, xtdd = xu - y, vu - yd, acc_u - ydd
    if name == TYRE_DEFLECTION:
        return 1.0 - xt, -xtd
    if name == TYRE_FORCE:
        return car.a2 * ((1.0 - xt) - car.eta * xtd), car.a2 * (-xtd - car.eta * xtdd)
    raise ValueError(name)


def _scale(car: Car, name: str) -> float:
    return max(car.a2, 1.0) if name == TYRE_FORCE else 1.0


def watched(car: Car, mode: Mode):
    """[(function name, direction, part, next label)] for the piece ``mode``."""
    out = []
    if mode.tyre == CONTACT:
        out.append((TYRE_FORCE, -1.0, "tyre", None))  # next label decided at the switch
    elif mode.tyre == COMPRESSED_FREE:
        out.append((TYRE_FORCE, 1.0, "tyre", CONTACT))
        out.append((TYRE_DEFLECTION, -1.0, "tyre", AIRBORNE))
    else:
        out.append((TYRE_DEFLECTION, 1.0, "tyre", CONTACT))
    if car.has_stop:
        out.append((BUMP_STOP, 1.0, "bump", ENGAGED) if mode.bump == FREE else (BUMP_STOP, -1.0, "bump", FREE))
    if car.asymmetric:
        out.append((DAMPER, -1.0, "damper", REBOUND) if mode.damper == COMPRESSION else (DAMPER, 1.0, "damper", COMPRESSION))
    return out


def initial_mode(car: Car, r: float, t: float, z) -> Mode:
    """Labels at (t, z); on a surface the side the car moves to decides."""
    z = np.asarray(z, float)
    probe = Mode(CONTACT, FREE, COMPRESSION)
    delta, ddelta = switching_function(car, r, probe, TYRE_DEFLECTION, t, z)
    force, dforce = switching_function(car, r, probe, TYRE_FORCE, t, z)
    if delta > 0 or (delta == 0 and ddelta > 0):
        tyre = CONTACT if (force > 0 or (force == 0 and dforce > 0)) else COMPRESSED_FREE
        if car.eta == 0.0 and tyre == COMPRESSED_FREE:
            tyre = AIRBORNE
    else:
        tyre = AIRBORNE
    bump = FREE
    if car.has_stop:
        g, dg = switching_function(car, r, probe, BUMP_STOP, t, z)
        bump = ENGAGED if (g > 0 or (g == 0 and dg > 0)) else FREE
    damper = COMPRESSION
    if car.asymmetric:
        v, dv = switching_function(car, r, Mode(tyre, bump, COMPRESSION), DAMPER, t, z)
        damper = REBOUND if (v < 0 or (v == 0 and dv < 0)) else COMPRESSION
    return Mode(tyre, bump, damper)


@dataclass
class Piece:
    t0: float
    t1: float
    mode: Mode
    sol: object  # solve_ivp's OdeSolution, valid on [t0, t1]
    steps: np.ndarray  # step points inside [t0, t1]


@dataclass
class Run:
    """What ``simulate`` returns.

    events: [(time, function name, old label, new label)] in time order;
    t, z: the times (t_eval, or every step point) and the states there, z of shape (4, len(t));
    z_end: the state at t_end; time_in: {"contact", "compressed_free", "airborne": time spent};
    pieces: the pieces with their dense outputs (for checks); energy: the EnergyBalance if asked for.
    """

    events: list
    t: np.ndarray
    z: np.ndarray
    z_end: np.ndarray
    t_end: float
    time_in: dict
    pieces: list = field(repr=False)
    energy: object = None

    def __getitem__(self, key):  # dict-style access as well
        return getattr(self, key)


def _refine(g, a: float, b: float, t_guess: float) -> float:
    """brentq on g around t_guess inside [a, b]; t_guess if no bracket is found."""
    for w in (1e-12, 1e-10, 1e-8):
        lo, hi = max(a, t_guess - w), min(b, t_guess + w)
        if hi <= lo:
            continue
        glo, ghi = g(lo), g(hi)
        if glo == 0.0:
            return lo
        if ghi == 0.0:
            return hi
        if glo * ghi < 0:
            return brentq(g, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    return t_guess


def _scan(car, r, mode, sol, steps, t_from, t_to, name, direction):
    """Earliest crossing of ``name`` in ``direction`` in (t_from, t_to) from samples of the dense output."""
    if t_to <= t_from:
        return None
    knots = np.concatenate([[t_from], steps[(steps > t_from) & (steps < t_to)], [t_to]])
    frac = np.linspace(0.0, 1.0, SAMPLES_PER_STEP + 1)[:-1]
    tt = np.concatenate([(a + (b - a) * frac) for a, b in zip(knots[:-1], knots[1:])] + [[t_to]])
    zz = sol(tt)
    g, gd = switching_function(car, r, mode, name, tt, zz)
    h, hd = direction * g, direction * gd

    def hf(t):
        return direction * switching_function(car, r, mode, name, t, sol(t))[0]

    def hdf(t):
        return direction * switching_function(car, r, mode, name, t, sol(t))[1]

    for i in range(tt.size - 1):
        if h[i] < 0 <= h[i + 1]:
            return brentq(hf, tt[i], tt[i + 1], xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
        if h[i] < 0 and h[i + 1] < 0 and hd[i] > 0 > hd[i + 1]:
            tm = brentq(hdf, tt[i], tt[i + 1], xtol=1e-15, maxiter=200)
            if hf(tm) >= 0:  # a graze: up through zero and back inside one sample interval
                return brentq(hf, tt[i], tm, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    return None


def _next_tyre(car, r, mode, t, z, name):
    if mode.tyre == CONTACT:
        delta = switching_function(car, r, mode, TYRE_DEFLECTION, t, z)[0]
        return COMPRESSED_FREE if (car.eta > 0 and delta > 0) else AIRBORNE
    if mode.tyre == COMPRESSED_FREE:
        return CONTACT if name == TYRE_FORCE else AIRBORNE
    return CONTACT


def simulate(params, r: float, z0, t_end: float, t_eval=None, *, rtol=1e-12, atol=1e-14, max_step=None, energy=False, max_events=200000):
    """Integrate from tau = 0 (road phase 0) to t_end; see ``Run`` for the fields returned.

    Event labels: the tyre's "contact" / "compressed_free" / "airborne", the bump stop's "free" / "engaged",
    the damper's "compression" / "rebound". ``energy=True`` adds the EnergyBalance of the run.
    """
    car = car_of(params)
    period = 2 * math.pi / r
    max_step = period / 64 if max_step is None else max_step
    t, z = 0.0, np.asarray(z0, float).copy()
    mode = initial_mode(car, r, t, z)
    just: set = set()
    events, pieces = [], []
    while t < t_end and len(events) <= max_events:
        acts = watched(car, mode)
        f = _make_rhs(car, r, mode)
        evs = []
        for name, direction, _, _ in acts:
            ev = _make_event(car, r, mode, name)
            ev.terminal, ev.direction = True, direction
            evs.append(ev)
        sol = solve_ivp(f, (t, t_end), z, method="DOP853", rtol=rtol, atol=atol, max_step=max_step, dense_output=True, events=evs)
        if not sol.success:
            raise RuntimeError(sol.message)
        t_last = float(sol.t[-1])
        cands = []
        for k, (name, _, _, _) in enumerate(acts):
            for te in sol.t_events[k]:
                cands.append((float(te), name))
        valid = [(te, n) for te, n in cands if not (n in just and te - t < SKIP)]
        for name, direction, _, _ in acts:
            start = t + SKIP if name in just else t
            tg = _scan(car, r, mode, sol.sol, sol.t, start, t_last, name, direction)
            if tg is not None:
                valid.append((tg, name))
        if not valid and sol.status == 1:
            # solve_ivp stopped on the crossing just taken, seen again: step over it in the same piece.
            t_next = min(t + STEP_OVER, t_end)
            short = solve_ivp(f, (t, t_next), z, method="DOP853", rtol=rtol, atol=atol, dense_output=True)
            pieces.append(Piece(t, t_next, mode, short.sol, short.t))
            t, z, just = t_next, short.y[:, -1].copy(), set()
            continue
        if not valid:
            pieces.append(Piece(t, t_last, mode, sol.sol, sol.t))
            t, z = t_last, sol.y[:, -1].copy()
            break
        te, first = min(valid)
        g_first = _make_event(car, r, mode, first, sol.sol)
        te = _refine(g_first, t, t_last, te)
        ze = sol.sol(te) if te < t_last else sol.y[:, -1].copy()
        switched = []
        for name, direction, part, nxt in acts:
            g, gd = switching_function(car, r, mode, name, te, ze)
            if name == first or (abs(g) <= SIMULTANEOUS * _scale(car, name) and direction * gd >= 0 and not (name in just and te - t < SKIP)):
                switched.append((name, part, nxt))
        pieces.append(Piece(t, te, mode, sol.sol, sol.t[sol.t <= te]))
        new = dict(tyre=mode.tyre, bump=mode.bump, damper=mode.damper)
        tyre_done = False
        for name, part, nxt in switched:
            if part == "tyre":
                if tyre_done:
                    continue
                tyre_done = True
                nxt = _next_tyre(car, r, mode, te, ze, name)
            events.append((te, name, getattr(mode, part), nxt))
            new[part] = nxt
        mode = Mode(**new)
        t, z, just = te, np.asarray(ze, float).copy(), {n for n, _, _ in switched}
        if tyre_done and car.eta == 0.0:  # F = alpha^2 delta: both count as just crossed
            just |= {TYRE_FORCE, TYRE_DEFLECTION}
    if t < t_end:
        raise RuntimeError(f"simulate: more than {max_events} events before t = {t_end}")
    return _collect(car, r, pieces, events, z, t_end, t_eval, energy)


def _make_rhs(car, r, mode):
    def f(t, z):
        acc_s, acc_u, _ = _accelerations(car, r, mode, t, z)
        return np.array([z[2], z[3], acc_s, acc_u])

    return f


def _make_event(car, r, mode, name, sol=None):
    return _Event(car, r, mode, name, sol)


class _Event:
    """g(t, z) for solve_ivp's events; g(t) on a piece's dense output when built with ``sol``."""

    def __init__(self, car, r, mode, name, sol=None):
        self.car, self.r, self.mode, self.name, self.sol = car, r, mode, name, sol

    def __call__(self, t, z=None):
        if z is None:
            z = self.sol(t)
        return float(switching_function(self.car, self.r, self.mode, self.name, t, z)[0])


def _collect(car, r, pieces, events, z_end, t_end, t_eval, energy):
    if t_eval is None:
        ts = np.unique(np.concatenate([p.steps for p in pieces] + [[p.t1] for p in pieces]))
    else:
        ts = np.asarray(t_eval, float)
    zs = np.full((4, ts.size), np.nan)
    time_in = {CONTACT: 0.0, COMPRESSED_FREE: 0.0, AIRBORNE: 0.0}
    for p in pieces:
        inside = (ts >= p.t0) & (ts <= p.t1)
        if inside.any():
            zs[:, inside] = p.sol(ts[inside])
        time_in[p.mode.tyre] += p.t1 - p.t0
    run = Run(events=events, t=ts, z=zs, z_end=np.asarray(z_end, float), t_end=t_end, time_in=time_in, pieces=pieces)
    if energy:
        run.energy = _energy(car, r, pieces)
    return run


class EnergyBalance(NamedTuple):
    """Over a run: W (road work) = D (main damper) + Dt (tyre damper, with the compressed_free relaxation) + dE."""

    road_work: float
    damper_dissipation: float
    tyre_dissipation: float
    stored_change: float

    @property
    def residual(self) -> float:
        return self.road_work - self.damper_dissipation - self.tyre_dissipation - self.stored_change


def stored_energy(params_or_car, r: float, t, z) -> float:
    """E of the module docstring at (t, z)."""
    car = params_or_car if isinstance(params_or_car, Car) else car_of(params_or_car)
    xs, xu, vs, vu = (float(v) for v in z)
    y = car.y0 * math.cos(r * t)
    e = 0.5 * vs * vs + 0.5 * vu * vu / car.eps + 0.5 * (xs - xu) ** 2 + car.a2 * xu / car.eps
    if car.has_stop:
        e += 0.5 * car.kappa * max(xu - xs - car.gap, 0.0) ** 2
    e += 0.5 * car.a2 * max(1.0 - (xu - y), 0.0) ** 2 / car.eps
    return e


def powers(car: Car, r: float, mode: Mode, t, z):
    """(road power, damper power, tyre-damper power) along the piece ``mode``."""
    xs, xu, vs, vu = z[0], z[1], z[2], z[3]
    v = vu - vs
    c = car.xi if mode.damper == COMPRESSION else car.xi * car.rho
    _, _, tyre = _accelerations(car, r, mode, t, z)
    y, yd, _ = _road(car, r, t)
    xt, xtd = xu - y, vu - yd
    road = yd * tyre / car.eps
    damper = 2.0 * c * v * v
    if mode.tyre == CONTACT:
        loss = car.a2 * car.eta * xtd * xtd / car.eps
    elif mode.tyre == COMPRESSED_FREE:
        loss = car.a2 * (1.0 - xt) * xtd / car.eps
    else:
        loss = 0.0 * xs
    return road, damper, loss


def _energy(car, r, pieces) -> EnergyBalance:
    total = np.zeros(3)
    for p in pieces:
        if p.t1 <= p.t0:
            continue
        knots = np.concatenate([[p.t0], p.steps[(p.steps > p.t0) & (p.steps < p.t1)], [p.t1]])
        a, b = knots[:-1], knots[1:]
        half = 0.5 * (b - a)
        tt = (0.5 * (a + b))[:, None] + half[:, None] * _GL_X[None, :]
        zz = p.sol(tt.ravel())
        for k, pw in enumerate(powers(car, r, p.mode, tt.ravel(), zz)):
            total[k] += float(np.sum((np.asarray(pw).reshape(tt.shape) * _GL_W[None, :]).sum(axis=1) * half))
    first, last = pieces[0], pieces[-1]
    de = stored_energy(car, r, last.t1, last.sol(last.t1)) - stored_energy(car, r, first.t0, first.sol(first.t0))
    return EnergyBalance(float(total[0]), float(total[1]), float(total[2]), float(de))


def energy_balance(params, r: float, z0, periods: int) -> EnergyBalance:
    """(road work, damper dissipation, tyre-damper dissipation, change of stored energy) over ``periods`` periods."""
    return simulate(params, r, z0, periods * 2 * math.pi / r, energy=True).energy


def poincare(params, r: float, z0, periods: int, **kw) -> np.ndarray:
    """States at tau = T, 2T, ..., periods T from z0 at tau = 0: (periods, 4)."""
    period = 2 * math.pi / r
    run = simulate(params, r, z0, periods * period, period * np.arange(1, periods + 1), **kw)
    return run.z.T


@dataclass
class PeriodicOrbit:
    """z: the state at tau = 0 of the orbit; residual: |P^n(z) - z|; multipliers: eigenvalues of dP^n."""

    z: np.ndarray
    residual: float
    iterations: int
    multipliers: np.ndarray


def newton_periodic(params, r: float, z_guess, n_periods: int = 1, *, tol=1e-10, max_iter=40, h=1e-6) -> PeriodicOrbit:
    """Newton on z -> P^n(z) - z, the Jacobian by central differences of this reference."""
    t_end = n_periods * 2 * math.pi / r

    def flow(z):
        return simulate(params, r, z, t_end).z_end

    z = np.asarray(z_guess, float).copy()
    for it in range(max_iter + 1):
        res = flow(z) - z
        norm = float(np.max(np.abs(res)))
        jac = np.empty((4, 4))
        if norm < tol:
            for j in range(4):
                dz = np.zeros(4)
                dz[j] = h * (1 + abs(z[j]))
                jac[:, j] = (flow(z + dz) - flow(z - dz)) / (2 * dz[j])
            return PeriodicOrbit(z, norm, it, np.linalg.eigvals(jac))
        for j in range(4):
            dz = np.zeros(4)
            dz[j] = h * (1 + abs(z[j]))
            jac[:, j] = (flow(z + dz) - flow(z - dz)) / (2 * dz[j]) - (j == np.arange(4))
        step = np.linalg.solve(jac, -res)
        z = z + step
    raise RuntimeError(f"newton_periodic: no convergence, |residual| {norm:.3g}")
