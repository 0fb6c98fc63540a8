"""The built documentation site in a real Chromium: the index, an API page and a notebook page of the course.

Needs the site built first (``make docs``, into docs/_build/html; ``QCSEP_DOCS_HTML`` points elsewhere). The site
is served over HTTP from a loopback port, as a reader's browser would get it. On each page every image is
loaded (none broken, each with a size), the page's figures are there, and nothing asks the network; a screenshot
of each page at 1280 x 720 and 1920 x 1080 goes to test-artifacts/docs-site/ to be looked at.
"""

from __future__ import annotations

import functools
import http.server
import os
import threading
from pathlib import Path

import pytest

import lab
import qcsep
from qcsep import plots, widgets

pytestmark = pytest.mark.browser

SITE = Path(os.environ.get("QCSEP_DOCS_HTML", lab.REPO / "docs" / "_build" / "html"))
SHOTS = lab.REPO / "test-artifacts" / "docs-site"
VIEWPORTS = [(1280, 720), (1920, 1080)]


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002  (the base class's name)
        pass


@pytest.fixture(scope="module")
def site_url():
    if not (SITE / "index.html").exists():
        pytest.skip(f"the documentation site is not built ({SITE}): run make docs first")
    handler = functools.partial(_QuietHandler, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def _open(browser, site_url: str, path: str, width: int, height: int):
    """The page at ``path`` of the site; requests outside the site are refused (the test runs offline) and kept."""
    context = browser.new_context(viewport={"width": width, "height": height})
    page = context.new_page()
    outside: list[str] = []
    failed: list[str] = []

    def route(route):
        if route.request.url.startswith(site_url):
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    page.route("**/*", route)
    page.on("requestfailed", lambda request: failed.append(request.url) if request.url.startswith(site_url) else None)
    page.goto(f"{site_url}/{path}", wait_until="load", timeout=60_000)
    # Every image has finished (loaded or failed: the test tells which), lazy ones included once scrolled to.
    page.evaluate("() => Array.from(document.images).forEach(img => { img.loading = 'eager'; })")
    page.wait_for_function("() => Array.from(document.images).every(img => img.complete)", timeout=60_000)
    return context, page, outside, failed


def _images(page) -> list[dict]:
    """Every <img> of the page: its source, whether it loaded, and its natural size."""
    return page.evaluate("""() => Array.from(document.images).map(img => ({
        src: img.getAttribute('src'), complete: img.complete, width: img.naturalWidth, height: img.naturalHeight,
        shown: img.getBoundingClientRect().width}))""")


def _check_page(browser, site_url: str, path: str, name: str, min_figures: int, figure_selector: str) -> None:
    for width, height in VIEWPORTS:
        context, page, outside, failed = _open(browser, site_url, path, width, height)
        try:
            images = _images(page)
            broken = [image["src"] for image in images if not image["complete"] or image["width"] == 0]
            assert not broken, f"{path}: broken images {broken}"
            figures = page.locator(figure_selector)
            assert figures.count() >= min_figures, f"{path}: {figures.count()} figures, expected at least {min_figures}"
            for i in range(figures.count()):
                box = figures.nth(i).bounding_box()
                # Visible, and not wider than the window (a figure that overflows the page is cut).
                assert box is not None and box["width"] > 100 and box["x"] + box["width"] <= width + 1, (path, i, box)
            assert not failed, f"{path}: failed requests {failed}"
            # MathJax is the one outside script a page may ask for (formulas render where it is reachable; offline
            # they stay TeX source): no widget JavaScript, no fonts, nothing else from outside.
            outside = [url for url in outside if not url.startswith("data:")]
            assert all("mathjax" in url.lower() for url in outside), f"{path}: requests outside the site {outside}"
            SHOTS.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(SHOTS / f"{name}-{width}x{height}.png"))
        finally:
            context.close()


def test_index_shows_its_figure(browser, site_url):
    _check_page(browser, site_url, "index.html", "index", 1, "article img")


def test_an_api_page_has_its_signature_parameters_and_example(browser, site_url):
    _check_page(browser, site_url, "api/generated/qcsep.separation_points.html", "api", 0, "article img")
    context, page, _, _ = _open(browser, site_url, "api/generated/qcsep.separation_points.html", 1280, 720)
    try:
        signature = page.locator('dt.sig[id="qcsep.separation_points"]')
        assert signature.count() == 1
        text = page.locator("article").inner_text()
        for section in ("Parameters", "Returns", "Examples"):
            assert section in text
        assert "array([4.39574])" in text.replace(" ", "") or "4.3957" in text
    finally:
        context.close()


def test_a_notebook_page_shows_every_panel_as_a_figure(browser, site_url):
    # Notebook 02: the Fig. 2 panel (a slider panel, shown by its static snapshot) and no widget repr as text.
    _check_page(browser, site_url, "notebooks/02_frequency_response.html", "notebook-02", 1, ".cell_output img")
    context, page, _, _ = _open(browser, site_url, "notebooks/02_frequency_response.html", 1280, 720)
    try:
        outputs = page.locator(".cell_output").all_inner_texts()
        assert not [text for text in outputs if text.lstrip().startswith(("VBox(", "HBox(", "Output("))]
    finally:
        context.close()


def test_every_public_name_has_an_api_page():
    if not (SITE / "index.html").exists():
        pytest.skip(f"the documentation site is not built ({SITE}): run make docs first")
    names = [f"qcsep.{name}" for name in qcsep.__all__]
    names += [f"qcsep.plots.{name}" for name in plots.__all__] + [f"qcsep.widgets.{name}" for name in widgets.__all__]
    missing = [
        name
        for name in names
        if not (SITE / "api" / "generated" / f"{name}.html").exists()
        and f'id="{name}"' not in (SITE / "api" / "generated" / f"{name.rsplit('.', 1)[0]}.html").read_text()
    ]
    assert not missing
