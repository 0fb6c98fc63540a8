"""qcsep._batch: many cars propagated in lockstep equal the scalar exact propagator, cell by cell."""

from __future__ import annotations

import numpy as np
import pytest

import qcsep
from qcsep._batch import BatchSystem

try:
    from qcsep._propagator import _Recorder, _System
except ImportError:
    from qcsep.nonlinear import _Recorder, _System


def _random_batch(seed: int, cells: int = 10):
    """Random cars of Table 1's ranges at one random r, started anywhere from deep contact to high flight."""
    rng = np.random.default_rng(seed)
    r = float(rng.uniform(0.2, 10.0))
    alpha, eps, xi = rng.uniform(1, 10, cells), rng.uniform(2, 20, cells), rng.uniform(0.01, 1.0, cells)
    z = rng.normal(size=(cells, 4)) * rng.choice([0.2, 2.0, 10.0], size=(cells, 1))
    return r, alpha, eps, xi, z


def _scalar_period_map(car, r, z, min_steps=None, polys=False):
    sys = _System(car, r) if min_steps is None else _System(car, r, min_steps=min_steps)
    v = sys.to_balanced(z)
    rec = _Recorder(polys=polys)
    v_end, mode, phi = sys.period_map(v, sys.mode_of(v), rec, np.eye(7))
    monodromy = phi[:4, :4] * sys.scale[:4, None] / sys.scale[None, :4]
    return sys.to_physical(v_end), mode, monodromy, rec, sys


@pytest.mark.parametrize("seed", range(8))
def test_period_maps_and_monodromy_equal_the_scalar_propagator(seed):
    r, alpha, eps, xi, z = _random_batch(seed)
    batch = BatchSystem(alpha, eps, xi, 1.0, r)
    v = batch.to_balanced(z)
    v_end, mode, phi, flight = batch.period_map(v, batch.mode_of(v), monodromy=True, flight_time=True)
    z_end, mono = batch.to_physical(v_end), batch.monodromy_physical(phi)
    for c in range(alpha.size):
        car = qcsep.Suspension(alpha[c], eps[c], xi[c])
        # Same step as the batch: equal to rounding.
        zs, ms, phis, rec, sys = _scalar_period_map(car, r, z[c], min_steps=batch.n)
        assert sys.n == batch.n and ms == mode[c]
        size = 1.0 + np.abs(zs).max()
        assert np.abs(z_end[c] - zs).max() <= 1e-12 * size
        assert np.abs(mono[c] - phis).max() <= 1e-12 * (1.0 + np.abs(phis).max())
        assert abs(flight[c] - rec.time[1]) <= 1e-12 * sys.period
        # The scalar's own (coarser) step: the same exact map, to the propagator's accuracy.
        zo, _, phio, _, _ = _scalar_period_map(car, r, z[c])
        assert np.abs(z_end[c] - zo).max() <= 1e-10 * size
        assert np.abs(mono[c] - phio).max() <= 1e-10 * (1.0 + np.abs(phio).max())


def test_the_random_batches_include_flight_and_contact():
    in_flight = []
    for seed in range(8):
        r, alpha, eps, xi, z = _random_batch(seed)
        batch = BatchSystem(alpha, eps, xi, 1.0, r)
        v = batch.to_balanced(z)
        in_flight.append(batch.period_map(v, batch.mode_of(v), flight_time=True)[3] / batch.period)
    share = np.concatenate(in_flight)
    assert (share == 0).sum() >= 10 and ((share > 0) & (share < 1)).sum() >= 10


def test_recorders_receive_what_the_scalar_records():
    # The extremes of Xt over the period and the switch instants come from the recorded polynomials.
    r, alpha, eps, xi, z = _random_batch(3, cells=6)
    batch = BatchSystem(alpha, eps, xi, 1.0, r)
    v = batch.to_balanced(z)
    recs = [_Recorder(polys=True) for _ in range(alpha.size)]
    batch.period_map(v, batch.mode_of(v), recorders=recs)
    switched = 0
    for c in range(alpha.size):
        _, _, _, rec, _ = _scalar_period_map(qcsep.Suspension(alpha[c], eps[c], xi[c]), r, z[c], batch.n, polys=True)
        np.testing.assert_allclose(recs[c].extremes(), rec.extremes(), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose([t for t, _ in recs[c].events], [t for t, _ in rec.events], rtol=1e-12, atol=1e-12)
        assert [m for _, m in recs[c].events] == [m for _, m in rec.events]
        switched += len(rec.events) > 0
    assert switched >= 2


def test_monodromy_is_the_derivative_of_the_batched_map():
    # Central differences of the batched map itself (independent of the scalar propagator),
    # on hopping steady states of (6, 4, 0.4) and its neighbours at r = 6 (two switches per period).
    alpha = np.array([5.5, 6.0, 6.5])
    starts = np.array([qcsep.steady_state(qcsep.Suspension(a, 4, 0.4), 6.0).state for a in alpha])
    batch = BatchSystem(alpha, 4.0, 0.4, 1.0, 6.0)

    def period_map(z):
        v = batch.to_balanced(z)
        return batch.to_physical(batch.period_map(v, batch.mode_of(v))[0])

    v0 = batch.to_balanced(starts)
    _, _, phi = batch.period_map(v0, batch.mode_of(v0), monodromy=True)
    mono = batch.monodromy_physical(phi)
    delta = 1e-6
    for i in range(4):
        step = np.zeros(4)
        step[i] = delta
        column = (period_map(starts + step) - period_map(starts - step)) / (2 * delta)
        np.testing.assert_allclose(column, mono[:, :, i], rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("r", [0.45, 6.0])
def test_steady_states_are_fixed_points_of_the_batched_map(r):
    cars = [(3.0, 8.0, 0.08), (4.0, 8.0, 0.08), (6.0, 4.0, 0.4), (2.0, 4.0, 0.4)]
    steady = [qcsep.steady_state(qcsep.Suspension(*car), r) for car in cars]
    assert all(s.converged and s.period_multiple == 1 for s in steady)
    states = np.array([s.state for s in steady])
    alpha, eps, xi = np.array(cars).T
    batch = BatchSystem(alpha, eps, xi, 1.0, r)
    v = batch.to_balanced(states)
    z_end = batch.to_physical(batch.period_map(v, batch.mode_of(v))[0])
    np.testing.assert_allclose(z_end, states, rtol=0, atol=1e-9)


def test_a_car_needing_too_many_steps_is_refused():
    with pytest.raises(ValueError, match="MAX_STEPS_PER_PERIOD"):
        BatchSystem([1.0, 10.0], 4.0, 0.2, 1.0, r=1e-6)
