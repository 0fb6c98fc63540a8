"""Burst settle time: 30 fast arrow presses on a slider, then how long until the page shows the last value.

For notebooks 03 (linear, Fig. 3) and 09 (the explorer: switching model, three figures) in JupyterLab and
Voila, in headless Chromium: focus a slider's handle, press an arrow key 30 times as fast as Playwright
sends them, and measure inside the page (``performance.now()``) from the last keydown to the last
animation frame in which a figure changed, once the readout shows the final value (and no figure changed
for 1 s). Before issue 12 every press queued its own recompute; now the kernel coalesces a burst.

Baseline, same run and server: the same 30 presses on a slider whose callback only swaps a precomputed
line (no qcsep computation; see bench_browser_latency.py). Goal (issue 12): settle within 1.5 s.

    .venv/bin/python bench/bench_browser_bursts.py [--presses 30] [--servers lab,voila] [--repeat 3]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "browser"))
import lab  # noqa: E402
from bench_browser_latency import BASELINE, open_page  # noqa: E402

# notebook, slider, key, how the readout prints the slider's value
CASES = [("03_stiffness_ratio.ipynb", "xi", "ArrowLeft", "ξ = {:.2f}"), ("09_explorer.ipynb", "r", "ArrowRight", "at r = {:.2f}")]
GOAL_S = 1.5

_ARM_JS = """
(selector) => {
  const canvases = [...document.querySelectorAll(selector)];
  const signature = () => canvases.map(c => {
    if (!c.width || !c.height) return 0;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += 16) h = (Math.imul(h, 31) + d[i] + 3 * d[i + 1] + 7 * d[i + 2]) | 0;
    return h;
  }).join(',');
  const state = window.__qcsepBurst = {keys: [], lastChange: null, sig: signature(), stop: false};
  document.addEventListener('keydown', () => state.keys.push(performance.now()), {capture: true});
  const tick = () => {
    const s = signature();
    if (s !== state.sig) { state.sig = s; state.lastChange = performance.now(); }
    if (!state.stop) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
"""


def burst(page, slider: str, key: str, presses: int, expected_text=None, timeout: float = 30.0) -> float:
    handle = page.locator(f".qcsep-slider-{slider} .noUi-handle").first
    handle.scroll_into_view_if_needed()
    handle.focus()
    page.evaluate(_ARM_JS, lab.CANVAS_SELECTOR)
    for _ in range(presses):
        page.keyboard.press(key)
    final = lab.slider_value(page, slider)
    start = time.monotonic()
    while True:
        state = page.evaluate("() => ({now: performance.now(), last: window.__qcsepBurst.lastChange, keys: window.__qcsepBurst.keys})")
        shown = expected_text is None or expected_text.format(final) in lab.readout_text(page)
        if shown and state["last"] is not None and state["now"] - state["last"] > 1000:
            break
        if time.monotonic() - start > timeout:
            raise AssertionError(f"{slider}: the page did not settle on {final} within {timeout} s")
        time.sleep(0.1)
    page.evaluate("() => { window.__qcsepBurst.stop = true; }")
    assert len(state["keys"]) == presses, state["keys"]
    return (state["last"] - state["keys"][-1]) / 1000.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presses", type=int, default=30)
    parser.add_argument("--servers", default="lab,voila")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    executable = lab.chromium_executable()
    if executable is None:
        print(f"no Chromium: set {lab.CHROMIUM_ENV} or apt-get install chromium", file=sys.stderr)
        return 1
    from playwright.sync_api import sync_playwright

    missed = []
    with tempfile.TemporaryDirectory(prefix="qcsep-bench-") as tmp, sync_playwright() as playwright:
        tmp = Path(tmp)
        root = lab.copy_notebooks(tmp / "notebooks")
        lab.write_notebook(root / "_bench_baseline.ipynb", *BASELINE)
        browser = lab.launch_chromium(playwright, executable)
        print(f"burst settle: {args.presses} arrow presses, last keydown -> last changed figure frame, "
              f"Chromium {browser.version}, median (min-max) of {args.repeat} bursts, seconds")
        for kind in args.servers.split(","):
            with lab.jupyter_server(kind, root, tmp / f"jupyter-{kind}") as server:
                for name, slider, key, text in [("_bench_baseline.ipynb", "baseline", "ArrowRight", None), *CASES]:
                    context = browser.new_context(viewport={"width": 1400, "height": 1000})
                    page = context.new_page()
                    open_page(page, server, name)
                    lab.poll(lambda: slider in lab.slider_names(page), 30, f"slider {slider} of {name}", 0.2)
                    times = []
                    for k in range(args.repeat):
                        times.append(burst(page, slider, key if k % 2 == 0 else ("ArrowLeft" if key == "ArrowRight" else "ArrowRight"),
                                           args.presses, text))
                    median = statistics.median(times)
                    verdict = "ok" if median <= GOAL_S else f"MISSES the {GOAL_S} s goal"
                    if median > GOAL_S:
                        missed.append((kind, name))
                    print(f"  {kind:5s} {name + ' [' + slider + ']':40s} {median:5.2f} ({min(times):.2f}-{max(times):.2f})  {verdict}")
                    context.close()
                    if kind == "lab":
                        lab.shutdown_sessions(server)
        browser.close()
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
