"""qcsep.paper's recomputed statements, checked against the printed eq. (5) directly."""

import numpy as np
import pytest
from reference import eq5_printed, separation_points_brute_force

from qcsep.paper import READING_PRECISION, paper_checks


@pytest.fixture(scope="module")
def checks():
    return {(c.figure, c.quantity): c for c in paper_checks()}


def _number(text):
    return float(text.split("=")[-1].split(":")[0])


def test_separation_points_of_figs_2_3_5_match_brute_force(checks):
    for key, (alpha, eps, xi), index in [
        (("Fig. 2", "separation point S"), (6, 4, 0.4), 0),
        (("Fig. 3", "S2 (alpha = 4)"), (4, 4, 0.4), 0),
        (("Fig. 5", "r1 (alpha = 2)"), (2, 4, 0.2), 0),
        (("Fig. 5", "r2 (alpha = 2)"), (2, 4, 0.2), 1),
        (("Fig. 5", "r3 (alpha = 2)"), (2, 4, 0.2), 2),
    ]:
        roots, _ = separation_points_brute_force(alpha, eps, xi)
        check = checks[key]
        assert _number(check.computed) == pytest.approx(roots[index], abs=5e-6)
        assert check.agrees == (abs(roots[index] - _number(check.paper)) <= READING_PRECISION)


def test_exactly_the_two_known_disagreements(checks):
    disagreeing = sorted(key for key, c in checks.items() if not c.agrees)
    assert disagreeing == [("Fig. 4", "P(r = 3, alpha = 2) in contact"), ("Fig. 5", "r3 (alpha = 2)")]


def test_point_p_value(checks):
    check = checks[("Fig. 4", "P(r = 3, alpha = 2) in contact")]
    assert _number(check.computed) == pytest.approx(np.sqrt(eq5_printed(3.0, 2.0, 4.0, 0.4)), abs=5e-4)


def test_fig6_split_mass_ratio(checks):
    # xi_c(eps) = (1 - 1/sqrt(1 + eps)) / 2 = 0.3  <=>  sqrt(1 + eps) = 2.5  <=>  eps = 5.25
    check = checks[("Fig. 6", "two branches at xi = 0.3")]
    assert _number(check.computed.replace(">", "=")) == pytest.approx(5.25, abs=1e-5)


def test_r3_note_names_a_stiffness_ratio_on_whose_boundary_2_6_lies(checks):
    note = checks[("Fig. 5", "r3 (alpha = 2)")].note
    alpha = float(note.split("alpha = ")[1].split(",")[0])
    assert eq5_printed(2.6, alpha, 4.0, 0.2) == pytest.approx(1.0, abs=1e-3)  # alpha printed to 4 decimals
