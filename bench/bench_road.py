"""Benchmark of qcsep.road: the exact switching car on a random road, per km.

Measured in one run, on the same machine, for the sedan preset at 100 km/h on ISO 8608 roads
sampled every 5 cm (one road interval = 1.8 ms):

* ``simulate_road`` over 10 km (200,000 road intervals): wall time (best of 3 warm runs: on
  this shared machine the best run is the least disturbed one), per km, for classes C (no lift-off), D (a few per km) and E (hundreds per km);
* the baseline a user would write: ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8, atol 1e-11,
  max_step half a road interval so no road kink is stepped over), the tire force
  kt (y - xu + delta) clipped at 0 as one law for contact and flight, the road interpolated
  linearly, events on the gap in both directions for lift-off and touch-down; run over the
  first BASELINE_M metres of the same road (best of 2) and scaled to a km;
* agreement of the two over that stretch: flight fraction and number of lift-offs.

Targets (exit status 1 if one is missed), on class D (a rough road with a few lift-offs per km
at this speed): at least 100x faster per km than the baseline and 10 km under 2 s; on every
class: flight fraction within 2e-3 and lift-offs within 1 of the baseline. The cost of the exact
run grows with the number of switches (each is located in Python), so class E is reported too.

Run: ``make bench`` or ``.venv/bin/python bench/bench_road.py``.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import qcsep

CAR = qcsep.preset("sedan")
SPEED_KMH = 100.0
DX_M = 0.05
LENGTH_M = 10_000.0
BASELINE_M = 200.0
CLASSES = ("C", "D", "E")
SEED = 8608
TARGET_RATIO = 100.0
TARGET_10KM_S = 2.0


def baseline(car: qcsep.QuarterCar, profile: qcsep.RoadProfile, speed_kmh: float) -> tuple[float, int]:
    """solve_ivp over the profile: (flight fraction, lift-offs)."""
    v = speed_kmh / 3.6
    t_road = (profile.x_m - profile.x_m[0]) / v
    y_road = profile.height_m
    ms, mu, ks, kt, cs, g = car.ms, car.mu, car.ks, car.kt, car.cs, car.g
    delta = (ms + mu) * g / kt

    def rhs(t, z):
        xs, xu, vs, vu = z
        spring = ks * (xs - xu) + cs * (vs - vu)
        tire = max(0.0, kt * (float(np.interp(t, t_road, y_road)) - xu + delta))
        return [vs, vu, -spring / ms, (spring + tire - (ms + mu) * g) / mu]

    def up(t, z):
        return z[1] - float(np.interp(t, t_road, y_road)) - delta

    def down(t, z):
        return up(t, z)

    up.direction, down.direction = 1.0, -1.0
    t_end = float(t_road[-1])
    sol = solve_ivp(
        rhs, (0.0, t_end), [y_road[0], y_road[0], 0.0, 0.0], events=(up, down), rtol=1e-8, atol=1e-11, max_step=0.5 * float(np.diff(t_road).min())
    )
    switches = sorted([(t, 1) for t in sol.t_events[0]] + [(t, -1) for t in sol.t_events[1]])
    flown, since = 0.0, None
    for t, kind in switches:
        if kind == 1:
            since = t
        elif since is not None:
            flown, since = flown + t - since, None
    if since is not None:
        flown += t_end - since
    return flown / t_end, len(sol.t_events[0])


def main() -> int:
    ok = True
    print(f"sedan at {SPEED_KMH:g} km/h, dx = {DX_M:g} m, {LENGTH_M / 1e3:g} km per run (best of 3 warm runs)")
    print("class | lift-offs/km | exact s/10 km | exact ms/km | solve_ivp s/km | ratio | agreement (flight fraction, lift-offs)")
    for road_class in CLASSES:
        road = qcsep.iso8608_profile(road_class, LENGTH_M, dx_m=DX_M, seed=SEED)
        qcsep.simulate_road(CAR, road, speed_kmh=SPEED_KMH, progress=False)  # warm-up
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            response = qcsep.simulate_road(CAR, road, speed_kmh=SPEED_KMH, progress=False)
            times.append(time.perf_counter() - t0)
        exact_10km = min(times)
        exact_per_km = exact_10km / (LENGTH_M / 1e3)
        n_base = round(BASELINE_M / DX_M)
        stretch = qcsep.RoadProfile(road.x_m[: n_base + 1], road.height_m[: n_base + 1])
        base_times = []
        for _ in range(2):
            t0 = time.perf_counter()
            ff_ref, lifts_ref = baseline(CAR, stretch, SPEED_KMH)
            base_times.append(time.perf_counter() - t0)
        base_per_km = min(base_times) / (BASELINE_M / 1e3)
        short = qcsep.simulate_road(CAR, stretch, speed_kmh=SPEED_KMH, transient_s=0.0, progress=False)
        d_ff, d_n = abs(short.flight_fraction - ff_ref), abs(short.lift_offs - lifts_ref)
        ratio = base_per_km / exact_per_km
        print(
            f"{road_class} | {response.lift_offs_per_km:.1f} | {exact_10km:.3f} | {1e3 * exact_per_km:.1f} | "
            f"{base_per_km:.2f} | {ratio:.0f}x | {d_ff:.1e}, {short.lift_offs} vs {lifts_ref}"
        )
        ok &= d_ff <= 2e-3 and d_n <= 1
        if road_class == "D":
            ok &= ratio >= TARGET_RATIO and exact_10km < TARGET_10KM_S
    print("targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
