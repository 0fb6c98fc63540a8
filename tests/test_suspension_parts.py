"""The parameters of the three suspension parts: tyre damper, bump stop, asymmetric damper.

Defaults are the paper's car; each bad value is refused with its name and range; the SI car maps to the
nondimensional one as computed by hand here (not by the code under test) and back.
"""

import dataclasses
import math

import pytest

import qcsep
from qcsep.dimensional import PRESETS, QuarterCar, Scales, preset
from qcsep.linear.tyre_damping import check_tyre_damping
from qcsep.suspension import Suspension, check_paper_car

PART_NAMES = ("tyre_damping", "bump_stop_gap", "bump_stop_stiffness", "rebound_ratio")
SI_PART_NAMES = ("ct_n_s_per_m", "bump_stop_gap_m", "k_bump_n_per_m", "cs_rebound_n_s_per_m")


# --- the paper's car is unchanged -------------------------------------------------------------


def test_the_defaults_are_the_papers_car():
    car = Suspension(6, 4, 0.4)
    assert repr(car) == "Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)"
    assert not car.has_parts and car.parts == {}
    explicit = Suspension(6.0, 4.0, 0.4, 1.0, tyre_damping=0.0, bump_stop_gap=math.inf, bump_stop_stiffness=0.0, rebound_ratio=1.0)
    assert explicit == car and hash(explicit) == hash(car)
    assert (car.tyre_damping, car.bump_stop_gap, car.bump_stop_stiffness, car.rebound_ratio) == (0.0, math.inf, 0.0, 1.0)


def test_the_parts_are_keyword_only():
    # A positional fifth number would silently become a tyre damping.
    with pytest.raises(TypeError):
        Suspension(6, 4, 0.4, 1.0, 0.01)


def test_a_car_with_parts_differs_and_prints_them():
    car = Suspension(6, 4, 0.4, tyre_damping=0.01)
    assert car != Suspension(6, 4, 0.4)
    assert repr(car) == "Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0, tyre_damping=0.01)"
    full = Suspension(6, 4, 0.4, 0.5, tyre_damping=0.02, bump_stop_gap=3, bump_stop_stiffness=5, rebound_ratio=2.5)
    assert repr(full) == (
        "Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=0.5, tyre_damping=0.02, bump_stop_gap=3.0, bump_stop_stiffness=5.0, rebound_ratio=2.5)"
    )
    assert eval(repr(full), {"Suspension": Suspension}) == full


@pytest.mark.parametrize(
    "parts, present",
    [
        (dict(tyre_damping=0.01), True),
        (dict(rebound_ratio=2.0), True),
        (dict(rebound_ratio=0.5), True),
        (dict(bump_stop_gap=2.0, bump_stop_stiffness=5.0), True),
        (dict(bump_stop_gap=0.0, bump_stop_stiffness=5.0), True),  # engaged from static equilibrium on
        (dict(bump_stop_gap=2.0), False),  # a gap with no stiffness: no stop
        (dict(bump_stop_stiffness=5.0), False),  # a stiffness never reached: no stop
    ],
)
def test_has_parts_is_true_only_for_a_part_that_acts(parts, present):
    car = Suspension(6, 4, 0.4, **parts)
    assert car.has_parts is present
    # parts lists what was given, so the car can be rebuilt from it.
    assert car.parts == {k: float(v) for k, v in parts.items()}
    assert Suspension(car.alpha, car.eps, car.xi, car.y0, **car.parts) == car


def test_replace_accepts_and_lists_the_part_names():
    car = Suspension(6, 4, 0.4).replace(bump_stop_gap=1.5, bump_stop_stiffness=8)
    assert (car.bump_stop_gap, car.bump_stop_stiffness) == (1.5, 8.0)
    with pytest.raises(ValueError, match="allowed: alpha, eps, xi, y0, tyre_damping, bump_stop_gap, bump_stop_stiffness, rebound_ratio"):
        Suspension(6, 4, 0.4).replace(bump_gap=1.0)


# --- bad input ---------------------------------------------------------------------------------------

BAD = [
    ("tyre_damping", -0.1, "tyre_damping must be a finite real number in [0, 1]; got -0.1"),
    ("tyre_damping", 1.5, "tyre_damping must be a finite real number in [0, 1]; got 1.5"),
    ("tyre_damping", math.nan, "tyre_damping must be a finite real number in [0, 1]; got nan"),
    ("bump_stop_gap", -1, "bump_stop_gap must be a real number in [0, inf]; got -1.0"),
    ("bump_stop_gap", -math.inf, "bump_stop_gap must be a real number in [0, inf]; got -inf"),
    ("bump_stop_gap", math.nan, "bump_stop_gap must be a real number in [0, inf]; got nan"),
    ("bump_stop_stiffness", -2, "bump_stop_stiffness must be a finite real number in [0, 1000]; got -2.0"),
    ("bump_stop_stiffness", 1001, "bump_stop_stiffness must be a finite real number in [0, 1000]; got 1001.0"),
    ("bump_stop_stiffness", math.inf, "bump_stop_stiffness must be a finite real number in [0, 1000]; got inf"),
    ("rebound_ratio", 0, "rebound_ratio must be a finite real number in (0, 100]; got 0.0"),
    ("rebound_ratio", -1, "rebound_ratio must be a finite real number in (0, 100]; got -1.0"),
    ("rebound_ratio", 101, "rebound_ratio must be a finite real number in (0, 100]; got 101.0"),
    ("rebound_ratio", math.nan, "rebound_ratio must be a finite real number in (0, 100]; got nan"),
]


@pytest.mark.parametrize("name, value, message", BAD, ids=[f"{n}={v}" for n, v, _ in BAD])
def test_a_bad_part_is_refused_with_its_name_and_range(name, value, message):
    with pytest.raises(ValueError) as info:
        Suspension(6, 4, 0.4, **{name: value})
    assert str(info.value) == message
    with pytest.raises(ValueError, match=name):
        Suspension(6, 4, 0.4).replace(**{name: value})


@pytest.mark.parametrize("name", PART_NAMES)
def test_a_part_of_the_wrong_type_is_refused(name):
    for value in ("0.1", None, True, 1j):
        with pytest.raises(ValueError, match=f"^{name} must be"):
            Suspension(6, 4, 0.4, **{name: value})


@pytest.mark.parametrize(
    "name, value", [("tyre_damping", 0), ("tyre_damping", 1), ("bump_stop_gap", 0), ("bump_stop_stiffness", 1000), ("rebound_ratio", 100)]
)
def test_the_ends_of_each_range_are_accepted(name, value):
    assert getattr(Suspension(6, 4, 0.4, **{name: value}), name) == value


def test_the_linear_model_and_the_car_share_one_tyre_damping_rule():
    for value in (-0.1, 1.0000001, math.nan):
        with pytest.raises(ValueError) as by_car:
            Suspension(6, 4, 0.4, tyre_damping=value)
        with pytest.raises(ValueError) as by_linear:
            check_tyre_damping(value)
        assert str(by_car.value) == str(by_linear.value)
    assert check_tyre_damping(1.0) == Suspension(6, 4, 0.4, tyre_damping=1.0).tyre_damping == 1.0


def test_a_paper_car_only_model_can_refuse_a_car_with_parts():
    assert check_paper_car(Suspension(6, 4, 0.4), where="f") == Suspension(6, 4, 0.4)
    # A half-given stop acts on nothing, so it is still the paper's car.
    assert check_paper_car(Suspension(6, 4, 0.4, bump_stop_stiffness=5.0), where="f").bump_stop_stiffness == 5.0
    with pytest.raises(ValueError, match=r"^separation_points models the paper's car only.*rebound_ratio=2\.0"):
        check_paper_car(Suspension(6, 4, 0.4, rebound_ratio=2), where="separation_points")
    with pytest.raises(TypeError):
        check_paper_car(preset("sedan"), where="f")


# --- the SI car --------------------------------------------------------------------------------------

# One car chosen so that the hand computation is short: omega_s = sqrt(30000 / 300) = 10 rad/s exactly.
SI = dict(ms=300.0, mu=40.0, ks=30_000.0, kt=240_000.0, cs=1_500.0, g=9.81)
SI_PARTS = dict(ct_n_s_per_m=250.0, bump_stop_gap_m=0.05, k_bump_n_per_m=150_000.0, cs_rebound_n_s_per_m=3_600.0)


def test_si_parts_map_to_the_nondimensional_ones_as_by_hand():
    car = QuarterCar(**SI, **SI_PARTS)
    s = car.nondimensional()
    # omega_s = 10 rad/s; delta = (300 + 40) 9.81 / 240000 m = 3335.4 / 240000 m; eps = 7.5; alpha^2 = 7.5 * 8 = 60;
    # xi = 1500 / (2 sqrt(9e6)) = 0.25.
    assert (s.alpha, s.eps, s.xi, s.y0) == pytest.approx((math.sqrt(60.0), 7.5, 0.25, 1.0), rel=1e-15)
    assert s.tyre_damping == pytest.approx(250.0 * 10.0 / 240_000.0, rel=1e-15)  # = 1/96
    assert s.tyre_damping == pytest.approx(1.0 / 96.0, rel=1e-15)
    assert s.bump_stop_gap == pytest.approx(0.05 * 240_000.0 / 3335.4, rel=1e-14)  # 12000 / 3335.4 = 3.5977...
    assert s.bump_stop_stiffness == 5.0  # 150000 / 30000
    assert s.rebound_ratio == pytest.approx(2.4, rel=1e-15)  # 3600 / 1500
    assert s.has_parts


def test_an_si_car_without_parts_is_the_papers_car():
    car = QuarterCar(**SI)
    assert repr(car) == "QuarterCar(ms=300.0, mu=40.0, ks=30000.0, kt=240000.0, cs=1500.0, g=9.81)"
    assert car.nondimensional().parts == {}
    assert QuarterCar(**SI, cs_rebound_n_s_per_m=1500.0).nondimensional().rebound_ratio == 1.0


def test_si_round_trips_keep_the_parts():
    car = QuarterCar(**SI, **SI_PARTS)
    back = QuarterCar.from_nondimensional(car.nondimensional(), car.scales)
    for field in dataclasses.fields(QuarterCar):
        assert getattr(back, field.name) == pytest.approx(getattr(car, field.name), rel=1e-12, abs=0), field.name
    # And from the nondimensional side: gap 2 delta, kappa 4, eta_t 0.01, a damper 3x stiffer in rebound.
    s = Suspension(6.0, 9.0, 0.15, tyre_damping=0.01, bump_stop_gap=2.0, bump_stop_stiffness=4.0, rebound_ratio=3.0)
    scales = Scales(omega_s=10.0, delta=0.025, ms=4500.0)
    si = QuarterCar.from_nondimensional(s, scales)
    # By hand: ks = 4500 * 100 = 450000, kt = 36 * 450000 / 9 = 1.8e6, cs = 2 * 0.15 * 4500 * 10 = 13500.
    assert si.ct_n_s_per_m == pytest.approx(0.01 * 1.8e6 / 10.0, rel=1e-14)
    assert si.bump_stop_gap_m == pytest.approx(0.05, rel=1e-14)
    assert si.k_bump_n_per_m == pytest.approx(4.0 * 450_000.0, rel=1e-14)
    assert si.cs_rebound_n_s_per_m == pytest.approx(3.0 * 13_500.0, rel=1e-14)
    again = si.nondimensional()
    for name in ("alpha", "eps", "xi", *PART_NAMES):
        assert getattr(again, name) == pytest.approx(getattr(s, name), rel=1e-12), name


def test_no_stop_and_a_symmetric_damper_survive_the_round_trip():
    back = QuarterCar.from_nondimensional(Suspension(6.0, 9.0, 0.15), Scales(10.0, 0.025, 4500.0))
    assert back.bump_stop_gap_m == math.inf and back.k_bump_n_per_m == 0.0
    assert back.cs_rebound_n_s_per_m is None and back.ct_n_s_per_m == 0.0


def test_a_rebound_damping_without_a_damper_is_refused_with_the_reason():
    with pytest.raises(ValueError, match=r"cs_rebound_n_s_per_m = 1000 N s/m needs cs > 0"):
        QuarterCar(**{**SI, "cs": 0.0}, cs_rebound_n_s_per_m=1000.0)
    with pytest.raises(ValueError, match=r"rebound_ratio = 2 needs xi > 0"):
        QuarterCar.from_nondimensional(Suspension(6.0, 9.0, 0.0, rebound_ratio=2.0), Scales(10.0, 0.025, 4500.0))
    # An undamped car without a rebound value is fine.
    assert QuarterCar(**{**SI, "cs": 0.0}).nondimensional().rebound_ratio == 1.0


SI_BAD = [
    ("ct_n_s_per_m", -1.0, "ct_n_s_per_m must be a finite real number >= 0 (N s/m); got -1.0"),
    ("ct_n_s_per_m", math.inf, "ct_n_s_per_m must be a finite real number >= 0 (N s/m); got inf"),
    ("bump_stop_gap_m", -0.01, "bump_stop_gap_m must be a real number in [0, inf] (m); got -0.01"),
    ("bump_stop_gap_m", math.nan, "bump_stop_gap_m must be a real number in [0, inf] (m); got nan"),
    ("k_bump_n_per_m", -5.0, "k_bump_n_per_m must be a finite real number >= 0 (N/m); got -5.0"),
    ("cs_rebound_n_s_per_m", 0.0, "cs_rebound_n_s_per_m must be a finite real number > 0 (N s/m); got 0.0"),
    ("cs_rebound_n_s_per_m", -3000.0, "cs_rebound_n_s_per_m must be a finite real number > 0 (N s/m); got -3000.0"),
]


@pytest.mark.parametrize("name, value, message", SI_BAD, ids=[f"{n}={v}" for n, v, _ in SI_BAD])
def test_a_bad_si_part_is_refused_with_its_name_and_unit(name, value, message):
    with pytest.raises(ValueError) as info:
        QuarterCar(**SI, **{name: value})
    assert str(info.value) == message


def test_an_si_part_beyond_its_nondimensional_range_names_the_si_parameter():
    # kt / omega_s = 24000 N s/m is the largest tyre damping (eta_t = 1); k_bump at most 1000 ks = 3e7 N/m;
    # cs_rebound at most 100 cs = 150000 N s/m.
    assert QuarterCar(**SI, ct_n_s_per_m=24_000.0).nondimensional().tyre_damping == pytest.approx(1.0)
    for name, value in (("ct_n_s_per_m", 24_100.0), ("k_bump_n_per_m", 3.01e7), ("cs_rebound_n_s_per_m", 150_100.0)):
        with pytest.raises(ValueError, match=f"^{name} is out of range"):
            QuarterCar(**SI, **{name: value})


def test_the_si_parts_are_keyword_only():
    with pytest.raises(TypeError):
        QuarterCar(300.0, 40.0, 30_000.0, 240_000.0, 1_500.0, 9.81, 250.0)


# --- presets -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(PRESETS))
def test_presets_keep_no_parts_and_parts_true_adds_them_to_the_same_car(name):
    plain, real = preset(name), preset(name, parts=True)
    assert plain is PRESETS[name] and not plain.nondimensional().has_parts
    assert [getattr(real, f) for f in ("ms", "mu", "ks", "kt", "cs", "g")] == [getattr(plain, f) for f in ("ms", "mu", "ks", "kt", "cs", "g")]
    s = real.nondimensional()
    assert s.has_parts and s.tyre_damping > 0 and s.has_bump_stop and s.rebound_ratio > 1


@pytest.mark.parametrize("name", ["compact", "sedan", "suv"])
def test_passenger_car_parts_lie_in_the_documented_typical_ranges(name):
    car = preset(name, parts=True)
    assert 100.0 <= car.ct_n_s_per_m <= 500.0
    assert 0.040 <= car.bump_stop_gap_m <= 0.080
    assert 3.0 <= car.k_bump_n_per_m / car.ks <= 10.0
    assert 2.0 <= car.cs_rebound_n_s_per_m / car.cs <= 3.0


def test_the_parts_table_in_the_docstring_matches_the_presets():
    rows = {}
    for line in qcsep.dimensional.preset.__doc__.splitlines():
        cells = line.split()
        if cells and cells[0] in PRESETS:
            rows.setdefault(cells[0], []).append([float(c) for c in cells[1:]])
    assert set(rows) == set(PRESETS)
    for name, (_, (ct, gap_mm, k_bump_kn, cs_rebound, eta_t, gap, kappa, rebound)) in rows.items():
        car = preset(name, parts=True)
        assert (ct, gap_mm / 1e3, k_bump_kn * 1e3, cs_rebound) == pytest.approx(
            (car.ct_n_s_per_m, car.bump_stop_gap_m, car.k_bump_n_per_m, car.cs_rebound_n_s_per_m)
        )
        # The derived columns, from the SI values by hand.
        omega_s, delta = math.sqrt(car.ks / car.ms), (car.ms + car.mu) * car.g / car.kt
        assert eta_t == pytest.approx(car.ct_n_s_per_m * omega_s / car.kt, abs=5e-5)
        assert gap == pytest.approx(car.bump_stop_gap_m / delta, abs=0.005)
        assert kappa == pytest.approx(car.k_bump_n_per_m / car.ks)
        assert rebound == pytest.approx(car.cs_rebound_n_s_per_m / car.cs)


def test_preset_parts_must_be_a_bool():
    with pytest.raises(ValueError, match="parts must be True or False"):
        preset("sedan", parts="yes")
