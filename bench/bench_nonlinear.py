"""Benchmark of qcsep.switching.responses: the true nonlinear frequency response of Fig. 2.

Measured in one run, on the same machine:

* ``frequency_sweep`` of 200 r values in [0.1, 10] for (alpha, eps, xi) = (6, 4, 0.4):
  wall time (median of 5 warm runs), and the process's peak memory;
* the baseline a user would write: ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8,
  atol 1e-10, max_step T/20, a terminal event on Xt = 1 to switch between eqs. (2) and (3),
  an event on dXt/dtau = 0 to catch the maxima), started from the same linear steady state
  at tau = 0 and run for BASELINE_PERIODS forcing periods, max Xt taken over the last period;
  timed on every 10th r of the sweep;
* the same fixed-period measure done with qcsep's exact propagator (no Newton shooting),
  to separate the propagator's speed from the shooting's.

At low damping, in the same run:

* ``frequency_sweep`` of 61 r values in [0.1, 10] for (6, 4, 0.05) (best of 5, wall and CPU time, and the
  forcing periods integrated per r), against the low-damping baseline: solve_ivp (RK45, rtol 1e-8,
  the same events), 200 periods *from rest*, timed on every 6th r;
* ``qcsep.attractors`` with the default starts at four r of (3, 8, 0.08) (contact and hopping,
  coexisting periods 1-3, the period-7 window, the quasi-periodic band).

Targets (exit status 1 if one is missed): at least 100x faster per frequency than the
baseline, max Xt agreeing with it to 1e-6, the whole sweep under 0.5 s, peak memory under 200 MB
beyond the numba runtime (the line was set before numba: importing numba and loading the compiled
kernels maps ~107 MB, 85 MB of it read-only pages of libllvmlite.so; that share is measured before
the sweeps and printed, and the whole-process peak is printed too);
at low damping: the sweep at least 900x faster per r than its baseline (the one switching engine's goal; the
sweep before it was asked 500x), ``attractors`` under 10 s.

Run: ``make bench`` or ``.venv/bin/python bench/bench_nonlinear.py``.
"""

from __future__ import annotations

import math
import os
import resource
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import qcsep
from qcsep.switching._propagator import _Recorder, _System
from qcsep.switching._orbit_search import linear_steady_start as _linear_steady_start
from qcsep.switching.responses import frequency_sweep

CAR = qcsep.Suspension(alpha=6, eps=4, xi=0.4)
R_VALUES = np.linspace(0.1, 10.0, 200)
BASELINE_PERIODS = 200  # as in the design notes' measurement of the solve_ivp approach
TARGET_RATIO = 100.0
TARGET_SWEEP_S = 0.5
TARGET_AGREEMENT = 1e-6
TARGET_MEMORY_MB = 200.0
LOW_CAR = qcsep.Suspension(alpha=6, eps=4, xi=0.05)
LOW_R = np.linspace(0.1, 10.0, 61)
LOW_REPEATS = 5
TARGET_LOW_RATIO = 900.0  # the one switching engine's goal (500x before it)
ATTRACTOR_CAR = qcsep.Suspension(alpha=3, eps=8, xi=0.08)
ATTRACTOR_R = (0.45, 1.0, 4.3, 4.5)
TARGET_ATTRACTORS_S = 10.0


def baseline_max_xt(car: qcsep.Suspension, r: float, periods: int, start: np.ndarray | None = None) -> float:
    """solve_ivp, contact/flight switched by events, max Xt over the last forcing period."""
    a2, eps, xi, y0 = car.alpha**2, car.eps, car.xi, car.y0
    period = 2 * math.pi / r
    t_end = periods * period
    t_last = (periods - 1) * period

    def rhs(contact):
        def f(t, z):
            xs, xu, vs, vu = z
            tire = a2 * (xu - y0 * math.cos(r * t)) if contact else a2
            return [vs, vu, -2 * xi * (vs - vu) - (xs - xu), -2 * eps * xi * (vu - vs) - eps * (xu - xs) - tire]

        return f

    def gap(t, z):
        return z[1] - y0 * math.cos(r * t) - 1.0

    def gap_rate(t, z):
        return z[3] + y0 * r * math.sin(r * t)

    gap.terminal = True
    gap_rate.direction = -1.0  # a maximum of Xt
    t, z = 0.0, (_linear_steady_start(car, r) if start is None else start)
    contact = gap(0.0, z) < 0
    best = -math.inf
    while t < t_end:
        gap.direction = 1.0 if contact else -1.0
        sol = solve_ivp(rhs(contact), (t, t_end), z, method="RK45", rtol=1e-8, atol=1e-10, max_step=period / 20, events=[gap, gap_rate])
        peaks_t, peaks_z = sol.t_events[1], sol.y_events[1]
        for tp, zp in zip(peaks_t, peaks_z):
            if tp >= t_last:
                best = max(best, zp[1] - y0 * math.cos(r * tp))
        if sol.status == 1:
            t, z, contact = float(sol.t_events[0][0]), sol.y_events[0][0], not contact
            if t >= t_last:
                best = max(best, 1.0)
        else:
            break
    # The period's end point can be the maximum too (no interior stationary point).
    best = max(best, sol.y[1, -1] - y0 * math.cos(r * sol.t[-1]))
    return best


def fixed_period_max_xt(car: qcsep.Suspension, r: float, periods: int) -> float:
    """The baseline's measure computed with qcsep's exact propagator."""
    system = _System(car, r)
    v = system.to_balanced(_linear_steady_start(car, r))
    mode = system.mode_of(v)
    for _ in range(periods - 1):
        v, mode, _ = system.period_map(v, mode, _Recorder(), None)
    rec = _Recorder(polys=True)
    system.period_map(v, mode, rec, None)
    return rec.extremes()[0] + 1.0


def _rss_mb() -> float:
    """Resident memory of this process now (Linux /proc), MB."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def main() -> int:
    # The linear model first (sympy derivation and lambdify caches: part of the pre-numba peak too),
    # then the warm-up sweep loads numba and the compiled kernels: the share measured apart.
    qcsep.relative_amplitude(CAR, R_VALUES)
    qcsep.linear.steady_state_amplitudes(CAR, 3.0)
    before_numba = _rss_mb()
    frequency_sweep(CAR, R_VALUES[:3], progress=False)  # warm-up: numba and its compiled kernels
    numba_runtime_mb = _rss_mb() - before_numba
    times = []
    for _ in range(5):
        start = time.perf_counter()
        sweep = frequency_sweep(CAR, R_VALUES, progress=False)
        times.append(time.perf_counter() - start)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    sweep_s = statistics.median(times)
    per_r_sweep = sweep_s / R_VALUES.size

    timed = R_VALUES[::10]
    idx = np.arange(0, R_VALUES.size, 10)
    base_times, base_max, fixed_times, fixed_max = [], [], [], []
    for r in timed:
        start = time.perf_counter()
        base_max.append(baseline_max_xt(CAR, float(r), BASELINE_PERIODS))
        base_times.append(time.perf_counter() - start)
        start = time.perf_counter()
        fixed_max.append(fixed_period_max_xt(CAR, float(r), BASELINE_PERIODS))
        fixed_times.append(time.perf_counter() - start)
    base_max, fixed_max = np.array(base_max), np.array(fixed_max)
    per_r_base = float(np.mean(base_times))
    per_r_fixed = float(np.mean(fixed_times))
    agree_sweep = float(np.abs(sweep.max_xt[idx] - base_max).max())
    agree_fixed = float(np.abs(fixed_max - base_max).max())
    ratio = per_r_base / per_r_sweep
    ratio_fixed = per_r_base / per_r_fixed

    print(f"car (alpha, eps, xi, y0) = ({CAR.alpha:g}, {CAR.eps:g}, {CAR.xi:g}, {CAR.y0:g}); r: 200 values in [0.1, 10]")
    print(
        f"frequency_sweep, 200 r: median {sweep_s:.3f} s of 5 (min {min(times):.3f}, max {max(times):.3f}); "
        f"{1e3 * per_r_sweep:.2f} ms per r; converged {int(sweep.converged.sum())}/200; "
        f"flight at {int((sweep.flight_fraction > 0).sum())} r"
    )
    print(
        f"peak memory (ru_maxrss, whole process incl. imports): {peak_mb:.0f} MB, of which numba and its "
        f"compiled kernels added {numba_runtime_mb:.0f} MB: "
        f"{peak_mb - numba_runtime_mb:.0f} MB without it"
    )
    print(f"baseline solve_ivp RK45, {BASELINE_PERIODS} periods, 20 r: {per_r_base:.3f} s per r")
    print(
        f"qcsep propagator, same {BASELINE_PERIODS} periods, 20 r: {1e3 * per_r_fixed:.2f} ms per r "
        f"(ratio {ratio_fixed:.0f}x); |max Xt - baseline| <= {agree_fixed:.1e}"
    )
    print(f"ratio per frequency, baseline / frequency_sweep: {ratio:.0f}x; |max Xt - baseline| <= {agree_sweep:.1e}")
    checks = {
        f"ratio >= {TARGET_RATIO:g}x": ratio >= TARGET_RATIO,
        f"max Xt agreement <= {TARGET_AGREEMENT:g}": agree_sweep <= TARGET_AGREEMENT,
        f"sweep < {TARGET_SWEEP_S} s": sweep_s < TARGET_SWEEP_S,
        f"peak memory beyond the numba runtime < {TARGET_MEMORY_MB:g} MB": peak_mb - numba_runtime_mb < TARGET_MEMORY_MB,
    }
    checks.update(low_damping())
    for name, ok in checks.items():
        print(f"  {'PASS' if ok else 'FAIL'}: {name}")
    return 0 if all(checks.values()) else 1


def _count_periods(store: list):
    """Wrap the sweep's scalar path (qcsep.switching.lanes._steady) so each r it computes lands in ``store`` as
    (kind, periods integrated); the r its compiled lane accepts (period 1 at the first try) are not counted."""
    import importlib

    lanes = importlib.import_module("qcsep.switching.lanes")
    original = lanes._steady

    def counted(*args, **kwargs):
        state = original(*args, **kwargs)
        store.append((state["kind"], state["periods_integrated"]))
        return state

    lanes._steady = counted
    return lambda: setattr(lanes, "_steady", original)


def low_damping() -> dict[str, bool]:
    """At low damping: the 61-point sweep of (6, 4, 0.05) and attractors at (3, 8, 0.08).

    The sweep is timed best of LOW_REPEATS (wall and process CPU time, each the minimum: the machine is
    shared, and load only ever adds time); the baseline once per r (each r costs seconds). The propagator
    work, forcing periods integrated per r, does not depend on load.
    """
    frequency_sweep(LOW_CAR, LOW_R[:2], progress=False)
    walls, cpus = [], []
    for _ in range(LOW_REPEATS):
        start, cpu = time.perf_counter(), time.process_time()
        sweep = frequency_sweep(LOW_CAR, LOW_R, progress=False)
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    periods: list = []
    restore = _count_periods(periods)
    try:
        frequency_sweep(LOW_CAR, LOW_R, progress=False)
    finally:
        restore()
    sweep_s, sweep_cpu = min(walls), min(cpus)
    kinds = {k: int((sweep.kind == k).sum()) for k in ("periodic", "quasi-periodic", "chaotic", "unconverged")}
    total = sum(n for _, n in periods)
    other = [n for k, n in periods if k != "periodic"]
    base, base_cpu = [], []
    for r in LOW_R[::6]:
        start, cpu = time.perf_counter(), time.process_time()
        baseline_max_xt(LOW_CAR, float(r), BASELINE_PERIODS, start=np.zeros(4))
        base.append(time.perf_counter() - start)
        base_cpu.append(time.process_time() - cpu)
    per_r_base, per_r_base_cpu = float(np.mean(base)), float(np.mean(base_cpu))
    ratio = per_r_base / (sweep_s / LOW_R.size)
    ratio_cpu = per_r_base_cpu / (sweep_cpu / LOW_R.size)
    print(
        f"car (6, 4, 0.05), 61 r in [0.1, 10]: frequency_sweep best of {LOW_REPEATS}: {sweep_s:.3f} s wall "
        f"(median {statistics.median(walls):.3f}), {sweep_cpu:.3f} s CPU; {1e3 * sweep_s / LOW_R.size:.1f} ms per r; "
        f"kinds {kinds}"
    )
    print(
        f"periods integrated on the scalar path ({len(periods)} of {LOW_R.size} r): {total} in all, {total / LOW_R.size:.0f} per r; "
        f"the {len(other)} non-periodic r "
        f"{sum(other)} ({min(other, default=0)}-{max(other, default=0)} each), the periodic r {total - sum(other)}"
    )
    print(
        f"baseline solve_ivp RK45 from rest, {BASELINE_PERIODS} periods, {len(base)} r: {per_r_base:.3f} s wall, "
        f"{per_r_base_cpu:.3f} s CPU per r; ratio per r {ratio:.0f}x (wall), {ratio_cpu:.0f}x (CPU)"
    )
    attractor_s = []
    for r in ATTRACTOR_R:
        start = time.perf_counter()
        found = qcsep.attractors(ATTRACTOR_CAR, r)
        attractor_s.append(time.perf_counter() - start)
        summary = ", ".join(f"{a.kind} {a.period_multiple or ''} ({a.basin_share:.0%})".replace(" (", "(") for a in found)
        print(f"attractors (3, 8, 0.08), r = {r}: {attractor_s[-1]:.2f} s, {len(found)} found: {summary}")
    return {
        f"low-damping sweep ratio >= {TARGET_LOW_RATIO:g}x (wall and CPU)": min(ratio, ratio_cpu) >= TARGET_LOW_RATIO,
        f"attractors < {TARGET_ATTRACTORS_S:g} s at each r": max(attractor_s) < TARGET_ATTRACTORS_S,
    }


if __name__ == "__main__":
    sys.exit(main())
