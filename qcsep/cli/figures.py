"""Command line: ``python -m qcsep figures --out DIR [--only NAME,...] [--style paper|talk] [--format png,svg,pdf]
[--dpi 150] [--width 7.5] [--list]`` and ``python -m qcsep student --out DIR``.

``figures`` writes every figure the notebooks show (the paper's Figs. 1-6 with the parameters of
:data:`qcsep.paper.FIGURE_PARAMETERS`, the time responses of notebook 07, the real car of notebook 10
and the six figures of notebook 11) through the same :mod:`qcsep.plots` builders the notebooks use;
``--only paper`` or ``--only NAME[,NAME]`` picks some, ``--list`` names them all. ``--style talk``
draws 16:9 slides (8 x 4.5 in at 240 dpi unless given: 1920 x 1080 px, so every text is 1.7 times
larger on the slide than on a 13.3 in figure). A PNG is exactly ``figsize * dpi`` pixels (no tight
bounding box). ``student`` writes the student edition of the notebooks (:mod:`qcsep.cli.student`).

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
from collections.abc import Callable, Sequence

from qcsep.cli import atlas as _atlas_cli
from qcsep._files import write_atomically
from qcsep.cli.registry import PAPER, REGISTRY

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


#: Every figure the notebooks show, by name: the entries of the one registry, :data:`qcsep.cli.registry.REGISTRY`.
FIGURES = {e.name: e for e in REGISTRY}
STYLES = ("paper", "talk")
TALK_FIGSIZE, TALK_DPI = (8.0, 4.5), 240.0


def _names(text: str) -> list[str]:
    names = []
    for name in (n.strip() for n in text.split(",") if n.strip()):
        if name == "paper":
            names += PAPER
        elif name in FIGURES:
            names.append(name)
        else:
            raise argparse.ArgumentTypeError(f"unknown figure {name!r}; --list names them (or 'paper' for Figs. 1-6)")
    if not names:
        raise argparse.ArgumentTypeError("names no figure; --list names them")
    return list(dict.fromkeys(names))


def _figure_list() -> str:
    return "\n".join(f"  {e.name:26s} {e.description} (notebook {e.notebook})" for e in REGISTRY)


def build_parser() -> argparse.ArgumentParser:
    from qcsep import __version__

    parser = argparse.ArgumentParser(prog="python -m qcsep", description="Tire-road separation of a nondimensional quarter car.")
    parser.add_argument("--version", action="version", version=f"qcsep {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    fig = sub.add_parser(
        "figures",
        help="write every figure the notebooks show (--list names them)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Write every figure the notebooks show, or those --only names:\n" + _figure_list(),
    )
    fig.add_argument("--version", action="version", version=f"qcsep {__version__}")
    fig.add_argument("--list", action="store_true", help="print the figure names and exit")
    fig.add_argument("--only", type=_names, default=None, help="comma-separated figure names, or 'paper' for Figs. 1-6 (default: all)")
    fig.add_argument(
        "--style",
        choices=STYLES,
        default="paper",
        help=f"paper (default) or talk: 16:9 slides, {TALK_FIGSIZE[0]:g} x {TALK_FIGSIZE[1]:g} in at {TALK_DPI:g} dpi, text sized for a projector",
    )
    fig.add_argument("--out", type=_out_folder, help="output folder (created if missing); required unless --list")
    fig.add_argument("--format", type=_formats, default=["png"], help="comma-separated: png,svg,pdf (default png)")
    fig.add_argument(
        "--dpi",
        type=_in_range(*DPI_RANGE, "dots per inch"),
        default=None,
        help=f"raster resolution, {DPI_RANGE[0]:g}-{DPI_RANGE[1]:g} (default {DEFAULT_DPI}; talk {TALK_DPI:g})",
    )
    fig.add_argument(
        "--width",
        type=_in_range(*WIDTH_RANGE, "inches"),
        default=None,
        help=f"figure width in inches, {WIDTH_RANGE[0]:g}-{WIDTH_RANGE[1]:g} (default {DEFAULT_FIGSIZE[0]}; talk {TALK_FIGSIZE[0]:g})",
    )
    fig.add_argument("--no-nonlinear", action="store_true", help="leave the switching model's curve out of Fig. 2 (faster)")
    student = sub.add_parser("student", help="write the student edition of the notebooks (no solutions, no outputs)")
    student.add_argument("--out", required=True, type=_out_folder, help="output folder (created if missing)")
    _atlas_cli.add_subcommand(sub)
    return parser


def _build(name: str, figsize: tuple[float, float], nonlinear: bool, talk: bool):
    """The figure ``name`` of :data:`FIGURES` at ``figsize``, as its notebook draws it."""
    return FIGURES[name].figure(figsize, nonlinear=nonlinear, talk=talk)


def _figure_names() -> list[str]:
    return list(PAPER)


def write_figures(
    out: Path,
    formats: Sequence[str] = ("png",),
    dpi: float = DEFAULT_DPI,
    width: float = DEFAULT_FIGSIZE[0],
    nonlinear: bool = True,
    on_written: Callable[[Path], None] | None = None,
    names: Sequence[str] | None = None,
    style: str = "paper",
) -> list[Path]:
    """Write figures to ``out`` as ``<name>.<format>``, each atomically (default: Figs. 1-6).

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
    names : sequence of str, optional
        Keys of :data:`FIGURES`; default the paper's six (:data:`PAPER`).
    style : {"paper", "talk"}
        ``talk``: every figure 16:9 (``width`` x ``width * 9 / 16``).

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
    if not isinstance(style, str) or style not in STYLES:
        raise ValueError(f"style must be one of {STYLES}; got {style!r}")
    names = list(PAPER if names is None else names)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ValueError(f"names: unknown figures {unknown}; known: {list(FIGURES)}")
    out.mkdir(parents=True, exist_ok=True)
    talk = style == "talk"
    figsize = (width, width * (9.0 / 16.0 if talk else DEFAULT_FIGSIZE[1] / DEFAULT_FIGSIZE[0]))
    written = []
    import matplotlib

    for name in names:
        # Built at the dpi it is saved at: text is measured, laid out and kept clear of curves at the
        # pixel size it is drawn with (at 150-240 dpi hinting makes text a few % wider than at 100,
        # enough to push a legend beside the axes out of the picture). The paper's Figs. 1-6 keep the
        # notebooks' layout in paper style (the pixel references of tests/test_paper_figure_pixels.py).
        with matplotlib.rc_context({"figure.dpi": dpi} if talk or name not in PAPER else {}):
            fig = _build(name, figsize, nonlinear, talk)
        for fmt in formats:
            path = out / f"{name}.{fmt}"
            _save_atomically(fig, path, fmt, dpi)
            written.append(path)
            if on_written is not None:
                on_written(path)
    return written


def _save_atomically(fig, path: Path, fmt: str, dpi: float) -> None:
    """Save through a temporary file next to ``path``, renamed into place (:func:`qcsep._files.write_atomically`).

    A reader sees the old file or the whole new one, never half a file; a symlink at ``path`` is
    replaced itself, its target left untouched; the temporary file is removed on any failure,
    including KeyboardInterrupt.
    """
    import matplotlib

    def save(handle) -> None:
        # A fixed salt makes the SVG element ids, and so the file, the same on every run.
        with matplotlib.rc_context({"svg.hashsalt": "qcsep"}):
            fig.savefig(handle, dpi=dpi, format=fmt, metadata=_metadata(fmt))

    write_atomically(path, save)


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
    if args.command == "student":
        from qcsep.cli.student import write_student_edition

        try:
            written = write_student_edition(args.out)
        except (ValueError, OSError) as exc:
            print(f"{parser.prog} student: error: {exc}", file=sys.stderr)
            return EXIT_USAGE
        print(f"wrote {len(written)} notebooks to {args.out}")
        return 0
    if args.command == "atlas":
        return _atlas_cli.run(args)
    prog = f"{parser.prog} figures"
    if args.list:
        print(_figure_list())
        return 0
    if args.out is None:
        print(f"{prog}: error: --out is required (or --list)", file=sys.stderr)
        return EXIT_USAGE
    talk = args.style == "talk"
    args.width = args.width if args.width is not None else (TALK_FIGSIZE[0] if talk else DEFAULT_FIGSIZE[0])
    args.dpi = args.dpi if args.dpi is not None else (TALK_DPI if talk else DEFAULT_DPI)
    names = args.only if args.only is not None else list(FIGURES)
    if args.width * args.dpi > MAX_PIXELS_WIDE:
        print(
            f"{prog}: error: --width {args.width:g} at --dpi {args.dpi:g} is {args.width * args.dpi:.0f} pixels wide; at most {MAX_PIXELS_WIDE}",
            file=sys.stderr,
        )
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

    total = len(names) * len(args.format)
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, request_stop) if in_main_thread else None
    try:
        write_figures(args.out, args.format, args.dpi, args.width, nonlinear=not args.no_nonlinear, on_written=report, names=names, style=args.style)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted: {len(written)} of {total} files written, each complete; no partial file left", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:  # disk full, a folder where a figure should go, ...
        where = f" ({exc.filename})" if exc.filename else ""
        print(f"{prog}: error: {exc.strerror or exc}{where}; {len(written)} of {total} files written, each complete", file=sys.stderr)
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
