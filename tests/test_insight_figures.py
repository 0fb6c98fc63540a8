"""The figures of notebook 11 (physics insights) against independent paths.

References: the printed eq. (5) and a complex linear solve (tests/reference.py style, written out
here), a discriminant derived by hand for xi_c, scipy's solve_ivp for the unilateral tire.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from test_plots import artist_ids, brute_points, eq5_printed

import qcsep
from qcsep import plots


def test_damping_invariant_points_are_on_every_printed_eq5_curve():
    fig = plots.damping_invariant_figure(alpha=9, eps=8)
    r, y = fig.invariant_points()
    # Design notes, section 2: r = 1.2426 (0.2071) and 7.2426 (1.2071).
    assert r == pytest.approx([1.2426, 7.2426], abs=1e-4)
    assert y == pytest.approx([0.2071, 1.2071], abs=1e-4)
    for xi in (0.0, 0.05, 0.3, 1.0, 2.0, 7.0):
        assert np.sqrt(eq5_printed(r, 9, 8, xi)) == pytest.approx(y, rel=1e-9)
    # Elsewhere the curves do depend on xi.
    assert abs(eq5_printed(3.0, 9, 8, 0.1) - eq5_printed(3.0, 9, 8, 1.0)) > 0.01
    for line, xi in zip(fig.artists["curves"], fig.xi_values):
        rr, yy = (np.asarray(d, dtype=float) for d in line.get_data())
        ok = np.isfinite(yy) & (yy < 1e5) & (rr > 0)
        assert np.allclose(yy[ok], np.sqrt(eq5_printed(rr[ok], 9, 8, xi)), rtol=1e-9)
    ids = artist_ids(fig)
    fig.update(alpha=6, eps=4)
    assert artist_ids(fig) == ids
    r2, y2 = fig.invariant_points()
    assert np.sqrt(eq5_printed(r2, 6, 4, 0.01)) == pytest.approx(np.sqrt(eq5_printed(r2, 6, 4, 1.5)), rel=1e-9)


def test_high_frequency_limit_is_one_from_above_and_the_boundary_sqrt2_r():
    fig = plots.high_frequency_figure(alpha=6, eps=4, xi=0.4)
    r, excess = (np.asarray(d, dtype=float) for d in fig.artists["excess"].get_data())
    assert np.all(excess > 0)
    assert excess == pytest.approx(np.sqrt(eq5_printed(r, 6, 4, 0.4)) - 1, rel=1e-8)
    # Beyond the (only) separation point r = 4.39574 the excess is positive all the way to r = 200.
    assert r.min() == pytest.approx(brute_points(6, 4, 0.4)[-1], abs=0.02)
    assert excess[-1] * r[-1] ** 2 / 36 == pytest.approx(1.0, abs=0.01)
    rb, ab = (np.asarray(d, dtype=float) for d in fig.artists["boundary"].get_data())
    assert np.allclose(eq5_printed(rb, ab, 4, 0.4), 1.0, atol=1e-8)  # on the boundary |Xt/Y0| = 1
    assert ab[-1] / (math.sqrt(2) * rb[-1]) == pytest.approx(1.0, abs=1e-3)


def test_critical_damping_curve_is_where_the_boundary_numerator_has_a_double_root():
    fig = plots.critical_damping_figure(xi=0.3)
    assert fig.crossing() == pytest.approx(5.25, abs=1e-12)
    eps, xi_c = (np.asarray(d, dtype=float) for d in fig.artists["curve"].get_data())
    # alpha_b^2's numerator 2 s^2 + b s + 2 (1 + eps), b = 8 (1 + eps) xi^2 - 2 eps - 4, has a double
    # positive root when b = -4 sqrt(1 + eps): solve that for xi.
    expected = np.sqrt((2 * eps + 4 - 4 * np.sqrt(1 + eps)) / (8 * (1 + eps)))
    assert xi_c == pytest.approx(expected, rel=1e-10)
    # Brute force on the printed eq. (5) at Fig. 6's damping: a contact gap (an r where no alpha
    # separates) exists just above eps = 5.25 and not just below.
    r = np.linspace(0.5, 3.0, 2001)
    alphas = np.linspace(0.01, 30, 3000)
    for e, gap in ((5.0, False), (5.6, True)):
        separates_somewhere = (eq5_printed(r[:, None], alphas[None, :], e, 0.3) > 1).any(axis=1)
        assert (~separates_somewhere).any() == gap, e
    fig.update(xi=0.2)
    assert fig.crossing() == pytest.approx(1 / 0.36 - 1, rel=1e-12)


def _unilateral_ivp(alpha, eps, xi, r, z0, t):
    """Eqs. (1)-(3) with the tire force alpha^2 max(0, 1 - Xt), integrated by solve_ivp."""

    def rhs(t, z):
        xs, xu, vs, vu = z
        y = math.cos(r * t)
        spring = (xs - xu) + 2 * xi * (vs - vu)
        tire = alpha**2 * min(xu - y, 1.0)
        return [vs, vu, -spring, eps * spring - tire]

    sol = solve_ivp(rhs, (t[0], t[-1]), z0, t_eval=t, rtol=1e-10, atol=1e-12, max_step=2 * math.pi / r / 200)
    xt = sol.y[1] - np.cos(r * t)
    return t, np.maximum(0.0, 1.0 - xt)


def test_two_way_spring_linear_force_pulls_and_the_true_one_matches_solve_ivp():
    fig = plots.two_way_spring_figure(alpha=6, eps=4, xi=0.4, r=6.0)
    t, lin = (np.asarray(d, dtype=float) for d in fig.artists["force_linear"].get_data())
    # The linear force 1 - Xt swings by |Xt/Y0| around 1 (printed eq. 5): its minimum is 1 - |Xt/Y0|.
    amp = math.sqrt(eq5_printed(6.0, 6, 4, 0.4))
    assert lin.min() == pytest.approx(1 - amp, abs=1e-3)
    assert lin.min() < 0
    _, true = (np.asarray(d, dtype=float) for d in fig.artists["force_true"].get_data())
    assert true.min() == 0.0 and np.all(true >= 0)
    assert fig.response.flight_fraction > 0.3
    # The flight intervals are where the true force is zero.
    for lo, hi in fig.flight_intervals():
        inside = (t > lo + 1e-3) & (t < hi - 1e-3)
        assert np.all(true[inside] == 0.0)
    # solve_ivp from the same start gives the same force (independent integrator).
    z0 = np.array([fig.response.xs[0], fig.response.xu[0], fig.response.vs[0], fig.response.vu[0]])
    t_ours = np.unique(fig.response.t)  # a switch instant may appear twice
    _, f_ivp = _unilateral_ivp(6, 4, 0.4, 6.0, z0, t_ours)
    f_ours = np.interp(t_ours, fig.response.t, fig.response.tire_force / 36)
    assert np.abs(f_ours - f_ivp).max() < 1e-6


@pytest.mark.slow
def test_hysteresis_up_sweep_is_linear_below_r1_and_down_sweep_flies_there():
    fig = plots.hysteresis_figure()  # (3, 8, 0.08), r = 0.3 .. 1.1
    r1 = brute_points(3, 8, 0.08)[0]
    r = fig.r_values
    below = r < r1
    assert fig.up.max_xt[below] == pytest.approx(np.sqrt(eq5_printed(r[below], 3, 8, 0.08)), rel=1e-8)
    assert np.all(fig.up.flight_fraction[below] == 0)
    down_flight = fig.down.flight_fraction[::-1]
    hopping = below & (down_flight > 0)
    assert hopping.sum() >= 5  # the down sweep keeps the wheel in the air below r1
    assert np.all(fig.differ()[hopping])
    above = r > 0.6
    assert fig.up.max_xt[above] == pytest.approx(fig.down.max_xt[::-1][above], rel=1e-6)


@pytest.mark.slow
def test_bifurcation_diagram_period_seven_at_r_4_3():
    fig = plots.bifurcation_figure(r_values=[3.4, 4.3], transient=1000, samples=21)
    assert fig.distinct_samples().tolist() == [1, 7]
    # Independently: Newton shooting / transient search of steady_state finds the same period.
    assert qcsep.steady_state(qcsep.Suspension(3, 8, 0.08), 4.3, max_multiple=10).period_multiple == 7
    r, x = (np.asarray(d, dtype=float) for d in fig.artists["sample_dots"].get_data())
    assert r.size == 42 and np.allclose(x, fig.poincare.xt.ravel())


# --------------------------------------------------------------------------------------------- notebook 11
# The checks notebook 11 used to run in its own cells (sections 1 and "the figures update in place"), on the
# same objects built with the same arguments: the notebook now keeps only the teaching cells.


def test_notebook_11_invariant_points_print_one_amplitude_for_every_xi():
    # Section 1's printed cell: at qcsep.damping_invariant_points(9, 8) the printed eq. (5) gives one value.
    r_inv = qcsep.damping_invariant_points(9, 8)
    assert len(r_inv) == 2
    for r in r_inv:
        values = [math.sqrt(eq5_printed(r, 9, 8, xi)) for xi in (0.0, 0.1, 0.5, 2.0)]
        assert np.ptp(values) < 1e-9


def test_notebook_11_figures_update_in_place():
    inv = plots.damping_invariant_figure(alpha=9, eps=8)
    before = inv.invariant_points()[0].copy()
    inv.update(alpha=6, eps=4)
    r_inv, y_inv = inv.invariant_points()
    assert not np.allclose(before, r_inv)
    for xi in (0.0, 0.3, 1.7):
        assert np.allclose(np.sqrt(eq5_printed(r_inv, 6, 4, xi)), y_inv, rtol=1e-9)

    crit = plots.critical_damping_figure(xi=0.3)
    crit.update(xi=0.25)
    assert np.isclose(crit.crossing(), 1 / (1 - 2 * 0.25) ** 2 - 1)  # xi_c = 0.25 solved by hand: eps = 3
    assert np.isclose((1 - 1 / np.sqrt(1 + crit.crossing())) / 2, 0.25)

    spring = plots.two_way_spring_figure(alpha=6, eps=4, xi=0.4, r=6.0)
    spring.update(r=5.0)
    _, force = spring.artists["force_linear"].get_data()
    assert np.isclose(np.min(force), 1 - np.sqrt(eq5_printed(5.0, 6, 4, 0.4)), atol=1e-3)
    assert spring.response.tire_force.min() == 0.0
