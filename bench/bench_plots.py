"""Benchmark of one slider update: ``LiveFigure.update(...)`` plus an Agg draw.

For each figure of :mod:`qcsep.plots` (and each two-figure slider panel of notebooks 04-06),
a slider is moved through 21 values back and forth; each step is timed from the update call
to the end of ``canvas.draw()`` on the Agg backend (what ipympl renders in the kernel before
sending the frame). The worst slider is used for each figure: ``xi`` for Fig. 6, which
recomputes every boundary of the series; ``alpha`` elsewhere.

Baseline, measured in the same run: a figure of the same size with one 801-point line whose
``set_ydata`` swaps in a precomputed curve before the same draw (what matplotlib costs with
no qcsep work). The ratio says how much qcsep's computing and richer drawing add.

Targets (exit status 1 if one is missed): median at most 50 ms for the linear figures,
300 ms for Fig. 2 with the nonlinear curve.

    .venv/bin/python bench/bench_plots.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qcsep import Suspension, plots, widgets

LINEAR_TARGET_MS = 50.0
NONLINEAR_TARGET_MS = 300.0
FIGSIZE = (7.5, 4.8)


def sweep_values(low: float, high: float, n: int = 21) -> list[float]:
    up = list(np.linspace(low, high, n))
    return up + up[-2::-1]


def time_steps(step, values, repeats: int) -> tuple[list[float], list[float]]:
    """Wall and CPU (process) milliseconds per step.

    On a shared 2-core machine the wall time includes waiting for a core; the process CPU
    time does not, so the targets are judged on it and both are reported.
    """
    step(values[0])  # warm: first call pays lambdify and font caches
    wall, cpu = [], []
    for _ in range(repeats):
        for value in values[1:]:
            t0, c0 = time.perf_counter(), time.process_time()
            step(value)
            wall.append(1e3 * (time.perf_counter() - t0))
            cpu.append(1e3 * (time.process_time() - c0))
    return wall, cpu


def figure_step(live: plots.LiveFigure, name: str):
    def step(value):
        live.update(**{name: float(value)})
        live.figure.canvas.draw()

    return step


def panel_step(panel: widgets.SliderPanel, name: str):
    # What a slider callback does with Agg canvases, without the PNG encoding of the inline view.
    def step(value):
        for fig in panel.figures:
            if name in fig.params:
                fig.update(**{name: float(value)})
            fig.figure.canvas.draw()

    return step


def baseline_step():
    fig = Figure(figsize=FIGSIZE)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    r = np.linspace(0, 10, 801)
    shapes = {k: 1 + 0.5 * np.sin(r + k / 10) for k in range(200)}
    (line,) = ax.plot(r, shapes[0])
    ax.set_ylim(0, 2)
    keys = iter(range(10**9))

    def step(_):
        line.set_ydata(shapes[next(keys) % 200])
        fig.canvas.draw()

    return step


def cases():
    yield "baseline: set_ydata + draw, no qcsep", baseline_step(), sweep_values(0, 1), None
    yield (
        "Fig. 2 linear (alpha)",
        figure_step(plots.frequency_response_figure(nonlinear=False, figsize=FIGSIZE), "alpha"),
        sweep_values(5, 7),
        LINEAR_TARGET_MS,
    )
    fig2 = plots.frequency_response_figure(nonlinear=True, figsize=FIGSIZE)
    yield "Fig. 2 with nonlinear curve, 61 r (alpha)", figure_step(fig2, "alpha"), sweep_values(5, 7), NONLINEAR_TARGET_MS
    yield "Fig. 3 (alpha)", figure_step(plots.stiffness_ratio_figure(figsize=FIGSIZE), "alpha"), sweep_values(3, 5), LINEAR_TARGET_MS
    yield "Fig. 4 (alpha of P)", figure_step(plots.separation_boundary_figure(figsize=FIGSIZE), "alpha"), sweep_values(1.5, 5), LINEAR_TARGET_MS
    yield (
        "Fig. 4 (xi: boundary recomputed)",
        figure_step(plots.separation_boundary_figure(figsize=FIGSIZE), "xi"),
        sweep_values(0.2, 0.6),
        LINEAR_TARGET_MS,
    )
    yield "Fig. 5 (alpha)", figure_step(plots.two_branches_figure(figsize=FIGSIZE), "alpha"), sweep_values(1.5, 3.5), LINEAR_TARGET_MS
    yield (
        "Fig. 6 (xi: all five boundaries)",
        figure_step(plots.mass_ratio_series_figure(alpha=3.0, figsize=FIGSIZE), "xi"),
        sweep_values(0.2, 0.4),
        LINEAR_TARGET_MS,
    )
    yield "panel 04: Fig. 4 + response (alpha)", panel_step(widgets.separation_boundary_panel(), "alpha"), sweep_values(1.5, 5), None
    yield "panel 05: Fig. 5 + response (alpha)", panel_step(widgets.two_branches_panel(), "alpha"), sweep_values(1.5, 3.5), None
    yield "panel 06: Fig. 6 + response (xi)", panel_step(widgets.mass_ratio_series_panel(), "xi"), sweep_values(0.2, 0.4), None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    Suspension(6, 4, 0.4)  # import cost out of the way
    rows, failed, base = [], False, None
    for label, step, values, target in cases():
        wall, cpu = time_steps(step, values, args.repeats)
        median_cpu, median_wall = statistics.median(cpu), statistics.median(wall)
        base = median_cpu if base is None else base
        ok = target is None or median_cpu <= target
        failed |= not ok
        rows.append((label, median_cpu, median_wall, float(np.percentile(wall, 90)), median_cpu / base, target, ok))
    print(f"load average before/after: {LOAD} / {_load()}")
    print("| update + Agg draw | median CPU ms | median wall ms | 90th pct wall ms | CPU / baseline | target ms (CPU) | ok |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for label, cpu, wall, p90, ratio, target, ok in rows:
        print(
            f"| {label} | {cpu:.1f} | {wall:.1f} | {p90:.1f} | {ratio:.1f}x | {'' if target is None else f'{target:.0f}'} | {'yes' if ok else 'NO'} |"
        )
    return 1 if failed else 0


def _load() -> str:
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:  # not Linux
        return "n/a"


LOAD = _load()


if __name__ == "__main__":
    sys.exit(main())
