"""Benchmark of the nonlinear separation atlas (issue 13), everything against baselines of the same run.

Measured, on this machine, in one process (plus the worker processes it starts):

1. Per-steady-state throughput of ``qcsep.atlas`` (default local execution: a process per core)
   against ``qcsep.frequency_sweep`` run row by row in this process (up and down), on the same
   rows: 8 alpha in [1, 10] x 200 r in [0.1, 10] at (eps, xi) = (4, 0.2). Goal >= 8x.
2. The 200 x 200 (alpha, r) atlas at (eps 4, xi 0.2), both directions (80,000 steady states). Goal < 10 s.
3. Scaling: the 40 x 200 atlas with 1 and 2 local workers, and on a dask.distributed
   LocalCluster of 2 worker processes (numbers checked identical to the local run).
4. The local scheduler: the kept process pool (cold, then warm) against Dask's "processes"
   scheduler (dask.compute over delayed blocks) on the same tasks.
5. The batched propagator (qcsep._batch.BatchSystem) against the scalar one: period maps with
   monodromy per cell and second, 16 and 200 cells (alpha in [1, 10], eps 4, xi 0.2) at r =
   0.5, 2 and 6, started on the steady states; and the set-up (matrices, Taylor stacks) per cell.
6. Peak memory (ru_maxrss) of this process and of the largest worker.

Times are wall-clock medians or minima as stated; the machine is shared, so the load average is
printed with the results. Nothing here fails on a missed goal: the goals of issue 13 wait for
the batched continuation (see docs/benchmarks.md).

Run: ``.venv/bin/python bench/bench_atlas.py`` (``--quick`` skips the 200 x 200 atlas).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import time

import numpy as np

import qcsep
from qcsep._batch import BatchSystem

try:
    from qcsep._propagator import _Recorder, _System
except ImportError:
    from qcsep.nonlinear import _Recorder, _System

EPS, XI = 4.0, 0.2
R_ROW = np.linspace(0.1, 10.0, 200)


def timed(fn, repeats=1, clock=time.perf_counter):
    times, out = [], None
    for _ in range(repeats):
        t = clock()
        out = fn()
        times.append(clock() - t)
    return out, times


def cpu_timed(fn, repeats=1):
    """CPU time of this process (robust on a shared machine, for work done in this process only)."""
    return timed(fn, repeats, time.process_time)


def _descendants():
    import psutil

    return psutil.Process().children(recursive=True)


def cpu_seconds() -> float:
    """CPU time of this process and of every live descendant (the pool's workers are children of
    its forkserver, so getrusage(RUSAGE_CHILDREN) never sees them); call with the pool kept."""
    import psutil

    total = time.process_time()
    for proc in _descendants():
        try:
            times = proc.cpu_times()
        except psutil.Error:
            continue
        total += times.user + times.system
    return total


def peak_rss_mb() -> tuple[float, float]:
    """Peak resident memory (VmHWM) of this process and the largest of its live descendants, MB."""
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    peaks = [0.0]
    for proc in _descendants():
        try:
            with open(f"/proc/{proc.pid}/status") as status:
                peaks += [int(line.split()[1]) / 1024 for line in status if line.startswith("VmHWM:")]
        except OSError:
            continue
    return own, max(peaks)


def shutdown_pool() -> None:
    __import__("qcsep.atlas", fromlist=["_shutdown_pool"])._shutdown_pool()


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def sweep_rows(alpha, r):
    for a in alpha:
        car = qcsep.Suspension(float(a), EPS, XI)
        qcsep.frequency_sweep(car, r, "up", progress=False)
        qcsep.frequency_sweep(car, r, "down", progress=False)


def throughput(results: dict) -> None:
    alpha = np.linspace(1.0, 10.0, 8)
    qcsep.frequency_sweep(qcsep.Suspension(3.0, EPS, XI), R_ROW[:3], progress=False)  # one-off lambdify
    cpu0 = time.process_time()
    _, base = timed(lambda: sweep_rows(alpha, R_ROW), repeats=2)
    base_cpu = (time.process_time() - cpu0) / 2
    qcsep.atlas(alpha[:2], R_ROW[:4], EPS, XI, chunk=1, progress=False)  # start the pool (measured in 4)
    _, fast = timed(lambda: qcsep.atlas(alpha, R_ROW, EPS, XI, chunk=1, progress=False), repeats=2)
    states = 2 * alpha.size * R_ROW.size
    b, a = min(base), min(fast)
    results["throughput"] = (states / b, states / a, b / a)
    print(f"1. throughput, {states} steady states: frequency_sweep in this process {states / b:.0f}/s ({b:.2f} s wall, "
          f"{base_cpu:.2f} s CPU: {base_cpu / states * 1e3:.2f} ms per steady state); "
          f"atlas on {os.cpu_count()} local processes {states / a:.0f}/s ({a:.2f} s): ratio {b / a:.2f}x (goal >= 8x)  [{load()}]")


def big_atlas(results: dict, n_alpha: int, n_r: int) -> None:
    alpha, r = np.linspace(1.0, 10.0, n_alpha), np.linspace(0.1, 10.0, n_r)
    cpu0 = cpu_seconds()  # the pool is warm from the measures before
    ds, (t,) = timed(lambda: qcsep.atlas(alpha, r, EPS, XI, progress=False))
    cpu = cpu_seconds() - cpu0
    results["big"] = (t, cpu)
    print(f"2. {n_alpha} x {n_r} atlas (eps {EPS}, xi {XI}, up and down, {2 * n_alpha * n_r} steady states): "
          f"{t:.1f} s wall (goal < 10 s), {cpu:.1f} s CPU in all processes "
          f"({cpu / (2 * n_alpha * n_r) * 1e3:.2f} ms per steady state); converged {float(ds.up_converged.mean()):.3f} up, {float(ds.down_converged.mean()):.3f} down; "
          f"bistable cells {int(ds.bistable.sum())}; flight cells {int((ds.up_flight_fraction > 0).sum())}  [{load()}]")


def scaling(results: dict) -> None:
    from distributed import Client, LocalCluster
    import xarray as xr

    alpha = np.linspace(1.0, 10.0, 40)
    c0 = cpu_seconds()
    one, (t1,) = timed(lambda: qcsep.atlas(alpha, R_ROW, EPS, XI, workers=1, progress=False))
    c1 = cpu_seconds()
    two, (t2,) = timed(lambda: qcsep.atlas(alpha, R_ROW, EPS, XI, workers=2, progress=False))
    c2 = cpu_seconds()
    xr.testing.assert_identical(one, two)
    t_start = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
        started = time.perf_counter() - t_start
        remote, (tc,) = timed(lambda: qcsep.atlas(alpha, R_ROW, EPS, XI, client=client, progress=False))
    xr.testing.assert_identical(one, remote)
    results["scaling"] = (t1, t2, tc)
    print(f"3. 40 x 200 atlas: 1 worker {t1:.2f} s wall ({c1 - c0:.2f} s CPU), 2 workers {t2:.2f} s wall "
          f"({c2 - c1:.2f} s CPU in all processes; speed-up {t1 / t2:.2f}x wall), "
          f"LocalCluster of 2 processes {tc:.2f} s (+ {started:.1f} s to start it); all three identical  [{load()}]")


def schedulers(results: dict) -> None:
    import dask

    atlas_module = __import__("qcsep.atlas", fromlist=["_grid"])
    alpha = np.linspace(1.0, 10.0, 8)
    atlas_module._shutdown_pool()
    _, (cold,) = timed(lambda: qcsep.atlas(alpha, R_ROW[::4], EPS, XI, chunk=1, progress=False))
    _, warm = timed(lambda: qcsep.atlas(alpha, R_ROW[::4], EPS, XI, chunk=1, progress=False), repeats=2)
    grid = atlas_module._grid(alpha, R_ROW[::4], EPS, XI, 1.0, 1)
    blocks = [dask.delayed(atlas_module._compute_block)(*grid.payload(t)) for t in grid.tasks()]
    _, dask_times = timed(lambda: dask.compute(*blocks, scheduler="processes", num_workers=os.cpu_count()), repeats=2)
    _, serial = timed(lambda: qcsep.atlas(alpha, R_ROW[::4], EPS, XI, chunk=1, workers=1, progress=False))
    results["schedulers"] = (cold, min(warm), min(dask_times), serial[0])
    print(f"4. 8 x 50 atlas, 8 tasks: kept process pool {cold:.2f} s cold, {min(warm):.2f} s warm; "
          f"dask 'processes' scheduler {min(dask_times):.2f} s (best of 2, {', '.join(f'{x:.2f}' for x in dask_times)}); "
          f"this process alone {serial[0]:.2f} s  [{load()}]")


def batched(results: dict) -> None:
    rows = []
    for r in (0.5, 2.0, 6.0):
        for cells in (16, 200):
            alpha = np.linspace(1.0, 1.0 + 9.0 * (cells - 1) / 199, cells)
            cars = [qcsep.Suspension(float(a), EPS, XI) for a in alpha]
            steady = [qcsep.steady_state(c, r) for c in cars]
            z = np.array([s.state for s in steady])
            flying = sum(s.flight_fraction > 0 for s in steady)
            systems = [_System(c, r) for c in cars]
            starts = [(s, s.to_balanced(zz)) for s, zz in zip(systems, z)]

            def scalar():
                for s, v in starts:
                    s.period_map(v, s.mode_of(v), _Recorder(), np.eye(7))

            batch = BatchSystem(alpha, EPS, XI, 1.0, r)
            v0 = batch.to_balanced(z)
            m0 = batch.mode_of(v0)
            _, ts = cpu_timed(scalar, repeats=7)
            _, tb = cpu_timed(lambda: batch.period_map(v0, m0, monodromy=True), repeats=7)
            _, ts_build = cpu_timed(lambda: [_System(c, r) for c in cars], repeats=5)
            _, tb_build = cpu_timed(lambda: BatchSystem(alpha, EPS, XI, 1.0, r), repeats=5)
            s_map, b_map = min(ts) / cells * 1e6, min(tb) / cells * 1e6
            s_set, b_set = min(ts_build) / cells * 1e6, min(tb_build) / cells * 1e6
            rows.append((r, cells, flying, batch.n, s_map, b_map, s_set, b_set))
    results["batched"] = rows
    print("5. period map with monodromy, per cell (us CPU; best of 7) and set-up per cell (us CPU; best of 5):")
    print("   | r | cells | in flight | steps n | scalar map | batched map | ratio | scalar set-up | batched set-up | ratio |")
    for r, cells, flying, n, s_map, b_map, s_set, b_set in rows:
        print(f"   | {r} | {cells} | {flying} | {n} | {s_map:.1f} | {b_map:.1f} | {s_map / b_map:.1f}x | {s_set:.0f} | {b_set:.0f} | {s_set / b_set:.1f}x |")
    print(f"   [{load()}]")


def memory(results: dict) -> None:
    own, worker = peak_rss_mb()
    results["memory"] = (own, worker)
    print(f"6. peak memory (VmHWM): this process {own:.0f} MB, largest live worker of the pool {worker:.0f} MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the 200 x 200 atlas")
    parser.add_argument("--alpha-points", type=int, default=200)
    parser.add_argument("--r-points", type=int, default=200)
    args = parser.parse_args()
    print(f"qcsep {qcsep.__version__}, {os.cpu_count()} cores, {load()}")
    results: dict = {}
    throughput(results)
    batched(results)
    schedulers(results)
    scaling(results)
    if not args.quick:
        big_atlas(results, args.alpha_points, args.r_points)
    memory(results)
    shutdown_pool()


if __name__ == "__main__":
    main()
