"""Every file qcsep writes goes to a temporary file in its folder and is renamed into place.

So a planted symlink is replaced (its target untouched), a failed write leaves the old file and no
temporary one, and the student edition, the figures command and ``figure.savefig`` all share the
one helper (:func:`qcsep._files.write_atomically`).
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from qcsep._files import create_directory_atomically, write_atomically

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}


def plant_symlink(folder: Path, name: str) -> tuple[Path, Path]:
    """A file outside ``folder`` and a symlink to it at ``folder / name``."""
    target = folder.parent / f"victim-of-{name}"
    target.write_text("the user's own file")
    link = folder / name
    link.symlink_to(target)
    return link, target


def test_a_symlink_is_replaced_and_its_target_untouched(tmp_path):
    link, target = plant_symlink(tmp_path, "out.txt")
    write_atomically(link, "new content\n")
    assert target.read_text() == "the user's own file"
    assert not link.is_symlink() and link.read_text() == "new content\n"


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "data.bin"
    path.write_bytes(b"old")

    def fail_half_way(handle):
        handle.write(b"half of the new")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        write_atomically(path, fail_half_way)
    assert path.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.bin"]


def test_the_written_file_has_ordinary_permissions(tmp_path):
    mask = os.umask(0o022)
    try:
        path = write_atomically(tmp_path / "f.txt", b"x")
    finally:
        os.umask(mask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644  # not mkstemp's private 0o600


def test_a_new_folder_appears_whole_and_an_existing_one_is_left_alone(tmp_path):
    made = create_directory_atomically(tmp_path / "new", lambda d: (d / "a.txt").write_text("a"))
    assert (made / "a.txt").read_text() == "a"
    keep = tmp_path / "keep"
    keep.mkdir()
    (keep / "mine.txt").write_text("mine")
    with pytest.raises(FileExistsError):
        create_directory_atomically(keep, lambda d: (d / "a.txt").write_text("a"))
    assert sorted(p.name for p in keep.iterdir()) == ["mine.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep", "new"]  # no temporary folder left

    def fail(folder):
        (folder / "part").write_text("p")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        create_directory_atomically(tmp_path / "never", fail)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep", "new"]


def test_the_student_edition_replaces_a_planted_symlink(tmp_path):
    out = tmp_path / "student"
    out.mkdir()
    link, target = plant_symlink(out, "00_index.ipynb")
    result = subprocess.run(
        [sys.executable, "-m", "qcsep", "student", "--out", str(out)], capture_output=True, text=True, env=ENV, cwd=tmp_path, timeout=300
    )
    assert result.returncode == 0, result.stderr
    assert target.read_text() == "the user's own file"
    assert not link.is_symlink()
    assert json.loads(link.read_text())["nbformat"] == 4
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary file left


def test_write_student_edition_through_the_api_replaces_a_symlink(tmp_path):
    from qcsep.cli.student import write_student_edition

    source = tmp_path / "instructor"
    source.mkdir()
    notebook = {"cells": [{"cell_type": "markdown", "metadata": {}, "source": "hi"}], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    (source / "01_a.ipynb").write_text(json.dumps(notebook))
    out = tmp_path / "out"
    out.mkdir()
    link, target = plant_symlink(out, "01_a.ipynb")
    write_student_edition(out, source)
    assert target.read_text() == "the user's own file"
    assert json.loads(link.read_text())["cells"][0]["source"] == "hi"


def test_figure_savefig_replaces_a_planted_symlink(tmp_path):
    from qcsep.plots import separation_boundary_figure

    fig = separation_boundary_figure(figsize=(4, 3), n_points=61)
    link, target = plant_symlink(tmp_path, "fig.svg")
    fig.savefig(link)
    assert target.read_text() == "the user's own file"
    assert not link.is_symlink() and link.read_text().lstrip().startswith("<?xml")
    fig.savefig(tmp_path / "noext", dpi=30)  # no extension: matplotlib's default format, its extension added
    assert (tmp_path / "noext.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig.svg", "noext.png"]
