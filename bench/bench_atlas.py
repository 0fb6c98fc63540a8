"""Benchmark of the nonlinear separation atlas, everything against baselines of the same run.

Measured, on this machine, in one process (plus the worker processes it starts):

1. Per-steady-state throughput of ``qcsep.atlas`` (default local execution: a process per core)
   against ``qcsep.frequency_sweep`` run row by row in one process (up and down), on the same
   rows: 8 alpha in [1, 10] x 200 r in [0.1, 10] at (eps, xi) = (4, 0.2). Two baselines:
   (a) ``frequency_sweep`` as it was before the atlas (the pure-Python
   propagator of commit 9191729, exported with ``git archive`` and run in a subprocess), and
   (b) ``frequency_sweep`` of this tree (the compiled propagator). Goal >= 8x.
2. The 200 x 200 (alpha, r) atlas at (eps 4, xi 0.2), both directions (80,000 steady states). Goal < 10 s.
3. Scaling: the 40 x 200 atlas with 1 and 2 local workers, and on a dask.distributed
   LocalCluster of 2 worker processes (numbers checked identical to the local run).
4. The local scheduler: the kept process pool (cold, then warm) against Dask's "processes"
   scheduler (dask.compute over delayed blocks) on the same tasks.
5. The batched row engine (qcsep.switching.lanes) in this process against frequency_sweep in this
   process, CPU per steady state, and the share of cells it hands to the scalar path.
6. Peak memory (ru_maxrss) of this process and of the largest worker.
7. ``--engine-before TREE``: the one switching engine's lines alone. Per steady state, ``qcsep.atlas``
   (local execution, a process per core) against ``frequency_sweep`` of the engine before it (the
   checkout TREE, e.g. a worktree of main before the engine with its kernels compiled, run in a
   subprocess), at (eps 4, xi 0.2) and (4, 0.05), goal >= 3x on 2 cores, in 3 rounds of a baseline and then
   the atlas (the median ratio counts); with each line, the CPU the atlas's blocks spend inside the
   compiled kernels (run in this process under cProfile), and the ratio that floor would allow with no
   Python at all on 2 busy cores; and the 200 x 200 (alpha, r) atlas at (4, 0.2), both directions,
   twice, goal < 5 s.

Times are wall-clock minima (of 2) unless stated; CPU counts every process. The machine is
shared, so the load average is printed with each result. Nothing here fails on a missed goal.

Run: ``.venv/bin/python bench/bench_atlas.py`` (``--quick`` skips the 200 x 200 atlas).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import qcsep

ROOT = Path(__file__).resolve().parents[1]
#: main before the atlas: frequency_sweep on the pure-Python propagator (before numba).
ISSUE_COMMIT = "9191729"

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
    __import__("qcsep.atlas.execution", fromlist=["shutdown_pool"]).shutdown_pool()


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def sweep_rows(alpha, r):
    for a in alpha:
        car = qcsep.Suspension(float(a), EPS, XI)
        qcsep.frequency_sweep(car, r, direction="up", progress=False)
        qcsep.frequency_sweep(car, r, direction="down", progress=False)


_BASELINE = """
import json, sys, time
import numpy as np
import qcsep
assert qcsep.__file__.startswith(sys.argv[1]), qcsep.__file__
alpha, r = np.linspace(1.0, 10.0, 8), np.linspace(0.1, 10.0, 200)
qcsep.frequency_sweep(qcsep.Suspension(3.0, 4.0, 0.2), r[:3], progress=False)  # one-off set-up
wall, cpu = time.perf_counter(), time.process_time()
for a in alpha:
    car = qcsep.Suspension(float(a), 4.0, 0.2)
    qcsep.frequency_sweep(car, r, direction="up", progress=False)
    qcsep.frequency_sweep(car, r, direction="down", progress=False)
print(json.dumps(dict(wall=time.perf_counter() - wall, cpu=time.process_time() - cpu)))
"""


def issue_baseline() -> tuple[float, float]:
    """(wall, CPU) of the 8 x 200 rows with frequency_sweep at ISSUE_COMMIT, in a subprocess."""
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", ISSUE_COMMIT, "qcsep"], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        env = dict(os.environ, PYTHONPATH=tmp)
        out = subprocess.run([sys.executable, "-c", _BASELINE, tmp], env=env, cwd=tmp, check=True, capture_output=True, text=True)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    return res["wall"], res["cpu"]


def throughput(results: dict) -> None:
    alpha = np.linspace(1.0, 10.0, 8)
    states = 2 * alpha.size * R_ROW.size
    old_wall, old_cpu = issue_baseline()
    qcsep.frequency_sweep(qcsep.Suspension(3.0, EPS, XI), R_ROW[:3], progress=False)  # one-off set-up
    cpu0 = time.process_time()
    _, base = timed(lambda: sweep_rows(alpha, R_ROW), repeats=2)
    base_cpu = (time.process_time() - cpu0) / 2
    qcsep.atlas(alpha[:2], R_ROW[:4], eps=EPS, xi=XI, chunk=1, progress=False)  # start the pool (measured in 4)
    fast, cpus = [], []
    for _ in range(2):
        c0 = cpu_seconds()
        _, (t,) = timed(lambda: qcsep.atlas(alpha, R_ROW, eps=EPS, xi=XI, progress=False))
        fast.append(t)
        cpus.append(cpu_seconds() - c0)
    b, a = min(base), min(fast)
    cpu = min(cpus)
    results["throughput"] = (old_wall / a, b / a)
    print(
        f"1. throughput, {states} steady states (8 x 200 rows, up and down):\n"
        f"   (a) frequency_sweep at {ISSUE_COMMIT} (the baseline before the atlas, pure Python): {states / old_wall:.0f}/s "
        f"({old_wall:.2f} s wall, {old_cpu:.2f} s CPU = {old_cpu / states * 1e3:.3f} ms per steady state)\n"
        f"   (b) frequency_sweep of this tree (compiled propagator): {states / b:.0f}/s ({b:.2f} s wall, "
        f"{base_cpu:.2f} s CPU = {base_cpu / states * 1e3:.3f} ms per steady state)\n"
        f"   atlas on {os.cpu_count()} local processes: {states / a:.0f}/s ({a:.2f} s wall, {cpu:.2f} s CPU in all "
        f"processes = {cpu / states * 1e3:.3f} ms per steady state)\n"
        f"   ratio vs (a) {old_wall / a:.1f}x wall ({old_cpu / cpu:.1f}x CPU), vs (b) {b / a:.1f}x wall "
        f"({base_cpu / cpu:.1f}x CPU); goal >= 8x  [{load()}]"
    )


def big_atlas(results: dict, n_alpha: int, n_r: int) -> None:
    alpha, r = np.linspace(1.0, 10.0, n_alpha), np.linspace(0.1, 10.0, n_r)
    cpu0 = cpu_seconds()  # the pool is warm from the measures before
    ds, (t,) = timed(lambda: qcsep.atlas(alpha, r, eps=EPS, xi=XI, progress=False))
    cpu = cpu_seconds() - cpu0
    results["big"] = (t, cpu)
    print(
        f"2. {n_alpha} x {n_r} atlas (eps {EPS}, xi {XI}, up and down, {2 * n_alpha * n_r} steady states): "
        f"{t:.1f} s wall (goal < 10 s), {cpu:.1f} s CPU in all processes "
        f"({cpu / (2 * n_alpha * n_r) * 1e3:.2f} ms per steady state); converged {float(ds.up_converged.mean()):.3f} up, {float(ds.down_converged.mean()):.3f} down; "
        f"bistable cells {int(ds.bistable.sum())}; flight cells {int((ds.up_flight_fraction > 0).sum())}  [{load()}]"
    )


def scaling(results: dict) -> None:
    from distributed import Client, LocalCluster
    import xarray as xr

    alpha = np.linspace(1.0, 10.0, 40)
    c0 = cpu_seconds()
    one, (t1,) = timed(lambda: qcsep.atlas(alpha, R_ROW, eps=EPS, xi=XI, workers=1, progress=False))
    c1 = cpu_seconds()
    two, (t2,) = timed(lambda: qcsep.atlas(alpha, R_ROW, eps=EPS, xi=XI, workers=2, progress=False))
    c2 = cpu_seconds()
    xr.testing.assert_identical(one, two)
    t_start = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
        started = time.perf_counter() - t_start
        remote, (tc,) = timed(lambda: qcsep.atlas(alpha, R_ROW, eps=EPS, xi=XI, client=client, progress=False))
    xr.testing.assert_identical(one, remote)
    results["scaling"] = (t1, t2, tc)
    print(
        f"3. 40 x 200 atlas: 1 worker {t1:.2f} s wall ({c1 - c0:.2f} s CPU), 2 workers {t2:.2f} s wall "
        f"({c2 - c1:.2f} s CPU in all processes; speed-up {t1 / t2:.2f}x wall), "
        f"LocalCluster of 2 processes {tc:.2f} s (+ {started:.1f} s to start it); all three identical  [{load()}]"
    )


def schedulers(results: dict) -> None:
    import dask

    atlas_module = __import__("qcsep.atlas", fromlist=["_grid"])
    alpha = np.linspace(1.0, 10.0, 8)
    __import__("qcsep.atlas.execution", fromlist=["shutdown_pool"]).shutdown_pool()
    _, (cold,) = timed(lambda: qcsep.atlas(alpha, R_ROW[::4], eps=EPS, xi=XI, chunk=1, progress=False))
    _, warm = timed(lambda: qcsep.atlas(alpha, R_ROW[::4], eps=EPS, xi=XI, chunk=1, progress=False), repeats=2)
    grid = atlas_module._grid(alpha, R_ROW[::4], EPS, XI, 1.0, 1)
    blocks = [dask.delayed(atlas_module._compute_block)(*grid.payload(t)) for t in grid.tasks()]
    _, dask_times = timed(lambda: dask.compute(*blocks, scheduler="processes", num_workers=os.cpu_count()), repeats=2)
    _, serial = timed(lambda: qcsep.atlas(alpha, R_ROW[::4], eps=EPS, xi=XI, chunk=1, workers=1, progress=False))
    results["schedulers"] = (cold, min(warm), min(dask_times), serial[0])
    print(
        f"4. 8 x 50 atlas, 8 tasks: kept process pool {cold:.2f} s cold, {min(warm):.2f} s warm; "
        f"dask 'processes' scheduler {min(dask_times):.2f} s (best of 2, {', '.join(f'{x:.2f}' for x in dask_times)}); "
        f"this process alone {serial[0]:.2f} s  [{load()}]"
    )


def engine(results: dict) -> None:
    """The row engine in this process (qcsep.atlas._sweep_rows) against frequency_sweep, on the same rows."""
    rows_module = __import__("qcsep.switching.lanes", fromlist=["_steady"])
    sweep_rows_engine = importlib.import_module("qcsep.atlas.compute")._sweep_rows
    sweep_rows_engine(EPS, XI, np.array([2.0, 6.0]), R_ROW[:4], 1.0)  # load the compiled kernels (numba cache)
    lines = []
    for eps, xi, n_alpha in ((EPS, XI, 16), (8.0, 0.08, 8), (8.0, 0.02, 4)):
        alpha = np.linspace(1.0, 10.0, n_alpha)
        states = 2 * n_alpha * R_ROW.size
        scalar_calls = [0]
        steady = rows_module._steady

        def counted(*args, **kw):
            scalar_calls[0] += 1
            return steady(*args, **kw)

        rows_module._steady = counted
        try:
            _, te = cpu_timed(lambda: sweep_rows_engine(eps, xi, alpha, R_ROW, 1.0))
        finally:
            rows_module._steady = steady

        def sweeps():
            for a in alpha:
                car = qcsep.Suspension(float(a), eps, xi)
                qcsep.frequency_sweep(car, R_ROW, direction="up", progress=False)
                qcsep.frequency_sweep(car, R_ROW, direction="down", progress=False)

        _, ts = cpu_timed(sweeps)
        lines.append((eps, xi, n_alpha, states, ts[0] / states * 1e6, te[0] / states * 1e6, ts[0] / te[0], scalar_calls[0] / states))
    results["engine"] = lines
    print("5. one process, CPU per steady state (us): frequency_sweep vs the row engine; share of cells on the scalar path")
    print("   | (eps, xi) | rows x r | frequency_sweep | row engine | ratio | scalar path |")
    for eps, xi, n_alpha, _states, s_us, e_us, ratio, share in lines:
        print(f"   | ({eps:g}, {xi:g}) | {n_alpha} x {R_ROW.size} | {s_us:.0f} | {e_us:.0f} | {ratio:.1f}x | {100 * share:.1f} % |")
    print(f"   [{load()}]")


def memory(results: dict) -> None:
    own, worker = peak_rss_mb()
    results["memory"] = (own, worker)
    print(f"6. peak memory (VmHWM): this process {own:.0f} MB, largest live worker of the pool {worker:.0f} MB")


_ENGINE_BEFORE = """
import json, sys, time
import numpy as np
import qcsep
assert qcsep.__file__.startswith(sys.argv[1]), qcsep.__file__
eps, xi, n_alpha, n_r = float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
alpha, r = np.linspace(1.0, 10.0, n_alpha), np.linspace(0.1, 10.0, n_r)
qcsep.frequency_sweep(qcsep.Suspension(3.0, eps, xi), r[:3], progress=False)  # one-off set-up
wall, cpu = time.perf_counter(), time.process_time()
for a in alpha:
    car = qcsep.Suspension(float(a), eps, xi)
    qcsep.frequency_sweep(car, r, direction="up", progress=False)
    qcsep.frequency_sweep(car, r, direction="down", progress=False)
print(json.dumps(dict(wall=time.perf_counter() - wall, cpu=time.process_time() - cpu)))
"""


def kernel_floor(eps: float, xi: float, alpha: np.ndarray, r: np.ndarray) -> tuple[float, float]:
    """(CPU, CPU inside the compiled kernels) of the atlas's blocks run one after another in this process.

    The second number is the floor that no trimming of Python can go below: the compiled work the
    orbit rules ask for (Newton, verification, the follows, the classification windows). Measured with
    cProfile, which sees each call of a numba dispatcher as one function of the module that defines it;
    a kernel's own calls to other kernels stay inside it.
    """
    import cProfile
    import pstats

    compute = importlib.import_module("qcsep.atlas.compute")
    grid = compute._grid(alpha, r, eps, xi, 1.0, None)
    blocks = [grid.payload(task) for task in grid.tasks()]
    compute._compute_block(*blocks[0])  # first use: the kernels loaded, the classification's imports made
    kernels = {
        (obj.py_func.__code__.co_filename, name)
        for module_name, module in list(sys.modules.items())
        if module_name.startswith("qcsep.switching")
        for name, obj in vars(module).items()
        if hasattr(obj, "py_func") and hasattr(obj, "signatures")
    }
    profile = cProfile.Profile()
    cpu = time.process_time()
    profile.enable()
    for payload in blocks:
        compute._compute_block(*payload)
    profile.disable()
    cpu = time.process_time() - cpu
    stats = pstats.Stats(profile).stats  # (file, line, name) -> (calls, primitive calls, own time, cumulative, callers)
    compiled = sum(own for (file, _, name), (_, _, own, _, _) in stats.items() if (file, name) in kernels)
    return cpu, compiled


def engine_before(tree: str, rounds: int = 3) -> None:
    """The one switching engine's lines: the atlas against the frequency_sweep of ``tree`` (before it); the 200 x 200 atlas.

    The machine swings between two speeds from one minute to the next, so a baseline measured once and an
    atlas measured later can differ by the swing alone. Each round measures the baseline and then the atlas,
    adjacent; the ratio is per round, and the median of the rounds is the line's number.
    """
    print(f"7. the atlas (local, {os.cpu_count()} processes) vs frequency_sweep of the engine before ({tree}), per steady state")
    print("   bound: 2 x the baseline's CPU / the CPU the atlas's blocks spend in compiled kernels (in this process, right after):")
    print("   the ratio with no Python at all and both cores always busy")
    print(
        "   | (eps, xi) | rows x r | round | frequency_sweep before, wall (CPU) | atlas now, wall | ratio | kernels of the blocks (all CPU) | bound | [load] |"
    )
    for eps, xi, n_alpha, n_r in ((4.0, 0.2, 8, 200), (4.0, 0.05, 8, 61)):
        env = dict(os.environ, PYTHONPATH=str(Path(tree).resolve()))
        alpha, r = np.linspace(1.0, 10.0, n_alpha), np.linspace(0.1, 10.0, n_r)
        states = 2 * n_alpha * n_r
        qcsep.atlas(alpha[:2], r[:4], eps=eps, xi=xi, chunk=1, progress=False)  # start the pool
        qcsep.atlas(alpha, r, eps=eps, xi=xi, progress=False)  # and every worker's first scalar search (its imports)
        ratios, bounds = [], []
        for k in range(rounds):
            out = subprocess.run(
                [sys.executable, "-c", _ENGINE_BEFORE, str(Path(tree).resolve()), str(eps), str(xi), str(n_alpha), str(n_r)],
                env=env,
                cwd=tree,
                check=True,
                capture_output=True,
                text=True,
            )
            base = json.loads(out.stdout.strip().splitlines()[-1])
            t = time.perf_counter()
            qcsep.atlas(alpha, r, eps=eps, xi=xi, progress=False)
            now = time.perf_counter() - t
            cpu, compiled = kernel_floor(eps, xi, alpha, r)
            ratios.append(base["wall"] / now)
            bounds.append(2 * base["cpu"] / compiled)
            print(
                f"   | ({eps:g}, {xi:g}) | {n_alpha} x {n_r} | {k + 1} | {1e6 * base['wall'] / states:.0f} us ({1e6 * base['cpu'] / states:.0f} us) "
                f"| {1e6 * now / states:.0f} us | {ratios[-1]:.1f}x | {compiled:.2f} s ({cpu:.2f} s) | {bounds[-1]:.1f}x | [{load()}] |"
            )
        print(
            f"   ({eps:g}, {xi:g}): median of {rounds} rounds {float(np.median(ratios)):.1f}x (goal >= 3x); "
            f"bound with no Python {float(np.median(bounds)):.1f}x"
        )
    alpha, r = np.linspace(1.0, 10.0, 200), np.linspace(0.1, 10.0, 200)
    walls = []
    for _ in range(2):
        t = time.perf_counter()
        qcsep.atlas(alpha, r, eps=EPS, xi=XI, progress=False)
        walls.append(time.perf_counter() - t)
        print(f"   200 x 200 (alpha, r) atlas at ({EPS:g}, {XI:g}), both directions: {walls[-1]:.2f} s (goal < 5 s)  [{load()}]")
    # A share, not seconds: the in-process run may meet the machine at another speed than the atlas did.
    cpu, compiled = kernel_floor(EPS, XI, alpha, r)
    print(
        f"   its blocks in this process: {cpu:.1f} s CPU, {compiled:.1f} s ({compiled / cpu:.0%}) in compiled kernels: "
        f"with no Python at all, about {compiled / cpu * min(walls):.1f} s at the faster run's speed  [{load()}]"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the 200 x 200 atlas")
    parser.add_argument("--alpha-points", type=int, default=200)
    parser.add_argument("--r-points", type=int, default=200)
    parser.add_argument(
        "--engine-before", metavar="TREE", help="only the one switching engine's lines, against the checkout TREE (the engine before it)"
    )
    args = parser.parse_args()
    print(f"qcsep {qcsep.__version__}, {os.cpu_count()} cores, {load()}")
    if args.engine_before:
        engine_before(args.engine_before)
        shutdown_pool()
        return
    results: dict = {}
    throughput(results)
    engine(results)
    schedulers(results)
    scaling(results)
    if not args.quick:
        big_atlas(results, args.alpha_points, args.r_points)
    memory(results)
    shutdown_pool()


if __name__ == "__main__":
    main()
