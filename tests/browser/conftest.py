"""Fixtures for the browser tests: one JupyterLab (and, when asked for, one Voila) per session, one headless
Chromium per session, a fresh browser context per test.

Without Chromium (``QCSEP_CHROMIUM`` or /usr/bin/chromium) or Playwright the tests skip; under ``CI=true``
``tests/conftest.py`` turns that skip into a failure. When a test fails, its page screenshot, the browser
console and the tail of the server log are saved in ``test-artifacts/<test id>/``.
"""

from __future__ import annotations

import re

import pytest

import lab

ARTIFACTS = lab.REPO / "test-artifacts"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    # Remember each phase's report on the item so fixtures can see, at teardown, whether the test failed.
    outcome = yield
    report = outcome.get_result()
    setattr(item, f"rep_{report.when}", report)


@pytest.fixture(scope="session")
def chromium_executable() -> str:
    path = lab.chromium_executable()
    if path is None:
        pytest.skip(f"no Chromium executable (set {lab.CHROMIUM_ENV} or apt-get install chromium)")
    return path


@pytest.fixture(scope="session")
def browser(chromium_executable):
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed")
    playwright = sync_api.sync_playwright().start()
    try:
        try:
            chromium = lab.launch_chromium(playwright, chromium_executable)
        except sync_api.Error as exc:
            pytest.skip(f"Chromium at {chromium_executable} does not start: {exc}")
        yield chromium
        chromium.close()
    finally:
        playwright.stop()


# The servers ask for the browser only so that, without one, tests skip before a server starts for nothing.
@pytest.fixture(scope="session")
def lab_server(tmp_path_factory, browser):
    """JupyterLab on a free loopback port, serving a temporary copy of notebooks/."""
    work = tmp_path_factory.mktemp("lab")
    root = lab.copy_notebooks(work / "notebooks")
    with lab.jupyter_server("lab", root, work / "jupyter") as server:
        yield server


@pytest.fixture
def lab_session(lab_server):
    """The session's Lab server; every kernel the test started is shut down afterwards."""
    yield lab_server
    lab.shutdown_sessions(lab_server)


@pytest.fixture(scope="session")
def voila_server(tmp_path_factory, browser):
    """Voila on a free loopback port, serving a temporary copy of notebooks/ (``/voila/render/<name>``)."""
    work = tmp_path_factory.mktemp("voila")
    root = lab.copy_notebooks(work / "notebooks")
    with lab.jupyter_server("voila", root, work / "jupyter") as server:
        yield server


def _new_page(browser):
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    context.set_default_timeout(30_000)
    page = context.new_page()
    console: list[str] = []
    page.on("console", lambda msg: console.append(f"[{msg.type}] {msg.text}"))
    page.on("pageerror", lambda exc: console.append(f"[pageerror] {exc}"))
    return context, page, console


def _failed(request) -> bool:
    return any(getattr(request.node, f"rep_{when}", None) is not None and getattr(request.node, f"rep_{when}").failed for when in ("setup", "call"))


def _save_artifacts(request, page, console: list[str]) -> None:
    """Screenshot, browser console and server log tail of a failed test, in test-artifacts/<test id>/."""
    folder = ARTIFACTS / re.sub(r"[^A-Za-z0-9_.-]+", "_", request.node.nodeid)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        page.screenshot(path=str(folder / "page.png"), full_page=True)
    except Exception as exc:  # a crashed page still gets its console log saved
        console = [*console, f"[qcsep] screenshot failed: {exc}"]
    (folder / "console.log").write_text("\n".join(console) + "\n")
    for name in ("lab_server", "voila_server"):
        if name in request.fixturenames:
            server = request.getfixturevalue(name)
            (folder / f"{server.kind}.log").write_text(server.log_tail(200) + "\n")


@pytest.fixture
def page(request, browser):
    """A page in a fresh browser context; on failure its screenshot and console log go to test-artifacts/."""
    context, page, console = _new_page(browser)
    yield page
    if _failed(request):
        _save_artifacts(request, page, console)
    context.close()


@pytest.fixture(scope="session")
def _lab_tab(browser):
    tab: dict = {}
    yield tab
    if tab:
        tab["context"].close()


@pytest.fixture
def lab_page(request, lab_session, _lab_tab):
    """A browser tab on the session's JupyterLab, reused from test to test (Lab loads once, ~3 s saved per
    notebook). Afterwards every document is closed and every kernel shut down; after a failure (artifacts
    saved, console lines of this test only) the tab is thrown away so the next test starts on a fresh one.
    """
    if not _lab_tab:
        _lab_tab["context"], _lab_tab["page"], _lab_tab["console"] = _new_page(request.getfixturevalue("browser"))
    page, console = _lab_tab["page"], _lab_tab["console"]
    first_line = len(console)
    yield page
    failed = _failed(request)
    if failed:
        _save_artifacts(request, page, console[first_line:])
    try:
        if page.url.startswith(lab_session.url):
            lab.close_all_documents(page)
    except Exception:
        failed = True  # a tab that cannot close its documents is not reused
    if failed:
        _lab_tab.pop("context").close()
        _lab_tab.clear()
