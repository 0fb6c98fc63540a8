"""The command line, ``python -m qcsep figures | student | atlas``: argument parsing around the public API."""

from qcsep.cli.figures import build_parser, main

__all__ = ["main", "build_parser"]
