"""Write the lock (``constraints.txt``): the exact versions installed in the running environment.

``make lock`` runs this inside a throw-away venv that has just installed qcsep with every extra from
pyproject's lower bounds, so the file records what a fresh install resolves to on the day it is run.
``make lab``, ``make test``, ``make app`` and Binder install with ``--constraint constraints.txt``:
a new upstream release changes nothing until someone runs ``make lock`` on purpose.

Run: ``python tools/write_lock.py constraints.txt`` (``make lock`` does, in a clean venv).
"""

import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path


def main(path: str) -> None:
    frozen = subprocess.run(
        [sys.executable, "-m", "pip", "freeze", "--all", "--exclude-editable"],
        capture_output=True, text=True, check=True,
    ).stdout
    # pip, setuptools and wheel are pinned too (--all), so `pip install -c` also fixes the installer.
    pins = sorted((line for line in frozen.splitlines() if "==" in line), key=str.lower)
    header = [
        "# The lock: every package the tests, Lab, the app and Binder install, at exact versions.",
        "# Made by `make lock` (pyproject's bounds resolved by pip in a clean venv, then `pip freeze`); do not edit by hand.",
        "# Used as a pip constraints file: pip install -c constraints.txt -e '.[lab]'",
        f"# Resolved with Python {platform.python_version()} on {sys.platform}-{platform.machine()}.",
    ]
    target = Path(path)
    # Written next to the target and renamed, so an interrupted run never leaves half a lock.
    with tempfile.NamedTemporaryFile("w", dir=target.resolve().parent, delete=False, suffix=".tmp") as handle:
        handle.write("\n".join(header + pins) + "\n")
    os.replace(handle.name, target)
    print(f"{target}: {len(pins)} pins")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "constraints.txt")
