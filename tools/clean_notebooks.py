"""Keep the stored notebooks clean: no output except in cells tagged ``nbval-check-output``.

JupyterLab's autosave writes every output into the notebook it saves; committed, that breaks the
rule that notebooks are stored without outputs (and bloats diffs with images and widget state).
This tool strips what does not belong without re-executing anything (``tools/execute_notebooks.py``
re-executes and stores from scratch):

    .venv/bin/python tools/clean_notebooks.py notebooks/*.ipynb          # fix in place
    .venv/bin/python tools/clean_notebooks.py --check notebooks/*.ipynb  # list what is stray; exit 1 if any

The test suite runs the check (tests/test_stored_notebooks.py), so a notebook saved from Lab with its
outputs fails CI with the fix command in the message.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

CHECKED_TAG = "nbval-check-output"


def _checked(cell: dict) -> bool:
    return CHECKED_TAG in cell.get("metadata", {}).get("tags", [])


def stray_outputs(notebook: dict) -> list[str]:
    """What a stored notebook holds that it should not: one line per problem (empty when clean)."""
    problems = []
    for index, cell in enumerate(notebook.get("cells", [])):
        if cell.get("cell_type") != "code" or _checked(cell):
            continue
        if cell.get("outputs"):
            problems.append(f"cell {index}: {len(cell['outputs'])} stored output(s)")
        if cell.get("execution_count") is not None:
            problems.append(f"cell {index}: execution count {cell['execution_count']}")
        if "execution" in cell.get("metadata", {}):
            problems.append(f"cell {index}: execution timing metadata")
    if "widgets" in notebook.get("metadata", {}):
        problems.append("notebook metadata: saved widget state")
    return problems


def clean(notebook: dict) -> dict:
    """``notebook`` without the outputs, execution counts and widget state :func:`stray_outputs` reports."""
    notebook = json.loads(json.dumps(notebook))
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") != "code" or _checked(cell):
            continue
        cell["outputs"] = []
        cell["execution_count"] = None
        cell.get("metadata", {}).pop("execution", None)
    notebook.get("metadata", {}).pop("widgets", None)
    return notebook


def main(argv: list[str]) -> int:
    check = "--check" in argv
    paths = [Path(a) for a in argv if a != "--check"]
    dirty = []
    for path in paths:
        notebook = json.loads(path.read_text(encoding="utf-8"))
        problems = stray_outputs(notebook)
        if not problems:
            continue
        dirty.append(path)
        if check:
            print(f"{path}: " + "; ".join(problems))
        else:
            # nbformat's own layout (indent 1, a final newline), so a cleaned file diffs only where it changed.
            path.write_text(json.dumps(clean(notebook), indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
            print(f"cleaned {path}")
    if check and dirty:
        print("fix: .venv/bin/python tools/clean_notebooks.py " + " ".join(str(p) for p in dirty))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
