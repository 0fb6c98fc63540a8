"""The course on the site: every ``notebooks/*.ipynb`` copied into ``docs/notebooks/`` and executed there.

A Sphinx extension of the qcsep documentation (``extensions`` in docs/conf.py). When the build starts it copies
each notebook of the repository into the site (so a new notebook joins the course by itself) and executes the
copies that are new or whose source changed, all at once in a pool of processes: one long notebook does not hold
up the others, and a second build re-executes only what changed. myst-nb then renders the stored outputs.

``QCSEP_DOCS_EXECUTE=0`` copies without executing (a quick look at the text); ``QCSEP_DOCS_WORKERS`` sets the
pool's size (default: one per core, at least two).
"""

from __future__ import annotations

import concurrent.futures
import hashlib
import json
import os
import re
import subprocess
import time
from pathlib import Path

from sphinx.util import logging

DOCS = Path(__file__).resolve().parents[1]
ROOT = DOCS.parent
EXECUTE = os.environ.get("QCSEP_DOCS_EXECUTE", "1") != "0"
EXECUTION_WORKERS = int(os.environ.get("QCSEP_DOCS_WORKERS", max(2, os.cpu_count() or 2)))


def github_slug() -> str | None:
    """``owner/name`` of the repository's GitHub remote ``origin``, or None (then no launch buttons)."""
    try:
        url = subprocess.run(
            ["git", "remote", "get-url", "origin"], cwd=ROOT, capture_output=True, text=True, check=False
        ).stdout.strip()
    except OSError:
        return None
    match = re.match(r"(?:https://github\.com/|git@github\.com:)([\w.-]+/[\w.-]+?)(?:\.git)?/?$", url)
    return match.group(1) if match else None


GITHUB_SLUG = github_slug()


# notebooks/00_index.ipynb carries a Binder badge with a placeholder owner (the repository's address is not known
# until it is published): on the site it points to the real repository, or is left out when none is known.
_BINDER_BADGE = re.compile(r"\[!\[Binder\]\([^)]*\)\]\(https://mybinder\.org/v2/gh/OWNER/qcsep/([^)]*)\)(?: &nbsp; or locally:)?")


def _site_copy(text: str) -> str:
    if GITHUB_SLUG:
        return _BINDER_BADGE.sub(lambda m: m.group(0).replace("OWNER/qcsep", GITHUB_SLUG), text)
    return _BINDER_BADGE.sub("Locally:", text)


def _source_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _execute(source: str, text: str, target: str) -> tuple[str, float]:
    """Run one notebook top to bottom on a fresh kernel (in the folder of its source, as in Lab); store it."""
    import nbclient
    import nbformat

    start = time.perf_counter()
    notebook = nbformat.reads(text, as_version=4)
    nbclient.NotebookClient(
        notebook, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(Path(source).parent)}}
    ).execute()
    notebook.metadata["qcsep_docs"] = {"source_sha256": _source_digest(text)}
    Path(target).write_text(nbformat.writes(notebook), encoding="utf-8")
    return Path(source).name, time.perf_counter() - start


def copy_notebooks(app) -> None:
    """Copy ``notebooks/*.ipynb`` into ``docs/notebooks/`` (the course) and execute the copies.

    Every notebook of the folder is taken, so a new one joins the course by itself. A copy is executed again only
    when its source changed (its metadata keeps the source's digest); the ones to execute run at once in a pool of
    ``EXECUTION_WORKERS`` processes, so one long notebook does not hold up the others. Copies of deleted notebooks
    are removed.
    """
    target = DOCS / "notebooks"
    target.mkdir(exist_ok=True)
    sources = {path.name: path for path in sorted((ROOT / "notebooks").glob("*.ipynb"))}
    for stale in target.glob("*.ipynb"):
        if stale.name not in sources:
            stale.unlink()
    jobs = []
    for name, source in sources.items():
        notebook = json.loads(source.read_text(encoding="utf-8"))
        for cell in notebook["cells"]:
            if cell["cell_type"] == "markdown":
                cell["source"] = _site_copy("".join(cell["source"]))
        text = json.dumps(notebook, indent=1, ensure_ascii=False) + "\n"
        copy = target / name
        if not EXECUTE:
            if not copy.exists() or copy.read_text(encoding="utf-8") != text:
                copy.write_text(text, encoding="utf-8")
            continue
        stored = json.loads(copy.read_text(encoding="utf-8")) if copy.exists() else {}
        if stored.get("metadata", {}).get("qcsep_docs", {}).get("source_sha256") != _source_digest(text):
            jobs.append((str(source), text, str(copy)))
    if not jobs:
        return
    logger = logging.getLogger("qcsep.docs")
    logger.info(f"executing {len(jobs)} notebooks, {EXECUTION_WORKERS} at a time")
    # The longest first (more code cells, more work), so the pool ends together.
    jobs.sort(key=lambda job: -job[1].count('"cell_type": "code"'))
    start = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(max_workers=EXECUTION_WORKERS) as pool:
        for name, seconds in pool.map(_execute, *zip(*jobs)):
            logger.info(f"executed {name} in {seconds:.1f} s")
    logger.info(f"executed {len(jobs)} notebooks in {time.perf_counter() - start:.1f} s")


def setup(app):
    app.connect("builder-inited", copy_notebooks)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
