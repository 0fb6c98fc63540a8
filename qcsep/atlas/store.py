"""The atlas's zarr store: which paths may hold one, creating it whole or not at all, opening a partly written
one to resume, and saying "damaged" (and how to start over) for a store that cannot be read.

Used by :func:`qcsep.atlas_to_zarr`; every check names the store and what is wrong with it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from qcsep._files import create_directory_atomically

#: The atlas's dimensions, in order (the same tuple as ``qcsep.atlas.DIMS``).
DIMS = ("eps", "xi", "alpha", "r")
# Format 2 with consolidated metadata: read by every zarr implementation, and xarray.open_zarr
# opens it without a fallback warning (format 3 has no consolidated metadata in its spec yet).
ZARR_FORMAT = 2
#: The ``title`` attribute of every store qcsep writes: what tells a qcsep atlas from another zarr group.
TITLE = "qcsep nonlinear separation atlas"


def check_store(store):
    """A path store as a checked ``str``; any other zarr store as it is.

    A path is refused when writing a store there could touch what is not qcsep's: the empty path
    and the current folder or one above it (a store *is* a folder: zarr would have written, and
    once emptied, the folder itself), a file, or a symlink to nothing.
    """
    if not isinstance(store, (str, os.PathLike)):
        return store
    text = os.fsdecode(os.fspath(store))
    if not text.strip():
        raise ValueError("store must name a folder for the atlas (e.g. 'atlas.zarr'); got an empty path, which means the current folder")
    path = Path(text)
    try:
        here, where = Path.cwd().resolve(), path.resolve()
    except OSError:  # a symlink loop, or a folder deleted under the process
        raise ValueError(f"store {text!r} cannot be resolved to a folder; use another path") from None
    if here == where or where in here.parents:
        raise ValueError(f"store {text!r} is the current folder or one above it; name a folder for the atlas inside it (e.g. 'atlas.zarr')")
    if path.is_symlink() and not path.exists():
        raise ValueError(f"store {text!r} is a symlink to nothing ({os.readlink(path)!r}); remove it or use another path")
    if path.exists() and not path.is_dir():
        raise ValueError(f"store {text!r} exists and is not a zarr store (a file); use a new path")
    return text


def damaged(store, what: str) -> ValueError:
    name = os.fspath(store) if isinstance(store, (str, os.PathLike)) else repr(store)
    return ValueError(f"store {name!r} is a damaged qcsep atlas ({what}); to start over, delete it (or move it aside) and run the same call again")


def read_store(store, what: str, read):
    """``read()``, with anything a damaged store raises (a missing key, a corrupt chunk) said as such."""
    try:
        return read()
    except Exception as exc:  # zarr and its codecs raise KeyError, RuntimeError (blosc), ValueError, OSError, ...
        raise damaged(store, f"{what} cannot be read: {type(exc).__name__}: {exc}") from exc


def create_store(store, template) -> None:
    """Write the new store's metadata (and coordinates); a folder is filled under a temporary name and renamed.

    So a store is either absent or whole, and nothing already at the path is emptied (zarr's
    ``mode="w"`` would delete it): a folder that is not empty is refused.
    """
    if not isinstance(store, str):
        template.to_zarr(store, mode="w-", compute=False, zarr_format=ZARR_FORMAT)
        return
    path = Path(store)
    if path.is_symlink():
        raise ValueError(f"store {store!r} is a symlink to an empty folder; give the folder itself or a new path")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)  # as zarr did: missing parents are made (nothing is removed)
    except OSError as exc:
        raise ValueError(f"store {store!r}: its folder {os.fspath(path.parent)!r} cannot be made ({exc.strerror or exc})") from None
    try:
        create_directory_atomically(path, lambda folder: template.to_zarr(os.fspath(folder), mode="a", compute=False, zarr_format=ZARR_FORMAT))
    except FileExistsError:
        raise ValueError(f"store {store!r} appeared while the atlas was being set up and is not empty; use a new path") from None


def _is_zarr_group(path: Path) -> bool:
    return (path / ".zgroup").is_file() or (path / "zarr.json").is_file()


def _is_zarr_array(path: Path) -> bool:
    return (path / ".zarray").is_file() or (path / "zarr.json").is_file()


def open_existing(xarray, store, variables):
    """The partly written (or complete) qcsep atlas at ``store``, or None where there is nothing yet."""
    if isinstance(store, str):
        path = Path(store)
        if not path.exists() or not any(path.iterdir()):
            return None
        if not _is_zarr_group(path):
            # Writing a new store would mix with (or, with zarr's mode="w", delete) what is there.
            raise ValueError(f"store {store!r} exists and is not a zarr store; use a new path")
        import zarr

        try:
            attrs = dict(zarr.open_group(store, mode="r").attrs)
        except Exception as exc:
            raise damaged(store, f"its group metadata cannot be read: {type(exc).__name__}: {exc}") from exc
        if attrs.get("title") != TITLE:
            raise ValueError(f"store {store!r} holds a zarr group that is not a qcsep atlas (no title {TITLE!r}); use a new path")
        # qcsep writes consolidated metadata: opened with it, xarray has no fallback to warn about.
        ds = read_store(store, "its consolidated metadata", lambda: xarray.open_zarr(store, consolidated=True))
    else:
        try:
            ds = xarray.open_zarr(store, consolidated=True)
        except (FileNotFoundError, KeyError, ValueError, OSError):
            return None
        if ds.attrs.get("title") != TITLE:
            raise ValueError(f"store {store!r} holds a zarr group that is not a qcsep atlas; use a new store")
    if "row_complete" not in ds:
        raise ValueError(f"store {store!r} holds something other than a partly written qcsep atlas; use a new path")
    missing = [name for name in (*DIMS, *variables) if name not in ds.variables]
    if isinstance(store, str):
        # The consolidated metadata still lists an array whose folder was deleted (it would read as all fill values).
        missing += [name for name in (*DIMS, *variables, "row_complete") if name not in missing and not _is_zarr_array(Path(store) / name)]
    if missing:
        raise damaged(store, f"{', '.join(missing)} missing")
    return ds


def check_same_grid(existing, grid, store) -> None:
    for name in DIMS:
        values = read_store(store, f"the {name} coordinate", lambda name=name: existing[name].values)
        if not np.array_equal(values, getattr(grid, name)):
            raise ValueError(f"store holds an atlas with other {name} values; use a new path to compute this grid")
    if existing.attrs.get("y0") != grid.y0:
        raise ValueError(f"store holds an atlas with y0 = {existing.attrs.get('y0')!r}, not {grid.y0!r}; use a new path")
    if bool(existing.attrs.get("attractors", 0)) != grid.attractors:
        have = "with" if existing.attrs.get("attractors", 0) else "without"
        raise ValueError(f"store holds an atlas {have} n_attractors; resume with attractors={not grid.attractors}, or use a new path")
    parts = ", ".join(f"{name}={value!r}" for name, value in grid.parts)
    if existing.attrs.get("parts", "") != parts:
        raise ValueError(f"store holds an atlas of cars with parts {existing.attrs.get('parts', '')!r}, not {parts!r}; use a new path")
    if int(existing.attrs.get("alpha_chunk", -1)) != grid.chunk:
        raise ValueError(f"store is chunked with chunk = {existing.attrs.get('alpha_chunk')!r}; resume with that chunk")
