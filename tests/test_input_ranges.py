"""Extreme and malformed inputs: a ValueError naming the argument and its range, never a crash or a numpy warning.

pytest turns every warning into an error, so each call here would fail on an overflow, divide or
invalid warning. The inputs are the ones that crashed or warned before: OverflowError from
``iso8608_profile``, numpy warnings from ``steady_state_amplitudes``, ``simulate``, the ISO 8608
PSD and road statistics, ``RoadProfile`` and ``simulate_road``; unclear messages for empty speed
arrays, string starts, a huge damper and an array direction.
"""

from __future__ import annotations

import re

import mpmath
import numpy as np
import pytest

import qcsep
from qcsep.road import ISO_BAND, ROAD_CLASSES

CAR = qcsep.Suspension(alpha=6.0, eps=4.0, xi=0.4)
SEDAN = qcsep.preset("sedan")


# --------------------------------------------------------------------------- linear, nonlinear


def mpmath_amplitudes(r: float, car: qcsep.Suspension) -> tuple[complex, complex]:
    """Eqs. (1)-(2) for Zs, Zu solved unscaled in 60-digit arithmetic (no overflow at any double r)."""
    mpmath.mp.dps = 60
    r, a2, eps, xi, y0 = (mpmath.mpf(v) for v in (r, car.alpha**2, car.eps, car.xi, car.y0))
    d = 1 + 2j * xi * r
    zs, zu = mpmath.lu_solve(mpmath.matrix([[d - r * r, -d], [-eps * d, eps * d + a2 - r * r]]), mpmath.matrix([0, a2 * y0]))
    return complex(zs), complex(zu)


@pytest.mark.parametrize("r", [0.7, 4.39574, 30.0, 1e3, 1e40, 1e80, 1e154, 1e200, 1e308])
def test_steady_state_amplitudes_at_any_r_equal_an_extended_precision_solve(r):
    zs, zu = qcsep.steady_state_amplitudes(CAR, r)
    ref_zs, ref_zu = mpmath_amplitudes(r, CAR)
    # Near the smallest doubles the reference itself underflows to 0; compare with an absolute floor.
    for got, ref in ((zs, ref_zs), (zu, ref_zu)):
        assert abs(got - ref) <= 1e-12 * abs(ref) + 1e-300, (r, got, ref)


def test_the_undamped_resonance_is_still_found_after_scaling():
    undamped = CAR.replace(xi=0.0)
    # Resonances of eqs. (1)-(2) at xi = 0: r^4 - (1 + eps + a2) r^2 + a2 = 0, solved here by hand.
    a2, eps = undamped.alpha**2, undamped.eps
    b = 1 + eps + a2
    for r2 in ((b - np.sqrt(b * b - 4 * a2)) / 2, (b + np.sqrt(b * b - 4 * a2)) / 2):
        with pytest.raises(qcsep.UndampedResonanceError):
            qcsep.steady_state_amplitudes(undamped, float(np.sqrt(r2)))


@pytest.mark.parametrize(
    "call",
    [
        lambda: qcsep.simulate(CAR, 1e308),
        lambda: qcsep.steady_state(CAR, 1e308),
        lambda: qcsep.frequency_sweep(CAR, [1.0, 1e308]),
        lambda: qcsep.attractors(CAR, 1e308),
    ],
)
def test_the_nonlinear_model_refuses_r_beyond_its_range(call):
    with pytest.raises(ValueError, match=r"^r must be a finite real number in \[0, 1e\+06\]"):
        call()


@pytest.mark.parametrize("starts", ["abc", [["a", "b", "c", "d"]], True, [[1.0, 2.0]], np.zeros((0, 4)), [[np.nan] * 4]])
def test_attractors_starts_that_are_not_states_name_starts(starts):
    with pytest.raises(ValueError, match=r"^starts must be an int \(how many\) or a \(k, 4\) array"):
        qcsep.attractors(CAR, 6.0, starts=starts)


@pytest.mark.parametrize("direction", [np.array(["up"]), ["up"], b"up", None, "sideways"])
def test_frequency_sweep_direction_must_be_the_string_up_or_down(direction):
    with pytest.raises(ValueError, match="^direction must be 'up' or 'down'"):
        qcsep.frequency_sweep(CAR, [1.0, 2.0], direction=direction)


# --------------------------------------------------------------------------- the dimensional car


@pytest.mark.parametrize("change, name", [(dict(cs=1e12), "cs"), (dict(cs=1e300), "cs"), (dict(mu=1e-5), "mu")])
def test_a_quarter_car_whose_ratios_are_out_of_range_blames_what_was_given(change, name):
    values = dict(ms=400.0, mu=50.0, ks=25_600.0, kt=200_000.0, cs=1_920.0) | change
    with pytest.raises(ValueError, match=rf"^{name} is out of range"):
        qcsep.QuarterCar(**values)


def test_the_largest_damper_allowed_still_makes_a_nondimensional_car():
    # xi = cs / (2 sqrt(ks ms)) = 1e6 exactly at cs = 2e6 sqrt(ks ms) = 2e6 * 3200 N s/m.
    car = qcsep.QuarterCar(ms=400.0, mu=50.0, ks=25_600.0, kt=200_000.0, cs=6.4e9)
    assert car.nondimensional().xi == pytest.approx(1e6, rel=1e-12)


# --------------------------------------------------------------------------- ISO 8608 roads


def test_a_profile_of_1e308_m_names_its_length():
    with pytest.raises(ValueError, match=r"^length_m / dx_m = inf samples exceeds MAX_ROAD_SAMPLES"):
        qcsep.iso8608_profile("C", 1e308)


@pytest.mark.parametrize("dx_m", [1e-308, 5e-324, 1e-7])
def test_a_sample_spacing_below_a_micrometre_names_dx_m(dx_m):
    with pytest.raises(ValueError, match=r"^dx_m must be a finite real number in \[1e-06, 0.176678\] \(m\)"):
        qcsep.iso8608_profile("C", 100.0, dx_m=dx_m)


def test_the_dx_m_bound_in_the_docstring_is_the_real_one():
    # The band's upper edge must lie at or below the Nyquist frequency: dx <= 1 / (2 * 2.83 cycles/m).
    nyquist_bound = 1.0 / (2.0 * 2.83)
    stated = [float(x) for x in re.findall(r"0\.17\d+", qcsep.iso8608_profile.__doc__)]
    assert stated, qcsep.iso8608_profile.__doc__
    for bound in stated:
        assert bound <= nyquist_bound < bound + 1e-6  # true to the digits given
        qcsep.iso8608_profile("C", 10.0, dx_m=bound)  # accepted, as the docstring says
    with pytest.raises(ValueError, match="^dx_m"):
        qcsep.iso8608_profile("C", 10.0, dx_m=nyquist_bound * (1 + 1e-12))
    assert ISO_BAND[1] == 2.83


@pytest.mark.parametrize("n", [5e-324, 1e-300, 1e308, 1e12])
def test_the_psd_outside_its_frequency_range_names_n(n):
    with pytest.raises(ValueError, match=r"^n must be a finite real number in \[1e-09, 1e\+09\] \(cycles/m\)"):
        qcsep.iso8608_psd(n, "C")


@pytest.mark.parametrize("road_class", ["A", "H"])
@pytest.mark.parametrize("waviness", [0.5, 2.0, 4.0])
def test_the_psd_at_the_ends_of_its_range_is_the_iso_law_and_finite(road_class, waviness):
    # Gd(n) = Gd(n0) (n / n0)^-w with Gd(n0) = 16e-6 * 4^k m^3 (ISO 8608's class table), in 50 digits.
    mpmath.mp.dps = 50
    gd0 = mpmath.mpf(16) * mpmath.mpf(4) ** "ABCDEFGH".index(road_class) / 10**6
    for n in (1e-9, 1e9):
        expected = float(gd0 * (mpmath.mpf(n) / mpmath.mpf("0.1")) ** (-waviness))
        got = float(qcsep.iso8608_psd(n, road_class, waviness=waviness))
        assert got == pytest.approx(expected, rel=1e-12) and np.isfinite(got) and got > 0
    assert ROAD_CLASSES["A"] == 16e-6


STATISTICS = [qcsep.dynamic_load_coefficient, qcsep.lift_off_probability, qcsep.lift_off_rate]


@pytest.mark.parametrize("statistic", STATISTICS)
@pytest.mark.parametrize("speed", [1e-300, 1e300, [50.0, 1e300], 5e-324])
def test_road_statistics_outside_the_speed_range_name_speed_kmh(statistic, speed):
    with pytest.raises(ValueError, match=r"^speed_kmh must be a finite real number in \[0.001, 10000\] \(km/h\)"):
        statistic(SEDAN, "C", speed_kmh=speed)


@pytest.mark.parametrize("statistic", STATISTICS)
def test_road_statistics_at_the_ends_of_the_speed_range_are_finite_without_warnings(statistic):
    value = statistic(SEDAN, "H", speed_kmh=[1e-3, 1e4])
    values = value.per_s if isinstance(value, tuple) else value
    assert np.all(np.isfinite(values)) and np.all(values >= 0)


@pytest.mark.parametrize(
    "call",
    [
        lambda: qcsep.dynamic_load_coefficient(SEDAN, "C", speed_kmh=[]),
        lambda: qcsep.lift_off_probability(SEDAN, "C", speed_kmh=np.array([])),
        lambda: qcsep.lift_off_rate(SEDAN, "C", speed_kmh=[]),
        lambda: qcsep.lift_off_monte_carlo(SEDAN, "C", speed_kmh=[], length_m=100.0),
    ],
)
def test_an_empty_speed_array_says_so(call):
    with pytest.raises(ValueError, match="^speed_kmh must hold at least one speed"):
        call()


def test_a_road_profile_beyond_1e9_m_names_x_m():
    with pytest.raises(ValueError, match=r"^x_m must be a finite real number in \[-1e\+09, 1e\+09\] \(m\)"):
        qcsep.RoadProfile([-1e308, 1e308], [0.0, 0.0])


def test_a_road_profile_with_heights_beyond_10_km_names_height_m():
    with pytest.raises(ValueError, match=r"^height_m must be a finite real number in \[-10000, 10000\] \(m\)"):
        qcsep.RoadProfile([0.0, 1.0], [0.0, 1e308])


def test_simulate_road_on_a_profile_finer_than_a_micrometre_names_the_spacing():
    profile = qcsep.RoadProfile(np.arange(10) * 5e-324, np.zeros(10))
    with pytest.raises(ValueError, match=r"^profile dx = .* m is finer than DX_MIN_M = 1e-06 m"):
        qcsep.simulate_road(SEDAN, profile, speed_kmh=100.0)


@pytest.mark.parametrize("speed", [1e-300, 1e300, 0.0])
def test_simulate_road_outside_the_speed_range_names_speed_kmh(speed):
    road = qcsep.iso8608_profile("C", 50.0, seed=1)
    with pytest.raises(ValueError, match="^speed_kmh must be a finite real number in"):
        qcsep.simulate_road(SEDAN, road, speed_kmh=speed)


def test_write_figures_style_must_be_a_string(tmp_path):
    from qcsep.cli.figures import write_figures

    with pytest.raises(ValueError, match="^style must be one of"):
        write_figures(tmp_path, ["svg"], names=["fig1_model"], style=np.array(["talk"]))
    assert list(tmp_path.iterdir()) == []
