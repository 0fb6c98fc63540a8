"""Writing files without losing any: every file qcsep writes goes through :func:`write_atomically`.

A file is written to a temporary name in its own folder and renamed into place (``os.replace``):
a reader sees the old file or the whole new one, never half of one; a crash or Ctrl-C leaves no
partial file (the temporary one is removed); and a symlink planted at the name is replaced itself,
its target left untouched, because a rename swaps the directory entry instead of writing through
it. :func:`create_directory_atomically` does the same for a new folder (a zarr store): it is
filled under a temporary name and renamed into place only if nothing is there yet, so an existing
folder is never emptied or overwritten.

>>> import tempfile
>>> with tempfile.TemporaryDirectory() as tmp:
...     path = write_atomically(Path(tmp) / "note.txt", "hello\\n")
...     path.read_text(), sorted(p.name for p in Path(tmp).iterdir())
('hello\\n', ['note.txt'])
"""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
from pathlib import Path
from typing import BinaryIO
from collections.abc import Callable

__all__ = ["write_atomically", "create_directory_atomically"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _no_ctrl_c():
    """Block SIGINT (returns the old mask, or None where signals cannot be masked)."""
    if hasattr(signal, "pthread_sigmask"):
        return signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    return None


def _restore(mask) -> None:
    if mask is not None:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def write_atomically(path: str | os.PathLike, content: bytes | str | Callable[[BinaryIO], None],
                     encoding: str = "utf-8") -> Path:
    """Write ``content`` to ``path`` through a temporary file in the same folder, then rename it into place.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write; its folder must exist. A symlink there is replaced, never followed.
    content : bytes, str or callable
        The bytes, a text (encoded with ``encoding``), or a function that writes to the open
        binary file it is given (e.g. ``lambda f: fig.savefig(f, format="png")``).
    encoding : str, default "utf-8"
        Encoding of a text ``content``.

    Returns
    -------
    pathlib.Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     target = Path(tmp) / "theirs.txt"
    ...     _ = target.write_text("keep me")
    ...     (Path(tmp) / "mine.txt").symlink_to(target)
    ...     _ = write_atomically(Path(tmp) / "mine.txt", b"new")
    ...     target.read_text(), (Path(tmp) / "mine.txt").is_symlink()
    ('keep me', False)
    """
    path = Path(path)
    if isinstance(content, str):
        content = content.encode(encoding)
    tmp = None
    try:
        # No Ctrl-C between creating the temporary file and knowing its name (it would be left).
        mask = _no_ctrl_c()
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
        finally:
            _restore(mask)
        with os.fdopen(fd, "wb") as handle:
            if isinstance(content, (bytes, bytearray, memoryview)):
                handle.write(content)
            else:
                content(handle)
            handle.flush()
            # On disk before the rename: after a power cut the name holds the old file or the new one, not an empty one.
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it private; the file is an ordinary one
        os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _has_entries(folder: Path) -> bool:
    with os.scandir(folder) as entries:
        return any(True for _ in entries)


def create_directory_atomically(path: str | os.PathLike, fill: Callable[[Path], None]) -> Path:
    """Create the folder ``path`` with what ``fill`` writes into it, all at once or not at all.

    ``fill`` is called with a new temporary folder next to ``path``; when it returns, the
    temporary folder is renamed to ``path``. That succeeds only where nothing is (or an empty
    folder): a folder with anything in it is left exactly as it was and ``FileExistsError`` is
    raised. On any failure the temporary folder (qcsep's own) is removed.

    Parameters
    ----------
    path : str or os.PathLike
        The folder to create; its parent must exist.
    fill : callable
        Writes the folder's content into the folder it is given.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    FileExistsError
        If ``path`` is a file, a symlink or a folder that is not empty.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     made = create_directory_atomically(Path(tmp) / "new", lambda d: (d / "a.txt").write_text("a"))
    ...     sorted(p.name for p in made.iterdir()), sorted(p.name for p in Path(tmp).iterdir())
    (['a.txt'], ['new'])
    """
    path = Path(path)
    mask = _no_ctrl_c()
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent))
    finally:
        _restore(mask)
    try:
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp makes it private
        fill(tmp)
        if os.path.lexists(path) and (path.is_symlink() or not path.is_dir()):
            raise FileExistsError(f"{os.fspath(path)!r} exists and is not a folder")
        try:
            # POSIX rename of a folder replaces only a missing name or an empty folder.
            os.rename(tmp, path)
        except OSError as exc:
            if os.path.isdir(path) and _has_entries(path):
                raise FileExistsError(f"{os.fspath(path)!r} exists and is not empty") from exc
            raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return path
