"""Sphinx configuration of the qcsep documentation (``make docs`` builds it into docs/_build/html).

Everything the build needs is installed from PyPI (``pip install -e '.[docs]'``); nothing is fetched while
building. The course is the repository's notebooks, copied into ``docs/notebooks/`` when the build starts
(every ``notebooks/*.ipynb``, so a new notebook joins the course without an edit here) and executed there by
the local extension docs/_ext/qcsep_course.py.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path


DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(DOCS / "_ext"))

import qcsep  # noqa: E402  (after the path, so the checkout is documented, not an installed copy)
from qcsep_course import EXECUTE, GITHUB_SLUG  # noqa: E402  (docs/_ext/qcsep_course.py: the course notebooks)

project = "qcsep"
author = "the qcsep developers"
copyright = "the qcsep developers, MIT licence"
release = version = qcsep.__version__

extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc", "sphinx.ext.mathjax", "qcsep_course", "qcsep_figures"]

exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints", "img/README*"]
templates_path = ["_templates"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}

# --- API reference: autosummary over each package's __all__ (a new public name appears by itself) ---
autosummary_generate = True
autosummary_ignore_module_all = False  # respect __all__: exactly the public names, imported ones included
autosummary_imported_members = True
autodoc_default_options = {"members": False}
autodoc_typehints = "none"  # numpydoc's Parameters section already gives the types
numpydoc_show_class_members = False  # the class template lists members itself (one table, no duplicates)
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# --- the course and the pages with code cells ---
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
# The course notebooks are executed by qcsep_course (all of them at once, in a pool, and only those whose
# source changed since the last build); myst-nb then renders the stored outputs. It executes the pages written
# as text notebooks (getting-started, design-notes, designers) itself.
nb_execution_mode = "force" if EXECUTE else "off"
nb_execution_excludepatterns = ["notebooks/*"]
nb_execution_timeout = 900
nb_execution_raise_on_error = True  # a notebook that fails fails the build
nb_execution_show_tb = True
nb_merge_streams = True
# An executed ipympl figure carries a widget view, a PNG and HTML. The widget view needs widget JavaScript
# from a CDN at view time (nothing shows offline); its PNG is the figure in its final state, so a static page
# shows that, and a widget with no static form (a slider box) shows nothing instead of its Python repr.
nb_mime_priority_overrides = [("html", "application/vnd.jupyter.widget-view+json", None), ("html", "image/png", 1)]
nb_render_markdown_format = "myst"
nb_ipywidgets_js: dict = {}  # widget views are not rendered (above), so no widget JavaScript is loaded
# The kernels inherit this: a slider panel's display then also carries a PNG of its figures in their final state
# (qcsep.widgets.display.with_static_snapshot), which the static page shows in place of the live widget.
os.environ["QCSEP_STATIC_SNAPSHOTS"] = "1"

# --- HTML ---
html_theme = "pydata_sphinx_theme"
html_title = "qcsep"
html_static_path = ["_static"]
html_css_files = ["qcsep.css"]
html_show_sourcelink = False
# Pages without children have nothing to list in the left sidebar: no empty "Section Navigation" there.
html_sidebars = {
    page: [] for page in ("index", "getting-started", "instructors", "designers", "design-notes", "architecture", "benchmarks", "contributing")
}
html_last_updated_fmt = None


html_context = {"github_slug": GITHUB_SLUG}
html_theme_options = {
    "navigation_with_keys": False,
    "header_links_before_dropdown": 5,
    "show_prev_next": True,
    "footer_start": ["copyright"],
    "footer_end": [],
    "secondary_sidebar_items": {"**": ["page-toc"]},
}
if GITHUB_SLUG:  # a Binder launch button on each notebook page, only where the repository is known
    html_theme_options["secondary_sidebar_items"]["notebooks/*"] = ["binder-launch", "page-toc"]
    html_theme_options["icon_links"] = [{"name": "GitHub", "url": f"https://github.com/{GITHUB_SLUG}", "icon": "fa-brands fa-github"}]


# Docstrings write absolute values as plain text, |Xt/Y0|, which reST would read as a substitution reference.
# Escape every bar in prose; leave literals (``...``, `...`, roles), doctests and tables alone.
_LITERAL = re.compile(r"(``.*?``|:\w+:`[^`]*`|`[^`]*`)")


def escape_bars(app, what, name, obj, options, lines: list[str]) -> None:
    in_doctest = False
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        if stripped.startswith(">>>"):
            in_doctest = True
        elif not stripped:
            in_doctest = False
        grid_table = stripped.startswith(("+-", "+=")) or (stripped.startswith("| ") and stripped.endswith(" |"))
        if in_doctest or "|" not in line or grid_table:
            continue
        parts = _LITERAL.split(line)
        lines[i] = "".join(part if k % 2 else part.replace("|", "\\|") for k, part in enumerate(parts))


def setup(app):
    app.connect("autodoc-process-docstring", escape_bars)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
