"""Notebook 12's figures fit their output areas in JupyterLab at 1280 x 720 and 1920 x 1080, text >= 9 px.

The atlas figure is 1000 px wide; Lab's output area at 1280 x 720 is narrower and does not scroll, so it
scales to the area (qcsep.widgets.display.fit_width_css). Read from the rendered page: every figure's
box inside its output area, and the atlas's smallest text (its size in points, from the figure the
notebook's code builds, times the on-screen scale of the canvas) at least 9 CSS px. Screenshots go to
test-artifacts/.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import interact
import lab

pytestmark = [pytest.mark.browser, pytest.mark.slow]

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
SIZES = [(1280, 720), (1920, 1080)]

_FIGURES_JS = """() => {
  const box = e => { const r = e.getBoundingClientRect(); return {left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width}; };
  const out = [];
  for (const img of document.querySelectorAll('.jp-OutputArea-output .jupyter-matplotlib-canvas-div canvas:first-child, .jp-OutputArea-output .qcsep-figure img')) {
    const area = img.closest('.jp-OutputArea-output');
    const natural = img.tagName === 'CANVAS' ? img.width / window.devicePixelRatio : img.naturalWidth;
    out.push({figure: box(img), area: box(area), scale: box(img).width / natural,
              atlas: !!img.closest('.qcsep-map-panel'), natural: natural});
  }
  return out;
}"""


def _smallest_atlas_text_px() -> float:
    """The atlas panel's smallest visible text, in figure pixels (points at the figure's dpi)."""
    from qcsep import widgets

    figure = widgets.atlas_panel().figure.figure
    figure.canvas.draw()
    texts = [t for t in figure.findobj(lambda a: hasattr(a, "get_fontsize") and hasattr(a, "get_text")) if t.get_visible() and t.get_text().strip()]
    return min(t.get_fontsize() for t in texts) * figure.dpi / 72


def _check_fit(page, width, height, smallest_px):
    page.set_viewport_size({"width": width, "height": height})
    page.wait_for_timeout(1500)  # Lab re-lays out the notebook
    figures = page.evaluate(_FIGURES_JS)
    assert any(f["atlas"] for f in figures), "the atlas figure is not on the page"
    for f in figures:
        fig, area = f["figure"], f["area"]
        assert fig["left"] >= area["left"] - 0.5 and fig["right"] <= area["right"] + 0.5, (width, f)
        assert f["scale"] <= 1.0 + 1e-6, f  # never drawn above its own size (blurred)
        if f["atlas"]:
            assert smallest_px * f["scale"] >= 9.0, f"atlas text {smallest_px * f['scale']:.1f} px at {width} x {height}"
    # The atlas in view, for the screenshot: its colour bar is at the right edge of the figure.
    page.locator(".qcsep-map-panel").first.scroll_into_view_if_needed()
    page.wait_for_timeout(500)
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"12_atlas_lab_{width}x{height}.png"))


def test_notebook_12_atlas_fits_its_output_area_in_lab(lab_session, browser):
    smallest_px = _smallest_atlas_text_px()
    context = browser.new_context(viewport={"width": SIZES[0][0], "height": SIZES[0][1]})
    context.set_default_timeout(30_000)
    try:
        page = context.new_page()
        name = "12_true_separation_map.ipynb"
        lab.open_notebook(page, lab_session, name)
        lab.run_all_and_wait(page, name)
        lab.assert_no_errors(page, name)
        interact.assert_figures_rendered(page)
        for width, height in SIZES:
            _check_fit(page, width, height, smallest_px)
    finally:
        context.close()
