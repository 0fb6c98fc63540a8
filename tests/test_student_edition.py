"""The student edition: no solution cell, no output, and every notebook still runs (nbval)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from qcsep.cli import student

ROOT = Path(__file__).resolve().parents[1]


def _cells(path):
    return json.loads(Path(path).read_text(encoding="utf-8"))["cells"]


def test_instructor_edition_has_solutions_without_stored_output():
    solutions = [(p.name, c) for p in sorted((ROOT / "notebooks").glob("*.ipynb")) for c in _cells(p) if "solution" in c["metadata"].get("tags", [])]
    assert len({name for name, _ in solutions}) >= 7  # notebooks 02-07 and 10
    for name, cell in solutions:
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [], name
            assert cell["metadata"].get("jupyter", {}).get("source_hidden"), name
            source = "".join(cell["source"])
            assert "\nwith capture_output() as solution_" in source, name  # Run All prints no answer ...
            assert "%%capture" not in source, name  # ... and an error still fails the run (%%capture would swallow it)
        else:
            assert "".join(cell["source"]).lstrip().startswith("<details><summary>Solution"), name


def test_student_edition_drops_solutions_and_outputs(tmp_path):
    written = student.write_student_edition(tmp_path)
    sources = sorted((ROOT / "notebooks").glob("*.ipynb"))
    assert [p.name for p in written] == [p.name for p in sources]
    for src, dest in zip(sources, written):
        before, after = _cells(src), _cells(dest)
        kept = [c for c in before if not {"solution", "instructor"} & set(c["metadata"].get("tags", []))]
        assert [c["source"] for c in after] == [c["source"] for c in kept]
        assert all(c.get("outputs", []) == [] for c in after)
        text = ["".join(c["source"]).lstrip() for c in after if c["cell_type"] == "code" or "Solution</summary>" in "".join(c["source"])]
        assert not any(t.startswith("<details><summary>Solution") or "capture_output() as solution_" in t for t in text), dest.name


def test_student_index_gives_no_advice_about_solutions_it_does_not_have(tmp_path):
    student.write_student_edition(tmp_path)
    text = (tmp_path / "00_index.ipynb").read_text(encoding="utf-8")
    assert "solution_N.show()" not in text and "capture_output" not in text
    # The instructor edition keeps the advice and lists the notebooks with solutions, every one of them:
    # the list printed in the stored index (nbval re-checks it) against a scan of the cells written here.
    source = _cells(ROOT / "notebooks" / "00_index.ipynb")
    assert any("solution_N.show()" in "".join(c["source"]) for c in source if "instructor" in c["metadata"].get("tags", []))
    printed = "".join("".join(o.get("text", "")) for c in source if "instructor" in c["metadata"].get("tags", []) for o in c.get("outputs", []))
    scanned = [p.name for p in sorted((ROOT / "notebooks").glob("*.ipynb")) if any("solution" in c["metadata"].get("tags", []) for c in _cells(p))]
    assert printed.strip() == ", ".join(scanned)
    assert "12_true_separation_map.ipynb" in scanned


def test_student_edition_rejects_bad_folders(tmp_path):
    with pytest.raises(ValueError, match="notebooks = .* holds no"):
        student.write_student_edition(tmp_path / "out", notebooks=tmp_path)
    with pytest.raises(ValueError, match="out = .* source folder"):
        student.write_student_edition(ROOT / "notebooks")


@pytest.mark.slow
def test_student_edition_runs_under_nbval(tmp_path):
    out = tmp_path / "student"
    student.write_student_edition(out)
    (tmp_path / "pytest.ini").write_text("[pytest]\n")
    # A notebook without solution cells has in the student edition the very code cells it has in
    # notebooks/, which nbval runs in this suite already: checked here, and only the notebooks that
    # lose solutions run again (it keeps CI under 20 minutes).
    changed = []
    for path in sorted(out.glob("*.ipynb")):
        source = nbformat.read(ROOT / "notebooks" / path.name, as_version=4)
        if any({"solution", "instructor"} & set(cell.metadata.get("tags", [])) for cell in source.cells):
            changed.append(str(path))
        else:
            code = [c.source for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
            assert code == [c.source for c in source.cells if c.cell_type == "code"], path.name
    assert len(changed) >= 8  # 02-07, 10, 12 have exercises with solutions; 00 loses its instructor section
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "--nbval-lax",
            "--nbval-current-env",
            "-c",
            str(tmp_path / "pytest.ini"),
            "--rootdir",
            str(tmp_path),
            *changed,
        ],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=1200,
    )
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-2000:]
    assert " passed" in result.stdout and "failed" not in result.stdout
