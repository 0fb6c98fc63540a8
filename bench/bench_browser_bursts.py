"""Burst settle time: 30 fast arrow presses on a slider, then how long until the page shows the last value.

For notebooks 03 (linear, Fig. 3) and 09 (the explorer: switching model, three figures) in JupyterLab and
Voila, in headless Chromium: focus a slider's handle, press an arrow key 30 times as fast as Playwright
sends them, and measure inside the page (``performance.now()``) from the last keydown to the last
animation frame in which a figure changed, once the readout shows the final value (and no figure changed
for 1 s). Before the burst coalescing, every press queued its own recompute; now the kernel coalesces a burst.

Baseline, same run and server: the same 30 presses on a slider whose callback only swaps a precomputed
line (no qcsep computation; see bench_browser_latency.py). Goal: settle within 1.5 s.

    .venv/bin/python bench/bench_browser_bursts.py [--presses 30] [--servers lab,voila] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "browser"))
import interact  # noqa: E402
import lab  # noqa: E402
from bench_browser_latency import BASELINE, open_page  # noqa: E402

# notebook, slider, key, how the readout prints the slider's value
CASES = [("03_stiffness_ratio.ipynb", "xi", "ArrowLeft", "ξ = {:.2f}"), ("09_explorer.ipynb", "r", "ArrowRight", "at r = {:.2f}")]
GOAL_S = 1.5


def run(args, browser, root: Path, tmp: Path) -> list:
    """Every case in every server; returns the (server, notebook) pairs that missed the goal."""
    missed = []
    print(
        f"burst settle: {args.presses} arrow presses, last keydown -> last changed figure frame, "
        f"Chromium {browser.version}, median (min-max) of {args.repeat} bursts, seconds"
    )
    for kind in args.servers.split(","):
        with lab.jupyter_server(kind, root, tmp / f"jupyter-{kind}") as server:
            for name, slider, key, text in [("_bench_baseline.ipynb", "baseline", "ArrowRight", None), *CASES]:
                context = browser.new_context(viewport={"width": 1400, "height": 1000})
                page = context.new_page()
                open_page(page, server, name)
                lab.poll(lambda: slider in interact.slider_names(page), 30, f"slider {slider} of {name}", 0.2)
                back = "ArrowLeft" if key == "ArrowRight" else "ArrowRight"
                times = [interact.burst_settle(page, slider, key if k % 2 == 0 else back, args.presses, text) for k in range(args.repeat)]
                median = statistics.median(times)
                verdict = "ok" if median <= GOAL_S else f"MISSES the {GOAL_S} s goal"
                if median > GOAL_S:
                    missed.append((kind, name))
                print(f"  {kind:5s} {name + ' [' + slider + ']':40s} {median:5.2f} ({min(times):.2f}-{max(times):.2f})  {verdict}")
                context.close()
                if kind == "lab":
                    lab.shutdown_sessions(server)
    return missed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presses", type=int, default=30)
    parser.add_argument("--servers", default="lab,voila")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    load = os.getloadavg()
    try:
        with lab.bench_browser({"_bench_baseline.ipynb": BASELINE}) as (browser, root, tmp):
            missed = run(args, browser, root, tmp)
    except lab.NoChromium as exc:
        print(exc, file=sys.stderr)
        return 1
    print(f"load average before {load[0]:.2f}, after {os.getloadavg()[0]:.2f} (1 min)")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
