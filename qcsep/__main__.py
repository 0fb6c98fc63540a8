"""Command line: ``python -m qcsep figures --out DIR [--format png,svg,pdf] [--dpi 150]``.

Writes every figure of the paper (Figs. 1-6, with the parameters of the design notes,
section 5) through the same :mod:`qcsep.plots` builders the notebooks use. A PNG is exactly
``figsize * dpi`` pixels (no tight bounding box).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

FORMATS = ("png", "svg", "pdf")
DEFAULT_FIGSIZE = (7.5, 4.8)
DEFAULT_DPI = 150


def _formats(text: str) -> list[str]:
    formats = [f.strip().lower().lstrip(".") for f in text.split(",") if f.strip()]
    bad = sorted(set(formats) - set(FORMATS))
    if not formats or bad:
        raise argparse.ArgumentTypeError(f"formats must be a comma-separated subset of {','.join(FORMATS)}; got {text!r}")
    return list(dict.fromkeys(formats))


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number; got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m qcsep", description="Tire-road separation of a nondimensional quarter car.")
    sub = parser.add_subparsers(dest="command", required=True)
    fig = sub.add_parser("figures", help="write every figure of the paper (Figs. 1-6)")
    fig.add_argument("--out", required=True, type=Path, help="output folder (created if missing)")
    fig.add_argument("--format", type=_formats, default=["png"], help="comma-separated: png,svg,pdf (default png)")
    fig.add_argument("--dpi", type=_positive, default=DEFAULT_DPI, help=f"raster resolution (default {DEFAULT_DPI})")
    fig.add_argument("--width", type=_positive, default=DEFAULT_FIGSIZE[0], help=f"figure width in inches (default {DEFAULT_FIGSIZE[0]})")
    fig.add_argument("--no-nonlinear", action="store_true", help="leave the switching model's curve out of Fig. 2 (faster)")
    return parser


def write_figures(out: Path, formats: Sequence[str] = ("png",), dpi: float = DEFAULT_DPI, width: float = DEFAULT_FIGSIZE[0], nonlinear: bool = True) -> list[Path]:
    """Write Figs. 1-6 to ``out`` as ``fig<N>_<name>.<format>``.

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
    import matplotlib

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
            # A fixed salt makes the SVG element ids, and so the file, the same on every run.
            with matplotlib.rc_context({"svg.hashsalt": "qcsep"}):
                fig.savefig(path, dpi=dpi, format=fmt, metadata=_metadata(fmt))
            written.append(path)
    return written


def _metadata(fmt: str) -> dict:
    # Reproducible files: no creation date or software version stamped into them.
    if fmt == "png":
        return {"Software": None}
    if fmt == "svg":
        return {"Date": None}
    return {"CreationDate": None, "Producer": None}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m qcsep`` and the ``qcsep`` script."""
    args = build_parser().parse_args(argv)
    if args.command == "figures":
        paths = write_figures(args.out, args.format, args.dpi, args.width, nonlinear=not args.no_nonlinear)
        for path in paths:
            print(f"wrote {path} ({path.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
