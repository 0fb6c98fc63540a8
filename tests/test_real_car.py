"""Notebook 10's panel: the speed answer against an independent conversion and the switching model.

The reference separation speeds are computed here from SI values alone: alpha, eps, xi and Y0 by
their definitions (design notes, section 1), r by a brute-force root search of the *printed*
eq. (5) (tests/test_plots.py), and v = r * omega_s * lambda / (2 pi) * 3.6 km/h.
"""

import math

import numpy as np
import pytest
from test_plots import artist_ids, brute_points, eq5_printed

import qcsep
from qcsep import plots, widgets

G = 9.81

# (preset, wavelength m, amplitude mm, kg/N/m/N s/m values written out, independent of qcsep.PRESETS)
CARS = {
    "compact": (275.0, 35.0, 16_000.0, 180_000.0, 1_300.0),
    "sedan": (400.0, 50.0, 25_600.0, 200_000.0, 1_920.0),
    "suv": (550.0, 65.0, 38_000.0, 260_000.0, 2_800.0),
    "truck_axle": (4_500.0, 500.0, 450_000.0, 1_800_000.0, 13_500.0),
    "race_car": (150.0, 25.0, 53_000.0, 280_000.0, 2_800.0),
}
ROADS = [
    ("sedan", 1.0, 20.0),  # two speeds
    ("truck_axle", 10.0, 30.0),  # three speeds
    ("race_car", 2.0, 10.0),  # one speed (Y0 > 1)
    ("compact", 2.0, 10.0),
    ("suv", 0.5, 20.0),
    ("compact", 2.0, 5.0),  # never leaves the road
]


def reference_speeds(name, wavelength, amplitude_mm):
    """Separation speeds in km/h from the printed eq. (5), converted by hand."""
    ms, mu, ks, kt, cs = CARS[name]
    eps = ms / mu
    alpha = math.sqrt(eps * kt / ks)
    xi = cs / (2 * math.sqrt(ks * ms))
    y0 = amplitude_mm / (1e3 * (ms + mu) * G / kt)
    omega_s = math.sqrt(ks / ms)
    r = brute_points(alpha, eps, xi, y0, r_max=400.0)
    return r * omega_s * wavelength / (2 * math.pi) * 3.6, (alpha, eps, xi, y0, omega_s)


@pytest.fixture(scope="module")
def panel():
    return widgets.real_car_panel()


@pytest.mark.parametrize("name, wavelength, amplitude", ROADS)
def test_speed_answer_is_the_printed_eq5_converted_to_kmh(panel, name, wavelength, amplitude):
    panel.choose(name, amplitude_mm=amplitude, wavelength_m=wavelength, speed_kmh=50.0)
    expected, _ = reference_speeds(name, wavelength, amplitude)
    speeds = panel.separation_speeds()
    assert speeds.shape == expected.shape
    assert speeds == pytest.approx(expected, rel=1e-9, abs=1e-9)
    # The printed answer carries the same numbers, and the states alternate from "in contact" at 0 km/h.
    text = panel.readout.value
    for v in expected:
        assert f"{v:.1f}" in text
    intervals = panel.speed_intervals()
    assert [iv.separated for iv in intervals] == [k % 2 == 1 for k in range(len(expected) + 1)]
    assert [iv.v_start for iv in intervals[1:]] == pytest.approx(expected, rel=1e-9)
    assert panel.preset.value == name


@pytest.mark.parametrize("name, wavelength, amplitude", [r for r in ROADS if r[0] != "compact" or r[2] != 5.0])
def test_switching_model_flies_just_above_the_first_speed_only(panel, name, wavelength, amplitude):
    panel.choose(name, amplitude_mm=amplitude, wavelength_m=wavelength)
    expected, (alpha, eps, xi, y0, omega_s) = reference_speeds(name, wavelength, amplitude)
    car = qcsep.Suspension(alpha, eps, xi, y0)
    v1 = expected[0]
    gap = (expected[1] - v1) if expected.size > 1 else v1
    dv = min(0.01 * v1, 0.25 * gap)
    r_below, r_above = ((v1 + s * dv) / 3.6 * 2 * math.pi / (wavelength * omega_s) for s in (-1, 1))
    below, above = qcsep.steady_state(car, r_below), qcsep.steady_state(car, r_above)
    assert below.flight_fraction == 0.0 and below.max_xt < 1.0
    assert above.flight_fraction > 0.0 and above.max_xt > 1.0
    # The panel's own cross-check says the same at every separation speed.
    checks = panel.cross_check()
    assert len(checks) == 2 * expected.size
    assert [c.speed_kmh for c in checks[:2]] == pytest.approx([v1 - dv, v1 + dv], rel=1e-9)
    assert checks[0].flight_fraction == 0.0 and checks[1].flight_fraction > 0.0
    for c in checks:
        assert (c.flight_fraction > 0.0) == c.linear_separated, str(c)


def test_dropdown_sets_the_car_and_follows_the_sliders(panel):
    panel.choose("sedan", amplitude_mm=20.0, wavelength_m=1.0, speed_kmh=60.0)
    panel.preset.value = "suv"  # as a user picks it
    assert panel.sliders["ms_kg"].value == 550.0 and panel.sliders["kt_n_per_mm"].value == 260.0
    assert panel.separation_speeds() == pytest.approx(reference_speeds("suv", 1.0, 20.0)[0], rel=1e-9)
    panel.sliders["cs_n_s_per_m"].value = 3000.0
    assert panel.preset.value == "custom"
    panel.sliders["cs_n_s_per_m"].value = 2800.0
    assert panel.preset.value == "suv"


def test_sliders_have_physical_units_and_css_classes(panel):
    for name, unit in [
        ("ms_kg", "kg"),
        ("mu_kg", "kg"),
        ("ks_n_per_mm", "N/mm"),
        ("kt_n_per_mm", "N/mm"),
        ("cs_n_s_per_m", "N s/m"),
        ("amplitude_mm", "mm"),
        ("wavelength_m", "m"),
        ("speed_kmh", "km/h"),
    ]:
        slider = panel.sliders[name]
        assert unit in slider.description, slider.description
        assert f"qcsep-slider-{name.replace('_', '-')}" in slider._dom_classes
    for name, (ms, mu, ks, kt, cs) in CARS.items():  # every preset fits the slider ranges
        for key, value in zip(("ms_kg", "mu_kg", "ks_n_per_mm", "kt_n_per_mm", "cs_n_s_per_m"), (ms, mu, ks / 1e3, kt / 1e3, cs)):
            assert panel.sliders[key].min <= value <= panel.sliders[key].max, (name, key)
    assert "qcsep-preset" in panel.preset._dom_classes


def test_an_unphysical_car_is_refused_with_the_unit_in_the_message(panel):
    panel.choose("sedan", amplitude_mm=20.0, wavelength_m=1.0, speed_kmh=60.0)
    before = panel.separation_speeds()
    with pytest.raises(ValueError, match="kt is softer than a tire can be"):
        panel.set(ms_kg=5000.0, kt_n_per_mm=50.0)
    assert panel.last_error is not None
    assert panel.figure.separation_speeds() == pytest.approx(before)  # artists unchanged
    panel.choose("sedan", amplitude_mm=20.0, wavelength_m=1.0, speed_kmh=60.0)


# --- the figure itself ------------------------------------------------------------------


def test_real_car_figure_draws_eq5_over_speed_and_the_car_on_the_map():
    fig = plots.real_car_figure()  # sedan, 1 m, 20 mm, 60 km/h
    ids = artist_ids(fig)
    fig.update(wavelength_m=2.0, amplitude_mm=25.0, speed_kmh=100.0)
    assert artist_ids(fig) == ids  # data changed, no artist added or replaced
    expected, (alpha, eps, xi, y0, omega_s) = reference_speeds("sedan", 2.0, 25.0)
    v, xt = (np.asarray(d, dtype=float) for d in fig.artists["response"].get_data())
    r = v / 3.6 * 2 * math.pi / (2.0 * omega_s)
    assert np.allclose(xt[1:], y0 * np.sqrt(eq5_printed(r[1:], alpha, eps, xi)), rtol=1e-9)
    shown = expected[expected <= fig.speed_max]
    assert np.asarray(fig.artists["speed_points"].get_xdata()) == pytest.approx(shown, rel=1e-9)
    car_r, car_alpha = (float(np.asarray(d)[0]) for d in fig.artists["car"].get_data())
    assert car_r == pytest.approx(100.0 / 3.6 * 2 * math.pi / (2.0 * omega_s), rel=1e-12)
    assert car_alpha == pytest.approx(alpha, rel=1e-12)
    # The map's boundary: points on it satisfy y0^2 eq5 = 1.
    rb, ab = (np.asarray(d, dtype=float) for d in fig.artists["boundary"].get_data())
    ok = np.isfinite(ab) & (ab > 0.05) & (ab < fig.ax_map.get_ylim()[1])
    assert ok.sum() > 50
    assert np.allclose(y0**2 * eq5_printed(rb[ok], ab[ok], eps, xi), 1.0, atol=1e-6)


def test_real_car_figure_rejects_bad_units():
    fig = plots.real_car_figure()
    with pytest.raises(ValueError, match=r"^wavelength_m must be a finite real number > 0 \(m\)"):
        fig.update(wavelength_m=0.0)
    with pytest.raises(ValueError, match="unknown parameter"):
        fig.update(alpha=3.0)
