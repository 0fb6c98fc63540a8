"""Every number a notebook's question or claim relies on, recomputed independently.

The references are the printed eq. (5) (tests/reference.py, no qcsep import), its roots by a scan and
brentq, hand formulas, or ``scipy.integrate.solve_ivp`` of eqs. (1)-(3); qcsep is only asked for what
the question tells a student to look at (so a wrong claim in a notebook makes its test fail).
"""

import math

import numpy as np
import pytest
from reference import eq5_printed, separation_points_brute_force
from switching_reference import poincare
from scipy.optimize import brentq

import qcsep
from qcsep._validate import TABLE1_RANGES


def n_points(alpha, eps, xi, y0=1.0):
    return len(separation_points_brute_force(alpha, eps, xi, y0, r_max=60.0)[0])


def test_02_q2_xi_0_1_still_has_one_point_and_extra_points_need_xi_below_0_0624():
    # Question 2 of notebook 02: at xi = 0.1 the Fig. 2 car still has a single separation point, near 4.69.
    (r_only,) = separation_points_brute_force(6, 4, 0.1, r_max=60.0)[0]
    assert abs(r_only - 4.69114) < 5e-6
    # Extra points appear where the low peak of |Xt/Y0| touches 1; bisect on the reference's peak height.
    r_low = np.linspace(0.5, 1.5, 20001)
    xi_star = brentq(lambda xi: np.sqrt(eq5_printed(r_low, 6, 4, xi)).max() - 1, 0.01, 0.2, xtol=1e-9)
    assert abs(xi_star - 0.0624) < 5e-5
    assert n_points(6, 4, xi_star - 1e-3) == 3 and n_points(6, 4, xi_star + 1e-3) == 1
    assert n_points(6, 4, 0.1) == 1


def test_02_q3_y0_0_8_has_a_last_separation_point():
    roots = separation_points_brute_force(6, 4, 0.4, 0.8)[0]
    assert len(roots) == 2 and 0.64 * eq5_printed(roots[-1] * 1.01, 6, 4, 0.4) < 1


def test_03_q3_and_exercise_alpha_with_s_at_r_5():
    alpha_5 = brentq(lambda a: eq5_printed(5.0, a, 4, 0.4) - 1, 4.0, 10.0, xtol=1e-14)
    assert math.isclose(float(qcsep.separation_boundary(5.0, 4, xi=0.4)), alpha_5, rel_tol=1e-10)


def test_04_q4_boundary_approaches_sqrt2_r():
    for r in (50.0, 200.0):
        alpha_b = brentq(lambda a: eq5_printed(r, a, 4, 0.4) - 1, 0.5 * r, 3 * r, xtol=1e-12)
        assert abs(alpha_b / (math.sqrt(2) * r) - 1) < 2e-2 * (50 / r)


def test_04_and_08_P_is_separated_for_every_xi_and_every_table1_mass_ratio():
    xi = np.linspace(*TABLE1_RANGES["xi"], 2001)
    assert np.all(eq5_printed(3.0, 2.0, 4.0, xi) > 1)  # notebook 08, question 2: no damping ratio helps
    eps = np.linspace(*TABLE1_RANGES["eps"], 2001)
    assert np.all(eq5_printed(3.0, 2.0, eps, 0.4) > 1)  # ... and no Table 1 mass ratio at xi = 0.4
    assert abs(math.sqrt(eq5_printed(3.0, 2.0, 4.0, 0.4)) - 1.156) < 5e-4


def test_05_branches_join_at_xi_c_4_and_paper_r3():
    assert abs((1 - 1 / math.sqrt(5)) / 2 - 0.27639) < 5e-6
    roots = separation_points_brute_force(2, 4, 0.2)[0]
    assert np.allclose(roots, [0.55108, 1.07009, 2.39817], atol=5e-6)
    assert eq5_printed(2.6, 2, 4, 0.2) > 1 > eq5_printed(2.3, 2, 4, 0.2)  # question 3: r = 2.6 is already separated


def test_01_q5_and_06_mass_ratio_with_xi_c_0_3_and_xi_c_20():
    eps_star = 1 / (1 - 2 * 0.3) ** 2 - 1  # xi_c = (1 - 1/sqrt(1 + eps))/2 solved by hand
    assert math.isclose(eps_star, 5.25)
    assert abs((1 - 1 / math.sqrt(21)) / 2 - 0.39089) < 5e-6


def test_07_q2_min_tire_force_at_r_4_and_largest_y0():
    amp = math.sqrt(eq5_printed(4.0, 6, 4, 0.4))
    assert abs((1 - amp) - 0.2) < 0.01  # min tire force alpha^2 (1 - |Xt|) is about 0.2 alpha^2
    assert abs(1 / amp - 1.257) < 1e-3


def _switching_rhs(alpha, eps, xi, y0, r):
    def rhs(t, z):
        xs, vs, xu, vu = z
        y = y0 * math.cos(r * t)
        fs = (xu - xs) + 2 * xi * (vu - vs)  # suspension force on the body, eq. (1)
        tire = alpha**2 * max(0.0, 1.0 - (xu - y)) - alpha**2  # unilateral tire about the static load, eqs. (2)-(3)
        return [vs, fs, vu, -eps * fs + tire]

    return rhs


def test_07_q4_from_rest_the_wheel_lifts_off_at_r_4_below_S():
    # From static equilibrium with the road at its crest (qcsep's initial="rest"), by solve_ivp of eqs. (1)-(3).
    from scipy.integrate import solve_ivp

    r, y0 = 4.0, 1.0
    sol = solve_ivp(_switching_rhs(6, 4, 0.4, y0, r), (0, 10 * 2 * math.pi / r), [0, 0, 0, 0], max_step=0.002, rtol=1e-9, atol=1e-11)
    xt = sol.y[2] - y0 * np.cos(r * sol.t)
    assert xt.max() > 1  # lifts off
    assert separation_points_brute_force(6, 4, 0.4)[0][0] > 4.39  # although S is above 4.39


def test_07_q5_low_damping_at_r_6_still_repeats_every_period():
    # Question 5: at xi = 0.1, r = 6 the wheel flies about half the time, yet the steady state
    # still repeats every forcing period. (The box once read a multiple of the period.)
    car = qcsep.Suspension(6, 4, 0.1)
    st = qcsep.steady_state(car, 6.0)
    assert st.converged and st.period_multiple == 1 and 0.4 < st.flight_fraction < 0.6
    # Independently: the DOP853 reference split at every switch, started on the reported state,
    # returns to it after one period and again after two.
    states = poincare(car, 6.0, st.state, 2)
    assert np.abs(states - st.state).max() < 1e-6


def test_09_q2_xi_0_2_alpha_2_has_two_separation_intervals():
    roots = separation_points_brute_force(2, 4, 0.2)[0]
    assert len(roots) == 3  # separated in [r1, r2] and [r3, inf): two intervals, contact between r2 and r3


def _speeds(ms, mu, ks, kt, cs, wavelength, amplitude_mm):
    eps, omega_s = ms / mu, math.sqrt(ks / ms)
    alpha, xi = math.sqrt(eps * kt / ks), cs / (2 * math.sqrt(ks * ms))
    y0 = amplitude_mm / (1e3 * (ms + mu) * 9.81 / kt)
    roots = separation_points_brute_force(alpha, eps, xi, y0)[0]
    return roots * omega_s * wavelength / (2 * math.pi) * 3.6


def test_10_q1_worn_truck_dampers_widen_the_band():
    t = qcsep.preset("truck_axle")
    full = _speeds(t.ms, t.mu, t.ks, t.kt, t.cs, 1.0, 20.0)
    worn = _speeds(t.ms, t.mu, t.ks, t.kt, t.cs / 2, 1.0, 20.0)
    assert len(full) == 2 and len(worn) == 4  # worn dampers add a narrow band near the body resonance ...
    assert worn[-2] < full[0] and worn[-1] > full[1]  # ... and widen the wheel-hop band
    assert worn[1] < 10  # the new band is at walking speed


def test_10_q2_stiffer_tire_raises_y0():
    s = qcsep.preset("sedan")
    assert (s.ms + s.mu) * 9.81 / (2 * s.kt) < (s.ms + s.mu) * 9.81 / s.kt  # delta halves, so Y0 = y0 / delta doubles


def test_10_q3_stiffer_spring_lowers_alpha_but_the_sedan_band_narrows():
    s = qcsep.preset("sedan")
    eps = s.ms / s.mu
    assert math.sqrt(eps * s.kt / (1.5 * s.ks)) < math.sqrt(eps * s.kt / s.ks)
    widths = [np.ptp(_speeds(s.ms, s.mu, k, s.kt, s.cs, 1.0, 20.0)) for k in (s.ks, 1.5 * s.ks)]
    assert widths[1] < widths[0]  # the question's "slightly narrower": xi and omega_s change too


# --------------------------------------------------------------------------- notebook 12, the true separation map

CAR_12 = qcsep.Suspension(3, 8, 0.08)


def test_12_linear_separation_points_of_the_hopping_car():
    roots = separation_points_brute_force(3, 8, 0.08, r_max=60.0)[0]
    np.testing.assert_allclose(roots, [0.5861, 1.0073, 3.5932], atol=5e-5)
    # Swept up the wheel is on the road up to 0.58: eq. (5) is below 1 there and above 1 at 0.59.
    assert eq5_printed(0.58, 3, 8, 0.08) < 1 < eq5_printed(0.59, 3, 8, 0.08)


def _down_states(r):
    sweep = qcsep.frequency_sweep(CAR_12, r, direction="down", progress=False)
    return dict(zip(np.round(sweep.r, 2), sweep.state))


@pytest.mark.slow
def test_12_the_wheel_keeps_hopping_down_to_0_36_and_contact_coexists():
    # The notebook prints: swept down, hopping down to r = 0.36; the sweeps differ for 0.36-0.59.
    from switching_reference import linear_start, max_xt

    r = np.round(np.arange(0.30, 0.625, 0.01), 2)
    states = _down_states(r)
    for ri in (0.36, 0.45, 0.58):
        # The DOP853 reference, split at every switch: the down sweep's state is a hopping orbit
        # (it returns after one period and flies), and the in-contact orbit of eq. (5) coexists.
        hop = states[ri]
        assert np.abs(poincare(CAR_12, ri, hop, 1)[0] - hop).max() < 1e-6
        assert max_xt(CAR_12, ri, hop, 1, points=4001) > 1.5
        contact = linear_start(CAR_12, ri)
        assert np.abs(poincare(CAR_12, ri, contact, 1)[0] - contact).max() < 1e-8
        assert max_xt(CAR_12, ri, contact, 1, points=4001) < 1.0
    # One step further down the hopping orbit is gone: the motion from the r = 0.36 orbit, now at
    # r = 0.35, settles on the road.
    last = poincare(CAR_12, 0.35, states[0.36], 100)[-1]
    assert max_xt(CAR_12, 0.35, last, 2, points=4001) < 1.0


def test_12_period_7_at_r_4_3_and_quasi_periodic_at_4_5():
    # The notebook prints the up sweep from 3.6 to 5.0: period 7 at 4.3, quasi-periodic at 4.5.
    r = np.round(np.arange(3.6, 5.01, 0.1), 1)
    sweep = qcsep.frequency_sweep(CAR_12, r, direction="up", progress=False)
    state = dict(zip(np.round(sweep.r, 1), sweep.state))
    seven = poincare(CAR_12, 4.3, state[4.3], 7)
    assert np.abs(seven[-1] - state[4.3]).max() < 1e-6  # back after seven periods
    assert np.abs(seven[:-1] - state[4.3]).max(axis=1).min() > 1e-3  # and not before
    # Quasi-periodic: over 60 periods the reference's Poincare samples never repeat (no period up to
    # 12) yet stay bounded.
    samples = poincare(CAR_12, 4.5, state[4.5], 60)
    tail = samples[24:]
    for n in range(1, 13):
        assert np.abs(tail[n:] - tail[:-n]).max() > 1e-3, n
    assert np.abs(samples).max() < 50


@pytest.mark.slow
def test_12_attractor_counts():
    # The notebook prints {'r = 0.3': 1, 'r = 0.45': 2}. At 0.45 the two orbits of the band test
    # coexist; at 0.3 the motion from a spread of starts (rest, the linear orbit, high flights)
    # always settles on the road, per the reference.
    from switching_reference import max_xt

    starts = [np.zeros(4), np.array([5.0, 8.0, 0.0, 0.0]), np.array([-3.0, 12.0, 1.0, -2.0])]
    for z0 in starts:
        last = poincare(CAR_12, 0.3, z0, 40)[-1]
        assert max_xt(CAR_12, 0.3, last, 1, points=4001) < 1.0


# --------------------------------------------------------------------------- exercise answers
# What the solution cells of notebooks 02-07 and 10 show, pinned here (the cells only print it).


def _alpha_b_reference(r, eps, xi):
    """Every alpha with printed eq. (5) = 1 at r, by a scan and brentq."""
    a = np.geomspace(0.05, 20 * r + 20, 20001)
    g = lambda alpha: eq5_printed(r, alpha, eps, xi) - 1  # noqa: E731
    v = g(a)
    idx = np.nonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)[0]
    return [brentq(g, a[i], a[i + 1], xtol=1e-14) for i in idx]


def test_02_exercise_1_s_of_fig_2():
    (r_s,) = separation_points_brute_force(6, 4, 0.4, r_max=60.0)[0]
    assert abs(r_s - 4.39574) < 5e-6
    np.testing.assert_allclose(qcsep.separation_points(qcsep.Suspension(6, 4, 0.4)), [r_s], atol=1e-9)


def test_02_exercise_2_qcsep_counts_change_at_the_reference_xi_star():
    r_low = np.linspace(0.5, 1.5, 20001)
    xi_star = brentq(lambda xi: np.sqrt(eq5_printed(r_low, 6, 4, xi)).max() - 1, 0.01, 0.2, xtol=1e-9)
    count = lambda xi: len(qcsep.separation_points(qcsep.Suspension(6, 4, xi)))  # noqa: E731
    assert count(0.01) == 3 and count(xi_star - 1e-4) == 3 and count(xi_star + 1e-4) == 1 and count(0.4) == 1


def test_03_exercise_1_s_at_r_5_is_qcsep_last_point():
    (alpha_5,) = _alpha_b_reference(5.0, 4, 0.4)
    assert abs(eq5_printed(5.0, alpha_5, 4, 0.4) - 1) < 1e-10
    assert abs(qcsep.separation_points(qcsep.Suspension(alpha_5, 4, 0.4))[-1] - 5.0) < 1e-9


def test_03_exercise_2_tire_for_alpha_10():
    ms, ks = 400, 25_600
    kt = 10**2 * ks * 50 / ms  # alpha^2 = (ms / mu) kt / ks solved by hand: 320 kN/m
    assert kt == 320_000
    car = qcsep.QuarterCar(ms=ms, mu=50, ks=ks, kt=kt, cs=1920)
    assert abs(car.nondimensional().alpha - 10) < 1e-12


def test_04_exercise_1_p_by_hand():
    r, a, e, x = 3.0, 2.0, 4.0, 0.4
    z1, z2 = r**2 * (r**2 - a**2) + (a**2 - (1 + e) * r**2), 2 * r * x * (a**2 - (1 + e) * r**2)
    assert math.isclose(z1, 4) and math.isclose(z2, -98.4)  # the hand values the solution prints
    xt = math.sqrt(eq5_printed(r, a, e, x))
    assert xt > 1  # separated
    assert abs(float(qcsep.relative_amplitude(qcsep.Suspension(2, 4, 0.4), 3)) - xt) < 1e-12


def test_04_exercise_2_alpha_b_at_r_3_grows_with_damping_from_3():
    xis = [0.0, 0.2, 0.4, 1.0, 2.0]
    ref = [_alpha_b_reference(3.0, 4, xi) for xi in xis]
    assert all(len(roots) == 1 for roots in ref)
    ref = [roots[0] for roots in ref]
    assert abs(ref[0] - 3) < 1e-9 and abs(ref[2] - 3.96) < 5e-3 and abs(ref[-1] - 8.07) < 5e-3  # the solution's numbers
    assert np.all(np.diff(ref) > 0)
    np.testing.assert_allclose(qcsep.separation_boundary(3.0, 4, xi=np.array(xis)), ref, rtol=1e-9)
    xi = np.linspace(0, 2, 201)
    assert np.all(eq5_printed(3.0, 0.99 * ref[0], 4, xi) > 1)  # below alpha = 3: separated for every xi


_GAP_GRID = np.linspace(0.2, 3.0, 20001)


def _has_gap(eps, xi, r_grid=_GAP_GRID):
    return bool(np.isnan(qcsep.separation_boundary(r_grid, eps, xi=xi)).any())


@pytest.mark.parametrize("eps", [4, 20])
def test_05_and_06_exercise_1_the_branches_join_at_the_formula_xi_c(eps):
    xi_c = (1 - 1 / math.sqrt(1 + eps)) / 2
    assert _has_gap(eps, xi_c - 0.005) and not _has_gap(eps, xi_c + 0.005)
    # Independently: just below xi_c some r has no alpha with eq. (5) = 1, just above every r has one.
    r = np.linspace(0.2, 3.0, 141)
    assert any(not _alpha_b_reference(ri, eps, xi_c - 0.005) for ri in r)
    assert all(_alpha_b_reference(ri, eps, xi_c + 0.005) for ri in r)


def test_06_exercise_1_symbolic_xi_c_20():
    import sympy as sp

    from qcsep.linear import symbolic as S

    assert abs(float(sp.N(S.critical_damping_expr().subs(S.eps, 20))) - (1 - 1 / math.sqrt(21)) / 2) < 1e-12


@pytest.mark.parametrize(("alpha", "eps", "xi"), [(2.5, 4, 0.2)] + [(3.0, e, 0.3) for e in (2.0, 4.0, 8.0, 12.0, 20.0)])  # Fig. 6
def test_05_and_06_exercise_2_separation_points_match_the_printed_eq_5(alpha, eps, xi):
    ref = separation_points_brute_force(alpha, eps, xi, r_max=60.0)[0]
    np.testing.assert_allclose(qcsep.separation_points(qcsep.Suspension(alpha, eps, xi)), ref, atol=1e-7)


def test_07_exercise_1_largest_contact_y0_at_r_4():
    car = qcsep.Suspension(6, 4, 0.4)
    y0_max = 1 / math.sqrt(eq5_printed(4.0, 6, 4, 0.4))
    assert qcsep.steady_state(car.replace(y0=0.99 * y0_max), 4.0).flight_fraction == 0
    assert qcsep.steady_state(car.replace(y0=1.01 * y0_max), 4.0).flight_fraction > 0


def test_07_exercise_2_free_flight_of_the_centre_of_mass():
    # In flight the tire force is zero, so eqs. (1)-(2) give eps Xs'' + Xu'' = -alpha^2 (gravity, nondimensional).
    car = qcsep.Suspension(6, 4, 0.4)
    resp = qcsep.simulate(car, 6.0, periods=1, initial=qcsep.steady_state(car, 6.0).state, samples_per_period=512)
    lift, land = resp.events[0].time, resp.events[1].time
    inside = (resp.t > lift + 1e-3) & (resp.t < land - 1e-3)
    accel = 2 * np.polyfit(resp.t[inside], car.eps * resp.xs[inside] + resp.xu[inside], 2)[0]
    assert abs(accel + car.alpha**2) < 1e-6


def _preset_speeds(name, wavelength, amplitude_mm):
    p = qcsep.preset(name)
    return _speeds(p.ms, p.mu, p.ks, p.kt, p.cs, wavelength, amplitude_mm)


def test_10_exercise_1_sedan_keeps_contact_up_to_the_critical_amplitude():
    s = qcsep.preset("sedan")
    eps, alpha, xi = s.ms / s.mu, math.sqrt(s.ms / s.mu * s.kt / s.ks), s.cs / (2 * math.sqrt(s.ks * s.ms))
    r = np.linspace(0.01, 40, 400001)
    peak = math.sqrt(eq5_printed(r, alpha, eps, xi).max())
    amplitude_max = 1e3 * (s.ms + s.mu) * 9.81 / s.kt / peak
    for wavelength in (0.5, 1.0, 5.0):
        assert _preset_speeds("sedan", wavelength, 0.999 * amplitude_max).size == 0
        assert _preset_speeds("sedan", wavelength, 1.001 * amplitude_max).size == 2
        assert qcsep.separation_speeds(s, wavelength, amplitude_mm=0.999 * amplitude_max).size == 0
        assert qcsep.separation_speeds(s, wavelength, amplitude_mm=1.001 * amplitude_max).size == 2


def test_10_exercise_2_speeds_scale_with_wavelength():
    v1, v3 = _preset_speeds("compact", 1.0, 10.0), _preset_speeds("compact", 3.0, 10.0)
    assert v1.size > 0
    np.testing.assert_allclose(v3, 3 * v1, rtol=1e-12)
    np.testing.assert_allclose(qcsep.separation_speeds(qcsep.preset("compact"), 1.0, amplitude_mm=10.0), v1, rtol=1e-7)
    np.testing.assert_allclose(qcsep.separation_speeds(qcsep.preset("compact"), 3.0, amplitude_mm=10.0), v3, rtol=1e-7)


@pytest.mark.parametrize("amplitude", [20.0, 5.0])
def test_10_exercise_3_odd_count_of_speeds_iff_y0_above_1(amplitude):
    p = qcsep.preset("race_car")
    y0 = amplitude / (1e3 * (p.ms + p.mu) * 9.81 / p.kt)
    ref = _preset_speeds("race_car", 1.0, amplitude)
    assert (ref.size % 2 == 1) == (y0 > 1)
    assert (y0 > 1) == (amplitude == 20.0)  # one case of each
    np.testing.assert_allclose(qcsep.separation_speeds(p, 1.0, amplitude_mm=amplitude), ref, rtol=1e-7)


# --------------------------------------------------------------------------------------------- notebook 15
# The parts' answers from tests/parts_reference.py (solve_ivp, one event per switching function, its own Newton
# for the periodic orbits) and, for the tyre-damped separation point, a complex linear solve of the in-contact car.
# qcsep only supplies a starting guess for the reference's Newton iteration.
FIG2 = qcsep.Suspension(6, 4, 0.4)


def _reference_orbit(car, r):
    import parts_reference as pr

    guess = qcsep.steady_state(car, r).state
    orbit = pr.newton_periodic(car, r, guess)
    assert orbit.residual < 1e-9 and np.all(np.abs(orbit.multipliers) < 1)  # a stable orbit of the reference itself
    return pr.simulate(car, r, orbit.z, 2 * math.pi / r)


def _off_road(run):
    return (run.time_in["compressed_free"] + run.time_in["airborne"]) / run.t_end


def _tyre_damped_force_ratio(r, alpha, eps, xi, eta):
    # Harmonic Y = exp(i r t): body A, wheel B; the tyre is the complex stiffness alpha^2 (1 + i eta r).
    c, kt = 1 + 2j * xi * r, alpha**2 * (1 + 1j * eta * r)
    m = np.array([[-(r**2) + c, -c], [-eps * c, -(r**2) + eps * c + kt]])
    a, b = np.linalg.solve(m, [0.0, kt])
    return abs((1 + 1j * eta * r) * (b - 1))  # dynamic tyre force over the static load


def test_15_q1_the_damped_tyre_lifts_off_at_xt_0_870_with_rate_2_61():
    car = FIG2.replace(tyre_damping=0.05)
    run = _reference_orbit(car, 5.0)
    (t_off,) = [t for t, name, old, new in run.events if name == "tyre force" and old == "contact"]
    piece = next(p for p in run.pieces if p.t0 <= t_off <= p.t1)
    xs, xu, vs, vu = piece.sol(t_off)
    xt, rate = xu - math.cos(5.0 * t_off), vu + 5.0 * math.sin(5.0 * t_off)
    assert abs(xt - 0.870) < 5e-4 and abs(rate - 2.61) < 5e-3
    assert abs(xt - (1 - 0.05 * rate)) < 1e-9  # the force is zero there, while the tyre is still compressed


def test_15_q2_the_bump_stop_is_hit_once_a_period_and_delays_the_first_flight():
    stop = dict(bump_stop_gap=1.0, bump_stop_stiffness=5.0)
    run = _reference_orbit(FIG2.replace(**stop), 5.0)
    assert sum(1 for _, name, _, new in run.events if name == "bump stop" and new == "engaged") == 1
    assert abs(_off_road(run) - 0.279) < 5e-4 and abs(_off_road(_reference_orbit(FIG2, 5.0)) - 0.329) < 5e-4
    # The sweep's grid (40 points on [0.5, 10]): 4.40 flies without the stop, not with it; 4.64 flies with it.
    grid = np.linspace(0.5, 10.0, 40)
    r_paper, r_stop = grid[np.argmin(abs(grid - 4.40))], grid[np.argmin(abs(grid - 4.64))]
    assert _off_road(_reference_orbit(FIG2, r_paper)) > 0 and _off_road(_reference_orbit(FIG2.replace(**stop), r_paper)) == 0
    assert _off_road(_reference_orbit(FIG2.replace(**stop), r_stop)) > 0
    assert eq5_printed(grid[grid < r_paper][-1], 6, 4, 0.4) < 1  # the point before is in contact by eq. (5)


def test_15_q3_rebound_damping_flies_at_r_4_and_packs_the_suspension_down():
    assert eq5_printed(4.0, 6, 4, 0.4) < 1  # the paper's car stays on the road
    run = _reference_orbit(FIG2.replace(rebound_ratio=2.5), 4.0)
    assert abs(_off_road(run) - 0.0801) < 5e-5
    t = np.linspace(0.0, run.t_end, 8193)
    z = np.column_stack([next(p for p in run.pieces if p.t0 <= ti <= p.t1).sol(ti) for ti in t])
    mean_compression = np.trapezoid(z[1] - z[0], t) / run.t_end
    assert abs(mean_compression - 2.06) < 5e-3


def test_15_q4_the_tyre_damped_s_is_where_the_switching_car_starts_to_fly():
    s0 = brentq(lambda r: _tyre_damped_force_ratio(r, 6, 4, 0.4, 0.0) - 1, 4.0, 5.0, xtol=1e-12)
    s = brentq(lambda r: _tyre_damped_force_ratio(r, 6, 4, 0.4, 0.05) - 1, 4.0, 5.5, xtol=1e-12)
    assert abs(s0 - 4.3957) < 5e-5 and abs(s - 4.8793) < 5e-5
    car = FIG2.replace(tyre_damping=0.05)
    assert _off_road(_reference_orbit(car, s - 0.02)) == 0 and _off_road(_reference_orbit(car, s + 0.02)) > 0.01
    grid = np.linspace(0.5, 10.0, 40)
    assert round(float(grid[grid > s][0]), 2) == 4.88 and round(float(grid[grid > s0][0]), 2) == 4.40
