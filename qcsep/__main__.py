"""``python -m qcsep``: the command line of :mod:`qcsep.cli`."""

import sys

from qcsep.cli import main

if __name__ == "__main__":
    sys.exit(main())
