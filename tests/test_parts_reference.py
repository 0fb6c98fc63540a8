"""Checks of tests/parts_reference.py, the solve_ivp reference of the quarter car with suspension parts.

The reference is compared with the paper car's reference (tests/switching_reference.py) where the two models
coincide, and otherwise tested against itself: event times under a tighter tolerance, the switching
functions at the switches, the labels of every piece against the physics, accelerations from finite
differences of the dense output, and the energy balance (any run, and periodic orbits).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import parts_reference as pr  # noqa: E402
import switching_reference as sr  # noqa: E402

HOPPING = dict(alpha=3.0, eps=8.0, xi=0.1, y0=1.0)
R_HOP = 5.0
PARTS = {
    "tyre damping": dict(tyre_damping=0.05),
    "strong tyre damping": dict(tyre_damping=0.2),
    "bump stop": dict(bump_stop_gap=0.4, bump_stop_stiffness=10.0),
    "rebound": dict(rebound_ratio=3.0),
}
ALL_PARTS = dict(tyre_damping=0.1, bump_stop_gap=0.4, bump_stop_stiffness=10.0, rebound_ratio=3.0)


def car(**kw):
    return SimpleNamespace(**kw)


def period(r):
    return 2 * math.pi / r


# --- independent formulas of the model, written again here -------------------------------------------------


def tyre_force(p, r, t, z):
    eta = getattr(p, "tyre_damping", 0.0)
    xt = z[1] - p.y0 * np.cos(r * t)
    xtd = z[3] + p.y0 * r * np.sin(r * t)
    return p.alpha**2 * ((1 - xt) - eta * xtd)


def tyre_deflection(p, r, t, z):
    return 1 - (z[1] - p.y0 * np.cos(r * t))


def function_value(p, r, name, t, z):
    if name == "tyre force":
        return tyre_force(p, r, t, z) / max(p.alpha**2, 1.0)
    if name == "tyre deflection":
        return tyre_deflection(p, r, t, z)
    if name == "bump stop":
        return z[1] - z[0] - p.bump_stop_gap
    if name == "damper":
        return z[3] - z[2]
    raise ValueError(name)


def wheel_acceleration(p, r, t, z, tyre_on: bool, rebound: bool, engaged: bool):
    eps, a2 = p.eps, p.alpha**2
    c = p.xi * (getattr(p, "rebound_ratio", 1.0) if rebound else 1.0)
    b = p.bump_stop_stiffness * (z[1] - z[0] - p.bump_stop_gap) if engaged else 0.0
    tyre = tyre_force(p, r, t, z) if tyre_on else 0.0
    return eps * (z[0] - z[1]) - 2 * eps * c * (z[3] - z[2]) - eps * b + tyre - a2


# --- (0) the right-hand side at eta = 0, no parts, is the paper's ----------------------------------------------


def test_rhs_is_the_papers_without_parts():
    rng = np.random.default_rng(7)
    p = car(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    for _ in range(50):
        r, t, z = rng.uniform(0.5, 8), rng.uniform(0, 20), rng.normal(size=4) * 2
        for contact, label in ((True, "contact"), (False, "airborne")):
            mine = pr.rhs(p, r, tyre=label)(t, z)
            theirs = np.array(sr.rhs(p, r, contact)(t, z))
            np.testing.assert_allclose(mine, theirs, rtol=1e-13, atol=1e-13)
    # compressed_free has no tyre force, as airborne
    z = rng.normal(size=4)
    np.testing.assert_allclose(pr.rhs(p, 2.0, tyre="compressed_free")(1.0, z), pr.rhs(p, 2.0, tyre="airborne")(1.0, z), rtol=0, atol=0)


def test_rhs_of_each_part():
    rng = np.random.default_rng(3)
    p = car(**HOPPING, tyre_damping=0.1, bump_stop_gap=0.3, bump_stop_stiffness=7.0, rebound_ratio=2.5)
    for _ in range(20):
        t, z = rng.uniform(0, 10), rng.normal(size=4)
        for tyre in ("contact", "compressed_free", "airborne"):
            for bump in ("free", "engaged"):
                for damper in ("compression", "rebound"):
                    f = pr.rhs(p, R_HOP, tyre, bump, damper)(t, z)
                    engaged, rebound = bump == "engaged", damper == "rebound"
                    c = p.xi * (p.rebound_ratio if rebound else 1.0)
                    b = p.bump_stop_stiffness * (z[1] - z[0] - p.bump_stop_gap) if engaged else 0.0
                    body = -(z[0] - z[1]) + 2 * c * (z[3] - z[2]) + b
                    wheel = wheel_acceleration(p, R_HOP, t, z, tyre == "contact", rebound, engaged)
                    np.testing.assert_allclose(f, [z[2], z[3], body, wheel], rtol=1e-14, atol=1e-13)


# --- (1) agreement with the paper car's reference -------------------------------------------------------------


@pytest.mark.parametrize(
    "params, r",
    [
        (dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0), 3.0),  # stays in contact: no events, the states must agree
        (dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0), 6.0),
        (dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0), 4.0),  # one short flight
        (HOPPING, R_HOP),
    ],
)
def test_agrees_with_the_switching_reference(params, r):
    p = car(**params)
    t_end = 10 * period(r)
    t_eval = np.linspace(0, t_end, 201)
    run = pr.simulate(p, r, np.zeros(4), t_end, t_eval)
    states, events, z_end = sr.reference(p, r, np.zeros(4), t_end, t_eval)
    assert len(run.events) == len(events)
    for (t, name, old, new), (t_ref, kind) in zip(run.events, events):
        assert name == "tyre force" if kind == "lift-off" else name == "tyre deflection"
        assert (old, new) == (("contact", "airborne") if kind == "lift-off" else ("airborne", "contact"))
        assert abs(t - t_ref) < 1e-9
    np.testing.assert_allclose(run.z, states, rtol=0, atol=1e-9)
    np.testing.assert_allclose(run.z_end, z_end, rtol=0, atol=1e-9)
    assert run.time_in["compressed_free"] == 0.0
    assert sum(run.time_in.values()) == pytest.approx(t_end, abs=1e-12)


def test_periodic_orbit_in_contact_is_the_linear_steady_state():
    p = car(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    orbit = pr.newton_periodic(p, 3.0, np.zeros(4))
    assert orbit.residual < 1e-10
    np.testing.assert_allclose(orbit.z, sr.linear_start(p, 3.0), rtol=0, atol=1e-9)
    assert np.all(np.abs(orbit.multipliers) < 1)
    assert pr.simulate(p, 3.0, orbit.z, period(3.0)).events == []


# --- (2) event times do not move when the tolerance is tightened ----------------------------------------------


@pytest.mark.parametrize("part", [*PARTS, "all"])
def test_event_times_invariant_to_tolerance(part):
    p = car(**HOPPING, **(ALL_PARTS if part == "all" else PARTS[part]))
    t_end = 6 * period(R_HOP)
    a = pr.simulate(p, R_HOP, np.zeros(4), t_end)
    b = pr.simulate(p, R_HOP, np.zeros(4), t_end, rtol=1e-13, atol=1e-15)
    names = {e[1] for e in a.events}
    if part == "all":  # all three parts switch (the tyre may not fly: compressed_free, then contact again)
        assert names >= {"tyre force", "bump stop", "damper"}
    else:
        assert names == {"tyre force", "tyre deflection"} | {"bump stop": {"bump stop"}, "rebound": {"damper"}}.get(part, set())
    assert [e[1:] for e in a.events] == [e[1:] for e in b.events]
    dt = max(abs(x[0] - y[0]) for x, y in zip(a.events, b.events))
    assert dt < 1e-10
    np.testing.assert_allclose(a.z_end, b.z_end, rtol=0, atol=1e-9)


# --- (3) at the switches: the state is continuous and the function is zero ------------------------------------


@pytest.mark.parametrize("part", list(PARTS))
def test_switch_instants(part):
    p = car(**HOPPING, **PARTS[part])
    run = pr.simulate(p, R_HOP, np.zeros(4), 6 * period(R_HOP))
    assert run.events
    starts = {piece.t0: piece for piece in run.pieces}
    for t, name, old, new in run.events:
        before = next(piece for piece in run.pieces if piece.t1 == t and piece.t0 < t)
        after = starts[t]
        z_left, z_right = before.sol(t), after.sol(t)
        np.testing.assert_allclose(z_left, z_right, rtol=0, atol=1e-12)  # no jump of the state
        assert abs(function_value(p, R_HOP, name, t, z_left)) < 1e-10
        part_of = {"tyre force": "tyre", "tyre deflection": "tyre", "bump stop": "bump", "damper": "damper"}[name]
        assert getattr(before.mode, part_of) == old and getattr(after.mode, part_of) == new
    # the pieces tile [0, t_end]
    for a, b in zip(run.pieces[:-1], run.pieces[1:]):
        assert a.t1 == b.t0
    assert run.pieces[0].t0 == 0 and run.pieces[-1].t1 == run.t_end


def test_touch_down_with_tyre_damping_jumps_the_force_not_the_state():
    p = car(**HOPPING, **PARTS["tyre damping"])
    run = pr.simulate(p, R_HOP, np.zeros(4), 4 * period(R_HOP))
    downs = [t for t, name, old, new in run.events if (old, new) == ("airborne", "contact")]
    assert downs
    for t in downs:
        z = next(piece for piece in run.pieces if piece.t0 == t).sol(t)
        force = tyre_force(p, R_HOP, t, z)
        assert abs(tyre_deflection(p, R_HOP, t, z)) < 1e-12
        assert force > 1e-3  # F = alpha^2 eta delta' > 0: the force jumps from 0


# --- (5) every piece satisfies the physics of its labels --------------------------------------------------------


@pytest.mark.parametrize("part", [*PARTS, "none"])
def test_piece_labels_match_the_physics(part):
    p = car(**HOPPING, **PARTS.get(part, {}))
    run = pr.simulate(p, R_HOP, np.zeros(4), 6 * period(R_HOP))
    for piece in run.pieces:
        if piece.t1 - piece.t0 < 1e-6:
            continue
        t = np.linspace(piece.t0, piece.t1, 50)[1:-1]
        z = piece.sol(t)
        delta, force = tyre_deflection(p, R_HOP, t, z), tyre_force(p, R_HOP, t, z)
        if piece.mode.tyre == "contact":
            assert np.all(delta > 0) and np.all(force > 0)
        elif piece.mode.tyre == "compressed_free":
            assert np.all(delta > 0) and np.all(force <= 0)
        else:
            assert np.all(delta < 0)
        if hasattr(p, "bump_stop_gap"):
            gap = z[1] - z[0] - p.bump_stop_gap
            assert np.all(gap > 0) if piece.mode.bump == "engaged" else np.all(gap < 0)
        if getattr(p, "rebound_ratio", 1.0) != 1.0:
            v = z[3] - z[2]
            assert np.all(v > 0) if piece.mode.damper == "compression" else np.all(v < 0)


@pytest.mark.parametrize("part", list(PARTS))
def test_wheel_acceleration_from_finite_differences(part):
    p = car(**HOPPING, **PARTS[part])
    run = pr.simulate(p, R_HOP, np.zeros(4), 4 * period(R_HOP))
    h = 1e-3
    seen = set()
    for piece in run.pieces:
        if piece.t1 - piece.t0 < 0.05:
            continue
        t = np.linspace(piece.t0 + 2 * h, piece.t1 - 2 * h, 7)
        z = piece.sol(t)
        vu = [piece.sol(t + k * h)[3] for k in (-2, -1, 1, 2)]
        fd = (vu[0] - 8 * vu[1] + 8 * vu[2] - vu[3]) / (12 * h)  # Xu'' from the dense output, 4th order
        m = piece.mode
        expected = wheel_acceleration(p, R_HOP, t, z, m.tyre == "contact", m.damper == "rebound", m.bump == "engaged")
        np.testing.assert_allclose(fd, expected, rtol=0, atol=1e-6)
        if m.tyre == "compressed_free":
            # the tyre is compressed (its spring would push alpha^2 delta) yet the wheel feels nothing
            spring = p.alpha**2 * tyre_deflection(p, R_HOP, t, z)
            assert np.max(spring) > 1e-3
        seen.add(m.tyre)
    assert "contact" in seen and "airborne" in seen
    if "tyre_damping" in PARTS[part]:
        assert "compressed_free" in seen


def test_compressed_free_ends_both_ways():
    """Strong tyre damping: compressed_free ends by contact (F rising) as well as by flight (delta falling)."""
    p = car(**HOPPING, **PARTS["strong tyre damping"])
    run = pr.simulate(p, R_HOP, np.zeros(4), 10 * period(R_HOP))
    kinds = {(name, old, new) for _, name, old, new in run.events}
    assert ("tyre force", "compressed_free", "contact") in kinds
    assert ("tyre deflection", "compressed_free", "airborne") in kinds
    assert ("tyre force", "contact", "compressed_free") in kinds
    assert run.time_in["compressed_free"] > 0


# --- grazing: a flight shorter than a step is still found -------------------------------------------------------


def test_short_flight_inside_one_step_is_found(monkeypatch):
    """y0 tuned so that the car barely lifts off: the flight lasts far less than a step of the integrator.

    Passing a long max_step makes the flight fall between two step points, where solve_ivp's event test sees
    no sign change; the scan of the dense output must find it, and agree with the short-step run.
    """
    p = car(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    r = 4.0
    t_end = 2 * period(r)
    base = pr.simulate(p, r, np.zeros(4), t_end)
    assert len(base.events) == 2
    # the largest Xt is 1 + a little: shrink y0 until the flight lasts 1e-4 to 1e-3 of a period (not less: a
    # grazing crossing's time is ill-conditioned, off by about the state's error over Xt' there)
    lo, hi = 0.5, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        events = pr.simulate(car(alpha=6.0, eps=4.0, xi=0.4, y0=mid), r, np.zeros(4), t_end).events
        flight = events[1][0] - events[0][0] if events else 0.0
        if 1e-4 * period(r) < flight < 1e-3 * period(r):
            hi = mid
            break
        lo, hi = (lo, mid) if events else (mid, hi)
    q = car(alpha=6.0, eps=4.0, xi=0.4, y0=hi)
    fine = pr.simulate(q, r, np.zeros(4), t_end)
    (t_up, *_), (t_down, *_) = fine.events
    assert 0 < t_down - t_up < 1e-3 * period(r)
    coarse = pr.simulate(q, r, np.zeros(4), t_end, max_step=period(r) / 2)
    assert [e[1:] for e in coarse.events] == [e[1:] for e in fine.events]
    assert max(abs(a[0] - b[0]) for a, b in zip(coarse.events, fine.events)) < 1e-9
    # without the scan, the coarse run misses the flight: the guard is what finds it
    monkeypatch.setattr(pr, "_scan", lambda *a, **k: None)
    assert pr.simulate(q, r, np.zeros(4), t_end, max_step=period(r) / 2).events == []


# --- (4) energy ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("part", [*PARTS, "none", "all"])
def test_energy_identity_on_a_transient(part):
    """W = D + Dt + dE holds over any run, not only a periodic one."""
    extra = ALL_PARTS if part == "all" else PARTS.get(part, {})
    p = car(**HOPPING, **extra)
    eb = pr.energy_balance(p, R_HOP, np.zeros(4), 5)
    assert eb.road_work > 0 and eb.damper_dissipation > 0 and eb.tyre_dissipation >= 0
    assert ("tyre_damping" in extra) == (eb.tyre_dissipation > 0)
    assert abs(eb.residual) < 1e-9 * eb.road_work


@pytest.mark.slow  # 2-4 s each: a Newton orbit of the reference, then its energy integrals
@pytest.mark.parametrize("part", [*PARTS, "none"])
def test_energy_balance_on_a_periodic_orbit(part):
    p = car(**HOPPING, **PARTS.get(part, {}))
    guess = pr.poincare(p, R_HOP, np.zeros(4), 40)[-1]
    orbit = pr.newton_periodic(p, R_HOP, guess)
    assert orbit.residual < 1e-10
    run = pr.simulate(p, R_HOP, orbit.z, period(R_HOP), energy=True)
    assert run.events  # a hopping orbit, with its part at work
    names = {e[1] for e in run.events}
    assert {"bump stop": "bump stop" in names, "rebound": "damper" in names}.get(part, True)
    eb = run.energy
    assert abs(eb.stored_change) < 1e-9
    assert abs(eb.road_work - eb.damper_dissipation - eb.tyre_dissipation) < 1e-8


@pytest.mark.slow
def test_energy_balance_of_the_paper_car_by_hand():
    """eta = 0, no parts: over the periodic orbit the road's work through alpha^2 (1 - Xt) Y'/eps equals the
    damper's 2 xi int (Xu' - Xs')^2, both computed here from a fine sampling of the reference's orbit."""
    p = car(**HOPPING)
    orbit = pr.newton_periodic(p, R_HOP, pr.poincare(p, R_HOP, np.zeros(4), 40)[-1])
    t = np.linspace(0, period(R_HOP), 40001)
    z = pr.simulate(p, R_HOP, orbit.z, period(R_HOP), t).z
    yd = -p.y0 * R_HOP * np.sin(R_HOP * t)
    force = np.maximum(p.alpha**2 * tyre_deflection(p, R_HOP, t, z), 0.0)
    road = np.trapezoid(force * yd / p.eps, t)
    damper = np.trapezoid(2 * p.xi * (z[3] - z[2]) ** 2, t)
    eb = pr.energy_balance(p, R_HOP, orbit.z, 1)
    assert road == pytest.approx(eb.road_work, rel=1e-6)
    assert damper == pytest.approx(eb.damper_dissipation, rel=1e-6)
    assert abs(eb.road_work - eb.damper_dissipation) < 1e-9


def test_plain_object_and_defaults():
    class Params:
        alpha, eps, xi, y0 = 3.0, 8.0, 0.1, 1.0

    a = pr.simulate(Params(), R_HOP, np.zeros(4), period(R_HOP))
    b = pr.simulate(
        car(**HOPPING, tyre_damping=0.0, bump_stop_gap=math.inf, bump_stop_stiffness=0.0, rebound_ratio=1.0), R_HOP, np.zeros(4), period(R_HOP)
    )
    assert a.events == b.events
    assert a["events"] == a.events
    np.testing.assert_array_equal(a.z_end, b.z_end)
    assert pr.poincare(Params(), R_HOP, np.zeros(4), 3).shape == (3, 4)
