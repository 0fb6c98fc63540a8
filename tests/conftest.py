"""Project-wide pytest hooks.

Under ``CI=true`` a test marked ``browser`` may not skip: on a developer's machine a missing Chromium or
Playwright is a reason to skip the browser tests, in CI it means the tests did not run, which must be red.
The hook below turns such a skip (from a fixture, ``pytest.skip`` or a ``skipif`` marker) into a failure
that keeps the skip reason. Expected failures (``xfail``) are reported as skips by pytest and are left alone.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# --doctest-modules would import each conftest.py again as a module named "conftest"; with two of them
# (this one and tests/browser/conftest.py, no __init__.py) the second import fails with "import file
# mismatch". They hold no doctests, so they are not collected; pytest still loads them as conftests.
collect_ignore = ["conftest.py", "browser/conftest.py"]


def pytest_configure(config):
    """Compile (or load from cache) the numba kernels once, before any test runs.

    ``make`` compiles them at install time, but an edited kernel invalidates numba's cache, and the first
    test to call it would then carry a minute of compilation. Done here, in the main process before pytest-xdist
    starts its workers, every worker loads the cached code. Skipped inside the workers themselves.
    """
    if hasattr(config, "workerinput"):
        return
    start = time.monotonic()
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "compile_kernels.py")], cwd=ROOT, capture_output=True, text=True)
    if done.returncode != 0:  # the tests that use the kernels will show the error; do not hide it here
        print(f"qcsep: compiling the kernels failed:\n{done.stderr[-2000:]}", file=sys.stderr)
    else:
        print(f"qcsep: kernels ready in {time.monotonic() - start:.1f} s ({done.stdout.strip()})", file=sys.stderr)


#: Files whose tests pytest-xdist may hand to its workers one by one: each test stands alone (one notebook's Run All
#: in Lab, about half a minute each), and kept together they were the longest stretch of one worker.
SPREAD_FILES = {"test_notebooks_in_lab.py"}


#: Doctests that are integration checks, not unit examples: the panels' examples build live widgets and figures, and
#: atlas_to_zarr's writes a store through a process pool. ``make test`` runs them; ``make test-fast`` leaves them out.
SLOW_DOCTEST_PREFIXES = ("qcsep.widgets.", "qcsep.atlas.atlas_to_zarr")


@pytest.hookimpl(tryfirst=True)  # before the ``-m`` deselection reads the markers
def pytest_collection_modifyitems(config, items):
    """Mark the slow doctests (see SLOW_DOCTEST_PREFIXES); under ``--dist loadgroup``, keep every other file on one
    worker: a notebook's cells share one kernel under nbval, and a module's fixtures (servers, atlases) are built once."""
    for item in items:
        if isinstance(item, pytest.DoctestItem) and item.name.startswith(SLOW_DOCTEST_PREFIXES):
            item.add_marker(pytest.mark.slow)
    if not config.pluginmanager.hasplugin("xdist"):
        return
    for item in items:
        if item.path.name not in SPREAD_FILES:
            item.add_marker(pytest.mark.xdist_group(str(item.path)))


def running_in_ci() -> bool:
    """True when the environment says CI (``CI=true``, as ``.ci/run`` exports)."""
    return os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail") and item.get_closest_marker("browser") is not None and running_in_ci():
        # longrepr of a skip is (path, lineno, reason); keep the reason in the failure message.
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"browser test skipped under CI=true, which counts as a failure: {reason}"


@pytest.fixture(autouse=True)
def _close_pyplot_figures():
    """Close pyplot's figures after each test: once a test switched matplotlib to ipympl, panels make their
    figures through pyplot, which keeps them (and warns, an error here, past 20)."""
    yield
    import sys

    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
