"""One switching engine, one set of orbit rules: the nonlinear answers at low damping, checked independently.

The cars, r values and starts are the four reproducible failures of the old engine (each one's
docstring says what it used to answer). Every orbit is checked against tests/switching_reference.py
(scipy's DOP853 split at every switch, written from eqs. (1)-(3) alone); the multipliers quoted are
those the reference's own Newton shooting gave for the failure reports.
"""

from __future__ import annotations

import importlib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import qcsep
from qcsep import Suspension, attractors, frequency_sweep, steady_state
from qcsep.switching import model
from switching_reference import poincare, reference

atlas_compute = importlib.import_module("qcsep.atlas.compute")

CAR_17, R_17 = Suspension(4, 6, 0.05), 4.7
START_17 = np.array([-0.04414225012512497, 1.2137878538788576, 6.357407076487382, -2.0828644813654558])


def closes_after(car, r, state, n, periods=None, tol=1e-7) -> np.ndarray:
    """Reference samples after 1..periods periods; asserts the orbit returns after n and not before."""
    points = poincare(car, r, state, periods or n)
    dist = np.abs(points - state).max(axis=1)
    assert dist[n - 1] <= tol
    for m in range(1, n):
        if n % m == 0:
            assert dist[m - 1] > 1e-4, f"returns after {m} < {n} periods"
    return dist


def shares_sum_to_one(found) -> bool:
    return abs(sum(a.basin_share for a in found) + found.unsettled_share - 1.0) <= 1e-12


# --------------------------------------------------------------------------- periods by recurrence


@pytest.mark.slow
def test_period_17_is_periodic_not_quasi_periodic():
    """Was: a "quasi-periodic" attractor (max_xt 16.927, lyapunov -0.0139), 10 of 26 starts left out of the shares."""
    found = attractors(CAR_17, R_17)
    seventeen = [a for a in found if a.period_multiple == 17]
    assert len(seventeen) == 1
    orbit = seventeen[0]
    assert orbit.max_xt == pytest.approx(16.927, abs=1e-3)
    assert orbit.max_multiplier == pytest.approx(0.677, abs=1e-3)  # the reference's Newton at n = 17
    assert not [a for a in found if a.kind != "periodic" and abs(a.max_xt - orbit.max_xt) < 1e-2]
    closes_after(CAR_17, R_17, orbit.state, 17)
    assert shares_sum_to_one(found)


# --------------------------------------------------------------------------- the orbit the motion reaches


@pytest.mark.slow
def test_start_is_assigned_to_the_orbit_its_motion_reaches():
    """Was: periodic 8 (max_xt 13.4734) after 90 periods; the motion from the start ends on the period-17 orbit."""
    found = steady_state(CAR_17, R_17, initial=START_17)
    assert found.converged and found.period_multiple == 17
    assert found.max_xt == pytest.approx(16.927, abs=1e-3)
    # Independent: the reference from the same start, 900 periods on, is on the reported orbit
    # (at some phase: compare with the reference's own 17 samples of the orbit).
    late = poincare(CAR_17, R_17, START_17, 900)[-1]
    orbit_points = np.vstack([found.state, poincare(CAR_17, R_17, found.state, 16)])
    assert float(np.abs(orbit_points - late).max(axis=1).min()) < 1e-6


# --------------------------------------------------------------------------- stationary windows only


@pytest.mark.slow
def test_decaying_bounce_is_not_an_attractor():
    """Was: two "quasi-periodic" entries (max_xt 2275 and 2999): whole-car flights whose peak falls period by period."""
    car, r = Suspension(3, 15, 0.15, 1.2), 7.0
    found = attractors(car, r)
    assert [a.kind for a in found] == ["periodic"] and found[0].period_multiple == 1
    assert found[0].max_xt < 10
    closes_after(car, r, found[0].state, 1)
    assert shares_sum_to_one(found) and found.unsettled_share < 0.5


def test_balance_identity_separates_a_steady_window_from_a_drifting_one():
    """The window's mean of min(Xt, 1) is exactly -(eps/alpha^2) (p_end - p_start) / duration (eqs. 1-2)."""
    from qcsep.switching._propagator import _System
    from qcsep.switching.attractors import is_stationary, lyapunov_window

    car, r = Suspension(6, 4, 0.4), 6.0  # a period-1 hopping orbit, strongly attracting
    sys = _System(car, r)
    orbit = steady_state(car, r)
    v = sys.to_balanced(orbit.state)
    win = lyapunov_window(sys, v, sys.mode_of(v), 64)
    assert abs(win.balance) <= 1e-9 and win.drift <= 1e-9 and is_stationary(win)
    # A whole-car free flight from high above the road: the motion falls, the balance is far from 0.
    high = orbit.state + np.array([200.0, 200.0, 0.0, 0.0])
    v = sys.to_balanced(high)
    win = lyapunov_window(sys, v, sys.mode_of(v), 64)
    momentum_drift = (win.samples[-1, 2] + win.samples[-1, 3] / car.eps) - (high[2] + high[3] / car.eps)
    duration = 64 * 2 * np.pi / r
    assert win.balance == pytest.approx(-(car.eps / car.alpha**2) * momentum_drift / duration, rel=1e-6)
    assert not is_stationary(win)


# --------------------------------------------------------------------------- a slow spiral is not a curve

CAR_SPIRAL, GRID_SPIRAL = Suspension(3.0, 8.0, 0.08), np.round(np.arange(3.6, 5.01, 0.1), 1)


@pytest.fixture(scope="module")
def spiral_row():
    """The up sweep of (alpha 3, eps 8, xi 0.08) on notebook 12's grid, as the atlas and frequency_sweep give it."""
    sweep = frequency_sweep(CAR_SPIRAL, GRID_SPIRAL, direction="up", progress=False)
    row = atlas_compute._sweep_rows(8.0, 0.08, np.array([3.0]), GRID_SPIRAL, 1.0)
    return sweep, row


@pytest.mark.slow  # a solve_ivp reference over many periods: make test runs it, make test-fast does not
@pytest.mark.parametrize("r", [4.1, 4.9])
def test_a_slow_spiral_onto_an_attracting_orbit_is_not_quasi_periodic(spiral_row, r):
    """Was: "quasi-periodic" at r = 4.1 and 4.9 of that row: a window cannot tell a spiral that contracts
    by under 1 % per 256 periods from a closed invariant curve.

    A period-1 orbit there attracts (largest multiplier 0.99996 and 0.99989; it closes in the
    reference), and the reference's motion from where the sweep left it approaches the orbit: the
    deviation's envelope over the last 100 of 400 periods is below that over the first 100, by at
    least half what the multiplier predicts for the 300 periods between.
    """
    from qcsep.switching._orbit_search import polish
    from qcsep.switching._propagator import _System

    sweep, row = spiral_row
    i = int(np.flatnonzero(GRID_SPIRAL == r)[0])
    kind = str(sweep.kind[i])
    assert kind != "quasi-periodic"
    assert atlas_compute.KINDS[int(row["up_kind"][0, i])] == kind
    sys = _System(CAR_SPIRAL, r)
    orbit, _ = polish(sys, sys.to_balanced(sweep.state[i]), 1, 1e-10)
    assert orbit is not None and orbit.n == 1 and orbit.stability == "attracting"
    assert 0.9998 < orbit.max_multiplier < 1
    closes_after(CAR_SPIRAL, r, orbit.z, 1)
    if kind == "periodic":  # only where the reach rule accepted it: then it is that orbit
        assert sweep.period_multiple[i] == 1
        assert float(np.abs(sweep.state[i] - orbit.z).max()) <= 1e-6
        return
    assert kind == "unconverged"
    points = poincare(CAR_SPIRAL, r, sweep.state[i], 400)
    dist = np.abs(points - orbit.z).max(axis=1)
    early, late = float(dist[:100].max()), float(dist[-100:].max())
    assert late < early * orbit.max_multiplier ** (0.5 * 300)


# --------------------------------------------------------------------------- the in-contact certificate


@pytest.mark.slow  # a solve_ivp reference over many periods: make test runs it, make test-fast does not
def test_a_certified_deviation_stays_in_contact_and_converges_in_the_reference():
    """contact_gain's radius: every deviation within it keeps the reference's motion on the road, where it converges."""
    from qcsep.switching import _shooting_kernels
    from qcsep.switching._orbit_search import polish
    from qcsep.switching._propagator import _System

    car, r = Suspension(5, 4, 0.2), 3.0
    sys = _System(car, r)
    orbit, _ = polish(sys, sys.to_balanced(steady_state(car, r).state), 1, 1e-10)
    gain = _shooting_kernels.contact_gain(sys.stacks, orbit.z, orbit.jacobian, 1, sys.scale, sys.v_period_start, sys.n)
    assert np.isfinite(gain) and gain > 0
    radius = _shooting_kernels.CONTACT_SHARE / gain  # max |e| in balanced coordinates
    rng = np.random.default_rng(7)
    for signs in rng.choice([-1.0, 1.0], size=(4, 4)):
        e = signs * radius * sys.scale[:4]
        _, events, last = reference(car, r, orbit.z + e, 40 * 2 * np.pi / r)  # at tau = 40 T
        assert events == []  # never leaves the road
        assert float(np.abs(last - orbit.z).max()) <= 1e-4 * float(np.abs(e).max())
    # A hopping orbit is not certified (its motion is watched until it closes in).
    sys = _System(car, 7.6)
    hop, _ = polish(sys, sys.to_balanced(steady_state(car, 7.6).state), 1, 1e-10)
    assert hop.rec.time[1] > 0
    assert _shooting_kernels.contact_gain(sys.stacks, hop.z, hop.jacobian, 1, sys.scale, sys.v_period_start, sys.n) == np.inf


@pytest.mark.slow  # a solve_ivp reference over many periods: make test runs it, make test-fast does not
@pytest.mark.parametrize("r", [5.0, 7.6])
def test_a_certified_hopping_deviation_contracts_in_the_reference(r):
    """hopping_radius's ball: from deviations on its edge the reference's motion contracts as certified.

    Each period the deviation's adapted norm shrinks at least by lam + c (1 - lam), c the remainder's
    share (the certificate's claim, in the independent solve_ivp reference), and the motion converges
    to the orbit.
    """
    from qcsep.switching import _certificates
    from qcsep.switching._orbit_search import polish
    from qcsep.switching._propagator import _Recorder, _System

    car = Suspension(5, 4, 0.2)
    sys = _System(car, r)
    orbit, _ = polish(sys, sys.to_balanced(steady_state(car, r).state), 1, 1e-10)
    assert orbit.rec.time[1] > 0  # it leaves the road
    powers = np.empty((_certificates.GAIN_POWERS + 1, 4, 4))
    radius, p0, lam, gain = _certificates.hopping_radius(
        sys.stacks, orbit.z, 1, orbit.max_multiplier, sys.scale, sys.v_period_start, sys.n, sys.period, sys.h, sys.hh, _Recorder().arrays, powers
    )
    assert radius > 1e-4 and p0 > 0 and orbit.max_multiplier < lam < 1
    rate = lam + _certificates.CERT_REMAINDER_SHARE * (1 - lam)
    rng = np.random.default_rng(11)
    for signs in rng.choice([-1.0, 1.0], size=(3, 4)):
        e_bal = signs * radius / gain  # |e|_* <= gain |e| = radius
        start = _certificates._adapted(powers, p0, lam, e_bal)
        assert start <= radius * (1 + 1e-12)
        samples = poincare(car, r, orbit.z + e_bal * sys.scale[:4], 30)
        norms = [_certificates._adapted(powers, p0, lam, (x - orbit.z) / sys.scale[:4]) for x in samples]
        bound = start * rate ** np.arange(1, 31)
        assert np.all(np.array(norms) <= bound * (1 + 1e-6) + 1e-8)  # + the reference's own error
        # and it converges: from the ball's edge the remainder is small, the deviation falls about as lam^p
        assert norms[-1] <= 0.1 * start


# --------------------------------------------------------------------------- atlas rows are sweeps


def _assert_rows_equal_sweeps(eps, xi, alphas, r):
    out = atlas_compute._sweep_rows(eps, xi, np.asarray(alphas, float), r, 1.0)
    for i, alpha in enumerate(alphas):
        car = Suspension(alpha, eps, xi)
        for direction, order in (("up", slice(None)), ("down", slice(None, None, -1))):
            sweep = frequency_sweep(car, r, direction=direction, progress=False)
            # Bit for bit: one engine, the sweep is a lane of one.
            np.testing.assert_array_equal(out[f"{direction}_max_xt"][i], sweep.max_xt[order])
            np.testing.assert_array_equal(out[f"{direction}_flight_fraction"][i], sweep.flight_fraction[order])
            np.testing.assert_array_equal(out[f"{direction}_period_multiple"][i], sweep.period_multiple[order])
            np.testing.assert_array_equal(out[f"{direction}_converged"][i], sweep.converged[order])
    return out


def test_atlas_row_is_frequency_sweep_where_it_was_not():
    """Was: at (4, 0.05, alpha 2.0), down, r = 3.2 the atlas said period 7 (bistable), the sweep period 8."""
    r = np.round(np.linspace(0.4, 8.0, 20), 6)
    out = _assert_rows_equal_sweeps(4.0, 0.05, [2.0, 5.5], r)
    # The cells right after a non-periodic one (where the old rows and sweeps parted): each converged
    # period-1 cell there is an orbit of the reference.
    checked = 0
    for direction, order in (("up", slice(None)), ("down", slice(None, None, -1))):
        for i, alpha in enumerate((2.0, 5.5)):
            period = out[f"{direction}_period_multiple"][i][order]
            state = frequency_sweep(Suspension(alpha, 4.0, 0.05), r, direction=direction, progress=False).state
            for k in range(1, r.size):
                if np.isnan(period[k - 1]) and period[k] == 1:
                    rk = r[order][k]
                    closes_after(Suspension(alpha, 4.0, 0.05), float(rk), state[k], 1)
                    checked += 1
    assert checked >= 2


@pytest.mark.slow
@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(alpha=st.floats(1.5, 8.0), eps=st.floats(3.0, 12.0), xi=st.floats(0.02, 0.1), seed=st.integers(0, 2**16))
def test_random_low_damping_rows_equal_their_sweeps(alpha, eps, xi, seed):
    rng = np.random.default_rng(seed)
    r = np.sort(rng.uniform(0.3, 8.0, 6))
    _assert_rows_equal_sweeps(eps, xi, [alpha], r)


# --------------------------------------------------------------------------- the property


def _every_attractor_stays_on_itself(alpha, eps, xi, r_share, starts, max_periods, periods=300):
    car = Suspension(alpha, eps, xi)
    points = qcsep.separation_points(car)
    r = float(r_share * (points[0] if points.size else 3.0))
    found = attractors(car, r, starts=starts, max_periods=max_periods)
    assert shares_sum_to_one(found)
    for a in found:
        if a.kind != "periodic":
            continue
        dist = closes_after(car, r, a.state, a.period_multiple, periods=max(periods // a.period_multiple, 1) * a.period_multiple)
        # It stays on it: every return within the periods followed is on the orbit.
        assert float(dist[a.period_multiple - 1 :: a.period_multiple].max()) <= 1e-6


LOW_DAMPING = dict(alpha=st.floats(2.0, 7.0), eps=st.floats(3.0, 10.0), xi=st.floats(0.02, 0.15), r_share=st.floats(0.8, 1.6))


@pytest.mark.slow
@settings(max_examples=2, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**LOW_DAMPING)
def test_every_reported_attractor_stays_on_itself_in_the_reference(alpha, eps, xi, r_share):
    _every_attractor_stays_on_itself(alpha, eps, xi, r_share, starts=1, max_periods=600)


# The same property for the fast loop: one derandomized example (the same car every run, so its cost
# is known: a few seconds), the two default starts (linear steady state and rest) only, each orbit
# followed 30 periods in the reference (the reference's 300 periods at r ~ 0.5 alone take ~30 s).
@settings(max_examples=1, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(**LOW_DAMPING)
def test_every_reported_attractor_stays_on_itself_quick(alpha, eps, xi, r_share):
    _every_attractor_stays_on_itself(alpha, eps, xi, r_share, starts=0, max_periods=300, periods=30)


# --------------------------------------------------------------------------- one model


def test_the_model_is_eqs_1_to_3():
    """The state-space form, written out from eqs. (1)-(3) here, against the module every engine uses."""
    alpha, eps, xi, y0, r = 3.0, 8.0, 0.1, 1.5, 2.0
    z = np.array([0.3, -0.2, 0.5, 0.7])
    tau = 0.4
    for forcing in ("harmonic", "ramp"):
        mats = model.mode_matrices(alpha, eps, xi, y0, r, forcing=forcing)
        road, slope = (y0 * np.cos(r * tau), -y0 * r * np.sin(r * tau))
        w = np.r_[z, np.cos(r * tau), np.sin(r * tau), 1.0] if forcing == "harmonic" else np.r_[z, road, slope, 1.0]
        xt = z[1] - road
        assert model.gap_row(y0, forcing) @ w == pytest.approx(xt - 1.0)
        for mode, tire in ((model.CONTACT, alpha**2 * xt), (model.FLIGHT, alpha**2)):
            acc_s = -2 * xi * (z[2] - z[3]) - (z[0] - z[1])  # eq. (1)
            acc_u = -2 * eps * xi * (z[3] - z[2]) - eps * (z[1] - z[0]) - tire  # eq. (2) / (3)
            np.testing.assert_allclose((mats[mode] @ w)[:4], [z[2], z[3], acc_s, acc_u], rtol=1e-13, atol=1e-13)
    lanes = model.mode_matrices(np.array([2.0, 3.0]), eps, xi, y0, np.array([1.0, 2.0]))
    np.testing.assert_array_equal(lanes[1], model.mode_matrices(3.0, eps, xi, y0, 2.0))


# --------------------------------------------------------------------------- the lanes' hand-over


def test_the_scalar_path_goes_on_where_the_lane_left_the_motion(monkeypatch):
    """A lane whose motion was followed and did not reach its orbit hands its state over: the sweep is
    the same, bit for bit, as when the scalar path repeats that follow from the start."""
    rows = importlib.import_module("qcsep.switching.lanes")
    car, r = Suspension(6, 4, 0.05), np.linspace(0.1, 10.0, 61)
    resumed = []
    original = rows._steady

    def counting(*args):
        resumed.append(args[-1] is not None)
        return original(*args)

    monkeypatch.setattr(rows, "_steady", counting)
    handed_over = frequency_sweep(car, r, progress=False)
    monkeypatch.setattr(rows, "_steady", lambda *args: original(*args[:-1], None))
    repeated = frequency_sweep(car, r, progress=False)
    assert sum(resumed) >= 1
    for name in ("max_xt", "min_xt", "amplitude", "flight_fraction", "min_tire_force", "period_multiple", "converged", "state", "kind"):
        np.testing.assert_array_equal(getattr(handed_over, name), getattr(repeated, name))
