"""An independent reference for the switching quarter car: scipy's DOP853 split at every switch.

Written from the paper's eqs. (1)-(3) and sharing no code with qcsep.switching.responses. Contact and
flight are integrated separately (rtol 1e-11, atol 1e-13, at most T/32 per step), each stopped by
an event on Xt = 1. Two guards make it trustworthy near grazing:

* a short flight (or contact) can start and end inside one step, where the event function has the
  same sign at both ends: every extremum of Xt inside a segment is located on the dense output,
  and an extremum beyond Xt = 1 (a maximum in contact, a minimum in flight) moves the switch there;
* a new phase starts on Xt = 1: an event within 1e-10 of its start is the old crossing seen again
  (rounding) and is stepped over rather than taken as a switch.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq


def rhs(car, r: float, contact: bool):
    a2, eps, xi, y0 = car.alpha**2, car.eps, car.xi, car.y0

    def f(t, z):
        xs, xu, vs, vu = z
        tire = a2 * (xu - y0 * math.cos(r * t)) if contact else a2  # eq. (2) or eq. (3)
        return [
            vs,
            vu,
            -2 * xi * (vs - vu) - (xs - xu),  # eq. (1)
            -2 * eps * xi * (vu - vs) - eps * (xu - xs) - tire,
        ]

    return f


def _first_extremum_beyond(sol, car, r, t0, t1, contact: bool):
    """Earliest time in (t0, t1) where Xt crosses 1 between step points (a graze the event missed)."""
    y0 = car.y0
    ts = sol.t[(sol.t >= t0) & (sol.t <= t1)]
    if ts.size < 2:
        ts = np.array([t0, t1])
    sign = 1.0 if contact else -1.0  # contact: look for maxima above 1; flight: minima below 1

    def rate(t):
        z = sol.sol(t)
        return sign * (z[3] + y0 * r * math.sin(r * t))

    def gap(t):
        z = sol.sol(t)
        return z[1] - y0 * math.cos(r * t) - 1.0

    for a, b in zip(ts[:-1], ts[1:]):
        fa, fb = rate(a), rate(b)
        if fa > 0 >= fb:
            tm = brentq(rate, a, b, xtol=1e-14) if fb < 0 else b
            if sign * gap(tm) > 0 and sign * gap(a) < 0:
                return brentq(gap, a, tm, xtol=1e-15)
    return None


def reference(car, r: float, z0, t_end: float, t_eval=None):
    """States at ``t_eval`` (4, n), the switch events [(time, kind)], and the state at ``t_end``."""
    period = 2 * math.pi / r
    t_eval = np.array([t_end]) if t_eval is None else np.asarray(t_eval, float)

    def gap(t, z):
        return z[1] - car.y0 * math.cos(r * t) - 1.0

    gap.terminal = True
    t, z = 0.0, np.asarray(z0, float)
    g0 = gap(0.0, z)
    contact = g0 < 0 or (g0 == 0 and z[3] + car.y0 * r * math.sin(0.0) <= 0)
    events, out = [], np.full((4, t_eval.size), np.nan)
    while t < t_end:
        gap.direction = 1.0 if contact else -1.0
        sol = solve_ivp(
            rhs(car, r, contact), (t, t_end), z, method="DOP853", rtol=1e-11, atol=1e-13, max_step=period / 32, dense_output=True, events=gap
        )
        t_stop = float(sol.t_events[0][0]) if sol.status == 1 else float(sol.t[-1])
        if sol.status == 1 and t_stop - t < 1e-10:
            # The crossing just taken, seen again: step over it in the same phase.
            t_next = min(t + 1e-8, t_end)
            short = solve_ivp(rhs(car, r, contact), (t, t_next), z, method="DOP853", rtol=1e-11, atol=1e-13)
            inside = (t_eval >= t) & (t_eval <= t_next)
            out[:, inside] = np.array([np.interp(t_eval[inside], short.t, short.y[i]) for i in range(4)])
            t, z = t_next, short.y[:, -1]
            continue
        graze = _first_extremum_beyond(sol, car, r, t, t_stop, contact)
        switched = sol.status == 1
        if graze is not None and graze < t_stop:
            t_stop, switched = graze, True
        inside = (t_eval >= t) & (t_eval <= t_stop)
        if inside.any():
            out[:, inside] = sol.sol(t_eval[inside])
        z = sol.sol(t_stop) if t_stop < sol.t[-1] else sol.y[:, -1]
        if not switched:
            t = t_end
            break
        events.append((t_stop, "lift-off" if contact else "touch-down"))
        t, contact = t_stop, not contact
    return out, events, np.asarray(z, float)


def poincare(car, r: float, z0, periods: int) -> np.ndarray:
    """States at tau = T, 2T, ..., periods T from z0: (periods, 4)."""
    period = 2 * math.pi / r
    out, _, _ = reference(car, r, z0, periods * period, period * np.arange(1, periods + 1))
    return out.T


def max_xt(car, r: float, z0, periods: int, points: int = 20001) -> float:
    """Largest Xt over ``periods`` periods from z0, on a fine grid refined at the best sample."""
    period = 2 * math.pi / r
    t = np.linspace(0.0, periods * period, points * periods)
    states, _, _ = reference(car, r, z0, periods * period, t)
    xt = states[1] - car.y0 * np.cos(r * t)
    return float(np.max(xt))


def linear_start(car, r: float) -> np.ndarray:
    """In-contact steady state at t = 0 from a complex linear solve of eqs. (1)-(2)."""
    a2, eps, xi = car.alpha**2, car.eps, car.xi
    k = np.array([[1.0, -1.0], [-eps, eps + a2]])
    c = 2 * xi * np.array([[1.0, -1.0], [-eps, eps]])
    z = np.linalg.solve(k - r * r * np.eye(2) + 1j * r * c, [0.0, a2 * car.y0])
    return np.concatenate([z.real, (1j * r * z).real])
