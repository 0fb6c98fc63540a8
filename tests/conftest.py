"""Project-wide pytest hooks.

Under ``CI=true`` a test marked ``browser`` may not skip: on a developer's machine a missing Chromium or
Playwright is a reason to skip the browser tests, in CI it means the tests did not run, which must be red.
The hook below turns such a skip (from a fixture, ``pytest.skip`` or a ``skipif`` marker) into a failure
that keeps the skip reason. Expected failures (``xfail``) are reported as skips by pytest and are left alone.
"""

from __future__ import annotations

import os

import pytest

# --doctest-modules would import each conftest.py again as a module named "conftest"; with two of them
# (this one and tests/browser/conftest.py, no __init__.py) the second import fails with "import file
# mismatch". They hold no doctests, so they are not collected; pytest still loads them as conftests.
collect_ignore = ["conftest.py", "browser/conftest.py"]


def running_in_ci() -> bool:
    """True when the environment says CI (``CI=true``, as ``.ci/run`` exports)."""
    return os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if (
        report.skipped
        and not hasattr(report, "wasxfail")
        and item.get_closest_marker("browser") is not None
        and running_in_ci()
    ):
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
