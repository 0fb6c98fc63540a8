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
from pathlib import Path
from collections.abc import Sequence

import numpy as np

__all__ = ["add_subcommand", "run", "main", "parse_values"]


def parse_values(text: str) -> np.ndarray:
    """Grid values from ``"4"``, ``"0.1,0.2"`` or ``"start:stop:count"``.

    Examples
    --------
    >>> parse_values("1:2:3").tolist(), parse_values("0.1,0.2").tolist(), parse_values("4").tolist()
    ([1.0, 1.5, 2.0], [0.1, 0.2], [4.0])
    """
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            n = int(count)
            if n < 1:
                raise ValueError
            return np.linspace(float(start), float(stop), n)
        return np.array([float(part) for part in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number, a comma-separated list or start:stop:count (count >= 1); got {text!r}"
        ) from None


def add_subcommand(subparsers) -> argparse.ArgumentParser:
    """Add the ``atlas`` command to the subparsers of ``python -m qcsep``."""
    cmd = subparsers.add_parser("atlas", help="compute the nonlinear separation atlas into a zarr store (resumable)")
    for name, what in (("alpha", "stiffness ratio"), ("r", "frequency ratio"), ("eps", "mass ratio"), ("xi", "damping ratio")):
        cmd.add_argument(f"--{name}", required=True, type=parse_values, help=f"{what}: x, x1,x2,... or start:stop:count")
    cmd.add_argument("--y0", type=float, default=1.0, help="road amplitude in static tire deflections (default 1)")
    cmd.add_argument("--out", required=True, type=Path, help="zarr store to write or resume (a directory)")
    cmd.add_argument("--scheduler", default=None, help="address of a Dask scheduler, e.g. tcp://host:8786 (default: local processes)")
    cmd.add_argument("--chunk", type=int, default=None, help="alpha values per task and zarr chunk")
    cmd.add_argument("--workers", type=int, default=None, help="local processes (default: one per core)")
    cmd.add_argument("--no-progress", action="store_true", help="no progress bar")
    cmd.add_argument("--attractors", action="store_true",
                     help="also count each cell's coexisting attractors (n_attractors; costly: 0.1-1.5 s per cell)")
    return cmd


def run(args: argparse.Namespace) -> int:
    """Compute the store described by parsed ``atlas`` arguments; print a summary."""
    from qcsep.atlas import atlas_to_zarr

    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    try:
        ds = atlas_to_zarr(str(args.out), args.alpha, args.r, args.eps, args.xi, args.y0, client=client,
                           chunk=args.chunk, workers=args.workers, progress=not args.no_progress,
                           attractors=args.attractors)
    finally:
        if client is not None:
            client.close()
    sizes = " x ".join(f"{n} {d}" for d, n in ds.sizes.items())
    print(f"wrote {args.out}: {sizes}, {int(ds.row_complete.sum())} of {ds.row_complete.size} rows complete")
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
