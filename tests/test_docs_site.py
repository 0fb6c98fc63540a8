"""The documentation site's own machinery: the internal-link check, the course's notebook list, the static
snapshot a panel adds for a static page, and a page for every public name.

The site itself (built by ``make docs``) is opened in a real browser by tests/browser/test_site_in_browser.py.
"""

from __future__ import annotations

import base64
import importlib.util
import io
import json
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

import qcsep
from qcsep import widgets
from qcsep.widgets import display as _display

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"


def _load(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


links = _load(REPO / "tools" / "check_docs_links.py", "check_docs_links")


# --- the internal-link check ---------------------------------------------------------------------------
def test_link_check_finds_each_kind_of_broken_link_and_nothing_else(tmp_path):
    site = tmp_path / "html"
    (site / "sub").mkdir(parents=True)
    (site / "_static").mkdir()
    (site / "index.html").write_text(
        '<a href="sub/page.html#part">ok</a> <a href="#top" id="top">self</a> <img src="img.png">'
        '<a href="https://example.org/x.html">external, not fetched</a> <a href="missing.html">missing</a>'
        '<a href="sub/page.html#nowhere">bad anchor</a> <a href="../outside.html">outside</a>'
        '<a href="sub/">a folder, served as its index.html</a>'
    )
    (site / "img.png").write_bytes(b"\x89PNG")
    (site / "sub" / "page.html").write_text(
        '<h2 id="part">Part</h2><a name="old">legacy anchor</a><a href="../index.html#top">up</a><script src="../_static/x.js"></script>'
    )
    (site / "sub" / "index.html").write_text("<p>folder index</p>")
    (site / "_static" / "template.html").write_text('<link href="{{ pathto(x) }}">')  # theme fragment: skipped
    (tmp_path / "outside.html").write_text("<p>not part of the site</p>")
    assert links.broken_links(site) == [
        "index.html: missing.html (no such file)",
        "index.html: sub/page.html#nowhere (no anchor #nowhere)",
        "index.html: ../outside.html (outside the site)",
        "sub/page.html: ../_static/x.js (no such file)",
    ]


def test_link_check_command_fails_without_a_site_and_on_a_broken_link(tmp_path):
    command = [sys.executable, str(REPO / "tools" / "check_docs_links.py"), str(tmp_path)]
    missing = subprocess.run(command, capture_output=True, text=True, check=False)
    assert missing.returncode == 1 and "no index.html" in missing.stdout
    (tmp_path / "index.html").write_text('<a href="gone.html">gone</a>')
    broken = subprocess.run(command, capture_output=True, text=True, check=False)
    assert broken.returncode == 1 and "index.html: gone.html (no such file)" in broken.stdout
    (tmp_path / "gone.html").write_text("<p>here</p>")
    fixed = subprocess.run(command, capture_output=True, text=True, check=False)
    assert fixed.returncode == 0 and "0 broken internal links" in fixed.stdout


# --- the course is every notebook, not a list ------------------------------------------------------------
def test_the_course_lists_notebooks_by_glob():
    course = (DOCS / "course.md").read_text()
    assert ":glob:" in course and "notebooks/*" in course
    assert "01_model" not in course  # no notebook named: a new one joins the course by itself


def _notebook(markdown: str) -> dict:
    return {"cells": [{"cell_type": "markdown", "id": "a", "metadata": {}, "source": markdown}], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}


@pytest.mark.parametrize("slug", [None, "someone/qcsep"])
def test_copy_notebooks_copies_every_notebook_and_fixes_the_binder_badge(tmp_path, monkeypatch, slug):
    course = _load(DOCS / "_ext" / "qcsep_course.py", "qcsep_course_under_test")
    root, docs = tmp_path / "repo", tmp_path / "repo" / "docs"
    (root / "notebooks").mkdir(parents=True)
    docs.mkdir()
    badge = (
        "Intro. [![Binder](https://mybinder.org/badge_logo.svg)](https://mybinder.org/v2/gh/OWNER/qcsep/HEAD?"
        "urlpath=lab/tree/notebooks/00_index.ipynb) &nbsp; or locally: `make lab`."
    )
    (root / "notebooks" / "00_index.ipynb").write_text(json.dumps(_notebook(badge)))
    (root / "notebooks" / "14_new.ipynb").write_text(json.dumps(_notebook("# A new notebook")))
    (docs / "notebooks").mkdir()
    (docs / "notebooks" / "07_deleted.ipynb").write_text("{}")
    monkeypatch.setattr(course, "ROOT", root)
    monkeypatch.setattr(course, "DOCS", docs)
    monkeypatch.setattr(course, "GITHUB_SLUG", slug)
    monkeypatch.setattr(course, "EXECUTE", False)  # executing is the site build's (make docs) to show
    course.copy_notebooks(None)
    assert sorted(p.name for p in (docs / "notebooks").iterdir()) == ["00_index.ipynb", "14_new.ipynb"]
    text = json.loads((docs / "notebooks" / "00_index.ipynb").read_text())["cells"][0]["source"]
    if slug is None:
        assert text == "Intro. Locally: `make lab`."
    else:
        assert "https://mybinder.org/v2/gh/someone/qcsep/HEAD?urlpath=lab/tree/notebooks/00_index.ipynb" in text
        assert "OWNER" not in text


# --- the static snapshot of a panel ----------------------------------------------------------------------
def _height(png: bytes) -> int:
    return mpimg.imread(io.BytesIO(png), format="png").shape[0]


def test_a_panel_shows_no_snapshot_unless_the_documentation_build_asks(monkeypatch):
    monkeypatch.delenv(_display.STATIC_SNAPSHOT_VARIABLE, raising=False)
    panel = widgets.frequency_response_panel(qcsep.Suspension(6, 4, 0.4), nonlinear=False)
    assert "image/png" not in panel._repr_mimebundle_()


@pytest.mark.slow
def test_a_panel_snapshot_stacks_its_figures_in_their_current_state(monkeypatch):
    monkeypatch.setenv(_display.STATIC_SNAPSHOT_VARIABLE, "1")
    panel = widgets.explorer_panel()
    bundle = panel._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle  # the live widget is still there
    png = base64.b64decode(bundle["image/png"])
    # One picture per figure, top to bottom: the height is the sum of the figures' own PNGs.
    assert _height(png) == sum(_height(fig._repr_png_()) for fig in panel.figures)


def test_the_snapshot_follows_the_sliders(monkeypatch):
    monkeypatch.setenv(_display.STATIC_SNAPSHOT_VARIABLE, "1")
    panel = widgets.frequency_response_panel(qcsep.Suspension(6, 4, 0.4), nonlinear=False)
    before = panel._repr_mimebundle_()["image/png"]
    panel.sliders["alpha"].value = 4.0
    panel.refresh()
    after = panel._repr_mimebundle_()["image/png"]
    assert after != before
    # The snapshot is the figure as it is now: its separation point moved to Fig. 3's S2 (r = 3.02689, the
    # printed eq. 5 at alpha = 4), and the picture is the figure's own.
    assert panel.figures[0].separation_points() == pytest.approx([3.02689], abs=1e-5)
    shown = mpimg.imread(io.BytesIO(base64.b64decode(after)), format="png")[..., :3]
    expected = mpimg.imread(io.BytesIO(panel.figures[0]._repr_png_()), format="png")[..., :3]
    assert shown.shape == expected.shape
    assert np.abs(shown - expected).max() <= 2 / 255
