"""Start-up as a student feels it: ``import qcsep``, and each notebook's first figure on a fresh kernel.

1. ``import qcsep`` in a fresh interpreter (median of ``--repeat`` runs), against ``import numpy`` measured the
   same way in the same run (the floor every session pays).
2. For each notebook (default all): a fresh kernel (nbclient, as nbval) runs the cells top to bottom; the time
   from the first code cell's start to the end of the first cell that shows a figure (an image, an ipympl
   canvas or a panel). The numba kernels must be compiled already (``tools/compile_kernels.py``).

Goals: ``import qcsep`` < 1 s; every notebook's first figure < 3 s.

    .venv/bin/python bench/bench_startup.py [--notebook NAME ...] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
FIGURE_TYPES = ("image/png", "application/vnd.jupyter.widget-view+json", "image/svg+xml")


def import_seconds(module: str, repeat: int) -> list[float]:
    code = f"import time; t = time.perf_counter(); import {module}; print(time.perf_counter() - t)"
    return [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout) for _ in range(repeat)]


def first_figure_seconds(name: str) -> tuple[float, int]:
    """Seconds from the first code cell's start to the end of the first cell with a figure, and that cell's index."""
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(NOTEBOOKS)}})
    with client.setup_kernel():
        start = None
        for index, cell in enumerate(nb.cells):
            if cell.cell_type != "code":
                continue
            start = time.perf_counter() if start is None else start
            client.execute_cell(cell, index)
            if any(kind in output.get("data", {}) for output in cell.outputs for kind in FIGURE_TYPES):
                return time.perf_counter() - start, index
    return float("nan"), -1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--notebook", action="append", help="notebook in notebooks/ (repeatable; default all)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    base, ours = import_seconds("numpy", args.repeat), import_seconds("qcsep", args.repeat)
    print(
        f"import numpy (baseline) {statistics.median(base):.3f} s, import qcsep {statistics.median(ours):.3f} s (median of {args.repeat}; goal < 1 s)"
    )
    names = args.notebook or sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))
    for name in names:
        seconds, index = first_figure_seconds(name)
        verdict = "no figure" if index < 0 else ("ok" if seconds < 3.0 else "over 3 s")
        print(f"  {name:36s} first figure {seconds:6.2f} s (cell {index})  {verdict}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
