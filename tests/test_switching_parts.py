"""The exact switching engine with suspension parts (tyre damping with the no-pull rule, a bump stop,
bump/rebound damping) against the independent solve_ivp reference of tests/parts_reference.py.

Every switch of every switching function (lift-off on the tyre force, touch-down on the deflection, the
bump stop, the damper's direction) is compared with the reference's events; periodic orbits the engine
reports must close under the reference, with the reference's multipliers (which checks the saltation
matrix at a damped tyre's touch-down) and its energy balance; and a car without parts, or with parts
that never engage, is the paper's car.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import qcsep
from qcsep import Suspension

sys.path.insert(0, str(Path(__file__).resolve().parent))

import parts_reference as pr  # noqa: E402

HOPPING = dict(alpha=3.0, eps=8.0, xi=0.1)
PARTS = {
    "tyre damping": dict(tyre_damping=0.05),
    "strong tyre damping": dict(tyre_damping=0.2),
    "bump stop": dict(bump_stop_gap=0.4, bump_stop_stiffness=10.0),
    "rebound": dict(rebound_ratio=3.0),
    "all three": dict(tyre_damping=0.1, bump_stop_gap=0.4, bump_stop_stiffness=10.0, rebound_ratio=3.0),
}

#: The engine's word for each of the reference's switches (function, old state, new state).
KINDS = {
    ("tyre force", "contact", "compressed_free"): "lift-off",
    ("tyre force", "compressed_free", "contact"): "touch-down",
    ("tyre deflection", "compressed_free", "airborne"): "tyre clears the road",
    ("tyre deflection", "airborne", "contact"): "touch-down",
    ("tyre deflection", "contact", "airborne"): "lift-off",
    ("tyre force", "contact", "airborne"): "lift-off",  # an undamped tyre: its force and deflection vanish together
    ("bump stop", "free", "engaged"): "bump stop on",
    ("bump stop", "engaged", "free"): "bump stop off",
    ("damper", "compression", "rebound"): "damper to rebound",
    ("damper", "rebound", "compression"): "damper to bump",
}


def _compare_events(car, r, z0, periods):
    resp = qcsep.simulate(car, r, periods=periods, initial=z0)
    run = pr.simulate(car, r, z0, periods * 2 * math.pi / r)
    got = [(e.time, e.kind) for e in resp.events]
    want = [(t, KINDS[(name, old, new)]) for t, name, old, new in run.events]
    assert [k for _, k in got] == [k for _, k in want]
    times = np.array([t for t, _ in got]) - np.array([t for t, _ in want])
    assert np.abs(times).max(initial=0.0) <= 1e-9
    assert np.abs(resp.final_state - run.z_end).max() <= 1e-9
    return resp, run


@pytest.mark.parametrize("name", list(PARTS))
def test_every_switch_of_every_part_is_the_reference_event_to_1e_9(name):
    car = Suspension(**HOPPING, **PARTS[name])
    resp, run = _compare_events(car, 5.0, np.zeros(4), 10)
    # Each part's own switches happen in this run (the comparison would be vacuous otherwise).
    own = {
        "tyre damping": {"tyre clears the road"},
        "strong tyre damping": {"tyre clears the road"},
        "bump stop": {"bump stop on", "bump stop off"},
        "rebound": {"damper to rebound", "damper to bump"},
        "all three": {"bump stop on", "damper to rebound"},
    }
    kinds = {e.kind for e in resp.events}
    assert own[name] <= kinds, kinds
    assert {"lift-off", "touch-down"} <= kinds


@pytest.mark.parametrize("name", ["tyre damping", "bump stop", "rebound", "all three"])
def test_the_paper_car_with_parts_from_an_arbitrary_start(name):
    car = Suspension(6.0, 4.0, 0.4, **PARTS[name])
    _compare_events(car, 6.0, np.array([0.1, -0.2, 0.3, 0.0]), 6)


def test_the_tyre_force_never_pulls_and_is_zero_while_unloaded():
    car = Suspension(**HOPPING, tyre_damping=0.2)
    resp = qcsep.simulate(car, 5.0, periods=5, initial=np.zeros(4))
    assert resp.tire_force.min() >= 0.0
    unloaded = ~resp.contact & (resp.xt < 1.0)  # compressed, but the tyre springs back slower than the wheel rises
    assert unloaded.any() and np.all(resp.tire_force[unloaded] == 0.0)
    # In contact the force is alpha^2 ((1 - Xt) - eta Xt'), recomputed here from the states.
    rate = resp.vu + car.y0 * 5.0 * np.sin(5.0 * resp.t)
    expected = car.alpha**2 * ((1.0 - resp.xt) - 0.2 * rate)
    inside = resp.contact & (expected > 1e-6)
    assert np.allclose(resp.tire_force[inside], expected[inside], rtol=1e-12, atol=1e-12)


def test_a_car_whose_parts_are_the_defaults_is_the_paper_car_exactly():
    plain = Suspension(6.0, 4.0, 0.4)
    same = Suspension(6.0, 4.0, 0.4, tyre_damping=0.0, rebound_ratio=1.0, bump_stop_stiffness=0.0)
    a = qcsep.simulate(plain, 6.0, periods=3)
    b = qcsep.simulate(same, 6.0, periods=3)
    assert np.array_equal(a.t, b.t) and np.array_equal(a.xt, b.xt) and a.events == b.events
    sa, sb = qcsep.frequency_sweep(plain, [5.0, 6.0], progress=False), qcsep.frequency_sweep(same, [5.0, 6.0], progress=False)
    assert np.array_equal(sa.max_xt, sb.max_xt) and np.array_equal(sa.state, sb.state)


def test_parts_that_never_engage_change_nothing_but_rounding():
    """A bump stop far beyond the travel and a rebound ratio of 1 + 1e-15: more modes and functions, same motion."""
    plain = Suspension(6.0, 4.0, 0.4)
    idle = Suspension(6.0, 4.0, 0.4, bump_stop_gap=50.0, bump_stop_stiffness=5.0)
    a = qcsep.simulate(plain, 6.0, periods=4, initial=np.zeros(4))
    b = qcsep.simulate(idle, 6.0, periods=4, initial=np.zeros(4))
    assert [e.kind for e in a.events] == [e.kind for e in b.events]
    assert np.abs(np.array([e.time for e in a.events]) - np.array([e.time for e in b.events])).max() <= 1e-12
    assert np.abs(a.final_state - b.final_state).max() <= 1e-11
    sa, sb = qcsep.steady_state(plain, 6.0), qcsep.steady_state(idle, 6.0)
    assert sa.period_multiple == sb.period_multiple == 1
    assert abs(sa.max_xt - sb.max_xt) <= 1e-10 and abs(sa.max_multiplier - sb.max_multiplier) <= 1e-8


@pytest.mark.parametrize("name", ["tyre damping", "strong tyre damping", "rebound", "all three"])
def test_steady_orbits_close_under_the_reference_with_its_multipliers_and_energy_balance(name):
    car = Suspension(**HOPPING, **PARTS[name])
    ss = qcsep.steady_state(car, 5.0)
    assert ss.kind == "periodic" and ss.converged
    n = ss.period_multiple
    orbit = pr.newton_periodic(car, 5.0, np.asarray(ss.state), n)
    assert np.abs(orbit.z - ss.state).max() <= 1e-8
    # The largest multiplier: at a damped tyre's touch-down the field jumps, and without the saltation
    # matrix the engine's monodromy is wrong (tried: the largest multiplier 3e-3 and 7e-3 off at eta 0.05, 0.2).
    assert abs(np.abs(orbit.multipliers).max() - ss.max_multiplier) <= 1e-5
    balance = pr.energy_balance(car, 5.0, np.asarray(ss.state), n)
    assert abs(balance.stored_change) <= 1e-7 * balance.road_work
    assert abs(balance.road_work - balance.damper_dissipation - balance.tyre_dissipation) <= 1e-7 * balance.road_work
    assert ss.flight_fraction > 0.0  # a hopping orbit: the tyre's switches are in it


def test_the_sweep_with_parts_closes_under_the_reference_and_is_its_one_lane_atlas_row():
    from qcsep.switching.lanes import sweep_lanes

    parts = PARTS["all three"]
    car = Suspension(6.0, 4.0, 0.4, **parts)
    r = np.linspace(4.0, 8.0, 5)
    sweep = qcsep.frequency_sweep(car, r, progress=False)
    assert sweep.flight_fraction.max() > 0.0
    for i in np.flatnonzero(sweep.period_multiple == 1):
        sample = pr.poincare(car, r[i], sweep.state[i], 1)[-1]
        assert np.abs(sample - sweep.state[i]).max() <= 1e-8
    rows = sweep_lanes(4.0, 0.4, np.array([5.0, 6.0]), np.tile(r, (2, 1)), 1.0, parts=parts)
    assert np.array_equal(rows["max_xt"][1], sweep.max_xt) and np.array_equal(rows["state"][1], sweep.state)


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    eta=st.sampled_from([0.0, 0.02, 0.1]),
    gap=st.sampled_from([math.inf, 0.5, 1.5]),
    kappa=st.floats(1.0, 20.0),
    rho=st.sampled_from([1.0, 0.5, 2.5]),
    r=st.floats(3.0, 7.0),
)
def test_every_reported_periodic_orbit_closes_under_the_reference(eta, gap, kappa, rho, r):
    car = Suspension(6.0, 4.0, 0.3, tyre_damping=eta, bump_stop_gap=gap, bump_stop_stiffness=kappa, rebound_ratio=rho)
    ss = qcsep.steady_state(car, r)
    if ss.kind != "periodic":
        return
    sample = pr.poincare(car, r, np.asarray(ss.state), ss.period_multiple)[-1]
    assert np.abs(sample - ss.state).max() <= 1e-8


@pytest.mark.slow  # 2-6 s each: the reference restarts at every road sample's kink
@pytest.mark.parametrize("name", ["tyre damping", "bump stop", "rebound", "all three"])
def test_a_car_with_parts_on_a_sampled_road_switches_where_the_reference_does(name, monkeypatch):
    """simulate_road with parts against the reference driven over the same piecewise-linear road."""
    part_si = {
        "tyre damping": dict(ct_n_s_per_m=600.0),
        "bump stop": dict(bump_stop_gap_m=0.012, k_bump_n_per_m=80_000.0),
        "rebound": dict(cs_rebound_n_s_per_m=3000.0),
        "all three": dict(ct_n_s_per_m=600.0, bump_stop_gap_m=0.012, k_bump_n_per_m=80_000.0, cs_rebound_n_s_per_m=3000.0),
    }[name]
    car = qcsep.QuarterCar(ms=275.0, mu=35.0, ks=16_000.0, kt=180_000.0, cs=1_000.0, **part_si)
    susp, scales = car.nondimensional(), car.scales
    rng = np.random.default_rng(7)
    x = np.arange(0.0, 12.0, 0.1)
    height = np.cumsum(rng.normal(0.0, 0.006, x.size))  # a rough road: the wheel hops
    speed_kmh = 60.0
    resp = qcsep.simulate_road(car, qcsep.RoadProfile(x, height), speed_kmh=speed_kmh, progress=False)
    v = speed_kmh / 3.6
    tau = scales.omega_s * x / v
    road = height / scales.delta

    def piecewise_linear_road(_car, _r, t):
        i = np.clip(np.searchsorted(tau, t, side="right") - 1, 0, tau.size - 2)
        slope = (road[i + 1] - road[i]) / (tau[i + 1] - tau[i])
        return road[i] + slope * (t - tau[i]), slope, 0.0 * t

    monkeypatch.setattr(pr, "_road", piecewise_linear_road)
    run = pr.simulate(susp, 1.0, np.array([road[0], road[0], 0.0, 0.0]), float(tau[-1]), max_step=float(np.diff(tau).min()) / 8)
    want = [(t / scales.omega_s, KINDS[(n, old, new)]) for t, n, old, new in run.events]
    got = [(e.time_s, e.kind) for e in resp.events]
    assert len(want) > 4 and [k for _, k in got] == [k for _, k in want]
    assert np.abs(np.array([t for t, _ in got]) - np.array([t for t, _ in want])).max() * scales.omega_s <= 1e-8
    assert resp.tire_force_n.min() >= 0.0


def test_attractors_of_a_car_with_parts_are_orbits_of_the_reference():
    car = Suspension(**HOPPING, tyre_damping=0.05, rebound_ratio=2.0)
    found = qcsep.attractors(car, 5.0, starts=6)
    assert len(found) >= 1 and abs(sum(a.basin_share for a in found) + found.unsettled_share - 1.0) <= 1e-12
    for attractor in found:
        assert attractor.kind == "periodic"
        sample = pr.poincare(car, 5.0, np.asarray(attractor.state), attractor.period_multiple)[-1]
        assert np.abs(sample - attractor.state).max() <= 1e-8


def test_the_steady_start_of_a_damped_tyre_below_separation_is_its_periodic_orbit():
    """initial="steady" with a tyre damper: the linear in-contact orbit of the damped tyre (the reference closes it)."""
    car = Suspension(6.0, 4.0, 0.4, tyre_damping=0.05)
    resp = qcsep.simulate(car, 3.0, periods=3)
    start = np.array([resp.xs[0], resp.xu[0], resp.vs[0], resp.vu[0]])
    assert resp.events == [] and np.abs(resp.final_state - start).max() <= 1e-10
    assert np.abs(pr.poincare(car, 3.0, start, 1)[-1] - start).max() <= 1e-9
    # The paper car's linear start is not that orbit (the damper changes it): the test can fail.
    paper = qcsep.simulate(Suspension(6.0, 4.0, 0.4), 3.0, periods=1)
    assert np.abs(np.array([paper.xs[0], paper.xu[0], paper.vs[0], paper.vu[0]]) - start).max() > 1e-3
