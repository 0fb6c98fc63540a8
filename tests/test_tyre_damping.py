"""Tyre damping in the linear model: the derivation, the numeric forms, separation points and boundary.

References are independent of qcsep.linear.tyre_damping: a complex 2x2 linear solve of eqs. (1)-(2) with the tyre damper
written out here, the paper's printed eq. (5), a brute-force sign-change scan with brentq, and solve_ivp of the
in-contact equations in the time domain.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from qcsep import Suspension, relative_amplitude, separation_boundary, separation_points
from qcsep.linear import symbolic
from qcsep.linear import tyre_damping as td


def force_by_linear_solve(r, alpha, eps, xi, eta):
    """|F/Y0| from eqs. (1)-(2) with the tyre force alpha^2 (Xt + eta Xt'), under Y = exp(i r tau).

    One complex 2x2 solve per r (stacked, so a scan of many r is one call).
    """
    r = np.asarray(r, dtype=float)
    d = 1 + 2j * xi * r
    k = alpha**2 * (1 + 1j * eta * r)  # the tyre's spring and damper together
    m = np.empty(r.shape + (2, 2), dtype=complex)
    m[..., 0, 0], m[..., 0, 1] = -(r**2) + d, -d
    m[..., 1, 0], m[..., 1, 1] = -eps * d, -(r**2) + eps * d + k
    rhs = np.zeros(r.shape + (2, 1), dtype=complex)
    rhs[..., 1, 0] = k
    xu = np.linalg.solve(m, rhs)[..., 1, 0]
    return np.abs((1 + 1j * eta * r) * (xu - 1.0))


def brute_force_points(car, eta, r_max, n=200_000):
    def g(r):
        return car.y0 * force_by_linear_solve(r, car.alpha, car.eps, car.xi, eta) - 1.0

    grid = np.geomspace(1e-3, r_max, n)
    values = g(grid)
    idx = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]
    return np.array([brentq(g, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-14) for i in idx])


CARS = [Suspension(6, 4, 0.4), Suspension(2, 4, 0.2), Suspension(3, 8, 0.08), Suspension(9, 8, 0.3), Suspension(5, 15, 0.15, 0.7)]


def test_the_derived_force_reduces_to_the_printed_eq5_without_a_tyre_damper():
    num, den = td.force_transfer_function()
    eta = td.ETA_T()

    def abs2(e):
        re, im = sp.expand(e).as_real_imag()
        return sp.expand(re**2 + im**2)

    without = sp.cancel(abs2(num.subs(eta, 0)) / abs2(den.subs(eta, 0)))
    assert sp.cancel(without - symbolic.eq5_printed()) == 0


def test_the_numeric_boundary_coefficients_are_the_derived_polynomial():
    # The numeric forms are plain arithmetic, so they can be evaluated on sympy symbols: this proves them equal.
    s, eps, xi, y0, alpha = symbolic.s, symbolic.eps, symbolic.xi, symbolic.Y0, symbolic.alpha
    c2, c1, c0 = td.boundary_coefficients(s, eps, xi, td.ETA_T(), y0)
    numeric = -(c2 * alpha**4 + c1 * alpha**2 + c0)
    assert sp.expand(numeric - td.separation_polynomial_derived()) == 0


@pytest.mark.parametrize("eta", [0.005, 0.02, 0.1])
@pytest.mark.parametrize("car", CARS, ids=str)
def test_force_amplitude_equals_a_complex_linear_solve(car, eta):
    r = np.concatenate([np.geomspace(1e-3, 300, 60), [1.0, car.alpha]])
    expected = force_by_linear_solve(r, car.alpha, car.eps, car.xi, eta)
    # xu - 1 in the reference cancels at small r (xu -> 1), so its error there is absolute, ~1e-16
    np.testing.assert_allclose(td.tyre_force_amplitude(car, r, tyre_damping=eta), expected, rtol=1e-11, atol=1e-14)


def test_force_amplitude_in_the_time_domain():
    """The steady in-contact motion from solve_ivp: the largest Xt + eta Xt' is y0 |F/Y0|."""
    car, eta, r = Suspension(6, 4, 0.4), 0.05, 3.0
    a2, e, x = car.alpha**2, car.eps, car.xi

    def rhs(t, z):
        xs, vs, xu, vu = z
        y, dy = np.cos(r * t), -r * np.sin(r * t)
        acc_s = -2 * x * (vs - vu) - (xs - xu)
        acc_u = -2 * e * x * (vu - vs) - e * (xu - xs) - a2 * ((xu - y) + eta * (vu - dy))
        return [vs, acc_s, vu, acc_u]

    period = 2 * np.pi / r
    sol = solve_ivp(rhs, (0, 80 * period), [0, 0, 0, 0], rtol=1e-11, atol=1e-12, dense_output=True, method="DOP853")
    t = np.linspace(79 * period, 80 * period, 4001)
    xs, vs, xu, vu = sol.sol(t)
    force = (xu - np.cos(r * t)) + eta * (vu + r * np.sin(r * t))
    assert np.max(force) == pytest.approx(float(td.tyre_force_amplitude(car, r, tyre_damping=eta)), rel=1e-7)


@pytest.mark.parametrize("eta", [0.005, 0.03])
@pytest.mark.parametrize("car", CARS, ids=str)
def test_separation_points_equal_a_brute_force_scan(car, eta):
    r_max = 4 * np.sqrt(max(1 / car.y0**2 - 1, 0.0)) / eta + 100.0
    expected = brute_force_points(car, eta, r_max)
    found = td.separation_points_with_tyre_damping(car, eta)
    assert len(found) == len(expected), (found, expected)
    np.testing.assert_allclose(found, expected, rtol=1e-9)


def test_below_unit_amplitude_the_damper_has_its_own_high_frequency_lift_off():
    car, eta = Suspension(6, 4, 0.4, 0.5), 0.02
    last = td.separation_points_with_tyre_damping(car, eta)[-1]
    # there y0 |F/Y0| = 1 with |Xt/Y0| close to 1, so y0 sqrt(1 + eta^2 r^2) is close to 1
    assert last == pytest.approx(np.sqrt(1 / car.y0**2 - 1) / eta, rel=0.01)
    assert car.y0 * force_by_linear_solve(last, car.alpha, car.eps, car.xi, eta) == pytest.approx(1.0, abs=1e-10)


@pytest.mark.parametrize("eta", [0.01, 0.05])
def test_the_boundary_separates_the_plane_where_the_linear_solve_says(eta):
    rng = np.random.default_rng(7)
    for _ in range(40):
        r, eps, xi = rng.uniform(0.2, 12), rng.uniform(2, 20), rng.uniform(0, 1)
        alpha_b = float(td.separation_boundary_with_tyre_damping(r, eps=eps, xi=xi, tyre_damping=eta))
        if np.isnan(alpha_b):  # contact for every alpha: check a spread of them
            assert all(force_by_linear_solve(r, a, eps, xi, eta) < 1 for a in np.geomspace(0.1, 100, 30))
            continue
        assert force_by_linear_solve(r, alpha_b, eps, xi, eta) == pytest.approx(1.0, abs=1e-8)
        assert force_by_linear_solve(r, alpha_b * (1 - 1e-4), eps, xi, eta) > 1.0  # separated below
        assert force_by_linear_solve(r, alpha_b * (1 + 1e-4), eps, xi, eta) < 1.0  # in contact above


def test_without_tyre_damping_every_answer_is_the_paper_cars_bit_for_bit():
    r = np.linspace(0, 20, 401)
    for car in CARS:
        assert np.array_equal(td.tyre_force_amplitude(car, r, tyre_damping=0.0), relative_amplitude(car, r))
        assert np.array_equal(td.separation_points_with_tyre_damping(car, 0.0), separation_points(car))
        np.testing.assert_array_equal(
            td.separation_boundary_with_tyre_damping(r, eps=car.eps, xi=car.xi, tyre_damping=0.0, y0=car.y0),
            separation_boundary(r, car.eps, xi=car.xi, y0=car.y0),
        )


def test_a_little_tyre_damping_moves_the_boundary_a_little():
    """Continuity: eta_t -> 0 approaches the paper's boundary (away from its double roots)."""
    r = np.linspace(0.3, 10, 50)
    paper = separation_boundary(r, 4, xi=0.4)
    near = td.separation_boundary_with_tyre_damping(r, eps=4, xi=0.4, tyre_damping=1e-7)
    ok = np.isfinite(paper)
    np.testing.assert_allclose(near[ok], paper[ok], rtol=1e-5)


def test_typical_tyre_damping_is_ct_omega_s_over_kt():
    assert td.typical_tyre_damping(300, 200e3, body_frequency_hz=1.2) == pytest.approx(300 * 2 * np.pi * 1.2 / 200e3)


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan"), "0.1", None, True])
def test_bad_tyre_damping_is_refused_naming_it(bad):
    with pytest.raises(ValueError, match=r"tyre_damping must be a finite real number in \[0, 1\]"):
        td.separation_points_with_tyre_damping(Suspension(6, 4, 0.4), bad)
    with pytest.raises(ValueError, match="tyre_damping"):
        td.separation_boundary_with_tyre_damping(2.0, eps=4, xi=0.4, tyre_damping=bad)


def test_bad_r_and_car_are_refused_naming_them():
    with pytest.raises(ValueError, match=r"^r must be"):
        td.tyre_force_amplitude(Suspension(6, 4, 0.4), 2e6, tyre_damping=0.01)
    with pytest.raises(ValueError, match=r"^eps must be"):
        td.separation_boundary_with_tyre_damping(2.0, eps=-4, xi=0.4, tyre_damping=0.01)
    with pytest.raises(TypeError, match="car"):
        td.tyre_force_amplitude((6, 4, 0.4), 2.0, tyre_damping=0.01)
    with pytest.raises(ValueError, match="ct_n_s_per_m"):
        td.typical_tyre_damping(-1, 200e3, body_frequency_hz=1.2)


def test_undamped_suspension_and_r_zero_behave():
    car = Suspension(6, 4, 0.0)
    assert float(td.tyre_force_amplitude(car, 0.0, tyre_damping=0.02)) == 0.0
    assert np.isnan(td.separation_boundary_with_tyre_damping(0.0, eps=4, xi=0.0, tyre_damping=0.02))
    points = td.separation_points_with_tyre_damping(car, 0.02)
    expected = brute_force_points(car, 0.02, 100.0)
    np.testing.assert_allclose(points, expected, rtol=1e-9)


@settings(max_examples=60, deadline=None)
@given(alpha=st.floats(1, 10), eps=st.floats(2, 20), xi=st.floats(0, 2), y0=st.floats(0.3, 3), eta=st.floats(1e-4, 0.2))
def test_every_point_is_a_root_and_contact_alternates_between_them(alpha, eps, xi, y0, eta):
    car = Suspension(alpha, eps, xi, y0)
    points = td.separation_points_with_tyre_damping(car, eta)
    if len(points):
        force = y0 * force_by_linear_solve(points, alpha, eps, xi, eta)
        np.testing.assert_allclose(force, 1.0, atol=1e-7)
    # Between and beyond the points the linear solve says contact and separation in turn, starting in contact
    # (at r -> 0 the wheel follows the road); a double root (tangency) would be reported twice and keep the side.
    edges = np.concatenate([[0.0], points, [points[-1] * 2 + 10 if len(points) else 100.0]])
    middles = 0.5 * (edges[:-1] + edges[1:])
    separated = y0 * force_by_linear_solve(middles, alpha, eps, xi, eta) > 1.0
    margin = np.abs(y0 * force_by_linear_solve(middles, alpha, eps, xi, eta) - 1.0)
    clear = margin > 1e-9  # a middle too close to 1 cannot tell the side
    expected = np.arange(len(middles)) % 2 == 1
    assert np.array_equal(separated[clear], expected[clear]), (points, separated)
