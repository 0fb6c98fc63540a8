"""How large a contraction certificate for hopping orbits could be: a sizing estimate, not a proof.

Command: ``PYTHONPATH=. python bench/size_hopping_certificate.py`` (about a minute; not one of the
bench_*.py that ``make bench`` runs: it has no target). For period-1 hopping orbits of the
(5, 4, 0.2) sweep it prints the radius a second-order remainder bound would certify, next to where the reach rule stops today (``CLOSE_IN`` times the start's deviation), and
checks in the independent reference (tests/switching_reference.py) that deviations of 1, 100 and
10^4 times that radius converge. The constants are taken on a dense grid (6000 points a period),
so the radius is an estimate of what a rigorous, compiled version would certify, not a bound.

The argument (physical coordinates, max norms; e = x - x* the deviation from the orbit x*):

* The tire force is ``-alpha^2 (1 + min(g, 0))`` with ``g = Xt - 1``, so exactly
  ``e' = A(t) e - alpha^2 e_4 rho(t)`` with A(t) the orbit's mode and
  ``rho = min(g* + e_2, 0) - min(g*, 0) - [g* < 0] e_2``; ``|rho| <= (|e_2| - |g*|)_+``.
* Over one period, with ``eps = sup |e_2|``: ``int |rho| <= I(eps) = int (eps - |g*|)_+ <= W eps^2``,
  W the sum of 1/|g*'| over the orbit's transversal switches, while eps stays below ``eps_max``
  (the smallest |g*| at an extremum that is not a switch: no new switch can appear).
* ``eps <= G |e0| + H W eps^2`` (G = sup |row 2 of Phi(s)|_1, H = alpha^2 sup |Phi(s, sigma)_{2,4}|), so by
  continuity ``eps <= 2 G |e0|`` when ``4 H W G |e0| <= 1`` and ``2 G |e0| <= eps_max``; then the
  one-period remainder ``R = P(x* + e0) - x* - J e0`` has ``|R| <= C |e0|^2``, ``C = 4 B W G^2``
  (B = alpha^2 sup_sigma |Phi(T, sigma) e_4|).
* In the adapted norm ``|e|_* = sup_p |J^p e| / lam^p`` (lam between the largest multiplier and 1;
  ``|e| <= |e|_* <= K |e|``) ``|J e|_* <= lam |e|_*``, so ``|e1|_* <= lam |e0|_* + K C |e0|_*^2``: the ball
  ``|e|_* <= rho_* = min((1 - lam) / (2 K C), 1 / (4 H W G), eps_max / (2 G))`` is invariant and the
  motion in it converges to the orbit (rate (1 + lam) / 2). In the plain norm: ``|e| <= rho_* / K``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.linalg import expm

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from switching_reference import poincare, reference  # noqa: E402

from qcsep import Suspension, frequency_sweep  # noqa: E402

CLOSE_IN = 1e-3  # qcsep.switching._shooting_kernels.CLOSE_IN (not imported: that loads the compiled kernels' module)


def constants(car: Suspension, r: float, z: np.ndarray, points: int = 6000) -> dict:
    """The certificate's constants for the period-1 orbit through z (dense grid, see the module docstring)."""
    a2, eps, xi, y0 = car.alpha**2, car.eps, car.xi, car.y0
    period = 2 * math.pi / r
    t = np.linspace(0, period, points + 1)
    states, _, _ = reference(car, r, z, period, t)
    g = states[1] - y0 * np.cos(r * t) - 1.0
    rate = states[3] + y0 * r * np.sin(r * t)
    flight = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-1, 1, -2 * xi, 2 * xi], [eps, -eps, 2 * eps * xi, -2 * eps * xi]], float)
    contact = flight.copy()
    contact[3, 1] -= a2
    step_c, step_f = expm(contact * period / points), expm(flight * period / points)
    phis = [np.eye(4)]
    for k in range(points):
        phis.append((step_c if g[k] + g[k + 1] < 0 else step_f) @ phis[-1])
    phi = np.array(phis)
    jac = phi[-1]
    col = np.linalg.inv(phi)[:, :, 3]  # Phi(sigma)^-1 e_4
    big_g = float(np.abs(phi[:, 1, :]).sum(axis=1).max())
    big_b = a2 * float(np.abs(jac @ col.T).max())
    sub = slice(None, None, max(1, points // 600))
    big_h = a2 * float(np.abs(np.tril(phi[sub, 1, :] @ col[sub].T)).max())
    sign = np.sign(g)
    w = sum(1.0 / abs(0.5 * (rate[k] + rate[k + 1])) for k in np.flatnonzero(sign[:-1] != sign[1:]))
    extrema = np.flatnonzero(np.sign(rate[:-1]) != np.sign(rate[1:]))
    eps_max = min([abs(float(g[k])) for k in extrema] + [math.inf])
    mult = float(np.abs(np.linalg.eigvals(jac)).max())
    lam = 0.5 * (1.0 + mult)
    gain, power = 1.0, np.eye(4)
    for p in range(1, 4000):
        power = jac @ power
        q = float(np.abs(power).sum(axis=1).max()) / lam**p
        gain = max(gain, q)
        if q <= 1.0:
            break
    c = 4 * big_b * w * big_g**2
    rho_star = min((1 - lam) / (2 * gain * c), 1 / (4 * big_h * w * big_g), eps_max / (2 * big_g))
    return dict(mult=mult, K=gain, G=big_g, H=big_h, B=big_b, W=w, eps_max=eps_max, C=c, radius=rho_star / gain)


def main() -> None:
    car = Suspension(5.0, 4.0, 0.2)
    sweep = frequency_sweep(car, np.linspace(0.1, 10, 200), progress=False)
    hopping = np.flatnonzero((sweep.flight_fraction > 0) & (sweep.period_multiple == 1))
    rng = np.random.default_rng(0)
    for k in hopping[:: max(1, hopping.size // 3)][:3]:
        r, z = float(sweep.r[k]), sweep.state[k]
        d0 = float(np.abs(sweep.state[k] - sweep.state[k - 1]).max())  # about the deviation a sweep starts with
        c = constants(car, r, z)
        print(
            f"r = {r:.3f}, flight {sweep.flight_fraction[k]:.3f}, multiplier {c['mult']:.3f}: K {c['K']:.1f}, G {c['G']:.2f}, "
            f"H {c['H']:.2f}, B {c['B']:.1f}, W {c['W']:.2f}, eps_max {c['eps_max']:.3g}, C {c['C']:.3g}; certified radius "
            f"{c['radius']:.3g}, where the reach rule stops now (CLOSE_IN x the start's deviation ~{d0:.3g}) {CLOSE_IN * d0:.3g}"
        )
        for factor in (1.0, 1e2, 1e4):
            size, converged = factor * c["radius"], True
            for _ in range(2):
                e = rng.uniform(-1, 1, 4)
                dev = np.abs(poincare(car, r, z + e * size / np.abs(e).max(), 30) - z).max(axis=1)
                converged &= bool(dev[-1] < 0.2 * size and dev.max() < 50 * size)
            print(
                f"    {factor:g} x the radius, 2 random directions, 30 periods in the reference: {'converges' if converged else 'NOT seen to converge'}"
            )


if __name__ == "__main__":
    main()
