"""atlas_to_zarr never deletes what qcsep did not create, and says plainly when a store is not one it can use.

The empty path and the current folder are refused (zarr's ``mode="w"`` on '' emptied the working
directory); a new store is built under a temporary name and renamed into place, so it is whole or
absent; a dangling symlink, a foreign zarr group, a store holding only ``row_complete``, a missing
array and a corrupt chunk each end in a ``ValueError`` naming the store (a damaged one says how to
start over), with no warning on the way.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import qcsep

xr = pytest.importorskip("xarray")
zarr = pytest.importorskip("zarr")

GRID = dict(alpha=[2.0, 3.0], r=[0.3, 0.45], eps=8.0, xi=0.08, workers=1, progress=False)


def tree(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` with its content: what must survive untouched."""
    return {str(p.relative_to(folder)): p.read_text() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture
def user_folder(tmp_path, monkeypatch):
    """A working directory holding the user's own files and folders."""
    (tmp_path / "thesis").mkdir()
    (tmp_path / "thesis" / "chapter1.tex").write_text("years of work")
    (tmp_path / "notes.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("store", ["", " ", ".", "./", Path("."), "thesis/..", ".."])
def test_the_current_folder_and_above_are_refused_and_nothing_is_deleted(user_folder, store):
    before = tree(user_folder)
    with pytest.raises(ValueError, match="^store "):
        qcsep.atlas_to_zarr(store, **GRID)
    assert tree(user_folder) == before
    assert sorted(p.name for p in user_folder.iterdir()) == ["notes.txt", "thesis"]


def test_a_folder_with_the_users_files_is_refused_untouched(user_folder):
    before = tree(user_folder)
    with pytest.raises(ValueError, match="is not a zarr store"):
        qcsep.atlas_to_zarr("thesis", **GRID)
    assert tree(user_folder) == before


def test_a_new_store_is_complete_and_leaves_no_temporary_folder(tmp_path):
    ds = qcsep.atlas_to_zarr(tmp_path / "a.zarr", **GRID)
    assert bool(ds.row_complete.all())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.zarr"]


def test_missing_parent_folders_are_made(tmp_path):
    ds = qcsep.atlas_to_zarr(tmp_path / "runs" / "today" / "a.zarr", **GRID)
    assert bool(ds.row_complete.all())
    assert sorted(p.name for p in (tmp_path / "runs" / "today").iterdir()) == ["a.zarr"]


def test_a_store_under_a_file_is_refused_naming_the_store(tmp_path):
    (tmp_path / "plain").write_text("a file")
    with pytest.raises(ValueError, match="^store .*cannot be made"):
        qcsep.atlas_to_zarr(tmp_path / "plain" / "a.zarr", **GRID)
    assert (tmp_path / "plain").read_text() == "a file"


def test_an_empty_folder_becomes_the_store(tmp_path):
    (tmp_path / "empty.zarr").mkdir()
    ds = qcsep.atlas_to_zarr(tmp_path / "empty.zarr", **GRID)
    assert dict(ds.sizes) == {"eps": 1, "xi": 1, "alpha": 2, "r": 2}


def test_a_failed_set_up_leaves_no_store(tmp_path, monkeypatch):
    # Ctrl-C (or any failure) while the store's metadata are written: no half-made store is left
    # (a later call would take it for a partly written atlas).
    real = xr.Dataset.to_zarr

    def interrupted(self, *args, **kwargs):
        if kwargs.get("compute") is False:
            real(self, *args, **kwargs)
            raise KeyboardInterrupt
        return real(self, *args, **kwargs)

    monkeypatch.setattr(xr.Dataset, "to_zarr", interrupted)
    with pytest.raises(KeyboardInterrupt):
        qcsep.atlas_to_zarr(tmp_path / "a.zarr", **GRID)
    assert list(tmp_path.iterdir()) == []


def test_a_dangling_symlink_is_refused_and_left(tmp_path):
    link = tmp_path / "atlas.zarr"
    link.symlink_to(tmp_path / "nowhere")
    with pytest.raises(ValueError, match="symlink to nothing"):
        qcsep.atlas_to_zarr(link, **GRID)
    assert link.is_symlink() and not (tmp_path / "nowhere").exists()


def test_a_file_is_refused_untouched(tmp_path):
    path = tmp_path / "atlas.zarr"
    path.write_text("not a store")
    with pytest.raises(ValueError, match="is not a zarr store"):
        qcsep.atlas_to_zarr(path, **GRID)
    assert path.read_text() == "not a store"


def test_a_foreign_zarr_group_is_refused_without_a_warning(tmp_path):
    # pytest turns warnings into errors: xarray's consolidated-metadata RuntimeWarning would fail here.
    store = tmp_path / "foreign.zarr"
    group = zarr.open_group(store, mode="w", zarr_format=2)
    group.create_array("x", shape=(3,), dtype="f8")
    with pytest.raises(ValueError, match="not a qcsep atlas"):
        qcsep.atlas_to_zarr(store, **GRID)
    assert "x" in zarr.open_group(store, mode="r")


def test_a_store_holding_only_row_complete_is_refused(tmp_path):
    store = tmp_path / "only.zarr"
    xr.Dataset({"row_complete": (("eps", "xi", "alpha"), np.zeros((1, 1, 2), dtype=bool))}).to_zarr(store, zarr_format=2)
    with pytest.raises(ValueError, match="^store .* not a qcsep atlas"):
        qcsep.atlas_to_zarr(store, **GRID)


@pytest.fixture
def finished_store(tmp_path):
    store = tmp_path / "done.zarr"
    qcsep.atlas_to_zarr(store, **GRID)
    return store


def test_a_qcsep_store_reduced_to_row_complete_is_damaged(finished_store):
    for folder in finished_store.iterdir():
        if folder.is_dir() and folder.name != "row_complete":
            shutil.rmtree(folder)
    with pytest.raises(ValueError, match="is a damaged qcsep atlas .* to start over, delete it"):
        qcsep.atlas_to_zarr(finished_store, **GRID)


def test_a_missing_variable_is_damaged(finished_store):
    shutil.rmtree(finished_store / "up_max_xt")
    with pytest.raises(ValueError, match=r"damaged qcsep atlas \(up_max_xt missing\)"):
        qcsep.atlas_to_zarr(finished_store, **GRID)


def test_a_corrupt_row_complete_chunk_is_damaged(finished_store):
    chunks = [p for p in (finished_store / "row_complete").iterdir() if not p.name.startswith(".")]
    assert chunks
    for chunk in chunks:
        chunk.write_bytes(b"not a blosc frame")
    with pytest.raises(ValueError, match="damaged qcsep atlas .*row_complete cannot be read"):
        qcsep.atlas_to_zarr(finished_store, **GRID)


def test_a_store_resumes_through_a_symlink_to_it(finished_store, tmp_path):
    link = tmp_path / "link.zarr"
    link.symlink_to(finished_store)
    ds = qcsep.atlas_to_zarr(link, **GRID)
    assert bool(ds.row_complete.all())
    assert link.is_symlink()


def test_the_cli_refuses_an_empty_out_and_the_current_folder(user_folder):
    from qcsep.cli.figures import main

    before = tree(user_folder)
    args = ["atlas", "--alpha", "3", "--r", "0.5", "--eps", "8", "--xi", "0.1", "--workers", "1", "--no-progress"]
    with pytest.raises(SystemExit) as stop:
        main([*args, "--out", ""])
    assert stop.value.code == 2
    assert main([*args, "--out", "."]) == 2
    assert main([*args, "--out", os.getcwd()]) == 2
    assert tree(user_folder) == before
