"""Command line of the atlas: ``python -m qcsep atlas --alpha 1:10:200 --r 0.1:10:400 --eps 4 --xi 0.1,0.2 --out atlas.zarr``.

Each grid argument is a number, a comma-separated list (``0.1,0.2``) or ``start:stop:count``
(``count`` points from ``start`` to ``stop`` inclusive, as :func:`numpy.linspace`). The store is
written block by block (:func:`qcsep.atlas_to_zarr`); run the same command again to resume a
killed run. ``--scheduler tcp://host:8786`` sends the blocks to a running Dask scheduler instead
of local processes.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

__all__ = ["add_subcommand", "run", "main", "parse_values", "EXIT_USAGE", "EXIT_INTERRUPTED"]


EXIT_USAGE = 2
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as the figures command
PROG = "python -m qcsep atlas"
#: The option of each parameter of :func:`qcsep.atlas_to_zarr` (its messages start with the parameter's name).
OPTIONS = {
    "alpha": "--alpha",
    "r": "--r",
    "eps": "--eps",
    "xi": "--xi",
    "y0": "--y0",
    "store": "--out",
    "chunk": "--chunk",
    "workers": "--workers",
    "attractors": "--attractors",
}


def parse_values(text: str) -> np.ndarray:
    """Grid values from ``"4"``, ``"0.1,0.2"`` or ``"start:stop:count"``.

    Parameters
    ----------
    text : str
        A number, a comma-separated list or ``start:stop:count`` (``count`` from 1 to
        :data:`qcsep.atlas.MAX_AXIS_VALUES`, checked before any value is made).

    Returns
    -------
    numpy.ndarray
        The values (1-d, float).

    Examples
    --------
    >>> parse_values("1:2:3").tolist(), parse_values("0.1,0.2").tolist(), parse_values("4").tolist()
    ([1.0, 1.5, 2.0], [0.1, 0.2], [4.0])
    >>> parse_values("0.1:10:1000000000")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: count must be at most 1000000 (MAX_AXIS_VALUES); got 1000000000 in '0.1:10:1000000000'
    """
    from qcsep.atlas import MAX_AXIS_VALUES

    try:
        if ":" in text:
            start, stop, count = text.split(":")
            n = int(count)
            if n < 1:
                raise ValueError
            if n > MAX_AXIS_VALUES:  # before linspace allocates it: 1e9 values are 8 GB
                raise argparse.ArgumentTypeError(f"count must be at most {MAX_AXIS_VALUES} (MAX_AXIS_VALUES); got {n} in {text!r}")
            return np.linspace(float(start), float(stop), n)
        return np.array([float(part) for part in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, a comma-separated list or start:stop:count (count >= 1); got {text!r}") from None


def _grid_axis(name: str):
    """The argparse type of ``--name``: parsed and checked as :func:`qcsep.atlas` checks it, so a bad value is named at once."""

    def parse(text: str) -> np.ndarray:
        from qcsep.atlas.compute import check_axis

        values = parse_values(text)
        try:
            return check_axis(name, values)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = name  # argparse names the type in its messages
    return parse


def _y0(text: str) -> float:
    from qcsep._validate import check_parameter

    try:
        return check_parameter("y0", float(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{exc}" if "y0" in str(exc) else f"y0 must be a number; got {text!r}") from None


def _count(name: str):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer >= 1; got {text!r}") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"{name} must be an integer >= 1; got {value}")
        return value

    parse.__name__ = name
    return parse


def _store(text: str) -> str:
    if not text.strip():
        raise argparse.ArgumentTypeError("must name a folder for the store (e.g. atlas.zarr); got an empty string")
    return text


def add_subcommand(subparsers) -> argparse.ArgumentParser:
    """Add the ``atlas`` command to the subparsers of ``python -m qcsep``."""
    cmd = subparsers.add_parser("atlas", help="compute the nonlinear separation atlas into a zarr store (resumable)")
    for name, what in (("alpha", "stiffness ratio"), ("r", "frequency ratio"), ("eps", "mass ratio"), ("xi", "damping ratio")):
        cmd.add_argument(f"--{name}", required=True, type=_grid_axis(name), help=f"{what}: x, x1,x2,... or start:stop:count")
    cmd.add_argument("--y0", type=_y0, default=1.0, help="road amplitude in static tire deflections (default 1)")
    cmd.add_argument("--out", required=True, type=_store, help="zarr store to write or resume (a directory)")
    cmd.add_argument("--scheduler", default=None, help="address of a Dask scheduler, e.g. tcp://host:8786 (default: local processes)")
    cmd.add_argument("--chunk", type=_count("chunk"), default=None, help="alpha values per task and zarr chunk")
    cmd.add_argument("--workers", type=_count("workers"), default=None, help="local processes (default: one per core)")
    cmd.add_argument("--no-progress", action="store_true", help="no progress bar")
    cmd.add_argument(
        "--attractors", action="store_true", help="also count each cell's coexisting attractors (n_attractors; costly: 0.1-1.5 s per cell)"
    )
    return cmd


def _error(message: str) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def _rows_complete(out: str) -> str:
    """``"N of M rows complete"`` of the store, read with zarr directly (the store may be half created)."""
    try:
        import zarr

        flags = zarr.open_group(out, mode="r")["row_complete"][...]
        return f"{int(flags.sum())} of {flags.size} rows complete"
    except Exception:  # nothing written yet, or no store at all
        return "no row complete"


def run(args: argparse.Namespace) -> int:
    """Compute the store described by parsed ``atlas`` arguments; print a summary.

    Returns the exit code: 0 done, 2 a bad value (one line naming the option), 130 Ctrl-C (one
    line saying how many rows are complete; run the same command again to resume).
    """
    from qcsep.atlas import atlas_to_zarr

    client = None
    out = str(args.out)
    try:
        if args.scheduler:
            from distributed import Client

            try:
                client = Client(args.scheduler, timeout="10s")
            except (OSError, ValueError, TypeError) as exc:
                return _error(f"--scheduler {args.scheduler}: cannot connect ({exc})")
        try:
            ds = atlas_to_zarr(
                out,
                args.alpha,
                r=args.r,
                eps=args.eps,
                xi=args.xi,
                y0=args.y0,
                client=client,
                chunk=args.chunk,
                workers=args.workers,
                progress=not args.no_progress,
                attractors=args.attractors,
            )
        finally:
            if client is not None:
                client.close()
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted: {_rows_complete(out)} in {out}, each written whole; run the same command again to resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (ValueError, TypeError, ImportError) as exc:
        message = " ".join(str(exc).split())  # one line
        option = OPTIONS.get(message.split(" ", 1)[0])
        return _error(f"{option}: {message}" if option else message)
    sizes = " x ".join(f"{n} {d}" for d, n in ds.sizes.items())
    print(f"wrote {out}: {sizes}, {int(ds.row_complete.sum())} of {ds.row_complete.size} rows complete")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m qcsep atlas ...`` on its own (argv without the word ``atlas`` also works)."""
    parser = argparse.ArgumentParser(prog="python -m qcsep")
    add_subcommand(parser.add_subparsers(dest="command", required=True))
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] != "atlas":
        argv = ["atlas", *argv]
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
