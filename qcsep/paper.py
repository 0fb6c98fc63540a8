"""Every number the paper states, against the value computed from its own eq. (5).

The paper ("Limitation of the tire-road contact") gives its results as numbers read off
its figures, to one decimal. :func:`paper_checks` recomputes each of them exactly and says
whether the two agree within that reading precision. Two statements do not agree with
the paper's own eq. (5): the point P of Fig. 4 and the third intersection r3 of Fig. 5.

The parameter values of Figs. 2 and 3 are not printed in the paper; (alpha, eps, xi) =
(6, 4, 0.4) and (4, 4, 0.4) are inferred from its text (Fig. 4 uses eps = 4, xi = 0.4 and
Fig. 3 "decreases the stiffness ratio" from alpha = 6) and reproduce its separation points.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from qcsep import linear
from qcsep._validate import check_parameter, check_parameter_array, check_real
from qcsep.suspension import Suspension

__all__ = [
    "PaperCheck",
    "paper_checks",
    "READING_PRECISION",
    "FIGURE_PARAMETERS",
    "FIG2",
    "FIG3",
    "FIG4",
    "FIG5",
    "FIG6",
    "PAPER_FIG5_POINTS",
    "LOW_DAMPING",
    "printed_eq5",
    "printed_eq5_roots",
]

# The paper reads values off its figures to one decimal; a computed value that differs by
# up to one unit of that last digit counts as agreeing (r2 = 1.07 is printed as 1.0).
READING_PRECISION = 0.1

# The parameters of each figure; Figs. 2-3 inferred (see the module
# docstring). qcsep.plots draws the paper's figures with these.
FIG2 = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
FIG3 = dict(alpha=4.0, alpha_ref=6.0, eps=4.0, xi=0.4, y0=1.0)  # alpha_ref: Fig. 2's car, for S1
FIG4 = dict(eps=4.0, xi=0.4, y0=1.0, r=3.0, alpha=2.0)  # the design point P(r = 3, alpha = 2)
FIG5 = dict(alpha=2.0, eps=4.0, xi=0.2, y0=1.0)
FIG6: dict[str, Any] = dict(xi=0.3, eps_values=(2.0, 4.0, 8.0, 12.0, 20.0))
#: The notebooks' low-damping demo car (not the paper's): a soft tire, a heavy body and little damping, so the
#: switching model shows what eq. (5) cannot: a bistable band of the hopping wheel below r = 0.6
#: (hysteresis, notebooks 11-12) and a period-7 orbit at r = 4.3 (the bifurcation diagram).
LOW_DAMPING = dict(alpha=3.0, eps=8.0, xi=0.08, y0=1.0)
#: r1, r2, r3 of Fig. 5 as printed; eq. (5) gives 0.55108, 1.07009, 2.39817.
PAPER_FIG5_POINTS = (0.6, 1.0, 2.6)

# (alpha, eps, xi) of each figure's car.
FIGURE_PARAMETERS = {
    "Fig. 2": Suspension(**FIG2),
    "Fig. 3": Suspension(FIG3["alpha"], FIG3["eps"], FIG3["xi"], FIG3["y0"]),
    "Fig. 4": Suspension(FIG4["alpha"], FIG4["eps"], FIG4["xi"], FIG4["y0"]),
    "Fig. 5": Suspension(**FIG5),
}


class PaperCheck(NamedTuple):
    """One statement of the paper and what eq. (5) gives for it."""

    figure: str
    quantity: str
    paper: str
    computed: str
    agrees: bool
    note: str

    def __str__(self) -> str:
        verdict = "agrees" if self.agrees else "DISAGREES"
        return f"{self.figure:7s} {self.quantity:34s} paper {self.paper:>14s}  computed {self.computed:>22s}  {verdict}"


def _close(computed: float, paper: float) -> bool:
    return abs(computed - paper) <= READING_PRECISION + 1e-12


def paper_checks() -> list[PaperCheck]:
    """Recompute every number the paper states.

    Returns
    -------
    list of PaperCheck
        One entry per statement, in the paper's order, with the computed value and
        whether it agrees within the paper's reading precision (``READING_PRECISION``).

    Examples
    --------
    >>> checks = paper_checks()
    >>> [c.quantity for c in checks if not c.agrees]
    ['P(r = 3, alpha = 2) in contact', 'r3 (alpha = 2)']
    """
    checks: list[PaperCheck] = []

    (s_fig2,) = linear.separation_points(FIGURE_PARAMETERS["Fig. 2"])
    checks.append(
        PaperCheck("Fig. 2", "separation point S", "r = 4.4", f"r = {s_fig2:.5f}", _close(s_fig2, 4.4), "alpha = 6, eps = 4, xi = 0.4 (inferred)")
    )

    (s2,) = linear.separation_points(FIGURE_PARAMETERS["Fig. 3"])
    checks.append(
        PaperCheck(
            "Fig. 3", "S2 (alpha = 4)", "r = 3.0", f"r = {s2:.5f}", _close(s2, 3.0), "lower stiffness ratio separates earlier (S1 = S of Fig. 2)"
        )
    )

    p_car = FIGURE_PARAMETERS["Fig. 4"]
    p_amp = float(linear.relative_amplitude(p_car, 3.0))
    xi_all = np.linspace(0.0, 2.0, 2001)
    separated_for_all_xi = bool(np.all(linear.is_separated(3.0, 2.0, eps=4.0, xi=xi_all)))
    alpha_b = float(linear.separation_boundary(3.0, 4.0, xi=0.4))
    checks.append(
        PaperCheck(
            "Fig. 4",
            "P(r = 3, alpha = 2) in contact",
            "in contact",
            f"|Xt| = {p_amp:.3f}: separated",
            p_amp < 1,
            f"alpha_b(3) = {alpha_b:.4f} > 2, and P separates for every xi in [0, 2]: {separated_for_all_xi}",
        )
    )

    fig5 = FIGURE_PARAMETERS["Fig. 5"]
    points = linear.separation_points(fig5)
    for name, paper, value in zip(("r1", "r2", "r3"), PAPER_FIG5_POINTS, points):
        note = ""
        if name == "r3":
            # Which stiffness ratio would put the third separation point at the paper's 2.6?
            alpha_26 = float(linear.separation_boundary(2.6, fig5.eps, xi=fig5.xi))
            note = f"r = 2.6 lies on the boundary of alpha = {alpha_26:.4f}, not 2"
        checks.append(PaperCheck("Fig. 5", f"{name} (alpha = 2)", f"r = {paper:.1f}", f"r = {value:.5f}", _close(value, paper), note))

    # The mass ratio at which xi_c(eps) = 0.3 (xi_c grows with eps): 5.25.
    eps_split = float(linear.critical_mass_ratio(FIG6["xi"]))
    two_branches = [bool(float(linear.critical_damping(e)) > FIG6["xi"]) for e in FIG6["eps_values"]]
    checks.append(
        PaperCheck(
            "Fig. 6",
            "two branches at xi = 0.3",
            "series of curves",
            f"for eps > {eps_split:.5f}",
            two_branches == [False, False, True, True, True],
            f"two branches where xi_c(eps) > 0.3; for eps = 2, 4, 8, 12, 20: {two_branches}",
        )
    )

    first = [float(linear.separation_points(Suspension(a, 4.0, 0.4))[0]) for a in (2.0, 4.0, 6.0, 8.0, 10.0)]
    checks.append(
        PaperCheck(
            "Sec. 4",
            "stiffer tire widens the contact zone",
            "yes",
            "yes" if np.all(np.diff(first) > 0) else "no",
            bool(np.all(np.diff(first) > 0)),
            "first separation point for alpha = 2, 4, 6, 8, 10 (eps 4, xi 0.4): " + ", ".join(f"{v:.3f}" for v in first),
        )
    )
    return checks


def printed_eq5(r, alpha: float | np.ndarray, eps: float | np.ndarray, xi: float | np.ndarray) -> np.ndarray:
    """|Xt/Y0|^2 exactly as the paper prints eq. (5), with its Z1 and Z2 (not :mod:`qcsep.linear`).

    The notebooks check :mod:`qcsep.linear` against this independent transcription.

    Parameters
    ----------
    r : float or array_like
        Frequency ratio, >= 0.
    alpha, eps, xi : float or array_like
        Stiffness ratio (> 0), mass ratio (> 0), damping ratio (>= 0); all four broadcast.

    Returns
    -------
    numpy.ndarray
        ``inf`` at an undamped resonance.

    Examples
    --------
    >>> round(float(np.sqrt(printed_eq5(3.0, 2, 4, 0.4))), 5)  # |Xt| at the paper's P
    1.15598
    """
    r, alpha, eps, xi = (check_parameter_array(name, value) for name, value in (("r", r), ("alpha", alpha), ("eps", eps), ("xi", xi)))
    z1 = r**2 * (r**2 - alpha**2) + (alpha**2 - (1 + eps) * r**2)
    z2 = 2 * r * xi * (alpha**2 - (1 + eps) * r**2)
    top = 4 * xi**2 * r**2 * (eps + 1) ** 2 + (r**2 - 1) ** 2 + eps**2 - 2 * eps * (r**2 - 1)
    with np.errstate(divide="ignore", invalid="ignore"):  # an undamped resonance gives inf
        return top * r**4 / (z1**2 + z2**2)


def printed_eq5_roots(alpha: float, eps: float, xi: float, y0: float = 1.0, *, r_max: float = 60.0) -> np.ndarray:
    """Every r in (0, r_max] where y0^2 |Xt/Y0|^2 = 1 in the printed eq. (5): a scan and brentq.

    Independent of :func:`qcsep.separation_points` (no polynomial, no sympy): a sign-change
    scan on 60 001 log-spaced points from 1e-3 to ``r_max``, each bracket refined by brentq.
    Roots closer together than the scan's spacing can be missed; the notebooks' cars are far
    from that.

    Parameters
    ----------
    alpha, eps, xi : float
        The car.
    y0 : float, default 1
        Road amplitude (static tire deflections), > 0.
    r_max : float, default 60
        End of the scan, > 0.

    Returns
    -------
    numpy.ndarray
        Ascending roots.

    Examples
    --------
    >>> printed_eq5_roots(2, 4, 0.2).round(5)
    array([0.55108, 1.07009, 2.39817])
    """
    y0 = check_parameter("y0", y0)
    r_max = check_real("r_max", r_max, lower=1e-3, inclusive=False)

    def excess(r):
        return y0**2 * printed_eq5(r, alpha, eps, xi) - 1.0

    grid = np.geomspace(1e-3, r_max, 60001)
    values = excess(grid)
    finite = np.isfinite(values)
    brackets = np.nonzero(finite[:-1] & finite[1:] & (np.sign(values[:-1]) * np.sign(values[1:]) < 0))[0]
    from scipy.optimize import brentq  # here, not at import: scipy.optimize takes a third of a second to load

    return np.array([brentq(lambda r: float(excess(r)), grid[i], grid[i + 1], xtol=1e-13) for i in brackets])
