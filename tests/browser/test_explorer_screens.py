"""The explorer (notebook 09) uses the screen it is given, in JupyterLab and in Voila, at 1280 x 720 and 1920 x 1080.

Read from the rendered page: every figure inside its output area and never drawn above its own size, and no
figure text under 9 CSS px. A text's on-screen size is its font size (points at the figure's dpi, from the
figures the notebook's own call ``widgets.explorer_panel()`` builds, here on Agg) times the canvas's on-screen
scale; the canvases' pixel sizes on the page must be those of the figures measured, so both are the same figures.
In Voila at 1920 x 1080 the layout grows: the figures reach the right edge of the window (no empty quarter) and
the slider text is larger than at 1280 x 720. Screenshots go to test-artifacts/ (explorer_<server>_<size>.png).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import interact
import lab

pytestmark = [pytest.mark.browser, pytest.mark.slow]

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
SIZES = [(1280, 720), (1920, 1080)]
NAME = "09_explorer.ipynb"

_LAYOUT_JS = """() => {
  const box = e => { const r = e.getBoundingClientRect(); return {left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width, height: r.height}; };
  const canvases = [...document.querySelectorAll('.qcsep-explorer-figures .jupyter-matplotlib-canvas-div canvas:first-child')];
  const label = document.querySelector('.qcsep-explorer .qcsep-slider-alpha .widget-label');
  return {
    figures: canvases.map(c => ({box: box(c), area: box(c.closest('.jp-OutputArea-output') || document.body),
                                 natural: [c.width / window.devicePixelRatio, c.height / window.devicePixelRatio]})),
    explorer: box(document.querySelector('.qcsep-explorer')),
    sliderFontPx: parseFloat(getComputedStyle(label).fontSize),
    width: window.innerWidth, height: window.innerHeight,
  };
}"""


def _smallest_text_px() -> list[tuple[float, tuple[float, float]]]:
    """For each explorer figure (response, map, time): its smallest visible text in figure pixels, and its pixel size."""
    from qcsep import widgets

    out = []
    for figure in (f.figure for f in widgets.explorer_panel().figures):
        figure.canvas.draw()
        texts = [
            t for t in figure.findobj(lambda a: hasattr(a, "get_fontsize") and hasattr(a, "get_text")) if t.get_visible() and t.get_text().strip()
        ]
        out.append((min(t.get_fontsize() for t in texts) * figure.dpi / 72, (figure.bbox.width, figure.bbox.height)))
    return out


@pytest.fixture(scope="module")
def smallest_text():
    return _smallest_text_px()


def _check(page, kind: str, width: int, height: int, smallest) -> dict:
    page.set_viewport_size({"width": width, "height": height})
    page.wait_for_timeout(1500)  # the page re-lays out
    layout = page.evaluate(_LAYOUT_JS)
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"explorer_{kind}_{width}x{height}.png"))
    assert len(layout["figures"]) == 3, layout
    for (text_px, size), shown, what in zip(smallest, layout["figures"], ("Fig. 2", "the map", "the time response")):
        fig, area = shown["box"], shown["area"]
        assert shown["natural"] == pytest.approx(list(size), abs=1.0), f"{what}: the page's canvas is not the figure measured"
        assert area["left"] - 0.5 <= fig["left"] and fig["right"] <= area["right"] + 0.5, f"{what} leaves its output area at {width} x {height}"
        scale = fig["width"] / shown["natural"][0]
        assert scale <= 1.0 + 1e-6, f"{what} is drawn above its own size (blurred) at {width} x {height}"
        assert text_px * scale >= 9.0, f"{what}: smallest text {text_px * scale:.1f} px in {kind} at {width} x {height}"
    return layout


@pytest.mark.parametrize("kind", ["lab", "voila"])
def test_explorer_text_is_readable_and_inside_at_both_screen_sizes(kind, smallest_text, request, browser):
    server = request.getfixturevalue("lab_session" if kind == "lab" else "voila_server")
    context = browser.new_context(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
    context.set_default_timeout(60_000)
    try:
        page = context.new_page()
        lab.open_as_served(page, server, NAME)
        interact.assert_figures_rendered(page)
        layouts = {}
        for width, height in SIZES:
            if kind == "lab":
                page.locator(".qcsep-explorer").first.scroll_into_view_if_needed()
            layouts[width] = _check(page, kind, width, height, smallest_text)
        if kind == "voila":
            big, small = layouts[1920], layouts[1280]
            right = max(f["box"]["right"] for f in big["figures"])
            assert right >= 0.9 * big["width"], f"at 1920 x 1080 the figures end at x = {right:.0f}: the right of the screen is empty"
            assert big["sliderFontPx"] >= 1.3 * small["sliderFontPx"], (big["sliderFontPx"], small["sliderFontPx"])
    finally:
        context.close()
