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

from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from qcsep import linear
from qcsep.suspension import Suspension

__all__ = ["PaperCheck", "paper_checks", "READING_PRECISION", "FIGURE_PARAMETERS"]

# The paper reads values off its figures to one decimal; a computed value that differs by
# up to one unit of that last digit counts as agreeing (r2 = 1.07 is printed as 1.0).
READING_PRECISION = 0.1

# (alpha, eps, xi) of each figure's car; Figs. 2-3 inferred (see the module docstring).
FIGURE_PARAMETERS = {
    "Fig. 2": Suspension(alpha=6.0, eps=4.0, xi=0.4),
    "Fig. 3": Suspension(alpha=4.0, eps=4.0, xi=0.4),
    "Fig. 4": Suspension(alpha=2.0, eps=4.0, xi=0.4),  # the point P(r = 3, alpha = 2)
    "Fig. 5": Suspension(alpha=2.0, eps=4.0, xi=0.2),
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
    checks.append(PaperCheck("Fig. 2", "separation point S", "r = 4.4", f"r = {s_fig2:.5f}",
                             _close(s_fig2, 4.4), "alpha = 6, eps = 4, xi = 0.4 (inferred)"))

    (s2,) = linear.separation_points(FIGURE_PARAMETERS["Fig. 3"])
    checks.append(PaperCheck("Fig. 3", "S2 (alpha = 4)", "r = 3.0", f"r = {s2:.5f}", _close(s2, 3.0),
                             "lower stiffness ratio separates earlier (S1 = S of Fig. 2)"))

    p_car = FIGURE_PARAMETERS["Fig. 4"]
    p_amp = float(linear.relative_amplitude(3.0, p_car))
    xi_all = np.linspace(0.0, 2.0, 2001)
    separated_for_all_xi = bool(np.all(linear.is_separated(3.0, 2.0, 4.0, xi_all)))
    alpha_b = float(linear.separation_boundary(3.0, 4.0, 0.4))
    checks.append(PaperCheck(
        "Fig. 4", "P(r = 3, alpha = 2) in contact", "in contact", f"|Xt| = {p_amp:.3f}: separated",
        p_amp < 1,
        f"alpha_b(3) = {alpha_b:.4f} > 2, and P separates for every xi in [0, 2]: {separated_for_all_xi}",
    ))

    fig5 = FIGURE_PARAMETERS["Fig. 5"]
    points = linear.separation_points(fig5)
    for name, paper, value in zip(("r1", "r2", "r3"), (0.6, 1.0, 2.6), points):
        note = ""
        if name == "r3":
            # Which stiffness ratio would put the third separation point at the paper's 2.6?
            alpha_26 = float(linear.separation_boundary(2.6, fig5.eps, fig5.xi))
            note = f"r = 2.6 lies on the boundary of alpha = {alpha_26:.4f}, not 2"
        checks.append(PaperCheck("Fig. 5", f"{name} (alpha = 2)", f"r = {paper:.1f}", f"r = {value:.5f}",
                                 _close(value, paper), note))

    # The mass ratio at which xi_c(eps) = 0.3 (xi_c grows with eps): 5.25 in closed form.
    eps_split = brentq(lambda e: float(linear.critical_damping(e)) - 0.3, 2.0, 20.0, xtol=1e-12)
    two_branches = [bool(float(linear.critical_damping(e)) > 0.3) for e in (2.0, 4.0, 8.0, 12.0, 20.0)]
    checks.append(PaperCheck(
        "Fig. 6", "two branches at xi = 0.3", "series of curves", f"for eps > {eps_split:.5f}",
        two_branches == [False, False, True, True, True],
        f"two branches where xi_c(eps) > 0.3; for eps = 2, 4, 8, 12, 20: {two_branches}",
    ))

    first = [float(linear.separation_points(Suspension(a, 4.0, 0.4))[0]) for a in (2.0, 4.0, 6.0, 8.0, 10.0)]
    checks.append(PaperCheck(
        "Sec. 4", "stiffer tire widens the contact zone", "yes", "yes" if np.all(np.diff(first) > 0) else "no",
        bool(np.all(np.diff(first) > 0)),
        "first separation point for alpha = 2, 4, 6, 8, 10 (eps 4, xi 0.4): " + ", ".join(f"{v:.3f}" for v in first),
    ))
    return checks
