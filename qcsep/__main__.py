"""Command line: ``python -m qcsep figures --out DIR [--format png,svg,pdf] [--dpi 150] [--width 7.5]``.

Writes every figure of the paper (Figs. 1-6, with the parameters of the design notes,
section 5) through the same :mod:`qcsep.plots` builders the notebooks use. A PNG is exactly
``figsize * dpi`` pixels (no tight bounding box).

Safe to run over an existing folder: every option is checked before anything is drawn (exit
code 2 and one line naming the option), each file is written to a temporary name in the output
folder and renamed into place (atomic, and a symlink planted at a figure's name is replaced,
never written through), each file is printed as it is written, and Ctrl-C stops after the file
being written, so only whole files are left, and says how many were written (exit code 130).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import tempfile
import threading
from pathlib import Path
from typing import Callable, Sequence

FORMATS = ("png", "svg", "pdf")
DEFAULT_FIGSIZE = (7.5, 4.8)
DEFAULT_DPI = 150
# Below 10 dpi FreeType cannot draw the text (and below 1 matplotlib divides by zero); above
# 1200 a page-wide figure needs gigabytes of raster.
DPI_RANGE = (10.0, 1200.0)
# Inches; the text and line widths are made for 4-15 inch figures.
WIDTH_RANGE = (2.0, 40.0)
# Raster width in pixels (width * dpi): Agg's limit is 2^16, and 16,000 px wide is 1 GB of RGBA.
MAX_PIXELS_WIDE = 16_000
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130  # 128 + SIGINT, the shell's convention


def _formats(text: str) -> list[str]:
    formats = [f.strip().lower().lstrip(".") for f in text.split(",") if f.strip()]
    bad = sorted(set(formats) - set(FORMATS))
    if not formats or bad:
        raise argparse.ArgumentTypeError(f"formats must be a comma-separated subset of {','.join(FORMATS)}; got {text!r}")
    return list(dict.fromkeys(formats))


def _in_range(low: float, high: float, unit: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = float("nan")
        if not low <= value <= high:  # also rejects nan and inf
            raise argparse.ArgumentTypeError(f"must be a number in [{low:g}, {high:g}] ({unit}); got {text!r}")
        return value

    return parse


def _out_folder(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a folder; got an empty string")
    return Path(text)


def build_parser() -> argparse.ArgumentParser:
    from qcsep import __version__

    parser = argparse.ArgumentParser(prog="python -m qcsep", description="Tire-road separation of a nondimensional quarter car.")
    parser.add_argument("--version", action="version", version=f"qcsep {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    fig = sub.add_parser("figures", help="write every figure of the paper (Figs. 1-6)")
    fig.add_argument("--out", required=True, type=_out_folder, help="output folder (created if missing)")
    fig.add_argument("--format", type=_formats, default=["png"], help="comma-separated: png,svg,pdf (default png)")
    fig.add_argument(
        "--dpi", type=_in_range(*DPI_RANGE, "dots per inch"), default=DEFAULT_DPI,
        help=f"raster resolution, {DPI_RANGE[0]:g}-{DPI_RANGE[1]:g} (default {DEFAULT_DPI})",
    )
    fig.add_argument(
        "--width", type=_in_range(*WIDTH_RANGE, "inches"), default=DEFAULT_FIGSIZE[0],
        help=f"figure width in inches, {WIDTH_RANGE[0]:g}-{WIDTH_RANGE[1]:g} (default {DEFAULT_FIGSIZE[0]})",
    )
    fig.add_argument("--no-nonlinear", action="store_true", help="leave the switching model's curve out of Fig. 2 (faster)")
    return parser


def _figure_names() -> list[str]:
    from qcsep import plots

    return list(plots.PAPER_FIGURES)


def write_figures(
    out: Path,
    formats: Sequence[str] = ("png",),
    dpi: float = DEFAULT_DPI,
    width: float = DEFAULT_FIGSIZE[0],
    nonlinear: bool = True,
    on_written: Callable[[Path], None] | None = None,
) -> list[Path]:
    """Write Figs. 1-6 to ``out`` as ``fig<N>_<name>.<format>``, each atomically.

    Parameters
    ----------
    out : pathlib.Path
        Folder, created if missing.
    formats : sequence of str
        Any of ``png``, ``svg``, ``pdf``.
    dpi : float
        Resolution of raster output.
    width : float
        Width of each figure in inches; the height keeps the default aspect.
    nonlinear : bool
        Draw the nonlinear curve of Fig. 2 (the switching model; slower).
    on_written : callable, optional
        Called with each path as soon as its file is complete.

    Returns
    -------
    list of pathlib.Path
        The files written, in figure order.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     paths = write_figures(Path(tmp), ["svg"], nonlinear=False)
    ...     [p.name for p in paths][:2]
    ['fig1_model.svg', 'fig2_frequency_response.svg']
    """
    from qcsep import plots

    out.mkdir(parents=True, exist_ok=True)
    figsize = (width, width * DEFAULT_FIGSIZE[1] / DEFAULT_FIGSIZE[0])
    written = []
    for name, build in plots.PAPER_FIGURES.items():
        if build is plots.model_figure:
            fig = build(figsize=(width, width * 5.0 / 8.0))
        elif build is plots.frequency_response_figure:
            fig = build(figsize=figsize, nonlinear=nonlinear, nonlinear_points=121)
        else:
            fig = build(figsize=figsize)
        for fmt in formats:
            path = out / f"{name}.{fmt}"
            _save_atomically(fig, path, fmt, dpi)
            written.append(path)
            if on_written is not None:
                on_written(path)
    return written


def _save_atomically(fig, path: Path, fmt: str, dpi: float) -> None:
    """Save to a temporary file next to ``path``, then rename it into place.

    os.replace swaps the directory entry: a reader sees the old file or the whole new one,
    never half a file, and a symlink at ``path`` is replaced itself, its target left untouched.
    The temporary file is removed on any failure, including KeyboardInterrupt.
    """
    import matplotlib

    tmp = None
    try:
        # No Ctrl-C between creating the temporary file and knowing its name (it would be left).
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if hasattr(signal, "pthread_sigmask") else None
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
        finally:
            if blocked is not None:
                signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        with os.fdopen(fd, "wb") as handle:
            # A fixed salt makes the SVG element ids, and so the file, the same on every run.
            with matplotlib.rc_context({"svg.hashsalt": "qcsep"}):
                fig.savefig(handle, dpi=dpi, format=fmt, metadata=_metadata(fmt))
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes it private; a figure is an ordinary file
        os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _metadata(fmt: str) -> dict:
    # Reproducible files: no creation date or software version stamped into them.
    if fmt == "png":
        return {"Software": None}
    if fmt == "svg":
        return {"Date": None}
    return {"CreationDate": None, "Producer": None}


def _check_out(out: Path) -> str | None:
    """Why ``out`` cannot take the figures (one line), or None if it can; creates it if missing."""
    if out.exists() and not out.is_dir():
        return f"--out {out} is a file, not a folder"
    for parent in out.parents:
        if parent.exists() and not parent.is_dir():
            return f"--out {out} lies under {parent}, which is a file, not a folder"
    try:
        out.mkdir(parents=True, exist_ok=True)
        # The real test of writability (os.access says yes to root, no to some network mounts).
        fd, probe = tempfile.mkstemp(prefix=".qcsep-write-test.", dir=out)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        return f"--out {out} is not a writable folder: {exc.strerror or exc}"
    return None


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m qcsep`` and the ``qcsep`` script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command != "figures":  # pragma: no cover - argparse allows only "figures"
        return EXIT_USAGE
    prog = f"{parser.prog} figures"
    if args.width * args.dpi > MAX_PIXELS_WIDE:
        print(f"{prog}: error: --width {args.width:g} at --dpi {args.dpi:g} is {args.width * args.dpi:.0f} pixels wide; "
              f"at most {MAX_PIXELS_WIDE}", file=sys.stderr)
        return EXIT_USAGE
    problem = _check_out(args.out)
    if problem:
        print(f"{prog}: error: {problem}", file=sys.stderr)
        return EXIT_USAGE
    written: list[Path] = []
    # Ctrl-C asks to stop after the file being written (so no write is cut short); a second
    # Ctrl-C interrupts at once, and the temporary file is removed then too.
    stop_requested = []

    finished = []

    def request_stop(signum, frame):
        if finished:
            return  # a late Ctrl-C while the process exits: nothing left to stop
        if stop_requested:
            raise KeyboardInterrupt
        stop_requested.append(signum)
        print(f"{prog}: stopping after the current file (Ctrl-C again to stop now)", file=sys.stderr, flush=True)

    def report(path: Path) -> None:
        written.append(path)
        print(f"wrote {path} ({path.stat().st_size} bytes)", flush=True)
        if stop_requested:
            raise KeyboardInterrupt

    total = len(_figure_names()) * len(args.format)
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, request_stop) if in_main_thread else None
    try:
        write_figures(args.out, args.format, args.dpi, args.width, nonlinear=not args.no_nonlinear, on_written=report)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted: {len(written)} of {total} files written, each complete; "
              "no partial file left", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:  # disk full, a folder where a figure should go, ...
        where = f" ({exc.filename})" if exc.filename else ""
        print(f"{prog}: error: {exc.strerror or exc}{where}; {len(written)} of {total} files written, "
              "each complete", file=sys.stderr)
        return 1
    finally:
        finished.append(True)
        # After a Ctrl-C the process is about to exit: keep the handler (now a no-op), so a second,
        # late Ctrl-C cannot turn the clean exit into a traceback. Otherwise give SIGINT back.
        if in_main_thread and not stop_requested:
            signal.signal(signal.SIGINT, previous)
    return 0


if __name__ == "__main__":
    sys.exit(main())
