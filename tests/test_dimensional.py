"""qcsep.dimensional: SI quarter car <-> the paper's nondimensional car, presets, road speeds.

Reference values are computed by hand (the arithmetic is in the comments) or from an independent
path: the paper's printed eq. (5), written out again below, evaluated at speeds converted with the
textbook formula omega = 2 pi v / lambda, and a brute-force sign-change search over a speed grid.
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from reference import eq5_printed
from scipy.optimize import brentq

import qcsep
from qcsep import PRESETS, QuarterCar, Scales, Suspension, frequency_ratio, preset, road_speed_kmh, separation_speeds

G = 9.81


def by_hand(ms, mu, ks, kt, cs, g=G):
    """The definitions of the nondimensional symbols, written out independently of qcsep.dimensional."""
    omega_s = math.sqrt(ks / ms)
    eps = ms / mu
    omega_u = math.sqrt(kt / mu)
    return dict(omega_s=omega_s, alpha=omega_u / omega_s, eps=eps, xi=cs / (2 * math.sqrt(ks * ms)), delta=(ms + mu) * g / kt)


def r_of_speed(speed_kmh, wavelength_m, ms, ks):
    """omega = 2 pi v / lambda with v in m/s, r = omega / sqrt(ks / ms)."""
    return 2 * np.pi * (np.asarray(speed_kmh) / 3.6) / wavelength_m / math.sqrt(ks / ms)


# Plausible SI cars (inside the plausibility limits: delta 0.1-300 mm, body 0.3-20 Hz).
cars = st.builds(
    dict,
    ms=st.floats(50.0, 20_000.0),
    mu=st.floats(5.0, 2_000.0),
    f_body=st.floats(0.5, 5.0),
    kt=st.floats(5e4, 5e6),
    cs=st.one_of(st.just(0.0), st.floats(1e-3, 5e4)),  # no subnormal damping: it has no 12 digits
    g=st.sampled_from([9.81, 1.62, 3.71]),
)


def build(c):
    ks = c["ms"] * (2 * math.pi * c["f_body"]) ** 2
    return dict(ms=c["ms"], mu=c["mu"], ks=ks, kt=c["kt"], cs=c["cs"], g=c["g"])


def plausible(c):
    delta_mm = 1e3 * (c["ms"] + c["mu"]) * c["g"] / c["kt"]
    return 0.1 <= delta_mm <= 300.0


# --- round trips -------------------------------------------------------------------------


def from_si(ms, mu, ks, kt, cs, g=G, *, amplitude_mm=None):
    """The nondimensional car and its units from SI values, through QuarterCar."""
    car = QuarterCar(ms=ms, mu=mu, ks=ks, kt=kt, cs=cs, g=g)
    return car.nondimensional(amplitude_mm=amplitude_mm), car.scales


@pytest.mark.parametrize("name", list(PRESETS))
def test_preset_round_trip_dimensional_nondimensional_dimensional(name):
    car = preset(name)
    suspension, scales = car.nondimensional(), car.scales
    back = QuarterCar.from_nondimensional(suspension, scales)
    for field in dataclasses.fields(QuarterCar):
        expected = getattr(car, field.name)  # None: a symmetric damper (cs_rebound_n_s_per_m not given)
        assert getattr(back, field.name) == (None if expected is None else pytest.approx(expected, rel=1e-12, abs=0))


@settings(max_examples=300, deadline=None)
@given(c=cars)
def test_round_trip_dimensional_nondimensional_dimensional(c):
    values = build(c)
    assume(plausible(values))
    suspension, scales = from_si(**values)
    back = QuarterCar.from_nondimensional(suspension, scales)
    for name, value in values.items():
        assert getattr(back, name) == pytest.approx(value, rel=1e-12, abs=1e-300 if value == 0 else 0)


@settings(max_examples=200, deadline=None)
@given(
    alpha=st.floats(1.0, 10.0),
    eps=st.floats(2.0, 20.0),
    xi=st.one_of(st.just(0.0), st.floats(1e-3, 2.0)),
    ms=st.floats(100.0, 5000.0),
    omega_s=st.floats(5.0, 30.0),
)
def test_round_trip_nondimensional_dimensional_nondimensional(alpha, eps, xi, ms, omega_s):
    # Choose delta so that g = 9.81: delta = (1 + eps) g / (alpha omega_s)^2.
    delta = (1 + eps) * G / (alpha * omega_s) ** 2
    assume(1e-4 <= delta <= 0.3)
    scales = Scales(omega_s=omega_s, delta=delta, ms=ms)
    car = QuarterCar.from_nondimensional(Suspension(alpha, eps, xi), scales)
    assert car.g == pytest.approx(G, rel=1e-12)
    again, scales_again = car.nondimensional(), car.scales
    assert again.alpha == pytest.approx(alpha, rel=1e-12)
    assert again.eps == pytest.approx(eps, rel=1e-12)
    assert again.xi == pytest.approx(xi, rel=1e-12, abs=1e-300 if xi == 0 else 0)
    for name in ("omega_s", "delta", "ms"):
        assert getattr(scales_again, name) == pytest.approx(getattr(scales, name), rel=1e-12)


def test_nondimensional_agrees_with_the_definitions_for_random_cars():
    rng = np.random.default_rng(6)
    for _ in range(200):
        values = dict(ms=rng.uniform(100, 5000), mu=rng.uniform(20, 600), ks=0.0, kt=rng.uniform(1e5, 2e6), cs=rng.uniform(0, 2e4))
        values["ks"] = values["ms"] * (2 * math.pi * rng.uniform(0.5, 4.0)) ** 2
        if not plausible({**values, "g": G}):
            continue
        expected = by_hand(**values)
        suspension, scales = from_si(**values)
        assert suspension.alpha == pytest.approx(expected["alpha"], rel=1e-13)
        assert suspension.eps == pytest.approx(expected["eps"], rel=1e-13)
        assert suspension.xi == pytest.approx(expected["xi"], rel=1e-13)
        assert scales.omega_s == pytest.approx(expected["omega_s"], rel=1e-13)
        assert scales.delta == pytest.approx(expected["delta"], rel=1e-13)


# --- hand-computed example ---------------------------------------------------------------


def test_sedan_preset_by_hand():
    # Sedan preset: ms = 400 kg, mu = 50 kg, ks = 25 600 N/m, kt = 200 000 N/m, cs = 1920 N s/m, g = 9.81.
    #   omega_s = sqrt(ks / ms) = sqrt(25600 / 400) = sqrt(64) = 8 rad/s;  f_s = 8 / (2 pi) = 1.2732395 Hz
    #   eps     = ms / mu = 400 / 50 = 8
    #   alpha^2 = eps kt / ks = 8 * 200000 / 25600 = 1600000 / 25600 = 62.5;  alpha = sqrt(62.5) = 7.9056942
    #     (check: omega_u = sqrt(kt / mu) = sqrt(4000) = 63.245553 rad/s, and 63.245553 / 8 = 7.9056942)
    #   xi      = cs / (2 sqrt(ks ms)) = 1920 / (2 sqrt(10 240 000)) = 1920 / (2 * 3200) = 0.3
    #   delta   = (ms + mu) g / kt = 450 * 9.81 / 200000 = 4414.5 / 200000 = 0.0220725 m = 22.0725 mm
    #   wheel hop sqrt((ks + kt) / mu) = sqrt(225600 / 50) = sqrt(4512) = 67.171422 rad/s; / (2 pi) = 10.690664 Hz
    #   a 10 mm road: Y0 = 10 / 22.0725 = 0.4530524
    car = preset("sedan")
    assert (car.ms, car.mu, car.ks, car.kt, car.cs, car.g) == (400.0, 50.0, 25_600.0, 200_000.0, 1_920.0, 9.81)
    suspension, scales = from_si(400, 50, 25_600, 200_000, 1_920, amplitude_mm=10.0)
    assert suspension.alpha == pytest.approx(7.9056942, abs=1e-7)
    assert suspension.alpha**2 == pytest.approx(62.5, rel=1e-14)
    assert suspension.eps == 8.0
    assert suspension.xi == pytest.approx(0.3, rel=1e-15)
    assert suspension.y0 == pytest.approx(0.4530524, abs=1e-7)
    assert scales.omega_s == 8.0
    assert scales.frequency_hz == pytest.approx(1.2732395, abs=1e-7)
    assert scales.delta == pytest.approx(0.0220725, rel=1e-14)
    assert scales.delta_mm == pytest.approx(22.0725, rel=1e-14)
    assert scales.ms == 400.0
    assert car.body_frequency_hz == pytest.approx(1.2732395, abs=1e-7)
    assert car.wheel_hop_frequency_hz == pytest.approx(10.690664, abs=1e-6)
    assert car.nondimensional() == suspension.replace(y0=1.0)


def test_truck_preset_by_hand():
    # ms = 4500, mu = 500, ks = 450 000, kt = 1 800 000, cs = 13 500:
    #   omega_s = sqrt(450000 / 4500) = sqrt(100) = 10 rad/s; eps = 9; alpha^2 = 9 * 1800000 / 450000 = 36, alpha = 6
    #   xi = 13500 / (2 sqrt(450000 * 4500)) = 13500 / (2 * 45000) = 0.15
    #   delta = 5000 * 9.81 / 1800000 = 0.02725 m
    suspension, scales = preset("truck_axle").nondimensional(), preset("truck_axle").scales
    assert suspension.alpha == pytest.approx(6.0, rel=1e-15)
    assert suspension.eps == 9.0
    assert suspension.xi == pytest.approx(0.15, rel=1e-15)
    assert scales.omega_s == 10.0
    assert scales.delta == pytest.approx(0.02725, rel=1e-14)


def test_amplitude_equal_to_the_static_tire_deflection_is_the_papers_y0_of_1():
    car = preset("compact")
    assert car.nondimensional(amplitude_mm=car.scales.delta_mm).y0 == pytest.approx(1.0, rel=1e-15)
    assert car.nondimensional().y0 == 1.0


# --- presets -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["compact", "sedan", "suv"])
def test_passenger_car_presets_are_inside_the_textbook_ranges_of_the_docstring(name):
    car = preset(name)
    s = car.nondimensional()
    assert 1.0 <= car.body_frequency_hz <= 1.5
    assert 10.0 <= car.wheel_hop_frequency_hz <= 15.0
    assert 5.0 <= s.eps <= 10.0
    assert 150e3 <= car.kt <= 300e3
    assert 0.2 <= s.xi <= 0.4


def test_truck_and_race_car_presets_are_inside_the_ranges_the_docstring_states():
    truck, race = preset("truck_axle"), preset("race_car")
    assert 0.1 <= truck.nondimensional().xi <= 0.2
    assert 10.0 <= truck.wheel_hop_frequency_hz <= 15.0
    assert race.body_frequency_hz >= 2.0
    assert race.wheel_hop_frequency_hz > 15.0  # "above the passenger-car range"
    assert 150e3 <= race.kt <= 300e3


def test_preset_table_in_the_docstring_matches_the_presets():
    rows = {}
    for line in qcsep.dimensional.preset.__doc__.splitlines():
        parts = line.split()
        if parts and parts[0] in PRESETS:
            # The first table is the cars; the second, their suspension parts (tests/test_suspension_parts.py).
            rows.setdefault(parts[0], [float(p) for p in parts[1:]])
    assert set(rows) == set(PRESETS)
    for name, (ms, mu, ks_kn, kt_kn, cs, f_s, f_hop, eps, alpha, xi, delta_mm) in rows.items():
        car = preset(name)
        expected = by_hand(car.ms, car.mu, car.ks, car.kt, car.cs)
        assert (ms, mu, ks_kn * 1e3, kt_kn * 1e3, cs) == pytest.approx((car.ms, car.mu, car.ks, car.kt, car.cs))
        assert f_s == pytest.approx(expected["omega_s"] / (2 * math.pi), abs=0.005)
        assert f_hop == pytest.approx(math.sqrt((car.ks + car.kt) / car.mu) / (2 * math.pi), abs=0.05)
        assert eps == pytest.approx(expected["eps"], abs=0.005)
        assert alpha == pytest.approx(expected["alpha"], abs=0.005)
        assert xi == pytest.approx(expected["xi"], abs=0.0005)
        assert delta_mm == pytest.approx(1e3 * expected["delta"], abs=0.005)


def test_presets_are_read_only_and_frozen():
    with pytest.raises(TypeError):
        PRESETS["sedan"] = preset("suv")  # type: ignore[index]
    with pytest.raises(dataclasses.FrozenInstanceError):
        preset("sedan").ms = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        preset("sedan").scales.delta = 1.0  # type: ignore[misc]


def test_unknown_preset_names_the_allowed_ones():
    with pytest.raises(ValueError, match=r"unknown preset 'bus'; allowed: compact, sedan, suv, truck_axle, race_car"):
        preset("bus")


# --- bad units and ranges ----------------------------------------------------------------

SEDAN = dict(ms=400.0, mu=50.0, ks=25_600.0, kt=200_000.0, cs=1_920.0)


@pytest.mark.parametrize(
    "changes, message",
    [
        (dict(ms=-3.0), r"^ms must be a finite real number > 0 \(kg\); got -3\.0$"),
        (dict(ms=0), r"^ms must be a finite real number > 0 \(kg\); got 0\.0$"),
        (dict(mu=float("nan")), r"^mu must be a finite real number > 0 \(kg\); got nan$"),
        (dict(mu=float("inf")), r"^mu must be a finite real number > 0 \(kg\); got inf$"),
        (dict(ks="25600"), r"^ks must be a finite real number > 0 \(N/m\); got '25600' of type str$"),
        (dict(kt=True), r"^kt must be a finite real number > 0 \(N/m\); got True of type bool$"),
        (dict(kt=-2e5), r"^kt must be a finite real number > 0 \(N/m\); got -200000\.0$"),
        (dict(cs=-1.0), r"^cs must be a finite real number >= 0 \(N s/m\); got -1\.0$"),
        (dict(cs=1j), r"^cs must be a finite real number >= 0 \(N s/m\); got 1j of type complex$"),
        (dict(g=0.0), r"^g must be a finite real number in \(0, 100\] \(m/s\^2\); got 0\.0$"),
        (dict(g=9810.0), r"^g must be a finite real number in \(0, 100\] \(m/s\^2\); got 9810\.0$"),
        # kt in kN/m: a 22 m static tire deflection.
        (dict(kt=200.0), r"^kt is softer than a tire can be: .* must be in \[0\.1, 300\] mm; got 22072\.5 mm"),
        # masses in grams: the same 22 m.
        (dict(ms=400e3, mu=50e3, ks=25.6e6), r"^kt is softer than a tire can be: .*got 22072\.5 mm"),
        # masses in tonnes: a 0.022 mm deflection.
        (dict(ms=0.4, mu=0.05, ks=25.6), r"^kt is stiffer than a tire can be: .*\[0\.1, 300\] mm; got 0\.0220725 mm"),
        # ks in kN/m: a body frequency of 0.04 Hz.
        (dict(ks=25.6), r"^ks is too soft for ms: .* must be in \[0\.3, 20\] Hz; got 0\.0402634 Hz"),
        (dict(ks=25.6e6), r"^ks is too stiff for ms: .* must be in \[0\.3, 20\] Hz; got 40\.2634 Hz"),
    ],
)
def test_bad_dimensional_input_is_rejected_with_a_clear_message(changes, message):
    with pytest.raises(ValueError, match=message):
        QuarterCar(**{**SEDAN, **changes})
    with pytest.raises(ValueError, match=message):
        from_si(**{**SEDAN, **changes})


def test_zero_damping_is_legal():
    car = QuarterCar(**{**SEDAN, "cs": 0})
    assert car.nondimensional().xi == 0.0
    speeds = separation_speeds(car, 2.0, amplitude_mm=22.0725)
    s = car.nondimensional()
    r = r_of_speed(speeds, 2.0, car.ms, car.ks)
    np.testing.assert_allclose(eq5_printed(r, s.alpha, s.eps, 0.0), 1.0, rtol=1e-9)


SEDAN_SCALES = Scales(omega_s=8.0, delta=0.0220725, ms=400.0)


@pytest.mark.parametrize(
    "call, message",
    [
        (
            lambda: frequency_ratio(-1.0, 2.0, scales=SEDAN_SCALES),
            r"^speed_kmh must be a finite real number >= 0 \(km/h\); got -1\.0 \(1 invalid entry\)$",
        ),
        (lambda: frequency_ratio([10.0, np.nan], 2.0, scales=SEDAN_SCALES), r"^speed_kmh .*got nan \(1 invalid entry\)$"),
        (lambda: frequency_ratio("fast", 2.0, scales=SEDAN_SCALES), r"^speed_kmh .*got an array of dtype <U4$"),
        (lambda: frequency_ratio(50.0, 0.0, scales=SEDAN_SCALES), r"^wavelength_m must be a finite real number > 0 \(m\); got 0\.0$"),
        (lambda: road_speed_kmh(-0.5, 2.0, scales=SEDAN_SCALES), r"^r must be a finite real number >= 0; got .*-0\.5"),
        (lambda: road_speed_kmh(1.0, -2.0, scales=SEDAN_SCALES), r"^wavelength_m must be .* > 0 \(m\); got -2\.0$"),
        (lambda: separation_speeds(preset("sedan"), 2.0, amplitude_mm=-10.0), r"^amplitude_mm must be a finite real number > 0 \(mm\); got -10\.0$"),
        (lambda: separation_speeds(preset("sedan"), 2.0, amplitude_mm=0.0), r"^amplitude_mm must be .* > 0 \(mm\); got 0\.0$"),
        (lambda: preset("sedan").nondimensional(amplitude_mm=float("nan")), r"^amplitude_mm .*got nan$"),
        (lambda: Scales(omega_s=-8.0, delta=0.02, ms=400.0), r"^omega_s must be a finite real number > 0 \(rad/s\); got -8\.0$"),
        (lambda: Scales(omega_s=8.0, delta=0.0, ms=400.0), r"^delta must be a finite real number > 0 \(m\); got 0\.0$"),
        (lambda: Scales(omega_s=8.0, delta=0.02, ms=None), r"^ms must be a finite real number > 0 \(kg\); got None of type NoneType$"),
    ],
)
def test_bad_road_and_scale_input_is_rejected_with_a_clear_message(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_made_up_scales_that_imply_a_strange_gravity_are_rejected():
    # alpha = 6, eps = 9, omega_s = 10: g = 36 * 100 * delta / 10 = 360 delta, so delta = 1 m gives g = 360.
    with pytest.raises(ValueError, match=r"^g must be a finite real number in \(0, 100\] \(m/s\^2\); got 360\.0"):
        QuarterCar.from_nondimensional(Suspension(6, 9, 0.15), Scales(omega_s=10.0, delta=1.0, ms=4500.0))


# --- road speed <-> frequency ratio ------------------------------------------------------


def test_frequency_ratio_by_hand():
    # 36 km/h = 10 m/s; on a wavelength of 2 pi m that is omega = 2 pi * 10 / (2 pi) = 10 rad/s;
    # the sedan's omega_s = 8 rad/s, so r = 10 / 8 = 1.25. Zero speed is r = 0.
    scales = preset("sedan").scales
    assert float(frequency_ratio(36.0, 2 * math.pi, scales=scales)) == pytest.approx(1.25, rel=1e-15)
    assert float(road_speed_kmh(1.25, 2 * math.pi, scales=scales)) == pytest.approx(36.0, rel=1e-15)
    assert float(frequency_ratio(0, 3.0, scales=scales)) == 0.0


def test_frequency_ratio_keeps_the_shape():
    speeds = np.linspace(0, 200, 12).reshape(3, 4)
    r = frequency_ratio(speeds, 5.0, scales=preset("suv").scales)
    assert r.shape == (3, 4)
    np.testing.assert_allclose(r, r_of_speed(speeds, 5.0, 550.0, 38_000.0), rtol=1e-14)


@settings(max_examples=200, deadline=None)
@given(speed=st.floats(0.0, 400.0), wavelength=st.floats(0.05, 100.0), name=st.sampled_from(list(PRESETS)))
def test_road_speed_is_the_inverse_of_frequency_ratio(speed, wavelength, name):
    scales = preset(name).scales
    r = frequency_ratio(speed, wavelength, scales=scales)
    assert float(road_speed_kmh(r, wavelength, scales=scales)) == pytest.approx(speed, rel=1e-13, abs=1e-300)


# --- separation speeds against the printed eq. (5) -----------------------------------------

# (preset, wavelength in m, amplitude in mm, number of separation speeds below 1000 km/h)
ROADS = [
    ("compact", 2.0, 10.0, 2),  # separates between about 74 and 119 km/h
    ("sedan", 2.0, 22.0725, 1),  # Y0 = 1: the paper's case, one point
    ("sedan", 2.0, 5.0, 0),  # a small amplitude never lifts the wheel
    ("sedan", 5.0, 20.0, 2),
    ("truck_axle", 10.0, 30.0, 3),  # near body resonance and again at wheel hop
    ("race_car", 2.0, 10.0, 1),  # Y0 > 1: separated at every higher speed
    ("suv", 1.0, 15.0, 2),
]


def brute_force_speeds(car: QuarterCar, wavelength_m, amplitude_mm, v_max=1000.0, n=200_001):
    """Sign changes of Y0^2 |Xt/Y0|^2 - 1 (printed eq. 5) over a speed grid, refined with brentq."""
    p = by_hand(car.ms, car.mu, car.ks, car.kt, car.cs, car.g)
    y0 = amplitude_mm / 1e3 / p["delta"]

    def excess(v):
        return y0**2 * eq5_printed(r_of_speed(v, wavelength_m, car.ms, car.ks), p["alpha"], p["eps"], p["xi"]) - 1.0

    grid = np.linspace(1e-3, v_max, n)
    sign = np.sign(excess(grid))
    idx = np.nonzero(sign[:-1] * sign[1:] < 0)[0]
    return np.array([brentq(excess, grid[i], grid[i + 1], xtol=1e-12, rtol=1e-15) for i in idx]), excess


@pytest.mark.parametrize("name, wavelength, amplitude, count", ROADS)
def test_separation_speeds_against_printed_eq5_and_a_brute_force_speed_scan(name, wavelength, amplitude, count):
    car = preset(name)
    speeds = separation_speeds(car, wavelength_m=wavelength, amplitude_mm=amplitude)
    expected, excess = brute_force_speeds(car, wavelength, amplitude)
    assert len(expected) == count
    within = speeds[speeds < 1000.0]
    np.testing.assert_allclose(within, expected, rtol=1e-9)
    # At the returned speeds y0 |Xt / Y0| == 1 exactly (printed eq. 5, speeds converted by hand).
    np.testing.assert_allclose(excess(speeds), 0.0, atol=1e-9)
    assert np.all(np.diff(speeds) > 0)


@settings(max_examples=150, deadline=None)
@given(name=st.sampled_from(list(PRESETS)), wavelength=st.floats(0.3, 30.0), amplitude=st.floats(0.5, 60.0))
def test_separation_speeds_are_where_the_contact_state_changes(name, wavelength, amplitude):
    car = preset(name)
    speeds = separation_speeds(car, wavelength_m=wavelength, amplitude_mm=amplitude)
    p = by_hand(car.ms, car.mu, car.ks, car.kt, car.cs)
    y0 = amplitude / 1e3 / p["delta"]

    def separated(v):
        return y0**2 * eq5_printed(r_of_speed(v, wavelength, car.ms, car.ks), p["alpha"], p["eps"], p["xi"]) > 1.0

    np.testing.assert_allclose(y0**2 * eq5_printed(r_of_speed(speeds, wavelength, car.ms, car.ks), p["alpha"], p["eps"], p["xi"]), 1.0, rtol=1e-8)
    # Contact at (almost) standstill, then the state alternates between consecutive speeds.
    edges = np.concatenate([[0.0], speeds, [2 * speeds[-1] + 100.0 if speeds.size else 1e4]])
    mids = 0.5 * (edges[:-1] + edges[1:])
    states = [bool(separated(v)) for v in mids]
    assert states == [i % 2 == 1 for i in range(len(states))]


def test_separation_speeds_of_a_suspension_with_scales_use_the_inverse():
    suspension, scales = from_si(**SEDAN, amplitude_mm=10.0)
    car = QuarterCar.from_nondimensional(suspension, scales)
    np.testing.assert_allclose(separation_speeds(car, 5.0, amplitude_mm=20.0), separation_speeds(preset("sedan"), 5.0, amplitude_mm=20.0), rtol=1e-12)
    # And the same points in r: qcsep.separation_points of the nondimensional car.
    r = qcsep.separation_points(preset("sedan").nondimensional(amplitude_mm=20.0))
    np.testing.assert_allclose(frequency_ratio(separation_speeds(car, 5.0, amplitude_mm=20.0), 5.0, scales=scales), r, rtol=1e-12)


def test_public_names_are_exported():
    for name in ("QuarterCar", "Scales", "PRESETS", "preset", "frequency_ratio", "road_speed_kmh"):
        assert name in qcsep.__all__
        assert getattr(qcsep, name) is getattr(qcsep.dimensional, name)
    # The speeds are the linear model's answers in km/h: they live with it (the units module only converts).
    assert "separation_speeds" in qcsep.__all__ and qcsep.separation_speeds is qcsep.linear.separation_speeds


def test_messages_name_the_parameter_first():
    # Every rejection starts with the offending parameter's name, so a user sees at once what to fix.
    for changes in (dict(ms=-1), dict(kt=200.0), dict(ks=25.6)):
        with pytest.raises(ValueError) as info:
            QuarterCar(**{**SEDAN, **changes})
        assert re.match(r"^(ms|kt|ks) ", str(info.value))
