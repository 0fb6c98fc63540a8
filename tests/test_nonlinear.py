"""Tests of the exact switching simulation (qcsep.switching.responses) against independent references.

The reference is a plain ``scipy.integrate.solve_ivp`` integration of eqs. (1)-(3), written
here from the paper's equations and sharing no code with qcsep.switching.responses: contact and flight
are integrated separately, each stopped by an event on Xt = 1 (rtol 1e-11).
"""

from __future__ import annotations

import math
import os
import pathlib
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import qcsep
from qcsep import Suspension
from qcsep.switching import responses as nonlinear
from qcsep.switching.responses import MAX_SAMPLES, frequency_sweep, poincare_samples, simulate, steady_state
from switching_reference import rhs  # eqs. (1)-(3) written once for the solve_ivp references

FIG2 = Suspension(alpha=6, eps=4, xi=0.4)


# --------------------------------------------------------------------------- reference


def reference(car: Suspension, r: float, z0, t_end: float, t_eval: np.ndarray):
    """solve_ivp with events on Xt = 1; returns (states at t_eval (4, n), [(time, kind)])."""

    def gap(t, z):
        return z[1] - car.y0 * math.cos(r * t) - 1.0

    gap.terminal = True
    t, z = 0.0, np.asarray(z0, float)
    contact = gap(0.0, z) < 0
    events, out = [], np.full((4, t_eval.size), np.nan)
    while t < t_end:
        gap.direction = 1.0 if contact else -1.0
        sol = solve_ivp(
            rhs(car, r, contact),
            (t, t_end),
            z,
            method="DOP853",
            rtol=1e-11,
            atol=1e-13,
            # Without a step limit the last step before a touch-down can span most of a flight,
            # and the event, located on the dense output, is then off by ~1e-8.
            max_step=2 * math.pi / r / 32,
            dense_output=True,
            events=gap,
        )
        t_stop = sol.t[-1]
        inside = (t_eval >= t) & (t_eval <= t_stop)
        if inside.any():
            out[:, inside] = sol.sol(t_eval[inside])
        if sol.status == 1:
            events.append((float(sol.t_events[0][0]), "lift-off" if contact else "touch-down"))
            # The new phase starts on Xt = 1; its event has the opposite direction, so it
            # does not fire at the start.
            t, z, contact = float(sol.t_events[0][0]), sol.y_events[0][0], not contact
        else:
            break
    return out, events


def linear_start(car: Suspension, r: float) -> np.ndarray:
    """In-contact steady state at t = 0 from a complex linear solve of eqs. (1)-(2)."""
    a2, eps, xi = car.alpha**2, car.eps, car.xi
    # (Xs, Xu) = Re(Z exp(i r t)):  [K - r^2 M + i r C] Z = (0, a2 y0)
    k = np.array([[1.0, -1.0], [-eps, eps + a2]])
    c = 2 * xi * np.array([[1.0, -1.0], [-eps, eps]])
    z = np.linalg.solve(k - r * r * np.eye(2) + 1j * r * c, [0.0, a2 * car.y0])
    return np.concatenate([z.real, (1j * r * z).real])


# --------------------------------------------------------------------------- agreement


def _random_cases(n: int, seed: int):
    rng = np.random.default_rng(seed)
    cases = []
    while len(cases) < n:
        car = Suspension(
            alpha=float(rng.uniform(1, 10)), eps=float(rng.uniform(2, 20)), xi=float(rng.uniform(0, 2)), y0=float(rng.choice([1.0, 1.0, 0.5, 2.0]))
        )
        points = qcsep.separation_points(car)
        r = float(rng.uniform(0.5, 1.5) * points[0]) if points.size else float(rng.uniform(0.3, 8))
        initial = ["steady", "rest"][len(cases) % 2]
        if initial == "steady" and car.xi == 0:
            continue
        cases.append((car, r, initial))
    return cases


@pytest.mark.slow
@pytest.mark.parametrize("car, r, initial", _random_cases(6, seed=20240603))
def test_trajectory_and_switch_times_match_solve_ivp(car, r, initial):
    res = simulate(car, r, periods=20, initial=initial, samples_per_period=32)
    z0 = linear_start(car, r) if initial == "steady" else np.zeros(4)
    ref, ref_events = reference(car, r, z0, res.t[-1], res.t)
    ours = np.vstack([res.xs, res.xu, res.vs, res.vu])
    scale = 1.0 + np.abs(ref).max()
    assert np.abs(ours - ref).max() <= 1e-7 * scale
    assert [k for _, k in ref_events] == [e.kind for e in res.events]
    if ref_events:
        assert np.abs(np.array([t for t, _ in ref_events]) - np.array([e.time for e in res.events])).max() <= 1e-8


def test_many_switches_are_checked():
    """The random cases above must actually exercise flights (or the comparison is vacuous)."""
    counts = [len(simulate(car, r, periods=20, initial=ini).events) for car, r, ini in _random_cases(6, seed=20240603)]
    assert sum(c > 0 for c in counts) >= 3


# --------------------------------------------------------------------------- steady state vs linear


@pytest.mark.parametrize("car", [FIG2, Suspension(2, 4, 0.2), Suspension(9, 8, 0.1, y0=0.7), Suspension(3, 12, 1.5, y0=2.0)])
def test_below_separation_the_steady_state_is_linear(car):
    points = qcsep.separation_points(car)
    first = points[0] if points.size else 10.0
    for r in np.linspace(0.05, 0.98, 5) * first:
        st = steady_state(car, r)
        linear = car.y0 * float(qcsep.relative_amplitude(car, r))
        assert abs(st.max_xt - linear) <= 1e-9
        assert abs(st.amplitude - linear) <= 1e-9
        assert st.flight_fraction == 0.0
        assert st.period_multiple == 1 and st.converged
        assert st.min_tire_force == pytest.approx(car.alpha**2 * (1 - linear), abs=1e-8)


def test_just_above_separation_a_short_flight_appears():
    r_s = float(qcsep.separation_points(FIG2)[0])
    st = steady_state(FIG2, r_s * (1 + 1e-4))
    # The flight lasts ~ sqrt(overshoot): 1e-4 above separation it is still under 1 % of T.
    assert 0.0 < st.flight_fraction < 0.01
    assert st.max_xt > 1.0 and st.min_tire_force == 0.0


def test_grazing_flight_is_not_missed():
    """A hair above the separation point the tire rises ~2.5e-10 above Xt = 1: still found."""
    r_s = float(qcsep.separation_points(FIG2)[0])
    res = simulate(FIG2, r_s * (1 + 1e-10), periods=1)
    assert [e.kind for e in res.events] == ["lift-off", "touch-down"]
    # A graze of height d over a parabola Xt'' lasts 2 sqrt(2 d / |Xt''|); here ~1e-5.
    overshoot = FIG2.y0 * float(qcsep.relative_amplitude(FIG2, r_s * (1 + 1e-10))) - 1
    duration = res.events[1].time - res.events[0].time
    curvature = (r_s * (1 + 1e-10)) ** 2  # Xt ~ cos(r t) near its peak: |Xt''| = r^2 |Xt|
    assert duration == pytest.approx(2 * math.sqrt(2 * overshoot / curvature), rel=1e-3)
    res = simulate(FIG2, r_s * (1 - 1e-10), periods=1)
    assert res.events == []


def test_fig2_curves_meet_at_the_separation_point_and_then_differ():
    r = np.array([4.0, 4.39574, 5.0, 6.0, 8.0])
    sweep = frequency_sweep(FIG2, r)
    assert abs(sweep.max_xt[1] - sweep.linear_max_xt[1]) < 1e-6
    assert abs(sweep.linear_max_xt[1] - 1.0) < 1e-5
    assert np.all(sweep.max_xt[:2] - sweep.linear_max_xt[:2] < 1e-6)
    assert np.all(np.abs(sweep.max_xt[2:] - sweep.linear_max_xt[2:]) > 0.02)
    assert np.all(sweep.flight_fraction[2:] > 0.05)


def test_tire_force_never_negative_and_mode_matches_gap():
    for car, r in [(FIG2, 6.0), (Suspension(2, 4, 0.2), 0.8), (Suspension(1.5, 10, 0.05), 3.0)]:
        res = simulate(car, r, periods=10, initial="rest")
        assert res.tire_force.min() >= 0.0
        assert np.all(res.xt[res.contact] <= 1 + 1e-12)
        assert np.all(res.xt[~res.contact] >= 1 - 1e-12)
        assert np.allclose(res.tire_force, car.alpha**2 * np.maximum(0, 1 - res.xt))


def test_measures_against_reference_steady_orbit():
    """max Xt and flight fraction from the reference integrated to steady state."""
    car, r = FIG2, 6.0
    st = steady_state(car, r)
    period = 2 * math.pi / r
    t_eval = np.linspace(40 * period, 41 * period, 20001)
    ref, events = reference(car, r, st.state, 41 * period, t_eval)
    xt = ref[1] - np.cos(r * t_eval)
    assert abs(xt.max() - st.max_xt) < 1e-6
    assert abs(xt.min() - st.min_xt) < 1e-6
    flights = [t for t, _ in events if 40 * period <= t <= 41 * period]
    assert len(flights) == 2
    assert (flights[1] - flights[0]) / period == pytest.approx(st.flight_fraction, abs=1e-8)


# --------------------------------------------------------------------------- hard corners


def test_undamped_stiff_and_tiny_r_run_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        undamped = simulate(Suspension(3, 5, 0.0), 4.0, periods=10, initial="rest")
        assert any(e.kind == "lift-off" for e in undamped.events)
        assert undamped.contact.any() and (~undamped.contact).any()
        st = steady_state(Suspension(3, 5, 0.0), 0.5)
        assert st.flight_fraction == 0.0 and np.isfinite(st.max_xt)
        stiff = steady_state(Suspension(10, 20, 0.4), 12.0)
        assert np.isfinite(stiff.max_xt) and stiff.min_tire_force >= 0
        stiff_sim = simulate(Suspension(10, 20, 0.4), 12.0, periods=5, initial="rest")
        assert stiff_sim.tire_force.min() >= 0
        tiny = steady_state(FIG2, 1e-3)
        linear = float(qcsep.relative_amplitude(FIG2, 1e-3))
        assert tiny.flight_fraction == 0.0 and abs(tiny.max_xt - linear) < 1e-12
        tiny_sim = simulate(FIG2, 1e-3, periods=1, samples_per_period=8)
        assert tiny_sim.events == []


def test_undamped_resonance_has_no_linear_start():
    car = Suspension(3, 5, 0.0)
    # An in-contact natural frequency: det(K - r^2 M) = 0.
    a2, eps = 9.0, 5.0
    s = ((1 + eps + a2) - math.sqrt((1 + eps + a2) ** 2 - 4 * a2)) / 2
    with pytest.raises(ValueError, match="resonance"):
        simulate(car, math.sqrt(s))
    assert simulate(car, math.sqrt(s), periods=2, initial="rest").t.size > 0


def test_sweep_up_and_down_and_poincare():
    r = np.linspace(3.0, 7.0, 9)
    up = frequency_sweep(FIG2, r, direction="up")
    down = frequency_sweep(FIG2, r, direction="down")
    assert np.all(np.diff(up.r) > 0) and np.all(np.diff(down.r) < 0)
    assert up.converged.all() and down.converged.all()
    # (6, 4, 0.4) is well damped: one response per r, the same both ways.
    assert np.allclose(up.max_xt, down.max_xt[::-1], atol=1e-8)
    ps = poincare_samples(FIG2, [6.0], transient=50, samples=5)
    assert ps.xt.shape == (1, 5)
    st = steady_state(FIG2, 6.0)
    assert np.allclose(ps.xt[0], st.state[1] - FIG2.y0, atol=1e-8)


def test_low_damping_period_multiple_is_a_real_repeat():
    """At low damping the response can repeat only after n > 1 road periods, or never."""
    car = Suspension(alpha=3, eps=8, xi=0.08)
    st = steady_state(car, 4.3, max_periods=1000)
    assert st.converged and st.period_multiple is not None and st.period_multiple > 1
    n = st.period_multiple
    # Checked with the independent reference: back after n periods, not after one.
    period = 2 * math.pi / 4.3
    ref, _ = reference(car, 4.3, st.state, n * period, np.array([period, n * period]))
    assert np.abs(ref[:, 1] - st.state).max() < 1e-6
    assert np.abs(ref[:, 0] - st.state).max() > 1e-3
    assert st.max_xt > 1 and 0 < st.flight_fraction < 1
    # No periodic orbit within the limit (r = 4.5, 300 periods): reported as such, not faked.
    chaotic = steady_state(car, 4.5, max_periods=300)
    assert chaotic.period_multiple is None and not chaotic.converged
    assert np.isnan(chaotic.max_multiplier) and chaotic.max_xt > 1


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: simulate(FIG2, -1.0), "r must be"),
        (lambda: simulate(FIG2, 0.0), "r must be"),
        (lambda: simulate(FIG2, float("nan")), "r must be"),
        (lambda: simulate(FIG2, 2.0, periods=0), "periods must be"),
        (lambda: simulate(FIG2, 2.0, periods=float("inf")), "periods must be"),
        (lambda: simulate(FIG2, 2.0, initial="moving"), "initial must be"),
        (lambda: simulate(FIG2, 2.0, initial=[1, 2, 3]), "initial state"),
        (lambda: simulate(FIG2, 2.0, periods=20_000), "MAX_SAMPLES"),
        (lambda: simulate(FIG2, 2.0, periods=1e7), r"periods must be a finite real number in \(0, 1e\+06\]"),
        (lambda: simulate(FIG2, 1e-9), "MAX_STEPS_PER_PERIOD"),
        # once an OverflowError from ceil(inf) before; now the range of r.
        (lambda: simulate(FIG2, 5e-324), r"r must be >= \d"),
        # samples_per_period=10**30 once blamed r.
        (lambda: simulate(FIG2, 2.0, samples_per_period=10**30), r"samples_per_period must be an integer in \[1, 1000000\]"),
        # tol=1.0 was once accepted and "converged" to a wrong orbit.
        (lambda: steady_state(FIG2, 2.0, tol=1.0), r"tol must be a finite real number in \(0, 1e-06\]"),
        (lambda: steady_state(FIG2, 2.0, tol=0.0), r"tol must be"),
        (lambda: frequency_sweep(FIG2, [1.0], tol=1e-3), r"tol must be"),
        (lambda: steady_state(FIG2, 2.0, max_periods=0), "max_periods"),
        (lambda: frequency_sweep(FIG2, [1.0, -2.0]), "r must be"),
        (lambda: frequency_sweep(FIG2, [1.0, 2.0], direction="sideways"), "direction"),
        (lambda: frequency_sweep(FIG2, []), "non-empty"),
        (lambda: poincare_samples(FIG2, [1.0], samples=MAX_SAMPLES + 1), "MAX_SAMPLES"),
    ],
)
def test_bad_input_raises_clear_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize(
    "call",
    [
        lambda: simulate("car", 2.0),
        lambda: steady_state(None, 2.0),
        lambda: frequency_sweep(qcsep.preset("sedan"), [1.0]),
        lambda: poincare_samples(3.0, [1.0]),
    ],
)
def test_wrong_suspension_type_is_a_type_error_naming_suspension(call):
    with pytest.raises(TypeError, match=r"suspension must be a qcsep\.Suspension"):
        call()


def test_quarter_car_instead_of_suspension_says_how_to_convert():
    with pytest.raises(TypeError, match=r"nondimensional\(\)"):
        simulate(qcsep.preset("sedan"), 2.0)


def test_sweep_at_an_undamped_resonance_gives_advice_that_fits_the_sweep():
    """frequency_sweep once advised initial='rest', a parameter it does not have."""
    car = Suspension(1, 2.25, 0)
    # The in-contact natural frequencies of (1, 2.25, 0) by hand: det(K - r^2 M) = 0 with
    # K = [[1, -1], [-eps, eps + a2]] is r^4 - 4.25 r^2 + 1 = 0, so r^2 = 0.25 or 4: r = 0.5 is one.
    with pytest.raises(qcsep.UndampedResonanceError) as info:
        frequency_sweep(car, [0.5, 1.0])
    message = str(info.value)
    assert "initial=" not in message and "frequency_sweep" in message and "xi > 0" in message
    assert frequency_sweep(car, [0.6, 1.0]).r.size == 2  # off the resonance it runs


@pytest.mark.parametrize("periods", [0.003, 0.004, 0.5, 1.37, 2.0])
def test_any_positive_span_is_honoured_exactly(periods):
    """periods=0.003 once covered no time (NaN flight fraction), 0.004 twice the time asked."""
    r = 6.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = simulate(FIG2, r, periods=periods)
        fraction = res.flight_fraction
    span = periods * 2 * math.pi / r
    assert res.t[0] == 0.0 and res.t[-1] == pytest.approx(span, rel=1e-15, abs=0)
    assert np.all(np.diff(res.t) >= 0) and 0.0 <= fraction <= 1.0
    z0 = linear_start(FIG2, r)
    ref, events = reference(FIG2, r, z0, span, np.array([span]))
    assert np.abs(res.final_state - ref[:, 0]).max() < 1e-8
    assert len(events) == len(res.events)


def test_simulate_output_never_exceeds_max_samples(monkeypatch):
    """At the limit simulate once returned 2,031,251 samples: the switch instants came on top.

    Checked with the limit lowered to 4,000 (the same code path as 2,000,000, in milliseconds).
    """
    monkeypatch.setattr(nonlinear, "MAX_SAMPLES", 4_000)
    n = nonlinear._System(FIG2, 6.0, min_steps=16).n
    periods = (4_000 - 2) // n  # the grid alone fits; with two switch instants a period it does not
    with pytest.raises(ValueError, match="MAX_SAMPLES = 4000"):
        simulate(FIG2, 6.0, periods=periods, samples_per_period=16)
    fits = simulate(FIG2, 6.0, periods=periods - 40, samples_per_period=16)  # 2 switches a period
    assert 3_000 < fits.t.size <= 4_000 and len(fits.events) >= 2 * (periods - 41)


# Peak memory of the run alone: VmHWM of the child's own address space. (ru_maxrss would not do in a
# subprocess: Linux carries the parent's high-water mark over fork and exec, so under pytest the
# child starts "at" pytest's size and a 160 MB run does not raise it.)
MEMORY_SCRIPT = """
import qcsep
from qcsep.switching.responses import simulate

def peak_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024.0

car = qcsep.Suspension(6, 4, 0.4)
simulate(car, 6.0, periods=2)  # warm: every import and cache
before = peak_mb()
res = simulate(car, 6.0, periods=15_000)  # 1.92 million grid points + 30,000 switch instants
print(res.t.size, peak_mb() - before)
"""


@pytest.mark.slow
def test_simulate_memory_at_the_limit_is_what_the_docs_say():
    """simulate near MAX_SAMPLES once peaked at 520 MB; the docs now give the measured figure."""
    import re
    import subprocess
    import sys as _sys

    if not os.path.exists("/proc/self/status"):
        pytest.skip("needs Linux /proc to read the peak memory of a process")
    out = subprocess.run([_sys.executable, "-c", MEMORY_SCRIPT], capture_output=True, text=True, check=True)
    samples, grown_mb = out.stdout.split()
    assert MAX_SAMPLES >= int(samples) > 0.97 * MAX_SAMPLES
    # The documented figure (next to MAX_SAMPLES in qcsep/switching/responses.py) is the measured one.
    documented = float(re.search(r"peaks ~(\d+) MB above the imports", pathlib.Path(nonlinear.__file__).read_text()).group(1))
    assert float(grown_mb) <= documented * 1.1
    assert float(grown_mb) >= documented * 0.6  # and not a stale overestimate


def test_public_names_are_reexported():
    for name in ("simulate", "steady_state", "frequency_sweep", "poincare_samples", "Response", "SteadyState", "Sweep"):
        assert getattr(qcsep, name) is getattr(qcsep.switching.responses, name)
