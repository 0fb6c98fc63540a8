"""Independent reference implementations for the tests.

Nothing here imports qcsep: each function is written from the paper's printed formulas
or from first principles, so a test that compares qcsep against it can fail.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq


def eq5_printed(r, alpha, eps, xi):
    """|Xt/Y0|^2 exactly as printed in the paper, eq. (5), with its Z1 and Z2."""
    r = np.asarray(r, dtype=float)
    z1 = r**2 * (r**2 - alpha**2) + (alpha**2 - (1 + eps) * r**2)
    z2 = 2 * r * xi * (alpha**2 - (1 + eps) * r**2)
    top = 4 * xi**2 * r**2 * (eps + 1) ** 2 + (r**2 - 1) ** 2 + eps**2 - 2 * eps * (r**2 - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return top / (z1**2 + z2**2) * r**4


def amplitude_by_linear_solve(r, alpha, eps, xi, with_condition=False):
    """|Xt/Y0| from a complex 2x2 linear solve of eqs. (1)-(2) with Y = exp(i r tau).

    With ``with_condition``, also return the condition number of the system.
    """
    d = 1 + 2j * xi * r
    m = np.array([[-(r**2) + d, -d], [-eps * d, -(r**2) + eps * d + alpha**2]], dtype=complex)
    xs, xu = np.linalg.solve(m, np.array([0.0, alpha**2], dtype=complex))
    if with_condition:
        return abs(xu - 1.0), np.linalg.cond(m)
    return abs(xu - 1.0)


def separation_points_brute_force(alpha, eps, xi, y0=1.0, r_max=None, n=40_000):
    """Roots of y0^2 * eq5 - 1 by a sign-change scan on a log grid plus brentq.

    Returns the roots and the grid (so a caller can judge what a scan of this
    resolution can resolve).
    """
    if r_max is None:
        # Beyond the last root the sign of y0^2 |Xt/Y0|^2 - 1 is fixed; the roots in
        # s = r^2 are bounded by the Cauchy bound of the separation polynomial, which
        # is below this generous estimate for the Table 1 ranges and beyond.
        r_max = 10.0 * (1 + alpha + eps) / max(abs(y0**2 - 1), 1e-3) ** 0.5 + 10.0
    grid = np.geomspace(1e-4, r_max, n)

    def g(r):
        return y0**2 * eq5_printed(r, alpha, eps, xi) - 1.0

    values = g(grid)
    finite = np.isfinite(values)
    sign = np.sign(values)
    idx = np.nonzero(finite[:-1] & finite[1:] & (sign[:-1] * sign[1:] < 0))[0]
    roots = [brentq(g, grid[i], grid[i + 1], xtol=1e-15, rtol=1e-15, maxiter=200) for i in idx]
    return np.array(roots), grid
