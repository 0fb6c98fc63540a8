"""Model functions the figures and widgets share (the figures and widgets call them instead of re-deriving):
linear.critical_mass_ratio, linear.all_contact_intervals, paper.printed_eq5(_roots).

References: xi_c written out from the design notes, the printed eq. (5) of tests/reference.py and
its brute-force root search.
"""

import numpy as np
import pytest
from reference import eq5_printed, separation_points_brute_force

from qcsep import Suspension, linear, paper


def xi_c(eps):
    return (1 - 1 / np.sqrt(1 + eps)) / 2  # design notes, section 4


@pytest.mark.parametrize("xi", [0.01, 0.1, 0.2, 0.3, 0.45, 0.499])
def test_critical_mass_ratio_inverts_xi_c(xi):
    eps = float(linear.critical_mass_ratio(xi))
    assert xi_c(eps) == pytest.approx(xi, rel=1e-12)
    # two branches (xi < xi_c) exactly above it
    assert xi < xi_c(eps * 1.001) and xi > xi_c(eps * 0.999)


def test_critical_mass_ratio_edges_and_arrays():
    assert float(linear.critical_mass_ratio(0.0)) == 0.0  # xi = 0: two branches for every eps > 0
    assert np.isinf(linear.critical_mass_ratio([0.5, 2.0])).all()  # xi_c < 1/2: never two branches
    assert linear.critical_mass_ratio([0.3, 0.2]).tolist() == pytest.approx([5.25, 1 / 0.36 - 1])
    with pytest.raises(ValueError, match="xi must be"):
        linear.critical_mass_ratio(-0.1)


@pytest.mark.parametrize("car", [Suspension(6, 4, 0.4), Suspension(2, 4, 0.2), Suspension(9, 8, 0.0), Suspension(3, 12, 0.3, y0=0.6),
                                 Suspension(2, 4, 0.2, y0=1.5)])
def test_all_contact_intervals_cover_zero_to_infinity_as_eq5_says(car):
    intervals = linear.all_contact_intervals(car)
    roots, _ = separation_points_brute_force(car.alpha, car.eps, car.xi, car.y0)
    assert intervals[0].r_start == 0.0 and np.isinf(intervals[-1].r_end)
    assert [iv.r_end for iv in intervals[:-1]] == pytest.approx(list(roots), abs=1e-8)
    for a, b in zip(intervals, intervals[1:]):
        assert a.r_end == b.r_start and a.separated != b.separated
    for iv in intervals:
        probe = iv.r_start + 1.0 if np.isinf(iv.r_end) else 0.5 * (iv.r_start + iv.r_end)
        assert iv.separated == bool(car.y0**2 * eq5_printed(probe, car.alpha, car.eps, car.xi) > 1)


def test_printed_eq5_is_the_printed_formula_and_its_roots_the_brute_force_ones():
    r = np.linspace(0.0, 12.0, 241)
    assert paper.printed_eq5(r, 6, 4, 0.4) == pytest.approx(eq5_printed(r, 6, 4, 0.4), rel=1e-12)
    for alpha, eps, xi, y0 in [(6, 4, 0.4, 1.0), (2, 4, 0.2, 1.0), (4, 4, 0.3, 1.2)]:
        roots, _ = separation_points_brute_force(alpha, eps, xi, y0, r_max=60.0)
        assert paper.printed_eq5_roots(alpha, eps, xi, y0) == pytest.approx(roots, abs=1e-9)
    with pytest.raises(ValueError, match="r_max"):
        paper.printed_eq5_roots(6, 4, 0.4, r_max=0.0)
