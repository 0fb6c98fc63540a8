"""The figures of the suspension parts (notebook 15): what they mark and draw, against the solve_ivp reference.

The reference (tests/parts_reference.py) integrates each car from the state the figure's window starts in, with
one event per switching function; the switches it finds must be the ones the figure marks, and the share of
time without tyre force the flight fraction it prints. Where a sweep says the flight begins, the reference
must see no flight one grid point before and the printed share at it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from label_check import collisions
from reference import separation_points_brute_force

import parts_reference as pr
from qcsep import Suspension, plots
from qcsep.plots.parts_response import PAPER_CASE, TYPICAL_PARTS, check_parts

pytestmark = pytest.mark.slow  # integration checks: each builds a figure of four switching runs

CAR = Suspension(6, 4, 0.4)


@pytest.fixture(scope="module")
def response():
    return plots.parts_response_figure(CAR, r=5.0)


@pytest.fixture(scope="module")
def sweep():
    return plots.parts_sweep_figure(CAR, n_points=40)


def _reference_run(car: Suspension, r: float, resp, periods: float):
    z0 = [resp.xs[0], resp.xu[0], resp.vs[0], resp.vu[0]]
    return pr.simulate(car, r, z0, periods * 2 * math.pi / r)


def _reference_events(run, function: str, new_label: str) -> np.ndarray:
    return np.array([t for t, name, _old, new in run.events if name == function and new == new_label])


@pytest.mark.parametrize("case", [PAPER_CASE, *TYPICAL_PARTS])
def test_marked_switches_and_flight_fraction_are_the_reference_ones(response, case):
    hist = response.data.histories[case]
    car = hist.response.car
    run = _reference_run(car, 5.0, hist.response, response.periods)
    lift_offs = np.concatenate([_reference_events(run, "tyre force", "compressed_free"), _reference_events(run, "tyre force", "airborne")])
    assert np.allclose(response.event_times(case, "lift-off"), np.sort(lift_offs), rtol=0, atol=1e-6)
    assert np.allclose(response.event_times(case, "touch-down"), _reference_events(run, "tyre deflection", "contact"), rtol=0, atol=1e-6)
    hits = _reference_events(run, "bump stop", "engaged")
    assert np.allclose(response.event_times(case, "bump stop on"), hits, rtol=0, atol=1e-6)
    # The markers are drawn at those times, on the curve.
    row = response.artists["rows"][list(response.data.histories).index(case)]
    assert np.allclose(row["marks"]["bump stop on"].get_xdata(), hits, rtol=0, atol=1e-6)
    off_road = run.time_in["compressed_free"] + run.time_in["airborne"]
    assert response.flight_fraction(case) == pytest.approx(off_road / run.t_end, abs=1e-6)


def test_each_part_acts_at_r_5_and_the_bump_stop_is_hit_once_a_period(response):
    assert response.events_per_period("bump stop", "bump stop on") == 1.0
    assert response.events_per_period("tyre damper", "tyre clears the road") == 1.0
    assert response.events_per_period("rebound damping", "damper to rebound") == 1.0
    for case in (PAPER_CASE, "bump stop", "tyre damper"):
        assert response.events_per_period(case, "damper to rebound") == 0.0
    legend = [t.get_text() for t in response.ax.get_legend().get_texts()]
    assert "bump stop hit (engages)" in legend and "damper turns to rebound" in legend


def test_the_sweep_starts_to_fly_where_the_reference_says(sweep):
    # Paper's car: the first flying grid point is the first one past S of the printed eq. (5).
    (s_paper,) = separation_points_brute_force(6, 4, 0.4, r_max=20.0)[0]
    grid = sweep.r_grid
    assert sweep.first_flight_r() == grid[grid > s_paper][0]
    for case, s in sweep.data.sweeps.items():
        i = int(np.flatnonzero(s.flight_fraction > 0)[0])
        car = CAR.replace(**TYPICAL_PARTS.get(case, {}))
        for j in (i - 1, i):
            r = float(s.r[j])
            run = pr.simulate(car, r, s.state[j], 2 * 2 * math.pi / r)  # two periods from the sweep's orbit
            off_road = run.time_in["compressed_free"] + run.time_in["airborne"]
            assert off_road / run.t_end == pytest.approx(s.flight_fraction[j], abs=1e-6), (case, r)
            assert np.allclose(run.z_end, s.state[j], rtol=0, atol=1e-7), (case, r)  # it is an orbit of the reference
        assert s.flight_fraction[i - 1] == 0


def test_the_tyre_damper_moves_the_first_flight_up_and_the_rebound_damper_down(sweep):
    assert sweep.first_flight_r("tyre damper") > sweep.first_flight_r() > sweep.first_flight_r("rebound damping")
    # The linear line of the damped tyre: where its closed-form force amplitude equals the static load.
    s_tyre = sweep.artists["s_tyre"].get_xdata()[0]
    assert sweep.first_flight_r() < s_tyre <= sweep.first_flight_r("tyre damper")


@pytest.mark.parametrize("build", ["response", "sweep"])
def test_no_label_collides(build, request):
    assert collisions(request.getfixturevalue(build).figure) == []


def test_bad_parts_are_refused():
    with pytest.raises(ValueError, match="may set only"):
        check_parts({"softer": {"xi": 0.2}})
    with pytest.raises(ValueError, match="bump_stop_gap"):
        check_parts({"stop": {"bump_stop_gap": -1.0}})
    with pytest.raises(ValueError, match="paper's car"):
        plots.parts_response_figure(CAR.replace(tyre_damping=0.01))


def test_the_tyre_dampers_least_force_is_measured_on_its_orbit_and_vanishes_at_its_separation_point(sweep):
    """The sweep leaves a damped tyre's least force in contact unmeasured (NaN); the figure reads it off the orbit."""
    label = "tyre damper"
    least = sweep.data.least_force[label]
    s = sweep.data.sweeps[label]
    assert np.isfinite(least).all() and np.isnan(s.min_tire_force[s.flight_fraction == 0]).all()
    # Against the reference: the force alpha^2 ((1 - Xt) - eta Xt') sampled densely along the reference's own orbit.
    car = Suspension(6.0, 4.0, 0.4, **TYPICAL_PARTS[label])
    i = int(np.argmin(np.abs(s.r - 3.0)))
    r = float(s.r[i])
    t = np.linspace(0.0, 2 * math.pi / r, 4001)
    run = pr.simulate(car, r, np.asarray(s.state[i]), float(t[-1]), t_eval=t)
    xt = run.z[1] - np.cos(r * t)
    rate = run.z[3] + r * np.sin(r * t)
    want = car.alpha**2 * np.min((1.0 - xt) - car.tyre_damping * rate)
    assert abs(least[i] - want) <= 1e-4 * car.alpha**2
    # It reaches 0 where the steady wheel first flies, past the closed-form S of the damped tyre.
    flying = s.flight_fraction > 0
    first = int(np.flatnonzero(flying)[0])
    assert least[first] == 0.0 and least[first - 1] > 0.0
    assert s.r[first - 1] < sweep.data.s_tyre[0] <= s.r[first]
