"""Benchmark of qcsep.design: the designer's chart of 200 x 200 designs and the optimiser.

Measured in one run, on the same machine, for the sedan preset on ISO 8608 class C at 100 km/h,
ks from 8 to 80 N/mm and cs from 250 to 8000 N s/m (both geometric):

* ``design_chart`` of 200 x 200 designs with a travel limit: wall time, best of 3 warm runs
  (on this shared machine the best run is the least disturbed one);
* the same chart with the paper's harmonic separation check (10 mm, 1 m, 30-80 km/h: the
  separation points of eq. 5 for 40,000 designs);
* the baseline a user would write: ``ride_metrics`` per design (one design at a time, each with
  its own quadrature) over the first BASELINE_DESIGNS designs of the grid, scaled to 40,000;
* ``optimize_suspension`` of the sedan on class C at 60, 100 and 130 km/h with a lift-off limit
  of 1e-3 and an 80 mm travel limit (41 x 41 grid per speed, then SLSQP), best of 3.

Targets (exit status 1 if one is missed): the 200 x 200 chart (without the harmonic check) under
1 s; the optimiser under 10 s.

Run: ``make bench`` or ``.venv/bin/python bench/bench_design.py``.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

import qcsep

CAR = qcsep.preset("sedan")
KS = np.geomspace(8e3, 80e3, 200)
CS = np.geomspace(250.0, 8000.0, 200)
HARMONIC = dict(amplitude_mm=10.0, wavelength_m=1.0, speed_kmh=(30.0, 80.0))
BASELINE_DESIGNS = 200
TARGET_CHART_S = 1.0
TARGET_OPTIMIZE_S = 10.0


def best_of(n: int, work) -> float:
    times = []
    for _ in range(n):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    print(f"load average {os.getloadavg()[0]:.2f} (1 min), {os.cpu_count()} cores")
    chart = lambda **kw: qcsep.design_chart(CAR, "C", speed_kmh=100.0, ks_n_per_m=KS, cs_n_s_per_m=CS, travel_limit_m=0.08, **kw)  # noqa: E731
    chart()  # warm: imports
    chart(harmonic=HARMONIC)
    t_chart = best_of(3, chart)
    t_harmonic = best_of(3, lambda: chart(harmonic=HARMONIC))

    def baseline():
        for k in range(BASELINE_DESIGNS):
            i, j = divmod(k, CS.size)
            car = qcsep.QuarterCar(ms=CAR.ms, mu=CAR.mu, ks=KS[i], kt=CAR.kt, cs=CS[j], g=CAR.g)
            qcsep.ride_metrics(car, "C", speed_kmh=100.0, travel_limit_m=0.08)

    t_base = best_of(1, baseline) * KS.size * CS.size / BASELINE_DESIGNS
    t_opt = best_of(
        3, lambda: qcsep.optimize_suspension(CAR, "C", speeds_kmh=[60.0, 100.0, 130.0], max_lift_off_probability=1e-3, travel_limit_m=0.08)
    )
    best = qcsep.optimize_suspension(CAR, "C", speeds_kmh=[60.0, 100.0, 130.0], max_lift_off_probability=1e-3, travel_limit_m=0.08)
    print(f"design_chart 200 x 200:                 {t_chart:.3f} s")
    print(f"design_chart 200 x 200 + harmonic check: {t_harmonic:.3f} s")
    print(f"baseline, ride_metrics per design:      {t_base:.1f} s for 40,000 designs (from {BASELINE_DESIGNS}); ratio {t_base / t_chart:.0f}x")
    print(f"optimize_suspension (3 speeds):         {t_opt:.3f} s -> {best}")
    print(f"load average {os.getloadavg()[0]:.2f} (1 min) at the end")
    ok = t_chart < TARGET_CHART_S and t_opt < TARGET_OPTIMIZE_S
    print("targets met" if ok else f"TARGET MISSED: chart < {TARGET_CHART_S} s, optimiser < {TARGET_OPTIMIZE_S} s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
