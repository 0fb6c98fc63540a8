"""Benchmark of the exact engine with all three suspension parts on: tyre damping (no-pull), a bump stop, bump/rebound damping.

Measured in one run, on the same machine:

* ``frequency_sweep`` of the 61 r values in [0.1, 10] of ``bench_nonlinear``'s low-damping line, for
  (alpha, eps, xi) = (6, 4, 0.05) with ``PARTS`` (wall and CPU time, the mean of one sweep before each
  baseline r: both sides timed in the same spells of a shared machine);
* the baseline a user would write: ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, atol 1e-10, max_step
  T/20) with one terminal event per switching function (the tyre force in contact, the tyre force and
  deflection while unloaded, the deflection in the air, the bump stop, the damper's relative velocity),
  200 forcing periods from rest, timed on every 6th r.

Target (exit status 1 if missed): the sweep at least 300x faster per r than the baseline, wall and CPU.

Run: ``make bench`` or ``.venv/bin/python bench/bench_parts.py``.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import qcsep

PARTS = dict(tyre_damping=0.02, bump_stop_gap=1.0, bump_stop_stiffness=5.0, rebound_ratio=2.5)
CAR = qcsep.Suspension(6.0, 4.0, 0.05, **PARTS)
R = np.linspace(0.1, 10.0, 61)
BASELINE_PERIODS = 200
TARGET_RATIO = 300.0


def baseline(car: qcsep.Suspension, r: float, periods: int) -> tuple[float, int]:
    """solve_ivp from rest with one event per switching function; (max Xt over the last period, switches)."""
    a2, eps, xi, y0 = car.alpha**2, car.eps, car.xi, car.y0
    eta, gap, kappa, rho = car.tyre_damping, car.bump_stop_gap, car.bump_stop_stiffness, car.rebound_ratio
    period = 2 * math.pi / r
    t_end, t_last = periods * period, (periods - 1) * period

    def xt(t, z):
        return z[1] - y0 * math.cos(r * t)

    def xt_rate(t, z):
        return z[3] + y0 * r * math.sin(r * t)

    def force(t, z):  # the tyre force over alpha^2
        return (1.0 - xt(t, z)) - eta * xt_rate(t, z)

    def rhs(tyre, engaged, rebound):
        c = xi * (rho if rebound else 1.0)

        def f(t, z):
            xs, xu, vs, vu = z
            bump = kappa * (xu - xs - gap) if engaged else 0.0
            load = a2 * force(t, z) if tyre == "contact" else 0.0
            return [vs, vu, -(xs - xu) + 2 * c * (vu - vs) + bump, eps * (xs - xu) - 2 * eps * c * (vu - vs) - eps * bump + load - a2]

        return f

    def event(fn, direction):
        def g(t, z):
            return fn(t, z)

        g.terminal, g.direction = True, direction
        return g

    # Direction-restricted: a function just crossed must not be found again at the restart.
    stops = {False: event(lambda t, z: z[1] - z[0] - gap, 1.0), True: event(lambda t, z: z[1] - z[0] - gap, -1.0)}
    dampers = {False: event(lambda t, z: z[3] - z[2], -1.0), True: event(lambda t, z: z[3] - z[2], 1.0)}
    t, z = 0.0, np.zeros(4)
    tyre = "contact" if force(0.0, z) > 0 else ("unloaded" if xt(0.0, z) < 1 else "airborne")
    engaged, rebound = False, False
    best, switches = -math.inf, 0
    while t < t_end:
        if tyre == "contact":
            tyre_events = [event(force, -1.0)]
        elif tyre == "unloaded":
            tyre_events = [event(force, 1.0), event(lambda t, z: 1.0 - xt(t, z), -1.0)]
        else:
            tyre_events = [event(lambda t, z: 1.0 - xt(t, z), 1.0)]
        events = tyre_events + [stops[engaged], dampers[rebound]]
        sol = solve_ivp(
            rhs(tyre, engaged, rebound), (t, t_end), z, method="RK45", rtol=1e-8, atol=1e-10, max_step=period / 20, events=events, dense_output=True
        )
        if sol.t[-1] >= t_last:
            ts = np.linspace(max(t, t_last), sol.t[-1], 200)
            best = max(best, float(np.max(sol.sol(ts)[1] - y0 * np.cos(r * ts))))
        if sol.status != 1:
            break
        fired = [i for i, te in enumerate(sol.t_events) if te.size]
        i = fired[0]
        t, z = float(sol.t_events[i][0]), sol.y_events[i][0]
        switches += 1
        if i < len(tyre_events):
            if tyre == "contact":
                tyre = "unloaded" if xt(t, z) < 1 else "airborne"
            elif tyre == "unloaded":
                tyre = "contact" if i == 0 else "airborne"
            else:
                tyre = "contact"
        elif i == len(tyre_events):
            engaged = not engaged
        else:
            rebound = not rebound
    return best, switches


def main() -> int:
    qcsep.frequency_sweep(CAR, R[:2], progress=False)  # compile / load the kernels
    # Interleaved: one sweep before each baseline r, so that both are timed in the same spell of the
    # machine (shared machines drift by tens of percent within a minute); the ratio is of the means.
    walls, cpus, base, base_cpu, switches = [], [], [], [], []
    for r in R[::6]:
        start, cpu = time.perf_counter(), time.process_time()
        sweep = qcsep.frequency_sweep(CAR, R, progress=False)
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
        start, cpu = time.perf_counter(), time.process_time()
        switches.append(baseline(CAR, float(r), BASELINE_PERIODS)[1])
        base.append(time.perf_counter() - start)
        base_cpu.append(time.process_time() - cpu)
    sweep_s, sweep_cpu = float(np.mean(walls)), float(np.mean(cpus))
    kinds = {k: int((sweep.kind == k).sum()) for k in ("periodic", "quasi-periodic", "chaotic", "unconverged")}
    per_r, per_r_cpu = float(np.mean(base)), float(np.mean(base_cpu))
    ratio, ratio_cpu = per_r / (sweep_s / R.size), per_r_cpu / (sweep_cpu / R.size)
    print(f"car (6, 4, 0.05) with {PARTS}")
    print(
        f"frequency_sweep, 61 r in [0.1, 10], mean of {len(walls)} (fastest {min(walls):.3f} s): {sweep_s:.3f} s wall, "
        f"{sweep_cpu:.3f} s CPU, {1e3 * sweep_s / R.size:.1f} ms per r; kinds {kinds}; flight at {int((sweep.flight_fraction > 0).sum())} r"
    )
    print(
        f"baseline solve_ivp RK45 with events, {BASELINE_PERIODS} periods from rest, {len(base)} r, each after a sweep: "
        f"{per_r:.3f} s wall, {per_r_cpu:.3f} s CPU per r ({int(np.mean(switches))} switches per r on average); "
        f"ratio per r {ratio:.0f}x (wall), {ratio_cpu:.0f}x (CPU)"
    )
    ok = min(ratio, ratio_cpu) >= TARGET_RATIO
    print(f"{'PASS' if ok else 'FAIL'}: with all three parts >= {TARGET_RATIO:g}x per r (wall and CPU)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
