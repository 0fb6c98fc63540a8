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


_PARTS_JS = """() => {
  const box = e => { const r = e.getBoundingClientRect(); return {left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width, height: r.height}; };
  const inside = (e, sel) => [...e.querySelectorAll(sel)].map(box);
  const parts = document.querySelector('.qcsep-explorer .qcsep-parts');
  return {
    controls: box(document.querySelector('.qcsep-explorer .qcsep-controls')),
    figures: box(document.querySelector('.qcsep-explorer-figures')),
    toggle: box(document.querySelector('.qcsep-explorer .qcsep-parts-toggle')),
    sliders: [...parts.querySelectorAll('.qcsep-slider')].map(s => ({box: box(s), label: box(s.querySelector('.widget-label')),
      readout: box(s.querySelector('.widget-readout')), text: s.querySelector('.widget-label').innerText})),
    note: inside(parts, '.widget-html'),
    width: window.innerWidth,
  };
}"""


def _overlap(a: dict, b: dict) -> bool:
    return a["left"] < b["right"] - 0.5 and b["left"] < a["right"] - 0.5 and a["top"] < b["bottom"] - 0.5 and b["top"] < a["bottom"] - 0.5


def test_explorer_parts_toggle_shows_four_sliders_that_fit_and_redraw(voila_server, browser):
    """The "more: suspension parts" toggle in Voila: four sliders appear in the slider column, clear of each other,
    of the figures and of the window's edge, at 1280 x 720 and 1920 x 1080; moving one redraws the time response."""
    context = browser.new_context(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
    context.set_default_timeout(60_000)
    try:
        page = context.new_page()
        lab.open_as_served(page, voila_server, NAME)
        interact.assert_figures_rendered(page)
        assert sorted(interact.slider_names(page)) == ["alpha", "eps", "r", "xi", "y0"]  # hidden: the class screen as before
        page.locator(".qcsep-parts-toggle").first.click()
        parts = ["tyre-damping", "bump-stop-gap", "bump-stop-stiffness", "rebound-ratio"]
        lab.poll(lambda: interact.slider_names(page)[5:] == parts, 30, "the four part sliders after the toggle")
        ARTIFACTS.mkdir(exist_ok=True)
        for width, height in SIZES:
            page.set_viewport_size({"width": width, "height": height})
            page.wait_for_timeout(1500)
            layout = page.evaluate(_PARTS_JS)
            page.screenshot(path=str(ARTIFACTS / f"explorer_parts_voila_{width}x{height}.png"), full_page=True)
            controls, figures = layout["controls"], layout["figures"]
            assert len(layout["sliders"]) == 4 and layout["note"], layout
            assert not _overlap(controls, figures), f"the slider column runs into the figures at {width} x {height}"
            boxes = [s["box"] for s in layout["sliders"]] + layout["note"] + [layout["toggle"]]
            for i, a in enumerate(boxes):
                # In the slider column (its sliders reach 2 px into its right margin, as the car's five do), left of the figures.
                assert controls["left"] - 0.5 <= a["left"] and a["right"] <= min(figures["left"], layout["width"]) + 0.5, (width, a, figures)
                assert not any(_overlap(a, b) for b in boxes[i + 1 :]), f"part controls overlap at {width} x {height}"
            for s in layout["sliders"]:
                assert s["readout"]["right"] <= s["box"]["right"] + 0.5 and s["label"]["width"] > 0, s
        page.set_viewport_size({"width": SIZES[0][0], "height": SIZES[0][1]})
        pictures = interact.figure_snapshots(page)
        interact.move_slider(page, "bump-stop-stiffness", 4, "ArrowRight")
        interact.wait_for_change(lambda: interact.figure_snapshots(page), pictures, 60, "a figure to change after the bump stop slider moved")
        lab.poll(lambda: "with the parts" in interact.readout_text(page), 60, "the verdict to say the parts are on")
        page.screenshot(path=str(ARTIFACTS / "explorer_parts_voila_1280x720_bump_stop.png"), full_page=True)
        lab.assert_no_errors(page)
    finally:
        context.close()
