"""qcsep.linear against independent paths: a complex linear solve, the printed eq. (5), a brute-force root search."""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from reference import amplitude_by_linear_solve, eq5_printed, separation_points_brute_force

import qcsep
from qcsep import Suspension

# Table 1 ranges and beyond them (the code must not depend on the typical ranges).
alphas = st.floats(0.2, 30.0)
epss = st.floats(0.1, 50.0)
xis = st.floats(0.0, 3.0)
table1 = dict(alpha=st.floats(1.0, 10.0), eps=st.floats(2.0, 20.0), xi=st.floats(0.0, 2.0))


# --- relative amplitude (eq. 5) ------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(r=st.floats(0.0, 300.0), alpha=alphas, eps=epss, xi=xis)
def test_relative_amplitude_equals_complex_linear_solve(r, alpha, eps, xi):
    expected, condition = amplitude_by_linear_solve(r, alpha, eps, xi, with_condition=True)
    assume(np.isfinite(expected) and np.isfinite(condition))
    got = float(qcsep.relative_amplitude(Suspension(alpha, eps, xi), r))
    # Xt = Xu - 1 from the solve carries an absolute rounding error of about
    # machine epsilon times the condition number of the 2x2 system (large at r = 0
    # for a soft tire); the relative tolerance is the target 1e-10.
    assert got == pytest.approx(expected, rel=1e-10, abs=1e-15 * condition)


def test_relative_amplitude_equals_printed_eq5_on_an_array():
    r = np.linspace(0.0, 20.0, 2001)
    car = Suspension(6, 4, 0.4)
    np.testing.assert_allclose(qcsep.relative_amplitude(car, r) ** 2, eq5_printed(r, 6, 4, 0.4), rtol=1e-12)


def test_relative_amplitude_keeps_the_shape_of_r():
    r = np.linspace(0.1, 5, 12).reshape(3, 4)
    assert qcsep.relative_amplitude(Suspension(6, 4, 0.4), r).shape == (3, 4)


def test_limits_zero_at_rest_one_from_above_at_high_frequency():
    car = Suspension(6, 4, 0.4)
    assert qcsep.relative_amplitude(car, 0.0) == 0.0
    high = qcsep.relative_amplitude(car, np.array([1e3, 1e4, 1e5]))
    assert np.all(high > 1) and np.all(np.diff(high) < 0) and high[-1] - 1 < 1e-6


def test_undamped_resonance_is_exactly_inf_without_warning():
    # xi = 0, alpha = 1, eps = 2.25: the denominator (alpha^2 - s)(1 - s) - eps s vanishes
    # exactly at s = 1/4 (r = 0.5), in binary floating point too.
    car = Suspension(alpha=1.0, eps=2.25, xi=0.0)
    assert (1 - 0.25) * (1 - 0.25) - 2.25 * 0.25 == 0.0  # the printed Z1 at r = 0.5
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        value = qcsep.relative_amplitude(car, np.array([0.0, 0.5, 0.7]))
        assert value[0] == 0.0 and np.isinf(value[1]) and np.isfinite(value[2])
        assert bool(qcsep.is_separated(0.5, 1.0, eps=2.25, xi=0.0))


@settings(max_examples=100, deadline=None)
@given(r=st.floats(0.01, 50.0), **table1, y0=st.floats(0.2, 3.0))
def test_steady_state_amplitudes_satisfy_eqs_1_2_and_eq5(r, alpha, eps, xi, y0):
    zs, zu = qcsep.steady_state_amplitudes(Suspension(alpha, eps, xi, y0), r)
    d = 1 + 2j * xi * r
    # eq. (1) and eq. (2) with X = Z exp(i r tau), Y = y0 exp(i r tau), residuals relative to the terms
    res1 = (d - r**2) * zs - d * zu
    res2 = (eps * d + alpha**2 - r**2) * zu - eps * d * zs - alpha**2 * y0
    scale = (abs(d) + r**2 + eps * abs(d) + alpha**2) * (abs(zs) + abs(zu) + y0)
    assert abs(res1) <= 1e-12 * scale and abs(res2) <= 1e-12 * scale
    assert abs(zu - y0) ** 2 / y0**2 == pytest.approx(eq5_printed(r, alpha, eps, xi), rel=1e-8)


def test_steady_state_amplitudes_reject_an_undamped_resonance():
    # xi = 0, alpha = 1, eps = 2.25: the in-contact car resonates at r = 0.5 (see above)
    with pytest.raises(ValueError, match="undamped resonance"):
        qcsep.steady_state_amplitudes(Suspension(1.0, 2.25, 0.0), 0.5)


# --- separation points ----------------------------------------------------------------


def _assert_same_roots(got, alpha, eps, xi, y0):
    brute, grid = separation_points_brute_force(alpha, eps, xi, y0)
    # Every root the scan finds is found, to 1e-10 relative.
    for root in brute:
        assert np.min(np.abs(got - root)) <= 1e-10 * root, (got, brute)
    # A root the scan missed must be one of a pair closer than the grid spacing (a sign
    # change the scan cannot see); check it is a true root of eq. (5) instead.
    for root in got:
        if np.min(np.abs(brute - root), initial=np.inf) > 1e-10 * root:
            spacing = grid[1] / grid[0] - 1
            partner = np.abs(got - root)
            partner = partner[partner > 0]
            assert partner.size and partner.min() < 4 * spacing * root, (got, brute)
            assert abs(y0**2 * eq5_printed(root, alpha, eps, xi) - 1) < 1e-8


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**table1)
def test_separation_points_equal_brute_force_unit_amplitude(alpha, eps, xi):
    got = qcsep.separation_points(Suspension(alpha, eps, xi))
    assert got.size in (1, 3)  # the cubic: negative constant, positive leading coefficient
    _assert_same_roots(got, alpha, eps, xi, 1.0)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**table1, y0=st.floats(0.2, 3.0).filter(lambda v: abs(v - 1) > 1e-3))
def test_separation_points_equal_brute_force_other_amplitudes(alpha, eps, xi, y0):
    got = qcsep.separation_points(Suspension(alpha, eps, xi, y0))
    _assert_same_roots(got, alpha, eps, xi, y0)


@pytest.mark.parametrize("alpha, eps, xi", [(2, 4, 0.2), (1.5, 10, 0.05), (3, 20, 0.1), (2.5, 8, 0.0), (1, 2, 0.01)])
def test_three_root_cases_equal_brute_force(alpha, eps, xi):
    got = qcsep.separation_points(Suspension(alpha, eps, xi))
    assert got.size == 3
    _assert_same_roots(got, alpha, eps, xi, 1.0)


def test_separation_points_many_equals_row_by_row():
    rng = np.random.default_rng(7)
    alpha, eps, xi = rng.uniform(1, 10, 300), rng.uniform(2, 20, 300), rng.uniform(0, 2, 300)
    y0 = np.where(rng.random(300) < 0.5, 1.0, rng.uniform(0.3, 3, 300))
    many = qcsep.separation_points_many(alpha, eps, xi=xi, y0=y0)
    assert many.shape == (300, 4)
    for row, a, e, x, y in zip(many, alpha, eps, xi, y0):
        one = qcsep.separation_points(Suspension(a, e, x, y))
        np.testing.assert_array_equal(row[: one.size], one)
        assert np.all(np.isnan(row[one.size :]))


def test_separation_points_are_where_the_printed_eq5_equals_one():
    rng = np.random.default_rng(3)
    rows = qcsep.separation_points_many(rng.uniform(1, 10, 500), rng.uniform(2, 20, 500), xi=rng.uniform(0, 2, 500))
    assert np.all(np.diff(rows, axis=1)[~np.isnan(np.diff(rows, axis=1))] > 0)  # sorted


# --- reference values (design notes section 5; paper Figs. 2-5) -----------------------


@pytest.mark.parametrize(
    "alpha, eps, xi, expected, paper",
    [
        (6, 4, 0.4, [4.39574], [4.4]),  # Fig. 2: S at r = 4.4
        (4, 4, 0.4, [3.02689], [3.0]),  # Fig. 3: S2 at r = 3.0
        (2, 4, 0.2, [0.55108, 1.07009, 2.39817], [0.6, 1.0, 2.6]),  # Fig. 5: r1, r2, r3
    ],
)
def test_reference_separation_points(alpha, eps, xi, expected, paper):
    got = qcsep.separation_points(Suspension(alpha, eps, xi))
    np.testing.assert_allclose(got, expected, atol=5e-6)
    # The paper reads its values off the figures to one decimal (r2 = 1.07 is given as
    # 1.0), so allow 0.1; Fig. 5's r3 = 2.6 is the statement that disagrees even so.
    agrees = np.abs(got - np.array(paper)) <= 0.1
    if (alpha, eps, xi) == (2, 4, 0.2):
        assert agrees.tolist() == [True, True, False]
    else:
        assert agrees.all()


def test_point_p_of_fig4_is_separated_contrary_to_the_paper():
    # Fig. 4 (eps = 4, xi = 0.4): the paper says P(r = 3, alpha = 2) is in contact.
    assert np.sqrt(eq5_printed(3.0, 2.0, 4.0, 0.4)) == pytest.approx(1.156, abs=5e-4)
    assert bool(qcsep.is_separated(3.0, 2.0, eps=4.0, xi=0.4))
    # ... and for every damping ratio at eps = 4 (design notes section 5)
    xi = np.linspace(0, 2, 401)
    assert np.all(eq5_printed(3.0, 2.0, 4.0, xi) > 1)
    assert np.all(qcsep.is_separated(3.0, 2.0, eps=4.0, xi=xi))


def test_critical_damping_reference_values():
    assert float(qcsep.critical_damping(4)) == pytest.approx(0.276393, abs=5e-7)
    assert float(qcsep.critical_damping(8)) == pytest.approx(1 / 3, rel=1e-14)
    # Fig. 6 at xi = 0.3: two branches exactly where eps > 5.25 (xi_c(5.25) = 0.3).
    assert float(qcsep.critical_damping(5.25)) == pytest.approx(0.3, rel=1e-14)


def test_damping_invariant_points_alpha9_eps8():
    r = qcsep.damping_invariant_points(9, 8)
    np.testing.assert_allclose(r, [1.2426, 7.2426], atol=5e-5)
    # Independent check: the printed eq. (5) is the same there for very different xi.
    for point, amplitude in zip(r, [0.2071, 1.2071]):
        values = np.sqrt(eq5_printed(point, 9, 8, np.array([0.0, 0.1, 0.5, 2.0])))
        np.testing.assert_allclose(values, amplitude, atol=5e-5)
        np.testing.assert_allclose(values, values[0], rtol=1e-9)


# --- separation test and boundary -----------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(r=st.floats(0.0, 200.0), **table1, y0=st.sampled_from([1.0, 0.5, 2.0]))
def test_is_separated_agrees_with_printed_eq5(r, alpha, eps, xi, y0):
    margin = y0**2 * eq5_printed(r, alpha, eps, xi) - 1
    assume(np.isfinite(margin) and abs(margin) > 1e-9)
    assert bool(qcsep.is_separated(r, alpha, eps=eps, xi=xi, y0=y0)) == (margin > 0)


@settings(max_examples=300, deadline=None)
@given(r=st.floats(0.0, 50.0), **table1)
def test_boundary_iff_separated_unit_amplitude(r, alpha, eps, xi):
    alpha_b = float(qcsep.separation_boundary(r, eps, xi=xi))
    margin = eq5_printed(r, alpha, eps, xi) - 1
    assume(np.isfinite(margin) and abs(margin) > 1e-9)
    separated = margin > 0
    if np.isnan(alpha_b):
        assert not separated
    else:
        assume(abs(alpha - alpha_b) > 1e-9 * alpha_b)
        assert (alpha < alpha_b) == separated


@settings(max_examples=300, deadline=None)
@given(r=st.floats(0.0, 50.0), **table1, y0=st.floats(0.2, 3.0))
def test_band_iff_separated_any_amplitude(r, alpha, eps, xi, y0):
    low, high = (float(v) for v in qcsep.separation_band(r, eps, xi=xi, y0=y0))
    margin = y0**2 * eq5_printed(r, alpha, eps, xi) - 1
    assume(np.isfinite(margin) and abs(margin) > 1e-8)
    if np.isnan(high):
        assert not margin > 0
    else:
        assume(min(abs(alpha - low), abs(alpha - high)) > 1e-8 * max(high, 1))
        assert (low < alpha < high) == (margin > 0)


def test_boundary_unit_amplitude_equals_the_general_quadratic():
    r = np.linspace(0, 30, 3001)
    np.testing.assert_allclose(qcsep.separation_boundary(r, 4.0, xi=0.2), qcsep.separation_band(r, 4.0, xi=0.2, y0=1.0)[1], rtol=1e-9, equal_nan=True)


def test_boundary_passes_through_the_separation_points():
    for alpha, eps, xi in [(6, 4, 0.4), (2, 4, 0.2), (4, 4, 0.4)]:
        points = qcsep.separation_points(Suspension(alpha, eps, xi))
        np.testing.assert_allclose(qcsep.separation_boundary(points, eps, xi=xi), alpha, rtol=1e-9)


def test_boundary_special_points():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # r = 0: in contact for every alpha
        assert np.isnan(qcsep.separation_boundary(0.0, 4, xi=0.4))
        # xi = 0, r = 1: y0 |Xt/Y0| = y0 for every alpha; touching (not strictly separated) at y0 = 1
        assert np.sqrt(eq5_printed(1.0, 3.0, 4.0, 0.0)) == pytest.approx(1.0)
        assert np.isnan(qcsep.separation_boundary(1.0, 4, xi=0.0))
        low, high = qcsep.separation_band(1.0, 4, xi=0.0, y0=1.5)
        assert low == 0 and np.isinf(high)
        # just below r = 1 undamped, the boundary tends to infinity
        assert qcsep.separation_boundary(1 - 1e-6, 4, xi=0.0) > 1e3
        # asymptote alpha_b ~ sqrt(2) r
        assert float(qcsep.separation_boundary(1e4, 4, xi=0.4)) / 1e4 == pytest.approx(np.sqrt(2), rel=1e-3)


def test_two_branches_iff_below_critical_damping():
    r = np.geomspace(0.05, 50, 20001)
    for eps in [2.0, 4.0, 8.0, 20.0]:
        xi_c = float(qcsep.critical_damping(eps))
        below = qcsep.separation_boundary(r, eps, xi=0.9 * xi_c)
        above = qcsep.separation_boundary(r, eps, xi=1.1 * xi_c)
        # Independent: the printed eq. (5) at a very small alpha is above 1 wherever
        # any alpha separates (separation happens for alpha below the boundary).
        gap_eq5 = ~(eq5_printed(r, 1e-3, eps, 0.9 * xi_c) > 1)
        inside = r > 0.2  # away from the r -> 0 contact region
        assert np.any(np.isnan(below) & inside)
        assert np.array_equal(np.isnan(below) & inside, gap_eq5 & inside)
        assert not np.any(np.isnan(above) & inside)


# --- contact intervals ------------------------------------------------------------------


def test_contact_intervals_fig5():
    car = Suspension(2, 4, 0.2)
    intervals = qcsep.contact_intervals(car, 4.0)
    assert [i.separated for i in intervals] == [False, True, False, True]
    assert intervals[0].r_start == 0 and intervals[-1].r_end == 4.0
    for interval in intervals:
        mid = 0.5 * (interval.r_start + interval.r_end)
        assert (eq5_printed(mid, 2, 4, 0.2) > 1) == interval.separated
    assert "in contact" in str(intervals[0]) and "separates" in str(intervals[1])


def test_contact_intervals_rejects_bad_r_max():
    with pytest.raises(ValueError, match="r"):
        qcsep.contact_intervals(Suspension(2, 4, 0.2), 0.0)
    with pytest.raises(ValueError, match="r"):
        qcsep.contact_intervals(Suspension(2, 4, 0.2), float("inf"))


# --- bad input ------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["alpha", "eps", "xi", "y0"])
@pytest.mark.parametrize("bad", [-1.0, float("nan"), float("inf"), 1 + 2j, "6", None, True])
def test_suspension_rejects_bad_parameters(name, bad):
    params = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    params[name] = bad
    with pytest.raises(ValueError, match=rf"^{name} must be a finite real number"):
        Suspension(**params)


@pytest.mark.parametrize("name", ["alpha", "eps", "y0"])
def test_zero_is_rejected_where_the_range_is_open(name):
    params = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    params[name] = 0
    with pytest.raises(ValueError, match=rf"{name} must be a finite real number in \(0, "):
        Suspension(**params)


def test_zero_damping_is_legal_and_replace_validates():
    car = Suspension(6, 4, 0)
    assert car.xi == 0.0 and isinstance(car.alpha, float)
    with pytest.raises(ValueError, match=r"xi must be a finite real number in \[0, 1e\+06\]"):
        car.replace(xi=-0.1)
    with pytest.raises(ValueError, match="unknown Suspension parameter"):
        car.replace(zeta=0.1)


@pytest.mark.parametrize("bad_r", [[1.0, -1.0], [1.0, np.nan], [np.inf], [1 + 1j], ["a"]])
def test_r_arrays_with_bad_entries_are_rejected(bad_r):
    with pytest.raises(ValueError, match="r must be a finite real number >= 0"):
        qcsep.relative_amplitude(Suspension(6, 4, 0.4), bad_r)
    with pytest.raises(ValueError, match="r must be"):
        qcsep.is_separated(bad_r, 6, eps=4, xi=0.4)
    with pytest.raises(ValueError, match="r must be"):
        qcsep.separation_boundary(bad_r, 4, xi=0.4)


def test_array_parameters_are_validated():
    with pytest.raises(ValueError, match="alpha must be"):
        qcsep.separation_points_many([6, -1], 4, xi=0.4)
    with pytest.raises(ValueError, match="eps must be"):
        qcsep.separation_boundary(1.0, [4, 0], xi=0.4)
    with pytest.raises(ValueError, match="xi must be"):
        qcsep.is_separated(1.0, 6, eps=4, xi=[np.nan])
    with pytest.raises(ValueError, match="y0 must be"):
        qcsep.separation_band(1.0, 4, xi=0.4, y0=-1)
