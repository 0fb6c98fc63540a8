"""Slider latency as a user feels it: from an arrow-key press on a slider to the first (and the last) changed figure frame.

For each slider notebook (default: every notebooks/*.ipynb with a ``qcsep-slider-*`` on the page, else a
built-in stand-in) and each server (JupyterLab, Voila): open it in headless Chromium, then press an arrow key
on the first slider ``--moves`` times (half right, half left) and time each press inside the page
(``performance.now()`` at keydown to the first animation frame whose canvas pixels differ, and to the last one
before 0.7 s without a change: every figure redrawn; the next press waits for that).

Baseline, measured in the same run and server: a slider whose callback only swaps in a precomputed line
(``set_ydata`` + ``draw_idle``), i.e. what the browser, the widget protocol and ipympl cost with no qcsep
computation. The ratio notebook / baseline says how much qcsep adds.

Goals (the verdict of each line, and ``--check``): median under 150 ms for linear figures, under 400 ms with the
nonlinear curve; the explorer (09) also within 1.3x the baseline; a move of notebook 12's atlas under 2 s.

    .venv/bin/python bench/bench_browser_latency.py [--notebook NAME ...] [--moves 20] [--servers lab,voila] [--check]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "browser"))
import interact  # noqa: E402  (tests/browser/interact.py: figure, slider and timing helpers)
import lab  # noqa: E402  (tests/browser/lab.py: servers and pages, shared with the browser tests)

BASELINE = [
    "%matplotlib widget\nimport numpy as np, matplotlib.pyplot as plt, ipywidgets as widgets",
    """\
r = np.linspace(0, 8, 400)
shapes = {k: 1 + np.sin(r + k / 10) for k in range(-100, 101)}  # precomputed: no work in the callback
fig, ax = plt.subplots(figsize=(5, 3))
line, = ax.plot(r, shapes[0])
ax.set_ylim(-0.5, 2.5)
shift = widgets.IntSlider(value=0, min=-100, max=100, description="shift")
shift.add_class("qcsep-slider-baseline")

def update(change):
    line.set_ydata(shapes[change["new"]])
    fig.canvas.draw_idle()

shift.observe(update, "value")
display(shift)""",
]
LINEAR_GOAL_MS, NONLINEAR_GOAL_MS = 150.0, 400.0
# Notebooks whose figures include the switching model's (nonlinear) curve: judged against 400 ms.
NONLINEAR_NOTEBOOKS = ["02_frequency_response.ipynb", "07_time_response.ipynb", "09_explorer.ipynb"]
#: Goals of their own: the explorer's first frame within this many times the baseline's (besides the 400 ms);
#: notebook 12 recomputes an atlas per move, so its goal is a move under 2 s.
RATIO_GOALS = {"09_explorer.ipynb": 1.3}
MS_GOALS = {"12_true_separation_map.ipynb": 2000.0}


def measure(page, slider: str, moves: int) -> tuple[list[float], list[float]]:
    """(first changed frame, last changed frame) of each move, in ms."""
    keys = ["ArrowRight"] * (moves // 2) + ["ArrowLeft"] * (moves - moves // 2)
    interact.key_to_figure_latencies(page, slider, keys[0])  # warm-up: first draws pay for imports and caches
    pairs = [interact.key_to_figure_latencies(page, slider, key) for key in keys]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def open_page(page, server, name: str) -> None:
    lab.open_as_served(page, server, name)
    interact.assert_figures_rendered(page)


def summary(values: list[float]) -> tuple[float, float]:
    return statistics.median(values), statistics.quantiles(values, n=10, method="inclusive")[8]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--notebook", action="append", help="notebook in notebooks/ (repeatable)")
    parser.add_argument("--moves", type=int, default=20)
    parser.add_argument("--servers", default="lab,voila")
    parser.add_argument(
        "--nonlinear",
        action="append",
        default=list(NONLINEAR_NOTEBOOKS),
        help=f"notebook whose figure includes the nonlinear curve (goal 400 ms, not 150 ms); default {', '.join(NONLINEAR_NOTEBOOKS)}",
    )
    parser.add_argument("--check", action="store_true", help="exit 1 when a median misses its goal")
    args = parser.parse_args()

    try:
        with lab.bench_browser({"_bench_baseline.ipynb": BASELINE, "_bench_demo_slider.ipynb": lab.DEMO_SLIDER_NOTEBOOK}) as (browser, root, tmp):
            missed = run(args, browser, root, tmp)
    except lab.NoChromium as exc:
        print(exc, file=sys.stderr)
        return 1
    return 1 if (missed and args.check) else 0


def run(args, browser, root: Path, tmp: Path) -> list:
    """Every notebook with sliders in every server; returns the (server, notebook) pairs that missed the goal."""
    missed = []
    if args.notebook:
        candidates = args.notebook
    else:
        candidates = [p.name for p in sorted(lab.NOTEBOOKS.glob("*.ipynb"))] or ["_bench_demo_slider.ipynb"]
    print(
        f"browser slider latency: key press -> first changed figure frame (and the last), {args.moves} moves, Chromium {browser.version}, "
        "median / p90 in ms"
    )
    with_sliders: set[str] = set()
    first_server_done = False
    for kind in args.servers.split(","):
        with lab.jupyter_server(kind, root, tmp / f"jupyter-{kind}") as server:
            context = browser.new_context(viewport={"width": 1400, "height": 1000})
            page = context.new_page()
            open_page(page, server, "_bench_baseline.ipynb")
            base_median, base_p90 = summary(measure(page, "baseline", args.moves)[0])
            print(f"  {kind:5s} {'baseline (precomputed line)':40s} {base_median:6.0f} / {base_p90:4.0f}")
            context.close()
            for name in candidates:
                if first_server_done and name not in with_sliders:
                    continue  # no slider in the first server: no need to open it again
                context = browser.new_context(viewport={"width": 1400, "height": 1000})
                page = context.new_page()
                open_page(page, server, name)
                # Voila renders widgets a moment after it finished executing: wait for them (longer for a
                # notebook that showed sliders in the first server, where their absence is an error).
                try:
                    lab.poll(lambda: interact.slider_names(page), 30 if name in with_sliders else 5, f"the sliders of {name} in {kind}", 0.2)
                except AssertionError:
                    if name in with_sliders:
                        raise
                    context.close()
                    continue
                sliders = [s for s in interact.slider_names(page) if s != "baseline"]
                with_sliders.add(name)
                slider = sliders[0]
                first, last = measure(page, slider, args.moves)
                median, p90 = summary(first)
                last_median, last_p90 = summary(last)
                goal = MS_GOALS.get(name, NONLINEAR_GOAL_MS if name in args.nonlinear else LINEAR_GOAL_MS)
                ratio, ratio_goal = median / base_median, RATIO_GOALS.get(name, float("inf"))
                misses = [f"the {goal:.0f} ms goal"] * (median >= goal) + [f"the {ratio_goal:g}x goal"] * (ratio > ratio_goal)
                verdict = "MISSES " + " and ".join(misses) if misses else "ok"
                if misses:
                    missed.append((kind, name))
                label = f"{name} [{slider}]"
                goals = f"goal {goal:.0f} ms" + (f" and {ratio_goal:g}x" if name in RATIO_GOALS else "")
                print(
                    f"  {kind:5s} {label:40s} {median:6.0f} / {p90:4.0f}   x{ratio:.2f} baseline, {goals}: {verdict}; "
                    f"every figure drawn {last_median:.0f} / {last_p90:.0f}"
                )
                context.close()
                if kind == "lab":
                    lab.shutdown_sessions(server)
        first_server_done = True
    return missed


if __name__ == "__main__":
    sys.exit(main())
