"""Execute notebooks on a fresh kernel and store them clean.

Only cells tagged ``nbval-check-output`` (cell metadata, invisible to students) keep their
(stdout) output, with execution counts 1, 2, ... so that nbval compares them and diffs stay
small; every other cell is stored without output, solution cells (tag ``solution``) included. Run after editing a notebook:

    .venv/bin/python tools/execute_notebooks.py notebooks/0*.ipynb
"""

import sys
import time
from pathlib import Path

import nbformat as nbf
from nbclient import NotebookClient

from qcsep._files import write_atomically


def execute_and_strip(path: Path) -> float:
    nb = nbf.read(path, as_version=4)
    start = time.time()
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
    count = 0
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        cell.metadata.pop("execution", None)
        tags = cell.metadata.get("tags", [])
        if "nbval-check-output" in tags or cell.source.startswith("# NBVAL_CHECK_OUTPUT"):
            if "solution" in tags:
                raise SystemExit(f"{path}: a solution cell cannot be checked (its output would show the answer):\n{cell.source}")
            if not cell.outputs or any(o.output_type != "stream" or o.name != "stdout" for o in cell.outputs):
                raise SystemExit(f"{path}: a nbval-check-output cell must print to stdout only:\n{cell.source}")
            count += 1
            cell.execution_count = count
        else:
            cell.outputs = []
            cell.execution_count = None
    nb.metadata.pop("widgets", None)  # widget state is not reproducible and not needed
    # As nbformat.write stores it (a final newline), through a temporary file renamed into place.
    text = nbf.writes(nb)
    write_atomically(path, text if text.endswith("\n") else text + "\n")
    return time.time() - start


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        print(f"{arg}: {execute_and_strip(Path(arg)):.1f} s")
