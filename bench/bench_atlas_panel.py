"""Benchmark of notebook 12's atlas panel: the time of a slider move, and of the figures command's atlas.

Measured in this process: :func:`qcsep.widgets.atlas_panel` built with its default live grid
(5 x 11 cells, computed in this process), then one ``panel.set(eps=, xi=)`` per slider position
below (each a new position, so nothing comes from the figure's cache): the coarse atlas, the
figure update and the redraw to PNG (the inline view; ipympl's draw costs about the same). Wall
and CPU time (``time.process_time``) per move; goal under 2 s. Baseline in the same run: one
steady state of ``qcsep.steady_state`` at (3, 8, 0.08), r = 0.45, for the machine's speed.
Then ``python -m qcsep figures --only atlas`` in a subprocess: wall time and the child's CPU.

Run: ``PYTHONPATH=. .venv/bin/python bench/bench_atlas_panel.py``. Prints; never fails.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time

POSITIONS = [(8.0, 0.08), (8.0, 0.02), (2.0, 0.05), (20.0, 0.02), (4.0, 0.4), (8.0, 0.3), (12.0, 0.15), (20.0, 1.0), (2.0, 1.0), (4.0, 0.2)]


def main() -> None:
    import qcsep
    from qcsep import widgets

    print(f"load average at start: {os.getloadavg()}")
    c = time.process_time()
    qcsep.steady_state(qcsep.Suspension(3, 8, 0.08), 0.45)
    print(f"baseline: one steady state at (3, 8, 0.08), r = 0.45: {1e3 * (time.process_time() - c):.1f} ms CPU")
    w, c = time.perf_counter(), time.process_time()
    panel = widgets.atlas_panel(eps=4.0, xi=0.3)
    print(f"panel built: {time.perf_counter() - w:.2f} s wall, {time.process_time() - c:.2f} s CPU")
    print("| eps | xi | wall s | CPU s | bistable cells | non-periodic cells |")
    print("| --- | --- | --- | --- | --- | --- |")
    for eps, xi in POSITIONS:
        w, c = time.perf_counter(), time.process_time()
        panel.set(eps=eps, xi=xi)
        wall, cpu = time.perf_counter() - w, time.process_time() - c
        n = panel.figure.counts()
        print(f"| {eps:g} | {xi:g} | {wall:.2f} | {cpu:.2f} | {n['bistable']} | {n['quasi-periodic'] + n['chaotic'] + n['unconverged']} |")
    print(f"load average after the moves: {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as out:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        w = time.perf_counter()
        subprocess.run([sys.executable, "-m", "qcsep", "figures", "--only", "atlas", "--out", out], check=True, capture_output=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
        print(f"python -m qcsep figures --only atlas: {time.perf_counter() - w:.2f} s wall, {cpu:.2f} s CPU (child)")
    print(f"load average at the end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
