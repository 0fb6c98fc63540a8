"""Trustworthy nonlinear answers at low damping: verified orbits, minimal periods,
starts that keep their attractor, coexisting orbits, quasi-periodic and chaotic motion.

Every orbit qcsep reports is checked against tests/switching_reference.py, scipy's DOP853 split at
every switch and written from eqs. (1)-(3) alone: the orbit must re-close there, with the same max Xt,
and its multiplier must match a finite-difference monodromy matrix of the reference.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import qcsep
from qcsep import Suspension, attractors, frequency_sweep, steady_state
from qcsep.switching import _orbit_search as _orbits
from qcsep.switching._propagator import _System
from qcsep.switching.attractors import LYAPUNOV_CHAOS
from switching_reference import linear_start, max_xt, poincare, reference

LOW = Suspension(alpha=3, eps=8, xi=0.08)  # the low-damping car of notebook 11


def recloses(car, r, state, n, tol=1e-7) -> bool:
    """The reference returns to ``state`` after n periods (absolute, max norm)."""
    return float(np.abs(poincare(car, r, state, n)[-1] - state).max()) <= tol


def assert_true_orbit(car, r, found):
    """A reported periodic orbit is one of the reference: it closes after its period, not before, with its max Xt."""
    n = found.period_multiple
    points = poincare(car, r, found.state, n)
    assert float(np.abs(points[-1] - found.state).max()) <= 1e-7
    for m in range(1, n):  # minimal: no earlier return
        if n % m == 0:
            assert float(np.abs(points[m - 1] - found.state).max()) > 1e-4
    assert abs(max_xt(car, r, found.state, n) - found.max_xt) <= 1e-6


def monodromy_reference(car, r, state, n, h=1e-6) -> np.ndarray:
    """Central finite differences of the reference's n-period map."""
    jac = np.empty((4, 4))
    for i in range(4):
        e = np.zeros(4)
        e[i] = h
        jac[:, i] = (poincare(car, r, state + e, n)[-1] - poincare(car, r, state - e, n)[-1]) / (2 * h)
    return jac


# --------------------------------------------------------------------------- never a false "converged"


@pytest.mark.slow
def test_rest_start_at_low_damping_is_the_true_orbit_not_a_runaway():
    """Reproducer 1: steady_state(Suspension(6, 4, 0.05), 6.0, initial='rest') said max Xt 3.65e30."""
    car, r = Suspension(6, 4, 0.05), 6.0
    found = steady_state(car, r, initial="rest")
    assert found.converged and found.kind == "periodic" and found.stability == "attracting"
    assert found.period_multiple == 1
    assert found.max_xt == pytest.approx(3.3349, abs=1e-4)  # reported as "settles at max Xt ~ 3.3"
    assert found.flight_fraction == pytest.approx(0.492, abs=1e-3)  # "... with ~49 % flight"
    assert_true_orbit(car, r, found)
    # Its multiplier, from a finite-difference monodromy of the reference.
    jac = monodromy_reference(car, r, found.state, 1)
    assert found.max_multiplier == pytest.approx(float(np.abs(np.linalg.eigvals(jac)).max()), abs=1e-5)
    # And the motion from rest does reach it: the reference from rest ends up on it.
    late = poincare(car, r, np.zeros(4), 700)[-1]
    assert float(np.abs(late - found.state).max()) < 1e-4


def test_runaway_iterate_is_rejected_by_the_verification():
    """A state thrown to 1e17 is pure flight: rigid-body multiplier 1, and a residual tiny relative to |z|.

    The absolute closure and the mean-force identity (mean tire force = alpha^2) reject it.
    """
    car, r = Suspension(6, 4, 0.05), 6.0
    sys = _System(car, r)
    runaway = np.array([4e17, 4e17, 0.0, 0.0])
    orbit, _ = _orbits.polish(sys, sys.to_balanced(runaway), 1, 1e-10)
    assert orbit is None
    # The reference agrees that it is no orbit: it does not re-close to the absolute tolerance.
    _, _, end = reference(car, r, runaway, 2 * math.pi / r)
    assert float(np.abs(end - runaway).max()) > 1e-7


def test_low_damping_sweep_has_no_runaway_values():
    """Reproducer: frequency_sweep(Suspension(6, 4, 0.01), linspace(4.85, 4.95, 11)) gave 7 points at ~4e17."""
    car = Suspension(6, 4, 0.01)
    r = np.linspace(4.85, 4.95, 11)
    sweep = frequency_sweep(car, r)
    assert np.all(np.isfinite(sweep.max_xt)) and sweep.max_xt.max() < 1e3
    assert set(sweep.kind) <= {"periodic", "quasi-periodic", "chaotic", "unconverged"}
    assert np.array_equal(sweep.converged, sweep.kind == "periodic")
    for i in np.flatnonzero(sweep.converged):
        assert recloses(car, float(sweep.r[i]), sweep.state[i], int(sweep.period_multiple[i]))
    # The runaway orbit is what the old code converged to; the true motion stays near the road.
    assert sweep.converged.any()


def test_undamped_motion_from_rest_never_converges():
    """Reproducer: at xi = 0 'converged' was True in a third of the starts from rest."""
    car = Suspension(6, 4, 0.0)
    rng = np.random.default_rng(9)
    for r in rng.uniform(0.5, 9.0, 6):
        found = steady_state(car, float(r), initial="rest", max_periods=300)
        assert not found.converged and found.period_multiple is None
    # (6, 4, 0) at r = 7.5 is chaotic: Xt from -25 to 262 (as first reported).
    chaotic = steady_state(car, 7.5, initial="rest")
    # Its one 256-period window (Xt up to ~300) passes the stationarity test or not depending on
    # rounding: starts within 1e-11 of rest give "chaotic" or "unconverged" alike, in the Python
    # propagator of 949cb1e (2 of 6 "unconverged") and the compiled one (4 of 6). Never "converged".
    assert chaotic.kind in ("chaotic", "unconverged") and chaotic.lyapunov > 0.05 and chaotic.max_xt > 10
    a = poincare(car, 7.5, chaotic.state, 80)[-1]  # independent: nearby motions separate (> 1000x)
    b = poincare(car, 7.5, chaotic.state + 1e-9, 80)[-1]
    assert float(np.abs(a - b).max()) > 1e-6
    # A start *on* an undamped orbit (the linear one, in contact) is reported, as neutral.
    on = steady_state(Suspension(3, 5, 0.0), 0.5)
    assert on.converged and on.stability == "neutral" and on.flight_fraction == 0.0
    assert abs(on.max_multiplier - 1.0) < 1e-7
    # A sweep starts on the first r's linear orbit; each later r starts off its own orbit, and
    # undamped motion never settles there.
    sweep = frequency_sweep(car, [0.5, 1.0, 2.0])
    assert sweep.kind.tolist() == ["periodic", "unconverged", "unconverged"]
    assert sweep.converged.tolist() == [True, False, False]


# --------------------------------------------------------------------------- minimal period


def test_period_is_minimal():
    """Reproducer: (4.3457, 11.8207, 1.93833) at r = 1.88708 said 4; the orbit closes after 2."""
    car, r = Suspension(4.3457, 11.8207, 1.93833), 1.88708
    found = steady_state(car, r)
    assert found.converged and found.period_multiple == 2
    assert_true_orbit(car, r, found)
    jac = monodromy_reference(car, r, found.state, 2)
    assert found.max_multiplier == pytest.approx(float(np.abs(np.linalg.eigvals(jac)).max()), abs=1e-5)


def test_up_sweep_labels_period_one_orbits_period_one():
    """Reproducer: the up sweep of (3, 8, 0.08) said 5 at r = 0.6 for a period-1 orbit."""
    r = np.linspace(0.3, 1.2, 37)
    sweep = frequency_sweep(LOW, r)
    i = int(np.argmin(np.abs(sweep.r - 0.6)))
    assert sweep.period_multiple[i] == 1 and sweep.converged[i]
    assert recloses(LOW, float(sweep.r[i]), sweep.state[i], 1)
    # In contact (flight fraction 0) an orbit is always period 1: the linear one.
    assert np.all(sweep.period_multiple[sweep.flight_fraction == 0] == 1)


# --------------------------------------------------------------------------- a start stays on its attractor


def test_start_on_period_three_orbit_stays_there():
    """Reproducer: at (3, 8, 0.08), r = 0.95, a start on the period-3 orbit (max Xt 3.880, |mu| 0.713)
    came back as the period-1 orbit (max Xt 1.209)."""
    r = 0.95
    found = {(a.period_multiple, round(a.max_xt, 3)): a for a in attractors(LOW, r)}
    three = found[(3, 3.88)]
    assert three.max_multiplier == pytest.approx(0.713, abs=1e-3)
    assert_true_orbit(LOW, r, three)
    stays = steady_state(LOW, r, initial=three.state)
    assert stays.period_multiple == 3 and stays.max_xt == pytest.approx(3.880, abs=1e-3)
    # A start near it, not on it (1e-3 off), also stays: it is inside the basin.
    near = steady_state(LOW, r, initial=three.state + 1e-3)
    assert near.period_multiple == 3 and np.abs(near.state - three.state).max() < 1e-8
    # The period-1 orbit of the same r is still found from its own start.
    assert steady_state(LOW, r).max_xt == pytest.approx(1.209, abs=1e-3)


def test_coexisting_orbits_at_r_1():
    """The issue: period 2 and 3 coexist at r = 1.0 (with the period-1 orbit); each is a true orbit."""
    found = attractors(LOW, 1.0)
    periods = sorted(a.period_multiple for a in found)
    assert {1, 2, 3} <= set(periods)
    assert sum(a.basin_share for a in found) == pytest.approx(1.0)
    assert [a.basin_share for a in found] == sorted((a.basin_share for a in found), reverse=True)
    for a in found:
        assert a.kind == "periodic" and a.max_multiplier < 1 and a.lyapunov < 0
        assert a.lyapunov == pytest.approx(math.log(a.max_multiplier) / a.period_multiple)
    for a in found:
        if a.period_multiple <= 3:
            assert recloses(LOW, 1.0, a.state, a.period_multiple)


@pytest.mark.slow  # two sweeps at low damping with the solve_ivp reference: make test runs it
def test_sweep_follows_its_branch_down():
    """A down sweep stays on the hopping branch below r1 = 0.586 (the up sweep is in contact there),
    until the hopping orbit stops attracting the motion that arrives from the r before."""
    r = np.linspace(0.36, 0.6, 9)
    down = frequency_sweep(LOW, r, direction="down")
    up = frequency_sweep(LOW, r, direction="up")
    assert np.all(down.flight_fraction[:-1] > 0.3)  # hopping all the way down to 0.39
    assert np.all(up.flight_fraction[up.r < 0.58] == 0.0)
    # The hopping orbit at 0.39 is a true orbit of the reference.
    assert down.converged[-2] and recloses(LOW, 0.39, down.state[-2], 1)
    # At 0.36 the motion from the 0.39 orbit falls into contact (a hopping orbit exists there, but the
    # motion does not reach it): the reference from the same state, 60 periods on, is on the contact orbit.
    assert down.converged[-1] and down.flight_fraction[-1] == 0.0
    assert recloses(LOW, 0.36, down.state[-1], 1)
    late = poincare(LOW, 0.36, down.state[-2], 60)[-1]
    assert float(np.abs(late - down.state[-1]).max()) < 1e-5


# --------------------------------------------------------------------------- quasi-periodic and chaotic


@pytest.mark.slow
def test_period_seven_window_inside_quasi_periodic_band():
    """(3, 8, 0.08): a quasi-periodic band 4.15-4.85 with a period-7 locking window at r = 4.3."""
    seven = attractors(LOW, 4.3)
    assert seven[0].kind == "periodic" and seven[0].period_multiple == 7
    assert_true_orbit(LOW, 4.3, seven[0])
    for r in (4.5, 4.7):
        quasi = attractors(LOW, r, starts=4)
        assert quasi[0].kind == "quasi-periodic" and quasi[0].period_multiple is None
        assert abs(quasi[0].lyapunov) < LYAPUNOV_CHAOS
        # Independent: the reference from its state does not return within 12 periods ...
        points = poincare(LOW, r, quasi[0].state, 12)
        assert float(np.abs(points - quasi[0].state).max(axis=1).min()) > 1e-4
        # ... and two nearby reference starts stay close (no exponential separation).
        a = poincare(LOW, r, quasi[0].state, 60)[-1]
        b = poincare(LOW, r, quasi[0].state + 1e-7, 60)[-1]
        assert float(np.abs(a - b).max()) < 1e-4
    below = attractors(LOW, 4.0, starts=4)
    assert [a.kind for a in below] == ["periodic"] and below[0].period_multiple == 1


def test_chaotic_motion_has_a_positive_exponent_checked_by_separation():
    car, r = Suspension(6, 4, 0.05), 10.0
    found = steady_state(car, r)
    assert not found.converged and found.kind == "chaotic" and found.lyapunov > 0.05
    # Independent: reference trajectories 1e-9 apart separate roughly as exp(lyapunov * periods)
    # (~e^13 in 100 periods; over 60 periods, e^8 ~ 3000, the growth from the states that rounding
    # picks on the attractor ranged from 585x to 5e6x, too close to the bound).
    a = poincare(car, r, found.state, 100)
    b = poincare(car, r, found.state + 1e-9, 100)
    sep = np.abs(a - b).max(axis=1)
    assert sep[-1] > 1e3 * 1e-9  # grew by more than 1000 in 100 periods


def test_attractors_rejects_undamped_and_bad_input():
    with pytest.raises(ValueError, match="xi > 0"):
        attractors(Suspension(6, 4, 0.0), 2.0)
    with pytest.raises(ValueError, match="r must be"):
        attractors(LOW, 0.0)
    with pytest.raises(ValueError, match="starts"):
        attractors(LOW, 1.0, starts=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="tol"):
        attractors(LOW, 1.0, tol=0.1)
    with pytest.raises(TypeError, match="qcsep.Suspension"):
        attractors("car", 1.0)


def test_attractors_are_reproducible_with_a_seed():
    a = attractors(LOW, 0.45, seed=3)
    b = attractors(LOW, 0.45, seed=3)
    assert [(x.period_multiple, x.max_xt, x.basin_share) for x in a] == [(x.period_multiple, x.max_xt, x.basin_share) for x in b]
    assert sorted(x.flight_fraction > 0 for x in a) == [False, True]  # contact and hopping coexist


# --------------------------------------------------------------------------- property


@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(alpha=st.floats(1.5, 9.0), eps=st.floats(2.0, 16.0), xi=st.floats(0.005, 0.06), r_share=st.floats(0.3, 2.0))
def test_every_converged_low_damping_orbit_is_a_true_orbit(alpha, eps, xi, r_share):
    car = Suspension(alpha, eps, xi)
    points = qcsep.separation_points(car)
    r = float(r_share * (points[0] if points.size else 3.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found = steady_state(car, r, initial="rest", max_periods=600)
    assert np.isfinite(found.max_xt) and found.max_xt < 1e4
    if found.converged:
        n = found.period_multiple
        assert float(np.abs(poincare(car, r, found.state, n)[-1] - found.state).max()) <= 1e-7
        assert abs(max_xt(car, r, found.state, n) - found.max_xt) <= 1e-6


def test_a_start_on_an_unstable_orbit_is_not_its_steady_state():
    """Inside the quasi-periodic band the period-1 orbit still exists, unstable: it is not reported."""
    r = 4.5
    sys = _System(LOW, r)
    start = linear_start(LOW, r)
    orbit, _ = _orbits.polish(sys, sys.to_balanced(start), 1, 1e-10)
    assert orbit is not None and orbit.stability == "unstable"
    # Independent: the reference's finite-difference monodromy has a multiplier outside the unit circle.
    assert float(np.abs(np.linalg.eigvals(monodromy_reference(LOW, r, orbit.z, 1))).max()) > 1.0
    assert recloses(LOW, r, orbit.z, 1)
    found = steady_state(LOW, r, initial=orbit.z)
    assert not found.converged and found.period_multiple is None
    # Rounding carries the motion off it, spiralling out slowly towards the invariant curve.
    assert found.kind in ("quasi-periodic", "unconverged")
