"""Stored notebooks stay clean: outputs only where nbval compares them (cells tagged ``nbval-check-output``).

JupyterLab's autosave writes outputs into the tracked notebooks; this check fails on them and names the
one-line fix (``tools/clean_notebooks.py``), which is itself checked on a dirtied copy.
"""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
TOOL = ROOT / "tools" / "clean_notebooks.py"


def _tool():
    spec = importlib.util.spec_from_file_location("clean_notebooks", TOOL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_notebook_has_no_stray_outputs(path):
    notebook = json.loads(path.read_text(encoding="utf-8"))
    problems = _tool().stray_outputs(notebook)
    assert not problems, (
        f"{path.name} was saved with outputs ({'; '.join(problems)}); fix: .venv/bin/python tools/clean_notebooks.py notebooks/{path.name}"
    )
    checked = [c for c in notebook["cells"] if c["cell_type"] == "code" and "nbval-check-output" in c["metadata"].get("tags", [])]
    # nbval compares these outputs, so each keeps one, numbered 1, 2, ... as tools/execute_notebooks.py stores them.
    assert [c["execution_count"] for c in checked] == list(range(1, len(checked) + 1)), path.name
    assert all(c["outputs"] for c in checked), path.name


def test_gitignore_keeps_generated_folders_out():
    ignored = {line.strip().rstrip("/") for line in (ROOT / ".gitignore").read_text().splitlines()}
    assert {"student", "figures", ".ipynb_checkpoints"} <= ignored


def test_clean_tool_check_fails_on_a_lab_saved_notebook_and_fixes_it(tmp_path):
    source = ROOT / "notebooks" / "00_index.ipynb"
    notebook = json.loads(source.read_text(encoding="utf-8"))
    # What Lab's autosave writes after Run All: outputs and counts on every cell, the widget state.
    code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    plain = {
        "cell_type": "code",
        "id": "stray",
        "metadata": {},
        "execution_count": 7,
        "source": ["1 + 1"],
        "outputs": [{"output_type": "execute_result", "execution_count": 7, "metadata": {}, "data": {"text/plain": ["2"]}}],
    }
    notebook["cells"].append(plain)
    notebook["metadata"]["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}
    dirty = tmp_path / "00_index.ipynb"
    dirty.write_text(json.dumps(notebook, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")

    check = subprocess.run([sys.executable, str(TOOL), "--check", str(dirty)], capture_output=True, text=True)
    assert check.returncode == 1
    assert "execution count 7" in check.stdout and "widget state" in check.stdout
    assert f"fix: .venv/bin/python tools/clean_notebooks.py {dirty}" in check.stdout

    subprocess.run([sys.executable, str(TOOL), str(dirty)], check=True, capture_output=True)
    cleaned = json.loads(dirty.read_text(encoding="utf-8"))
    assert cleaned["cells"][-1]["outputs"] == [] and cleaned["cells"][-1]["execution_count"] is None
    assert "widgets" not in cleaned["metadata"]
    # The checked cells keep what nbval compares, untouched.
    assert [c for c in cleaned["cells"] if c["cell_type"] == "code"][: len(code)] == code
    assert subprocess.run([sys.executable, str(TOOL), "--check", str(dirty)], capture_output=True).returncode == 0
    # Cleaning the clean file changes nothing (same bytes as the stored notebook plus the stripped cell).
    assert dirty.read_text(encoding="utf-8").startswith(source.read_text(encoding="utf-8")[:200])


def _private_uses(source: str) -> list[str]:
    """qcsep names a notebook reaches that are not public: an underscore module or name on the way."""
    import ast

    tree = ast.parse("\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines()))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "qcsep":
            parts = node.module.split(".") + [alias.name for alias in node.names]
            found += [node.module] if any(p.startswith("_") and not p.startswith("__") for p in parts) else []
        elif isinstance(node, ast.Import):
            found += [a.name for a in node.names if a.name.startswith("qcsep") and any(p.startswith("_") for p in a.name.split("."))]
        elif isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
            chain = node
            while isinstance(chain, ast.Attribute):
                chain = chain.value
            if isinstance(chain, ast.Name) and chain.id in ("qcsep", "plots", "widgets", "paper"):
                found.append(ast.unparse(node))
    return found


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebooks_use_only_the_public_api(path):
    cells = [c for c in json.loads(path.read_text(encoding="utf-8"))["cells"] if c["cell_type"] == "code"]
    private = [use for c in cells for use in _private_uses("".join(c["source"]))]
    assert private == [], f"{path.name} reaches private names: {private}"


def test_the_public_api_check_sees_private_uses():
    assert _private_uses("from qcsep.switching import _propagator\nqcsep.plots._raster.x\nimport qcsep._validate") == [
        "qcsep.switching",
        "qcsep._validate",
        "qcsep.plots._raster",
    ]
    assert _private_uses("import qcsep\nqcsep.__version__\nfrom qcsep import plots") == []
