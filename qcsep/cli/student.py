"""The student edition of the notebooks: solution cells removed, every output cleared.

A solution is a cell tagged ``solution`` (the collapsed *Solution* note and its hidden code cell); a cell
tagged ``instructor`` (advice on the solutions, such as the index's "For instructors" section) is dropped too,
since what it tells about solutions is not true of the student edition.
The notebooks are read and written as plain JSON (nbformat 4), so nothing beyond the standard
library is needed.
"""

from __future__ import annotations

import json
from pathlib import Path

from qcsep._files import write_atomically

#: The notebooks of a source checkout (``make student`` and ``python -m qcsep student`` read them).
NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"

SOLUTION_TAG = "solution"
INSTRUCTOR_TAG = "instructor"
#: Cells the student edition leaves out.
DROPPED_TAGS = frozenset({SOLUTION_TAG, INSTRUCTOR_TAG})


def _tags(cell: dict) -> list[str]:
    return cell.get("metadata", {}).get("tags", [])


def notebooks_with_solutions(notebooks: str | Path = NOTEBOOKS) -> list[str]:
    """The file names of the notebooks in ``notebooks`` that hold a solution cell, in name order.

    Read from the notebooks themselves (cells tagged ``solution``), so the index's list of exercises
    with solutions cannot go out of date.

    Parameters
    ----------
    notebooks : str or Path
        A folder of ``*.ipynb`` files (default: the ``notebooks/`` folder of this checkout).

    Returns
    -------
    list of str

    Examples
    --------
    >>> import json, tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> for name, tags in [("01_a.ipynb", []), ("02_b.ipynb", ["solution"])]:
    ...     _ = (folder / name).write_text(json.dumps({"cells": [{"cell_type": "code", "metadata": {"tags": tags}}]}))
    >>> notebooks_with_solutions(folder)
    ['02_b.ipynb']
    """
    names = []
    for path in sorted(Path(notebooks).glob("*.ipynb")):
        cells = json.loads(path.read_text(encoding="utf-8")).get("cells", [])
        if any(SOLUTION_TAG in _tags(cell) for cell in cells):
            names.append(path.name)
    return names


def student_notebook(notebook: dict) -> dict:
    """A copy of one notebook (nbformat-4 JSON) without solution and instructor cells and without any output.

    Parameters
    ----------
    notebook : dict
        The notebook as read by ``json.load``.

    Returns
    -------
    dict

    Examples
    --------
    >>> nb = {"cells": [{"cell_type": "code", "metadata": {"tags": ["solution"]}, "source": "print(42)", "outputs": [], "execution_count": 1},
    ...                 {"cell_type": "code", "metadata": {"tags": ["nbval-check-output"]}, "source": "print(1)",
    ...                  "outputs": [{"output_type": "stream", "name": "stdout", "text": "1\\n"}], "execution_count": 1}],
    ...       "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    >>> [(c["source"], c["outputs"], c["execution_count"]) for c in student_notebook(nb)["cells"]]
    [('print(1)', [], None)]
    """
    cells = []
    for cell in notebook["cells"]:
        if DROPPED_TAGS.intersection(_tags(cell)):
            continue
        cell = json.loads(json.dumps(cell))
        if cell["cell_type"] == "code":
            cell["outputs"] = []
            cell["execution_count"] = None
        cells.append(cell)
    out = {**notebook, "cells": cells, "metadata": {k: v for k, v in notebook.get("metadata", {}).items() if k != "widgets"}}
    return out


def write_student_edition(out: str | Path, notebooks: str | Path = NOTEBOOKS) -> list[Path]:
    """Write every ``*.ipynb`` of ``notebooks`` to ``out`` as :func:`student_notebook` makes it.

    Parameters
    ----------
    out : str or Path
        The folder to write (created if needed); must not be the source folder.
    notebooks : str or Path
        The instructor edition (default: the ``notebooks/`` folder of this checkout).

    Returns
    -------
    list of Path
        The notebooks written, in name order.

    Raises
    ------
    ValueError
        If ``notebooks`` holds no notebook, or ``out`` is the source folder.
    """
    source, target = Path(notebooks).resolve(), Path(out).resolve()
    paths = sorted(source.glob("*.ipynb"))
    if not paths:
        raise ValueError(f"notebooks = {str(source)!r} holds no *.ipynb file")
    if target == source:
        raise ValueError(f"out = {str(out)!r} is the source folder; the student edition must go elsewhere")
    target.mkdir(parents=True, exist_ok=True)
    written = []
    for path in paths:
        notebook = json.loads(path.read_text(encoding="utf-8"))
        dest = target / path.name
        # Through a temporary file renamed into place: a symlink planted at the name is replaced, never written through.
        write_atomically(dest, json.dumps(student_notebook(notebook), indent=1, ensure_ascii=False) + "\n")
        written.append(dest)
    return written


def main(argv: list[str] | None = None) -> int:
    """``python -m qcsep.cli.student --out DIR [--notebooks DIR]`` (``make student``)."""
    import argparse

    parser = argparse.ArgumentParser(
        prog="python -m qcsep.cli.student",
        description="Write the student edition of the notebooks: solution cells (tag 'solution') removed, every output cleared.",
    )
    parser.add_argument("--out", required=True, help="folder to write (created if needed)")
    parser.add_argument("--notebooks", default=str(NOTEBOOKS), help="the instructor edition (default: %(default)s)")
    args = parser.parse_args(argv)
    try:
        written = write_student_edition(args.out, args.notebooks)
    except ValueError as exc:
        parser.error(str(exc))
    print(f"wrote {len(written)} notebooks to {Path(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
