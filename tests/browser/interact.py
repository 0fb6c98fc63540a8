"""Read and drive what a page shows: figures, sliders, readouts, key-to-figure latency and burst settle.

The page and server set-up (Chromium, Jupyter/Voila servers, opening and running notebooks, error outputs) is in
:mod:`lab`; this module works on an open page (or a locator within it). Shared by the browser tests
(``tests/browser``) and the browser benchmarks (``bench/bench_browser_*.py``). Nothing here imports Playwright at
module level. Also holds the printed eq. (5) reference (:func:`eq5_separation_points`) the readout checks use.

Selectors relied upon are listed in :mod:`lab`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

from lab import CANVAS_SELECTOR, INLINE_IMAGE_SELECTOR, READOUT_SELECTOR, poll


# --------------------------------------------------------------------------------------------- figures
_INK_JS = """
(el) => {
  // Fraction of pixels that are neither transparent nor (near) white: 0 means nothing was drawn.
  let w, h, source = el;
  if (el.tagName === 'IMG') {
    if (!el.complete || !el.naturalWidth) return {w: 0, h: 0, ink: 0, url: ''};
    w = el.naturalWidth; h = el.naturalHeight;
  } else { w = el.width; h = el.height; }
  if (!w || !h) return {w, h, ink: 0, url: ''};
  const c = document.createElement('canvas'); c.width = w; c.height = h;
  const ctx = c.getContext('2d'); ctx.drawImage(source, 0, 0);
  const d = ctx.getImageData(0, 0, w, h).data;
  let ink = 0;
  for (let i = 0; i < d.length; i += 4)
    if (d[i + 3] > 16 && (d[i] < 235 || d[i + 1] < 235 || d[i + 2] < 235)) ink++;
  return {w, h, ink: ink / (w * h), url: el.tagName === 'CANVAS' ? el.toDataURL() : ''};
}
"""


def figure_locators(scope):
    """(ipympl canvases, inline images) in ``scope`` (a page or a locator) as Playwright locators."""
    return scope.locator(CANVAS_SELECTOR), scope.locator(INLINE_IMAGE_SELECTOR)


def canvas_snapshot(scope, index: int = 0) -> str:
    """The PNG data URL of the ``index``-th ipympl canvas in ``scope``: equal strings mean equal pictures."""
    return scope.locator(CANVAS_SELECTOR).nth(index).evaluate("c => c.toDataURL()")


def figure_snapshots(scope) -> list[str]:
    """Every figure in ``scope`` as data: canvas PNG data URLs, then inline images' ``src``."""
    canvases, images = figure_locators(scope)
    return canvases.evaluate_all("els => els.map(c => c.toDataURL())") + images.evaluate_all("els => els.map(i => i.src)")


def assert_figures_rendered(scope, timeout: float = 30.0, min_ink: float = 0.002) -> int:
    """Wait until every ipympl canvas and inline image shows something (not blank); return their number.

    Also waits for widgets still saying "Loading widget..." to render (a widget that never renders fails).
    """

    def settled():
        loading = [t for t in scope.locator(".jp-OutputArea-output").all_inner_texts() if t.strip() == "Loading widget..."]
        return not loading

    poll(settled, timeout, "every widget to render (some still say 'Loading widget...')", interval=0.2)
    canvases, images = figure_locators(scope)
    blank: list[str] = []

    def all_drawn():
        blank.clear()
        for kind, loc in (("canvas", canvases), ("image", images)):
            for i, info in enumerate(loc.evaluate_all(f"els => els.map({_INK_JS})")):
                if info["ink"] < min_ink:
                    blank.append(f"{kind} {i} ({info['w']}x{info['h']}, ink {info['ink']:.4f})")
        return not blank

    try:
        poll(all_drawn, timeout, "every figure to be drawn", interval=0.3)
    except AssertionError as exc:
        raise AssertionError(f"{exc}; blank: {', '.join(blank)}") from None
    return canvases.count() + images.count()


# --------------------------------------------------------------------------------------------- sliders
def panels(page) -> list:
    """One scope per :class:`qcsep.widgets.SliderPanel` on the page (``.qcsep-panel``), else the page.

    Sliders, figures and the readout of a panel belong together; checking them per panel keeps two panels
    in one notebook from being mixed up.
    """
    loc = page.locator(".qcsep-panel")
    return [loc.nth(i) for i in range(loc.count())] or [page]


def slider_names(scope) -> list[str]:
    """Names of the ``qcsep-slider-<name>`` widgets in ``scope`` (``alpha``, ``alpha-ref``...), DOM order."""
    classes = scope.locator('[class*="qcsep-slider-"]').evaluate_all("els => els.map(e => e.className)")
    names: list[str] = []
    for cls in classes:
        for token in cls.split():
            name = token.removeprefix("qcsep-slider-")
            if name != token and name and name not in names:
                names.append(name)
    return names


slider_names_on_page = slider_names


def slider_value(scope, name: str) -> float:
    """The value a slider prints in its ipywidgets readout (what the user reads)."""
    text = scope.locator(f".qcsep-slider-{name} .widget-readout").first.inner_text()
    return float(text.strip().replace("\u2212", "-"))


def readout_text(scope) -> str:
    """The text of the ``.qcsep-readout`` widgets in ``scope`` (empty when there is none)."""
    return "\n".join(scope.locator(READOUT_SELECTOR).all_inner_texts())


def _page_of(scope):
    return getattr(scope, "page", scope)  # a Locator knows its page; a Page is its own


def move_slider(scope, name: str, presses: int = 3, key: str = "ArrowRight") -> None:
    """Focus a slider's handle and press an arrow key ``presses`` times (as a keyboard user would)."""
    handle = scope.locator(f".qcsep-slider-{name} .noUi-handle").first
    handle.scroll_into_view_if_needed()
    handle.focus()
    for _ in range(presses):
        _page_of(scope).keyboard.press(key)


def type_slider_value(scope, name: str, value: float) -> None:
    """Type ``value`` into a slider's editable readout (the number next to it) and press Enter: a coarse jump."""
    readout = scope.locator(f".qcsep-slider-{name} .widget-readout").first
    readout.scroll_into_view_if_needed()
    readout.click()
    page = _page_of(scope)
    page.keyboard.press("Control+A")
    page.keyboard.type(f"{value:g}")
    page.keyboard.press("Enter")


def press_alternately(scope, names: list[str], presses: int, key: str = "ArrowRight") -> None:
    """Press ``key`` ``presses`` times, on the handles of the sliders ``names`` in turn (focus moves each press)."""
    handles = [scope.locator(f".qcsep-slider-{name} .noUi-handle").first for name in names]
    for k in range(presses):
        handle = handles[k % len(handles)]
        handle.scroll_into_view_if_needed()
        handle.focus()
        _page_of(scope).keyboard.press(key)


def wait_for_change(probe: Callable[[], object], before, timeout: float = 20.0, what: str = "a change"):
    """Poll ``probe()`` until it differs from ``before``; return the new value."""
    result = {}

    def changed():
        result["value"] = probe()
        return result["value"] != before

    poll(changed, timeout, what, interval=0.05)
    return result["value"]


# A page-side detector of changed figures, shared by the two measurements below. A canvas's pixels are read
# only in a frame after something painted on it (drawImage, putImageData, fillRect, clearRect, hooked once per
# page): reading and hashing every pixel of every canvas on every frame cost 11.6 ms a frame for the explorer's
# three 130-dpi canvases against 1.1 ms for the baseline's one small canvas (headless Chromium, this machine),
# so the instrument itself slowed the page it measured, and the bigger page more.
_CHANGED_FIGURES_JS = """
const qcsepChangedFigures = (selector, stride) => {
  if (!window.__qcsepPainted) {
    window.__qcsepPainted = new Set();
    const proto = CanvasRenderingContext2D.prototype;
    for (const name of ['drawImage', 'putImageData', 'fillRect', 'clearRect']) {
      const original = proto[name];
      proto[name] = function (...args) { window.__qcsepPainted.add(this.canvas); return original.apply(this, args); };
    }
  }
  const canvases = [...document.querySelectorAll(selector)];
  const signature = c => {
    if (!c.width || !c.height) return 0;
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += stride) h = (Math.imul(h, 31) + d[i] + 3 * d[i + 1] + 7 * d[i + 2]) | 0;
    return h;
  };
  const last = new Map(canvases.map(c => [c, signature(c)]));
  window.__qcsepPainted.clear();
  // Called once per animation frame: whether a figure's pixels differ from the last frame's.
  return () => {
    let changed = false;
    for (const c of canvases) {
      if (!window.__qcsepPainted.has(c)) continue;
      const s = signature(c);
      if (s !== last.get(c)) { last.set(c, s); changed = true; }
    }
    window.__qcsepPainted.clear();
    return changed;
  };
};
"""

_LATENCY_ARM_JS = (
    """
(args) => {
"""
    + _CHANGED_FIGURES_JS
    + """
  // Arm a measurement: t0 = the next keydown, t1 = the first animation frame in which a figure differs,
  // tLast = the last frame in which one changed, once none changed for args.quiet ms (every figure drawn).
  const changed = qcsepChangedFigures(args.selector, 4);
  const armed = performance.now();
  const state = window.__qcsepLatency = {t0: null, t1: null, tLast: null, done: false, timedOut: false};
  document.addEventListener('keydown', () => { state.t0 = performance.now(); }, {capture: true, once: true});
  const tick = () => {
    const now = performance.now();
    const differs = changed();  // every frame, so a paint before the keydown is not counted after it
    if (state.t0 !== null) {
      if (differs) { state.tLast = now; if (state.t1 === null) state.t1 = now; }
      if (state.tLast !== null && now - state.tLast > args.quiet) { state.done = true; return; }
    }
    if (now - armed > 15000 + args.quiet) { state.timedOut = state.t1 === null; state.done = true; return; }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
"""
)


def key_to_figure_latencies(scope, name: str, key: str = "ArrowRight", quiet: float = 0.7) -> tuple[float, float]:
    """Milliseconds from one arrow-key press on slider ``name`` to the first and to the last frame with a changed figure.

    Measured inside the page (``performance.now()`` at the keydown, then every animation frame), so the
    numbers are what a user sees, not Playwright's round trips. "Last" is the last change before ``quiet``
    seconds without one: every figure of the page has then been redrawn, and the next press starts from a
    quiet kernel.
    """
    page = _page_of(scope)
    handle = scope.locator(f".qcsep-slider-{name} .noUi-handle").first
    handle.focus()
    page.evaluate(_LATENCY_ARM_JS, {"selector": CANVAS_SELECTOR, "quiet": quiet * 1000})
    page.keyboard.press(key)
    page.wait_for_function("() => window.__qcsepLatency.done", timeout=30_000, polling=50)
    state = page.evaluate("() => window.__qcsepLatency")
    if state["timedOut"]:
        raise AssertionError(f"no figure changed within 15 s of pressing {key} on slider {name}")
    return state["t1"] - state["t0"], state["tLast"] - state["t0"]


def key_to_figure_latency(scope, name: str, key: str = "ArrowRight") -> float:
    """Milliseconds from one arrow-key press on slider ``name`` to the first frame with a changed figure
    (:func:`key_to_figure_latencies`; returns once every figure is drawn)."""
    return key_to_figure_latencies(scope, name, key)[0]


_BURST_ARM_JS = (
    """
(selector) => {
"""
    + _CHANGED_FIGURES_JS
    + """
  // Arm a burst measurement: every keydown's time, and the time of the last animation frame whose figures changed.
  const changed = qcsepChangedFigures(selector, 16);
  const state = window.__qcsepBurst = {keys: [], lastChange: null, stop: false};
  document.addEventListener('keydown', () => state.keys.push(performance.now()), {capture: true});
  const tick = () => {
    if (changed()) state.lastChange = performance.now();
    if (!state.stop) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
"""
)


def burst_settle(scope, slider: str, key: str, presses: int = 30, expected_text: str | None = None, timeout: float = 30.0) -> float:
    """Seconds from the last of ``presses`` fast arrow presses on ``slider`` to the last frame in which a figure
    changed, once the readout shows ``expected_text.format(final value)`` (if given) and no figure changed for 1 s.

    Measured inside the page (``performance.now()``); shared by the browser tests and bench/bench_browser_bursts.py.
    """
    page = _page_of(scope)
    handle = scope.locator(f".qcsep-slider-{slider} .noUi-handle").first
    handle.scroll_into_view_if_needed()
    handle.focus()
    page.evaluate(_BURST_ARM_JS, CANVAS_SELECTOR)
    for _ in range(presses):
        page.keyboard.press(key)
    final = slider_value(scope, slider)
    start = time.monotonic()
    while True:
        state = page.evaluate("() => ({now: performance.now(), last: window.__qcsepBurst.lastChange, keys: window.__qcsepBurst.keys})")
        shown = expected_text is None or expected_text.format(final) in readout_text(scope)
        if shown and state["last"] is not None and state["now"] - state["last"] > 1000:
            break
        if time.monotonic() - start > timeout:
            raise AssertionError(f"{slider}: the page did not settle on {final} within {timeout:.0f} s")
        time.sleep(0.1)
    page.evaluate("() => { window.__qcsepBurst.stop = true; }")
    assert len(state["keys"]) == presses, state["keys"]
    return (state["last"] - state["keys"][-1]) / 1000.0


# --------------------------------------------------------------------------------------------- eq. (5)
def eq5_amplitude_squared(r, alpha: float, eps: float, xi: float):
    """|Xt/Y0|^2 as printed in the paper's eq. (5), typed in independently of :mod:`qcsep`.

    >>> round(float(eq5_amplitude_squared(4.39574, 6, 4, 0.4)), 5)
    1.0
    """
    import numpy as np

    r = np.asarray(r, dtype=float)
    r2 = r * r
    z1 = r2 * (r2 - alpha**2) + (alpha**2 - (1 + eps) * r2)
    z2 = 2 * r * xi * (alpha**2 - (1 + eps) * r2)
    num = (4 * xi**2 * r2 * (eps + 1) ** 2 + (r2 - 1) ** 2 + eps**2 - 2 * eps * (r2 - 1)) * r2 * r2
    with np.errstate(divide="ignore", invalid="ignore"):
        return num / (z1 * z1 + z2 * z2)


def eq5_separation_points(alpha: float, eps: float, xi: float, y0: float = 1.0, r_max: float | None = None, n: int = 200_001) -> list[float]:
    """Separation ratios: sign changes of y0 |Xt/Y0| - 1 on a fine grid, each polished with brentq.

    A brute-force reference for the readout; not the closed-form root finder of :mod:`qcsep.linear`.

    >>> [round(r, 5) for r in eq5_separation_points(2, 4, 0.2)]
    [0.55108, 1.07009, 2.39817]
    """
    import numpy as np
    from scipy.optimize import brentq

    if r_max is None:  # beyond sqrt(2) alpha + a margin |Xt/Y0| stays above 1 (design notes, sec. 4)
        r_max = 4 * (alpha + math.sqrt(1 + eps)) + 10

    def f(r):
        return y0 * np.sqrt(eq5_amplitude_squared(r, alpha, eps, xi)) - 1

    r = np.linspace(1e-6, r_max, n)
    values = f(r)
    finite = np.isfinite(values)
    roots = []
    for i in np.nonzero(finite[:-1] & finite[1:] & (np.sign(values[:-1]) != np.sign(values[1:])))[0]:
        root = float(brentq(lambda x: float(f(x)), r[i], r[i + 1], xtol=1e-12))
        if not roots or root - roots[-1] > 1e-9:  # a grid point exactly on a root brackets it twice
            roots.append(root)
    return roots
