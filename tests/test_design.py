"""qcsep.design against independent paths: the standard's own table, a complex 2x2 solve with
adaptive quadrature, a time-domain simulation filtered with scipy.signal, the printed eq. (5) on a
dense speed grid, a brute-force grid search, and the exact switching car (Monte Carlo)."""

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
from reference import eq5_printed

import qcsep
from qcsep import design

SEDAN = qcsep.preset("sedan")

# ISO 2631-1:1997 Table 3, W_k (weighting factor x 1000) at the nominal one-third-octave frequencies.
TABLE3_WK = {
    0.1: 31.2,
    0.125: 48.6,
    0.16: 79.0,
    0.2: 121,
    0.25: 182,
    0.315: 263,
    0.4: 352,
    0.5: 418,
    0.63: 459,
    0.8: 477,
    1.0: 482,
    1.25: 484,
    1.6: 494,
    2.0: 531,
    2.5: 631,
    3.15: 804,
    4.0: 967,
    5.0: 1039,
    6.3: 1054,
    8.0: 1036,
    10.0: 988,
    12.5: 902,
    16.0: 768,
    20.0: 636,
    25.0: 513,
    31.5: 405,
    40.0: 314,
    50.0: 246,
    63.0: 186,
    80.0: 132,
    100.0: 88.7,
    125.0: 54.0,
    160.0: 28.5,
    200.0: 15.2,
    250.0: 7.90,
    315.0: 3.98,
    400.0: 1.95,
}


def last_digit(value: float) -> float:
    """One unit in the last of the table's three significant digits."""
    return 10.0 ** (math.floor(math.log10(value)) - 2)


def test_wk_reproduces_the_standards_table_to_its_last_digit():
    f = np.array(list(TABLE3_WK))
    table = np.array(list(TABLE3_WK.values()))
    w = 1e3 * design.iso2631_weighting(f)
    # The table is printed to three digits; the filter reproduces every entry to within one unit
    # of the last (most to half a unit: the standard computed it with its own rounding of the constants).
    assert np.all(np.abs(w - table) <= np.array([last_digit(t) for t in table])), np.c_[f, table, w]
    assert np.mean(np.abs(w - table) <= 0.5 * np.array([last_digit(t) for t in table])) > 0.8


def test_wk_limits_and_complex_response():
    h = design.iso2631_weighting([1e-3, 1e4], complex_response=True)
    assert abs(h[0]) < 1e-4 and abs(h[1]) < 1e-4  # band limited
    # Between the band edges and below the step the weighting is (f5 / f6)^2 = 0.5.
    assert abs(design.iso2631_weighting(1.0) - (2.37 / 3.35) ** 2) < 0.02


@pytest.mark.parametrize(
    "a_w, label",
    [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.5, "a little uncomfortable to fairly uncomfortable"),
        (0.7, "fairly uncomfortable"),
        (1.0, "uncomfortable"),
        (1.3, "uncomfortable to very uncomfortable"),
        (2.2, "very uncomfortable to extremely uncomfortable"),
        (10.0, "extremely uncomfortable"),
    ],
)
def test_comfort_label_annex_c(a_w, label):
    assert design.comfort_label(a_w) == label


# --------------------------------------------------------------------------- metrics: 2x2 complex solve


def reference_variances(car, road_class, speed_kmh):
    """Variances by a complex 2x2 solve per frequency and adaptive quadrature over the ISO band."""
    v = speed_kmh / 3.6
    gd0 = qcsep.ROAD_CLASSES[road_class]
    m = np.diag([car.ms, car.mu])
    k = np.array([[car.ks, -car.ks], [-car.ks, car.ks + car.kt]])
    c = np.array([[car.cs, -car.cs], [-car.cs, car.cs]])

    def responses(log_n):
        n = math.exp(log_n)
        w = 2 * math.pi * v * n
        xs, xu = np.linalg.solve(-(w**2) * m + 1j * w * c + k, np.array([0.0, car.kt]))
        acc = -(w**2) * xs
        wk = design.iso2631_weighting(v * n)
        force = car.kt * (1.0 - xu)
        g = gd0 * (n / 0.1) ** -2 * n  # dn = n d(ln n)
        return np.array([abs(acc) ** 2, abs(wk * acc) ** 2, abs(xs - xu) ** 2, abs(force) ** 2, w**2 * abs(force) ** 2]) * g

    lo, hi = math.log(qcsep.ISO_BAND[0]), math.log(qcsep.ISO_BAND[1])
    out = []
    for i in range(5):
        val, _ = scipy.integrate.quad(
            lambda x: responses(x)[i],
            lo,
            hi,
            limit=2000,
            epsabs=0,
            epsrel=1e-10,
            points=[math.log(f / v) for f in (car.body_frequency_hz, car.wheel_hop_frequency_hz)],
        )
        out.append(val)
    return out


@pytest.mark.parametrize("cs", [300.0, 1920.0, 6000.0])
def test_ride_metrics_agree_with_a_complex_2x2_solve(cs):
    car = qcsep.QuarterCar(ms=SEDAN.ms, mu=SEDAN.mu, ks=SEDAN.ks, kt=SEDAN.kt, cs=cs)
    acc2, wacc2, travel2, force2, force_rate2 = reference_variances(car, "C", 90.0)
    m = design.ride_metrics(car, "C", speed_kmh=90.0, travel_limit_m=0.05)
    static = (car.ms + car.mu) * car.g
    assert m.acceleration_rms_m_per_s2 == pytest.approx(math.sqrt(acc2), rel=1e-4)
    assert m.a_w_m_per_s2 == pytest.approx(math.sqrt(wacc2), rel=1e-4)
    assert m.travel_rms_m == pytest.approx(math.sqrt(travel2), rel=1e-4)
    assert m.dlc == pytest.approx(math.sqrt(force2) / static, rel=1e-4)
    dlc = math.sqrt(force2) / static
    rice = math.sqrt(force_rate2 / force2) * math.exp(-0.5 / dlc**2) / (2 * math.pi)
    assert m.lift_offs_per_s == pytest.approx(rice, rel=1e-3)
    assert m.lift_off_probability == pytest.approx(0.5 * math.erfc(1 / dlc / math.sqrt(2)), rel=1e-3)
    assert m.travel_exceedance_probability == pytest.approx(math.erfc(0.05 / math.sqrt(travel2) / math.sqrt(2)), rel=1e-3)


def test_chart_points_equal_ride_metrics_and_the_road_modules_dlc():
    ks, cs = np.linspace(15e3, 60e3, 7), np.geomspace(400.0, 6000.0, 6)
    chart = design.design_chart(SEDAN, "D", speed_kmh=110.0, ks_n_per_m=ks, cs_n_s_per_m=cs)
    for i, j in [(0, 0), (3, 2), (6, 5)]:
        car = qcsep.QuarterCar(ms=SEDAN.ms, mu=SEDAN.mu, ks=ks[i], kt=SEDAN.kt, cs=cs[j])
        m = design.ride_metrics(car, "D", speed_kmh=110.0)
        assert float(chart.a_w_m_per_s2[i, j]) == pytest.approx(float(m.a_w_m_per_s2), rel=2e-4)
        assert float(chart.dlc[i, j]) == pytest.approx(float(qcsep.dynamic_load_coefficient(car, "D", speed_kmh=110.0)), rel=2e-4)


def test_ride_metrics_over_speeds_and_undamped_car():
    m = design.ride_metrics(SEDAN, "B", speed_kmh=[[40.0, 80.0], [120.0, 160.0]])
    assert m.a_w_m_per_s2.shape == (2, 2) and np.all(np.diff(m.a_w_m_per_s2.ravel()) > 0)
    assert np.all(np.isnan(m.travel_exceedance_probability))
    with pytest.raises(qcsep.UndampedResonanceError, match="cs > 0"):
        design.ride_metrics(qcsep.QuarterCar(ms=400, mu=50, ks=25_600, kt=200_000, cs=0.0), "B", speed_kmh=80.0)


# --------------------------------------------------------------------------- a_w in the time domain


def wk_analog(p=design.WK_PARAMETERS):
    """W_k as one analogue transfer function (numerator, denominator), multiplied out from Annex A."""
    w = {k: 2 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6")}
    q1 = 1 / math.sqrt(2)
    num = np.polymul(
        np.polymul([1, 0, 0], [w["f2"] ** 2]), np.polymul(np.array([1, w["f3"]]) * w["f4"] ** 2 / w["f3"], [1, w["f5"] / p["Q5"], w["f5"] ** 2])
    )
    den = np.polymul(
        np.polymul([1, w["f1"] / q1, w["f1"] ** 2], [1, w["f2"] / q1, w["f2"] ** 2]),
        np.polymul([1, w["f4"] / p["Q4"], w["f4"] ** 2], [1, w["f6"] / p["Q6"], w["f6"] ** 2]),
    )
    return num, den


@pytest.mark.slow
def test_time_domain_a_w_agrees_with_the_spectral_integral():
    car, speed = SEDAN, 72.0
    road = qcsep.iso8608_profile("C", length_m=12_000.0, dx_m=0.05, seed=11)
    t = road.x_m / (speed / 3.6)
    # The in-contact linear car (eqs. 1-2 in SI), states (xs, xu, vs, vu), output the body acceleration.
    ms, mu, ks, kt, cs = car.ms, car.mu, car.ks, car.kt, car.cs
    a = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-ks / ms, ks / ms, -cs / ms, cs / ms], [ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu]])
    b = np.array([[0], [0], [0], [kt / mu]])
    c = a[2:3]
    _, acc, _ = scipy.signal.lsim((a, b, c, np.zeros((1, 1))), road.height_m, t)
    _, weighted, _ = scipy.signal.lsim(scipy.signal.lti(*wk_analog()), acc, t)
    keep = t > 20.0  # the start-up transients of the car and of the filter's 0.4 Hz high pass
    segments = np.array_split(weighted[keep], 12)
    mean_squares = np.array([np.mean(s**2) for s in segments])
    a_w_time = math.sqrt(mean_squares.mean())
    se = mean_squares.std(ddof=1) / math.sqrt(len(segments)) / (2 * a_w_time)  # of the RMS, by the delta method
    a_w = float(design.ride_metrics(car, "C", speed_kmh=speed).a_w_m_per_s2)
    assert abs(a_w_time - a_w) < 3 * se + 0.01 * a_w, (a_w_time, a_w, se)
    assert se < 0.05 * a_w  # the check has teeth


# --------------------------------------------------------------------------- harmonic separation


def test_harmonic_separation_matches_a_dense_speed_scan_of_the_printed_eq5():
    ks = np.linspace(12e3, 70e3, 9)
    cs = np.geomspace(300.0, 8000.0, 9)
    band = (20.0, 90.0)
    h = dict(amplitude_mm=12.0, wavelength_m=1.5, speed_kmh=band)
    chart = design.design_chart(SEDAN, "C", speed_kmh=80.0, ks_n_per_m=ks, cs_n_s_per_m=cs, harmonic=h)
    flags = chart.harmonic_separates.values
    eps = SEDAN.ms / SEDAN.mu
    delta_mm = 1e3 * (SEDAN.ms + SEDAN.mu) * SEDAN.g / SEDAN.kt
    speeds = np.linspace(*band, 40001)
    checked = 0
    for i, k in enumerate(ks):
        omega_s = math.sqrt(k / SEDAN.ms)
        r = 2 * math.pi * speeds / 3.6 / (1.5 * omega_s)
        for j, c in enumerate(cs):
            amp2 = (12.0 / delta_mm) ** 2 * eq5_printed(r, math.sqrt(eps * SEDAN.kt / k), eps, c / (2 * math.sqrt(k * SEDAN.ms)))
            if abs(amp2.max() - 1) < 1e-3:
                continue  # a tangency: the scan cannot decide
            assert flags[i, j] == (amp2.max() > 1), (k, c)
            checked += 1
    assert checked > 70 and flags.any() and not flags.all()


# --------------------------------------------------------------------------- Pareto front


def test_pareto_front_is_the_brute_force_nondominated_set():
    chart = design.design_chart(
        SEDAN, "C", speed_kmh=100.0, ks_n_per_m=np.linspace(10e3, 60e3, 15), cs_n_s_per_m=np.geomspace(300.0, 8000.0, 17), travel_limit_m=0.05
    )
    front = design.pareto_front(chart, "dlc", max_travel_exceedance_probability=0.01)
    a = chart.a_w_m_per_s2.values.ravel()
    d = chart.dlc.values.ravel()
    ok = chart.travel_exceedance_probability.values.ravel() <= 0.01
    brute = {(x, y) for x, y, o in zip(a, d, ok) if o and not np.any(ok & (a <= x) & (d <= y) & ((a < x) | (d < y)))}
    assert brute == set(zip(front.a_w_m_per_s2.values, front.dlc.values))


# --------------------------------------------------------------------------- the optimiser


def brute_force(car, road_class, speeds, p_max, limit, p_travel, ks_bounds, cs_bounds, n=121):
    ks = np.geomspace(*ks_bounds, n)
    cs = np.geomspace(*cs_bounds, n)
    charts = [design.design_chart(car, road_class, speed_kmh=v, ks_n_per_m=ks, cs_n_s_per_m=cs, travel_limit_m=limit) for v in speeds]
    worst = np.max([c.a_w_m_per_s2.values for c in charts], axis=0)
    ok = np.all([c.lift_off_probability.values <= p_max for c in charts], axis=0)
    if limit is not None:
        ok &= np.all([c.travel_exceedance_probability.values <= p_travel for c in charts], axis=0)
    step = np.max(np.abs(np.diff(worst, axis=0))), np.max(np.abs(np.diff(worst, axis=1)))
    return worst, ok, max(step)


@pytest.mark.slow
@pytest.mark.parametrize("road_class, speeds, p_max, limit", [("C", [60.0, 120.0], 1e-3, 0.05), ("C", [50.0, 90.0, 130.0], 1e-4, None)])
def test_optimum_beats_every_feasible_grid_point(road_class, speeds, p_max, limit):
    best = design.optimize_suspension(SEDAN, road_class, speeds_kmh=speeds, max_lift_off_probability=p_max, travel_limit_m=limit)
    assert best.feasible
    worst, ok, step = brute_force(
        SEDAN, road_class, speeds, p_max, limit, design.TRAVEL_EXCEEDANCE_PROBABILITY, best.ks_bounds_n_per_m, best.cs_bounds_n_s_per_m
    )
    assert ok.any()
    # No feasible grid point is better than the optimum by more than a fraction of the grid's step in a_w.
    assert worst[ok].min() >= best.worst_a_w_m_per_s2 - 0.1 * step, (worst[ok].min(), best.worst_a_w_m_per_s2, step)
    # The optimum meets the constraints, recomputed by ride_metrics (its own quadrature).
    assert np.all(best.metrics.lift_off_probability <= p_max * (1 + 1e-3))
    if limit is not None:
        assert np.all(best.metrics.travel_exceedance_probability <= design.TRAVEL_EXCEEDANCE_PROBABILITY * (1 + 1e-2))
    assert best.worst_a_w_m_per_s2 == pytest.approx(float(best.metrics.a_w_m_per_s2.max()), rel=1e-3)


def test_infeasible_request_names_the_binding_constraint_and_violates_least():
    best = design.optimize_suspension(SEDAN, "E", speeds_kmh=[80.0, 120.0], max_lift_off_probability=1e-4, travel_limit_m=0.2)
    assert not best.feasible and best.binding == "lift-off probability at 120 km/h"
    ks = np.geomspace(*best.ks_bounds_n_per_m, 81)
    cs = np.geomspace(*best.cs_bounds_n_s_per_m, 81)
    dlc_grid = design.design_chart(SEDAN, "E", speed_kmh=120.0, ks_n_per_m=ks, cs_n_s_per_m=cs).dlc.values
    assert float(best.metrics.dlc[-1]) <= dlc_grid.min() * (1 + 1e-4)


def test_monte_carlo_at_the_optimum_is_consistent_with_the_gaussian_estimate():
    best = design.optimize_suspension(SEDAN, "D", speeds_kmh=[50.0], max_lift_off_probability=2e-3)
    assert best.feasible and best.active == ("lift-off probability at 50 km/h",)
    check = design.verify_by_simulation(best, length_m=5000.0, runs=4, seed=3, progress=False)
    assert check.judged.all() and check.dlc[0] < design.GAUSSIAN_DLC_LIMIT
    # The exact flight share, by the switching car, against Phi(-1/DLC) = 2e-3 (independent of the optimiser),
    # within 3 standard errors and the 25 % the Gaussian model may be off by at this DLC.
    assert check.exact_fraction[0] > 0 and check.consistent.all(), check.report()


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(ks_n_per_m=[]), "ks_n_per_m must be a 1-d grid of at least 2"),
        (dict(ks_n_per_m=[30e3, 20e3]), "ks_n_per_m must be strictly increasing"),
        (dict(ks_n_per_m=[-1.0, 20e3]), "ks_n_per_m must be a finite real number > 0"),
        (dict(ks_n_per_m=[1e3, 20e3]), r"ks_n_per_m must lie in \[1421"),
        (dict(cs_n_s_per_m=[0.0, 1000.0]), "cs_n_s_per_m must be a finite real number > 0"),
        (dict(cs_n_s_per_m=[[1.0, 2.0]]), "cs_n_s_per_m must be a 1-d grid"),
        (dict(road_class="Z"), "road_class must be one of the ISO 8608 classes"),
        (dict(speed_kmh=0.0), "speed_kmh must be a finite real number > 0"),
        (dict(travel_limit_m=-0.1), "travel_limit_m must be a finite real number in"),
        (dict(harmonic=dict(amplitude_mm=5.0)), "harmonic must be a dict with the keys"),
        (dict(harmonic=dict(amplitude_mm=5.0, wavelength_m=1.0, speed_kmh=(90, 30))), "low < high"),
    ],
)
def test_design_chart_bad_input(kwargs, match):
    args = dict(road_class="C", speed_kmh=80.0, ks_n_per_m=[20e3, 30e3], cs_n_s_per_m=[1000.0, 2000.0]) | kwargs
    with pytest.raises(ValueError, match=match):
        design.design_chart(SEDAN, args.pop("road_class"), speed_kmh=args.pop("speed_kmh"), **args)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(max_lift_off_probability=0.0), "max_lift_off_probability must be a finite real number in"),
        (dict(max_lift_off_probability=0.7), "max_lift_off_probability must be a finite real number in"),
        (dict(max_travel_exceedance_probability=1.0), r"max_travel_exceedance_probability must be a finite real number in \(0, 1\)"),
        (dict(ks_bounds_n_per_m=(30e3, 20e3)), "ks_bounds_n_per_m must have low < high"),
        (dict(cs_bounds_n_s_per_m=(0.0, 20e3)), "cs_bounds_n_s_per_m low must be a finite real number > 0"),
        (dict(speeds_kmh=[]), "speeds_kmh must hold at least one speed"),
    ],
)
def test_optimize_bad_input(kwargs, match):
    args = dict(speeds_kmh=[80.0]) | kwargs
    with pytest.raises(ValueError, match=match):
        design.optimize_suspension(SEDAN, "C", speeds_kmh=args.pop("speeds_kmh"), **args)


def test_other_bad_input():
    with pytest.raises(ValueError, match="a_w must be a finite real number >= 0"):
        design.comfort_label(np.nan)
    with pytest.raises(ValueError, match="f_hz must be a finite real number >= 0"):
        design.iso2631_weighting(-1.0)
    with pytest.raises(ValueError, match="holding must be one of"):
        design.pareto_front(design.design_chart(SEDAN, "C", speed_kmh=80.0, ks_n_per_m=[2e4, 3e4], cs_n_s_per_m=[1e3, 2e3]), "comfort")
    with pytest.raises(ValueError, match="needs a chart with travel_limit_m"):
        design.pareto_front(
            design.design_chart(SEDAN, "C", speed_kmh=80.0, ks_n_per_m=[2e4, 3e4], cs_n_s_per_m=[1e3, 2e3]), max_travel_exceedance_probability=0.01
        )
    with pytest.raises(TypeError, match="car must be a qcsep.QuarterCar"):
        design.ride_metrics(qcsep.Suspension(6, 4, 0.4), "C", speed_kmh=80.0)
    with pytest.raises(ValueError, match="ms must be a finite real number > 0"):
        qcsep.QuarterCar(ms=0.0, mu=50, ks=25_600, kt=200_000, cs=1920)


# --------------------------------------------------------------------------- notebook 14's questions


def test_14_q1_dlc_doubles_per_class_and_grows_about_sqrt2_with_twice_the_speed():
    force_c50 = reference_variances(SEDAN, "C", 50.0)[3]
    force_c100 = reference_variances(SEDAN, "C", 100.0)[3]
    force_d100 = reference_variances(SEDAN, "D", 100.0)[3]
    assert math.sqrt(force_d100 / force_c100) == pytest.approx(2.0, rel=1e-9)
    assert math.sqrt(force_c100 / force_c50) == pytest.approx(math.sqrt(2), rel=0.03)  # the notebook prints 1.4437


@pytest.mark.slow
def test_14_q2_dampers_for_least_dlc_and_least_a_w():
    from scipy.optimize import minimize_scalar

    def quantity(cs, index):
        car = qcsep.QuarterCar(ms=SEDAN.ms, mu=SEDAN.mu, ks=SEDAN.ks, kt=SEDAN.kt, cs=cs)
        return reference_variances(car, "C", 100.0)[index]

    dlc = minimize_scalar(lambda cs: quantity(cs, 3), bounds=(500.0, 8000.0), method="bounded", options={"xatol": 5.0})
    a_w = minimize_scalar(lambda cs: quantity(cs, 1), bounds=(200.0, 3000.0), method="bounded", options={"xatol": 5.0})
    static = (SEDAN.ms + SEDAN.mu) * SEDAN.g
    # The notebook's solution: about 2660 N s/m (DLC 0.216) and about 730 N s/m (a_w 1.06 m/s^2).
    assert abs(dlc.x - 2660) < 40 and abs(math.sqrt(dlc.fun) / static - 0.216) < 5e-4
    assert abs(a_w.x - 730) < 25 and abs(math.sqrt(a_w.fun) - 1.06) < 5e-3


def test_14_q3_the_sedan_keeps_contact_on_the_harmonic_road_and_the_soft_optimum_does_not():
    def separates(car):
        eps = car.ms / car.mu
        delta_mm = 1e3 * (car.ms + car.mu) * car.g / car.kt
        omega_s = math.sqrt(car.ks / car.ms)
        speeds = np.linspace(30.0, 80.0, 50001)
        r = 2 * math.pi * speeds / 3.6 / (1.0 * omega_s)
        amp2 = (10.0 / delta_mm) ** 2 * eq5_printed(r, math.sqrt(eps * car.kt / car.ks), eps, car.cs / (2 * math.sqrt(car.ks * car.ms)))
        return bool(amp2.max() > 1)

    assert not separates(SEDAN)
    best = design.optimize_suspension(SEDAN, "C", speeds_kmh=[60.0, 100.0, 130.0], max_lift_off_probability=1e-3, travel_limit_m=0.08)
    # The notebook's numbers: the softest spring allowed (0.3 x the sedan's), cs about 909 N s/m.
    assert best.car.ks == pytest.approx(0.3 * SEDAN.ks) and abs(best.car.cs - 909) < 5
    assert separates(best.car)


def test_14_panel_redraw_path_marks_the_best_feasible_design_of_the_chart():
    from qcsep import widgets

    panel = widgets.design_panel(grid=30)
    panel.choose(road_class="D", speed_kmh=80.0, max_lift_off_probability=0.01, travel_limit_mm=60.0)
    fig = panel.figure
    assert fig.params == dict(road_class="D", speed_kmh=80.0, max_lift_off_probability=0.01, travel_limit_mm=60.0)
    # Independently of the figure: the chart's designs meeting both limits, and the least a_w among them.
    chart = design.design_chart(SEDAN, "D", speed_kmh=80.0, ks_n_per_m=fig.ks, cs_n_s_per_m=fig.cs, travel_limit_m=0.06)
    ok = (chart.lift_off_probability.values <= 0.01) & (chart.travel_exceedance_probability.values <= 2 * 0.5 * math.erfc(3 / math.sqrt(2)))
    i, j = np.unravel_index(np.argmin(np.where(ok, chart.a_w_m_per_s2.values, np.inf)), ok.shape)
    assert fig.artists["best"].get_xydata()[0] == pytest.approx([fig.ks[i] / 1e3, fig.cs[j]])
    assert f"cs = {fig.cs[j]:.0f} N s/m" in panel.readout.value
    # The lift-off line is the contour Phi(-1/DLC) = 0.01 on the chart: DLC there is 1 / 2.3263.
    from scipy.interpolate import RegularGridInterpolator

    vertices = np.concatenate(fig.artists["lift_off"].get_segments())
    dlc_at = RegularGridInterpolator((fig.ks / 1e3, fig.cs), chart.dlc.values)(vertices)
    assert vertices.size and np.allclose(dlc_at, 1 / 2.326348, atol=2e-3)
    panel.choose(road_class="G")
    assert fig.data.best is None and "no design" in panel.readout.value
