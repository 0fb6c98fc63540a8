"""qcsep.switching._propagation_kernels (the compiled propagator): its root isolation and its run measures against independent paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

import qcsep
from qcsep.switching import _propagation_kernels as _kernels
from qcsep.switching._propagator import _Recorder, _System
from switching_reference import reference


def _taylor_like(rng) -> np.ndarray:
    """Coefficients like the propagator's: a few damped / oscillating modes, |rate| <= 1.5 on s in [-1, 1]."""
    lam = rng.uniform(-1.5, 1.5, 4) + 1j * rng.uniform(-1.5, 1.5, 4) * rng.integers(0, 2, 4)
    amp = rng.normal(size=4) + 1j * rng.normal(size=4)
    q = np.array([(amp * lam**k).sum().real / math.factorial(k) for k in range(25)])
    q[0] += 0.1 * rng.normal()
    return q


@pytest.mark.parametrize("seed", range(4))
def test_critical_points_include_every_real_root_of_the_derivative(seed):
    rng = np.random.default_rng(seed)
    for _ in range(300):
        q = _taylor_like(rng)
        pts, count = _kernels.critical_points(q, q.size)
        pts = pts[:count]
        assert np.all(np.diff(pts) >= 0) and np.all(np.abs(pts) < 1)
        # Independent: numpy's companion-matrix roots of q' (real ones, well separated from others).
        roots = np.polynomial.polynomial.Polynomial(q).deriv().roots()
        real = roots[(np.abs(roots.imag) < 1e-9) & (np.abs(roots.real) < 1 - 1e-9)].real
        for x in real:
            assert np.abs(pts - x).min() < 1e-8, (x, pts)


@pytest.mark.parametrize("n", [1, 2, 3, 8, 24, 25])
def test_the_taylor_shift_is_the_exact_recentred_polynomial(n):
    # Independent: p(c + r t) in exact rational arithmetic, rounded once at the end.
    from fractions import Fraction
    from qcsep.switching._root_kernels import _taylor_shift

    rng = np.random.default_rng(n)
    for c, r in [(0.5, 0.5), (-0.5, 0.5), (0.25, 0.125), (-0.75, 0.25), (0.0, 1.0)]:
        p = rng.normal(size=n) * 0.5 ** np.arange(n)
        out = np.empty(n)
        _taylor_shift(p, n, c, r, out)
        exact = [Fraction(0)] * n
        for k, pk in enumerate(p):  # sum_k p_k (c + r t)^k, binomially
            for j in range(k + 1):
                exact[j] += Fraction(pk) * math.comb(k, j) * Fraction(c) ** (k - j) * Fraction(r) ** j
        expected = np.array([float(x) for x in exact])
        scale = np.abs(p).sum() * (1.0 + abs(c)) ** n
        assert np.allclose(out, expected, rtol=0, atol=1e-14 * scale), (c, r)


def test_the_ball_test_answers_as_the_adapted_norm_does():
    # Independent: the adapted norm max_p |J^p e| / lam^p in numpy, against _certified, whose
    # shortcut (stop when max |e| alone already fails) must not change an answer. The deviations
    # sit on both sides of the ball's edge, with J growing before it decays (so that max |e| can
    # pass where the adapted norm fails), none within 1e-9 of a tie.
    from qcsep.switching._certificates import CERT_SHARE, _certified

    rng = np.random.default_rng(7)
    scale = np.array([0.5, 2.0, 1.0, 4.0])
    z = rng.normal(size=4)
    answers = set()
    for trial in range(400):
        jac = rng.normal(size=(4, 4))
        jac *= rng.uniform(0.6, 1.4) / np.abs(np.linalg.eigvals(jac)).max()
        p0, lam = int(rng.integers(1, 30)), float(rng.uniform(0.5, 0.99))
        powers = np.empty((p0, 4, 4))
        powers[0] = np.eye(4)
        for p in range(1, p0):
            powers[p] = jac @ powers[p - 1]
        radius, slack = float(rng.uniform(0.1, 1.0)), float(rng.uniform(0.0, 0.05))
        e = rng.normal(size=4) * rng.uniform(0.01, 1.5) * radius
        w = np.zeros(7)
        w[:4] = e + z / scale
        adapted = max(np.abs(powers[p] @ e).max() / lam**p for p in range(p0))
        threshold = CERT_SHARE * radius
        if abs(adapted + slack - threshold) < 1e-9 * threshold:
            continue
        expected = adapted + slack <= threshold
        assert _certified(radius, powers, p0, lam, slack, w, scale, z) == expected, trial
        answers.add((expected, np.abs(e).max() + slack <= threshold))
    assert answers == {(True, True), (False, True), (False, False)}  # every case met


def test_a_monodromy_of_the_wrong_shape_is_refused():
    sys = _System(qcsep.Suspension(6, 4, 0.4), 3.0)
    v = sys.to_balanced(np.zeros(4))
    with pytest.raises(ValueError, match=r"\(4, 4\) monodromy"):
        sys.period_map(v, sys.mode_of(v), _Recorder(), np.eye(7))


def test_a_graze_above_rounding_gives_its_exit_and_a_double_root_is_not_lost():
    # q > 0 (contact side) dips to -1e-13 at s = 0.3 and comes back: one exit bracket around the dip.
    dip = np.polynomial.polynomial.Polynomial.fromroots([0.3, 0.3]) * 0.5 - 1e-13
    q = np.zeros(25)
    q[:3] = dip.coef
    status, brackets, count = _kernels.exit_brackets(q, False)
    assert status == _kernels.OK and count == 1
    a, b = brackets[0]
    assert a < 0.3 - 1e-7 and 0.3 - 1e-7 < b <= 0.3 + 1e-12
    root = _kernels.refine(q, a, b)
    assert abs(root - (0.3 - math.sqrt(2e-13))) < 1e-10  # rounding in q (~1e-17) over the slope there (4.5e-7)
    # Touching zero without crossing (the dip at +1e-13): no exit.
    q[0] += 2e-13
    assert _kernels.exit_brackets(q, False)[2] == 0


@pytest.mark.parametrize(
    "car, r, z0",
    [
        (qcsep.Suspension(6, 4, 0.4), 6.0, [0.0, 0.0, 0.0, 0.0]),  # hopping
        (qcsep.Suspension(3, 8, 0.08), 1.0, [2.0, 5.0, -1.0, 3.0]),  # a high flight
        (qcsep.Suspension(6, 4, 0.05), 0.3, [0.1, 0.2, 0.0, 0.0]),  # contact, many steps per period
    ],
)
def test_recorded_extremes_flight_time_and_contact_integral_match_the_reference(car, r, z0):
    sys = _System(car, r)
    periods = 3
    rec = _Recorder(polys=True)
    v = sys.to_balanced(np.array(z0, float))
    sys.periods(v, sys.mode_of(v), periods, rec)
    hi, lo = rec.extremes()
    # Independent: the DOP853 reference split at every switch, sampled densely over the same periods.
    span = periods * sys.period
    t = np.linspace(0.0, span, 60001)
    states, events, _ = reference(car, r, np.array(z0, float), span, t)
    xt = states[1] - car.y0 * np.cos(r * t)
    for i, value in ((int(xt.argmax()), hi + 1.0), (int(xt.argmin()), lo + 1.0)):
        # the grid's best sample refined on a 1000x finer grid around it
        fine = np.linspace(t[max(i - 1, 0)], t[min(i + 1, t.size - 1)], 2001)
        near, _, _ = reference(car, r, np.array(z0, float), fine[-1], fine)
        xt_near = near[1] - car.y0 * np.cos(r * fine)
        best = xt_near.max() if value == hi + 1.0 else xt_near.min()
        assert abs(value - best) < 1e-8
    flight = np.where(xt > 1.0, 1.0, 0.0)
    assert abs(rec.time[1] - np.trapezoid(flight, t)) < 2e-3 * span
    contact_integral = np.trapezoid(np.minimum(xt - 1.0, 0.0), t)  # integral of (Xt - 1) in contact
    assert abs(rec.contact_integral(sys.hh) - contact_integral) < 1e-6 * (1.0 + abs(contact_integral))
    assert [kind == "lift-off" for _, kind in events] == [mode == 0 for _, mode in rec.events]
    np.testing.assert_allclose([tt for tt, _ in rec.events], [tt for tt, _ in events], atol=1e-8)


def test_recorder_buffers_grow_and_the_run_is_repeated_exactly():
    # A run whose events overflow the initial buffer many times: the same events as one at a time.
    car, r = qcsep.Suspension(6, 4, 0.05), 9.0
    sys = _System(car, r)
    v0 = sys.to_balanced(np.zeros(4))
    whole = _Recorder(polys=True)
    v1, m1, _, _, _ = sys.periods(v0, sys.mode_of(v0), 200, whole)
    single, v, mode = _Recorder(polys=True), v0, sys.mode_of(v0)
    t = 0.0
    for _ in range(200):
        v, mode, _ = sys.period_map(v, mode, single, None, t0=t)
        t += sys.period
    assert len(whole.events) > 200 and whole.events == single.events
    assert np.array_equal(v1, v) and m1 == mode and whole.extremes() == single.extremes()


@pytest.mark.parametrize("forcing", ["harmonic", "ramp"])
@pytest.mark.parametrize("car, r", [((5.0, 4.0, 0.2, 1.0), 6.0), ((1.0, 4.0, 0.05, 1.0), 7.6), ((10.0, 20.0, 0.0, 3.0), 0.3)])
def test_the_taylor_exponential_is_scipys_expm_in_every_entry(car, r, forcing):
    """expm_taylor sums only the entries the model's block structure lets be nonzero; every entry,
    those it leaves at 0 and 1 included, must still be the exponential (scipy's Pade, an independent path)."""
    from scipy.linalg import expm

    from qcsep.switching import model

    mats = model.mode_matrices(*car, r, forcing=forcing)
    scale = model.balancing(mats)
    balanced = model.balanced(mats, scale)
    hh = 0.5 * 1.4 / float(np.abs(balanced).sum(axis=1).max())  # ||M h/2||_1 = 0.7 <= the step rule's 1.5
    row = model.gap_row(car[3], forcing) * scale
    taylor = _kernels.build(balanced, row[None, :], hh, 4)[2]
    for mode in (0, 1):
        for s in (-1.0, -0.37, 0.0, 0.61, 1.0):
            exact = expm(balanced[mode] * s * hh)
            got = _kernels.expm_taylor(taylor[mode], s)
            assert np.allclose(got, exact, rtol=1e-12, atol=1e-13 * np.abs(exact).max()), (mode, s)
            assert got[6, 6] == 1.0 and not got[4:, :4].any()


@pytest.mark.parametrize("forcing", ["harmonic", "ramp"])
@pytest.mark.parametrize("car, r", [((5.0, 4.0, 0.2, 1.0), 6.0), ((1.0, 4.0, 0.05, 1.0), 7.6), ((10.0, 20.0, 0.0, 3.0), 0.3)])
def test_the_small_products_are_the_plain_loops_bit_for_bit(car, r, forcing):
    """The system's matrix products skip zero terms and keep their sums in locals, the state's product reads
    the state once: each must give the very numbers of the plain loops (sums over k in order from +0.0),
    on the model's own matrices, their powers and states, so that nothing the engine computes moves."""
    from qcsep.switching import model

    def plain_matmul(a, b):
        out = np.empty((a.shape[0], b.shape[1]))
        for i in range(a.shape[0]):
            for j in range(b.shape[1]):
                acc = 0.0
                for k in range(a.shape[1]):
                    acc += float(a[i, k]) * float(b[k, j])
                out[i, j] = acc
        return out

    mats = model.mode_matrices(*car, r, forcing=forcing)
    balanced = model.balanced(mats, model.balancing(mats))
    rng = np.random.default_rng(7)
    for mode in (0, 1):
        power = np.eye(7)
        mh = balanced[mode] * 0.3
        for _ in range(6):  # the Taylor stack's products: a power times the mode matrix
            got = np.empty((7, 7))
            _kernels._matmul_into(power, mh, got)
            want = plain_matmul(power, mh)
            assert np.array_equal(got, want) and not np.signbit(got[want == 0.0]).any()
            power = got
        for _ in range(5):
            v = np.concatenate([rng.normal(size=6), [1.0]])
            for a in (power, mh, rng.normal(size=(25, 7))):
                got = np.empty(a.shape[0])
                _kernels._matvec_into(a, v, got)
                assert np.array_equal(got, plain_matmul(a, v[:, None])[:, 0])
    e = rng.normal(size=4)  # the 4x4 monodromy's product takes the general loop
    jac = rng.normal(size=(4, 4))
    got = np.empty(4)
    _kernels._matvec_into(jac, e, got)
    assert np.array_equal(got, plain_matmul(jac, e[:, None])[:, 0])
