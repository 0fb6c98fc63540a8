"""Benchmarks of the linear API, each against a baseline measured in the same run.

1. relative_amplitude on 10^6 points against a hand-written numpy expression of eq. (5):
   ratio at most 1.3.
2. separation_points_many for 10,000 random suspensions: under 50 ms in total, equal to
   separation_points row by row.
3. separation_boundary on 2,000 r values against the usual approach, a contour of eq. (5)
   on an 800 x 800 (r, alpha) grid with matplotlib's contour generator (contourpy):
   at least 50x faster, and the contour within one grid cell of the closed form.

Run: ``make bench`` or ``.venv/bin/python bench/bench_linear.py``. Exits 1 if a target is missed.
"""

from __future__ import annotations

import sys
import time

import contourpy
import numpy as np
from scipy.spatial import cKDTree

import qcsep
from qcsep import Suspension


def best_time(fn, repeat=7, number=1):
    """Minimum wall time of ``number`` calls over ``repeat`` runs (the least disturbed one)."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - start) / number)
    return min(times)


def eq5_by_hand(r, alpha, eps, xi):
    """|Xt/Y0| from eq. (5) as printed, written the way a user would write it in numpy."""
    r2 = r * r
    z1 = r2 * (r2 - alpha**2) + (alpha**2 - (1 + eps) * r2)
    z2 = 2 * r * xi * (alpha**2 - (1 + eps) * r2)
    top = 4 * xi**2 * r2 * (eps + 1) ** 2 + (r2 - 1) ** 2 + eps**2 - 2 * eps * (r2 - 1)
    return np.sqrt(top / (z1 * z1 + z2 * z2) * (r2 * r2))


def main() -> int:
    failures = []
    car = Suspension(6, 4, 0.4)
    # Warm-up: the one-off sympy derivation and lambdify are not part of the hot path.
    qcsep.relative_amplitude(car, 1.0)
    qcsep.separation_points_many(6, 4, xi=0.4)
    qcsep.separation_boundary(1.0, 4, xi=0.4)

    # 1. relative_amplitude vs hand-written eq. (5) ---------------------------------
    r = np.linspace(0.0, 20.0, 1_000_000)
    ours = best_time(lambda: qcsep.relative_amplitude(car, r), repeat=15)
    hand = best_time(lambda: eq5_by_hand(r, 6.0, 4.0, 0.4), repeat=15)
    ratio = ours / hand
    same = np.allclose(qcsep.relative_amplitude(car, r), eq5_by_hand(r, 6.0, 4.0, 0.4), rtol=1e-12)
    print(
        f"relative_amplitude, 1e6 points: {ours * 1e3:.2f} ms; hand-written eq. (5): {hand * 1e3:.2f} ms; "
        f"ratio {ratio:.2f} (target <= 1.3); equal to 1e-12: {same}"
    )
    if ratio > 1.3 or not same:
        failures.append("relative_amplitude ratio")

    # 2. separation_points_many on 10,000 random suspensions ------------------------
    rng = np.random.default_rng(2024)
    n = 10_000
    alpha, eps, xi = rng.uniform(1, 10, n), rng.uniform(2, 20, n), rng.uniform(0, 2, n)
    many_time = best_time(lambda: qcsep.separation_points_many(alpha, eps, xi=xi), repeat=7)
    many = qcsep.separation_points_many(alpha, eps, xi=xi)
    start = time.perf_counter()
    rows = [qcsep.separation_points(Suspension(a, e, x)) for a, e, x in zip(alpha, eps, xi)]
    loop_time = time.perf_counter() - start
    equal = all(np.array_equal(many[i, : row.size], row) and np.isnan(many[i, row.size :]).all() for i, row in enumerate(rows))
    counts = np.bincount(np.count_nonzero(~np.isnan(many), axis=1), minlength=4)
    print(
        f"separation_points_many, {n} suspensions: {many_time * 1e3:.1f} ms (target < 50 ms); "
        f"row-by-row loop {loop_time * 1e3:.0f} ms ({loop_time / many_time:.0f}x); equal row by row: {equal}; "
        f"suspensions with 1/3 separation points: {counts[1]}/{counts[3]}"
    )
    if many_time > 0.050 or not equal:
        failures.append("separation_points_many")

    # 3. closed-form boundary vs contour of eq. (5) on a grid -----------------------
    eps0, xi0 = 4.0, 0.2  # Fig. 5: two branches, the hard case for a contour
    r_line = np.linspace(0.0, 10.0, 2000)
    closed_time = best_time(lambda: qcsep.separation_boundary(r_line, eps0, xi=xi0), repeat=15)

    r_grid = np.linspace(0.01, 10.0, 800)
    a_grid = np.linspace(0.5, 10.0, 800)

    def contour_of_grid():
        rr, aa = np.meshgrid(r_grid, a_grid)
        level = eq5_by_hand(rr, aa, eps0, xi0)
        gen = contourpy.contour_generator(rr, aa, level, name="serial")
        return gen.lines(1.0)

    contour_time = best_time(contour_of_grid, repeat=5)
    lines = contour_of_grid()
    # Distance of every contour vertex from the finely sampled closed-form curve, in
    # grid cells (nearest point, so steep parts of the curve are measured fairly).
    dr, da = r_grid[1] - r_grid[0], a_grid[1] - a_grid[0]
    fine_r = np.linspace(0.0, 10.5, 400_001)
    fine_a = qcsep.separation_boundary(fine_r, eps0, xi=xi0)
    ok = ~np.isnan(fine_a)
    tree = cKDTree(np.column_stack([fine_r[ok] / dr, fine_a[ok] / da]))
    vertices = np.concatenate(lines)
    worst = float(tree.query(vertices / [dr, da])[0].max())
    speedup = contour_time / closed_time
    print(
        f"separation_boundary, 2000 r: {closed_time * 1e3:.3f} ms; contour of eq. (5) on 800x800: "
        f"{contour_time * 1e3:.1f} ms; speed-up {speedup:.0f}x (target >= 50x); "
        f"contour vertices within {worst:.3f} grid cells of the closed form (target <= 1)"
    )
    if speedup < 50 or worst > 1.0:
        failures.append("separation_boundary")

    if failures:
        print("MISSED:", ", ".join(failures))
        return 1
    print("all linear targets met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
