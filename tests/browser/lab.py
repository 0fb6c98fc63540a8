"""Drive JupyterLab and Voila in a real Chromium: browser, servers, opening and running notebooks, error outputs.

Reading and driving figures, sliders and readouts on an open page is in :mod:`interact`.

Shared by the browser tests (``tests/browser``) and the browser benchmarks (``bench/bench_browser_*.py``). Nothing here imports
Playwright at module level, so collecting this file (``--doctest-modules``) works without it.

Servers run on a free loopback port with throw-away Jupyter config/runtime/data directories and on a
*copy* of the notebooks, so a run never writes outputs, checkpoints or workspaces into the repository.
Each server gets a random token (any local user could otherwise run code in its kernels while the tests
run) and keeps Jupyter's XSRF checks on: pages are opened with ``?token=`` (the server then sets its login
cookie and the page's own API calls carry the XSRF cookie), REST calls send ``Authorization: token ...``
(:meth:`Server.request`), which Jupyter exempts from the XSRF check as it cannot come from a foreign page.

Selectors relied upon (stable across JupyterLab 4.x / ipywidgets 8 / ipympl 0.10):

- ``.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]``: error and stderr outputs,
  also inside ipywidgets ``Output`` widgets (where errors in slider callbacks end up);
- ``.jupyter-matplotlib-canvas-div > canvas:first-child``: the ipympl figure (the second canvas is the
  transparent overlay for the zoom rectangle);
- ``.qcsep-slider-<name> .noUi-handle`` and ``.widget-readout``: a slider's handle and its printed value;
- ``.qcsep-readout``: the separation readout of :mod:`qcsep.widgets`.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from collections.abc import Callable, Iterator

REPO = Path(__file__).resolve().parents[2]
# QCSEP_NOTEBOOKS points the suite at another folder (e.g. drafts outside the repo, where nbval cannot see them).
NOTEBOOKS = Path(os.environ.get("QCSEP_NOTEBOOKS", REPO / "notebooks"))

CHROMIUM_ENV = "QCSEP_CHROMIUM"
"""Environment variable naming the Chromium executable (default: /usr/bin/chromium, then ``chromium`` on PATH)."""

# The network here reaches package registries only: Chromium must not try to phone home.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]

# Generous: the nonlinear notebooks integrate for a while, and CI runs on 2 cores.
RUN_TIMEOUT_S = float(os.environ.get("QCSEP_BROWSER_TIMEOUT", "240"))

SLIDER_CLASS = re.compile(r"qcsep-slider-((?:[A-Za-z0-9_]+-)*[A-Za-z0-9_]+)")  # alpha, alpha-ref, ...
STDERR_SELECTOR = '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]'
CANVAS_SELECTOR = ".jupyter-matplotlib-canvas-div > canvas:first-child"
INLINE_IMAGE_SELECTOR = ".jp-OutputArea-output img"
READOUT_SELECTOR = ".qcsep-readout"
# What counts as a problem in stderr text: a traceback, an exception or a warning line.
PROBLEM_TEXT = re.compile(r"Traceback|\b\w*(?:Error|Exception|Warning)\b:")


# --------------------------------------------------------------------------------------------- browser
def chromium_executable() -> str | None:
    """The Chromium to drive, or None when there is none (the caller skips, or fails under CI)."""
    wanted = os.environ.get(CHROMIUM_ENV)
    candidates = [wanted] if wanted else ["/usr/bin/chromium", shutil.which("chromium") or ""]
    for path in candidates:
        if path and os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    return None


def launch_chromium(playwright, executable: str):
    """Launch headless Chromium (Playwright makes a fresh temporary profile for every launch)."""
    return playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS, headless=True)


# --------------------------------------------------------------------------------------------- servers
@dataclass
class Server:
    """A running JupyterLab or Voila: its base URL, the directory it serves and its log."""

    kind: str
    url: str
    root: Path
    log: Path
    process: subprocess.Popen = field(repr=False)
    token: str = field(default="", repr=False)

    def page_url(self, path: str) -> str:
        """``url + path`` with the token as a query parameter (for the browser's first request)."""
        return f"{self.url}{path}{'&' if '?' in path else '?'}token={self.token}"

    def request(self, path: str, method: str = "GET", timeout: float = 10.0):
        """A REST call authenticated by the token header; returns the open response."""
        request = urllib.request.Request(f"{self.url}{path}", method=method, headers={"Authorization": f"token {self.token}"})
        return urllib.request.urlopen(request, timeout=timeout)

    def log_tail(self, n: int = 60) -> str:
        lines = self.log.read_text(errors="replace").splitlines()
        return "\n".join(lines[-n:])


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def copy_notebooks(dest: Path, source: Path = NOTEBOOKS) -> Path:
    """Copy the notebooks folder (without checkpoints) so a browser run never writes into the repo."""
    shutil.copytree(source, dest, ignore=shutil.ignore_patterns(".ipynb_checkpoints"), dirs_exist_ok=True)
    return dest


def _lab_user_settings(config_dir: Path) -> None:
    """Settings for a predictable page: no news/update toasts, every cell in the DOM (no windowing)."""
    settings = {
        "@jupyterlab/apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False},
        "@jupyterlab/notebook-extension/tracker": {"windowingMode": "none"},
    }
    for name, value in settings.items():
        path = config_dir / "lab" / "user-settings" / f"{name}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value))


def _wait_until_answering(url: str, process: subprocess.Popen, log: Path, timeout: float, token: str) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"server exited with {process.returncode}:\n{log.read_text(errors='replace')}")
        try:
            request = urllib.request.Request(url, headers={"Authorization": f"token {token}"})
            with urllib.request.urlopen(request, timeout=2) as response:
                if response.status == 200:
                    return
        except urllib.error.HTTPError as exc:  # answering, not yet ready: close the response it holds
            exc.close()
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass
        time.sleep(0.2)
    raise RuntimeError(f"server did not answer {url} within {timeout:.0f} s:\n{log.read_text(errors='replace')}")


def _stop(process: subprocess.Popen, grace: float = 10.0) -> None:
    """SIGTERM the server's process group (it shuts its kernels down), SIGKILL if it lingers."""
    if process.poll() is not None:
        return
    with contextlib.suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGTERM)
    try:
        process.wait(grace)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(grace)


def _die_with_parent() -> None:  # runs in the child between fork and exec
    """Ask Linux to SIGTERM the server when the process that started it dies, even by SIGKILL."""
    with contextlib.suppress(Exception):
        import ctypes

        PR_SET_PDEATHSIG = 1
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


@contextlib.contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """While a server runs, SIGTERM (``timeout``, CI cancelling) acts like Ctrl-C: pytest then runs its
    teardown and stops the server, instead of dying at once and leaving it behind."""

    def interrupt(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    try:
        previous = signal.signal(signal.SIGTERM, interrupt)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def jupyter_server(kind: str, root: Path, workdir: Path | None = None, timeout: float = 90.0) -> Iterator[Server]:
    """Start JupyterLab (``kind="lab"``) or Voila (``kind="voila"``) serving ``root``; stop it on exit.

    ``root`` should be a copy of the notebooks (:func:`copy_notebooks`). Config, runtime and data dirs are
    fresh directories under ``workdir`` (a temporary directory when None). Both require a random token
    (:attr:`Server.token`; open pages with :meth:`Server.page_url`) and keep XSRF checks on. Lab exposes
    ``window.jupyterapp``; Voila serves the folder, a notebook is at ``/voila/render/<name>``.
    Kernels inherit the environment of this Python (the project's venv).
    """
    with contextlib.ExitStack() as stack:
        if workdir is None:
            workdir = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix=f"qcsep-{kind}-")))
        env = dict(os.environ)
        for var, sub in [
            ("JUPYTER_CONFIG_DIR", "config"),
            ("JUPYTER_RUNTIME_DIR", "runtime"),
            ("JUPYTER_DATA_DIR", "data"),
            ("IPYTHONDIR", "ipython"),
        ]:
            (workdir / sub).mkdir(parents=True, exist_ok=True)
            env[var] = str(workdir / sub)
        env["JUPYTER_PLATFORM_DIRS"] = "1"  # silences jupyter_core's deprecation notice in the log
        port = free_port()
        token = secrets.token_urlsafe(24)
        if kind == "lab":
            _lab_user_settings(workdir / "config")
            # JupyterLab refuses to start as root without --allow-root (containers, CI): pass it only then.
            as_root = ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
            cmd = [
                sys.executable,
                "-m",
                "jupyterlab",
                "--no-browser",
                *as_root,
                "--ServerApp.ip=127.0.0.1",
                f"--ServerApp.port={port}",
                "--ServerApp.port_retries=0",
                f"--IdentityProvider.token={token}",
                "--ServerApp.password=",
                f"--ServerApp.root_dir={root}",
                "--LabApp.expose_app_in_browser=True",
                "--LabApp.news_url=None",
                "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
            ]
            ready = f"http://127.0.0.1:{port}/api/status"
        elif kind == "voila":
            cmd = [
                sys.executable,
                "-m",
                "voila",
                str(root),
                f"--port={port}",
                "--no-browser",
                "--Voila.ip=127.0.0.1",
                "--Voila.port_retries=0",
                f"--Voila.token={token}",
            ]
            ready = f"http://127.0.0.1:{port}/"
        else:
            raise ValueError(f"kind must be 'lab' or 'voila', got {kind!r}")
        log = workdir / f"{kind}.log"
        log_file = stack.enter_context(open(log, "wb"))
        stack.enter_context(_sigterm_as_interrupt())
        # Own process group (so _stop reaches the server's children); dies with us even if we are SIGKILLed
        # (its kernels follow: ipykernel exits when its parent goes).
        process = subprocess.Popen(
            cmd,
            cwd=root,
            env=env,
            stdout=log_file,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
            preexec_fn=_die_with_parent if sys.platform == "linux" else None,
        )
        stack.callback(_stop, process)
        _wait_until_answering(ready, process, log, timeout, token)
        yield Server(kind, f"http://127.0.0.1:{port}", root, log, process, token)


def shutdown_sessions(server: Server) -> None:
    """Shut every kernel of a Lab server down (between tests, so kernels do not pile up on 2 cores)."""
    with contextlib.suppress(OSError, ValueError):
        with server.request("/api/sessions", timeout=5) as response:
            sessions = json.load(response)
        for session in sessions:
            with contextlib.suppress(OSError):
                server.request(f"/api/sessions/{session['id']}", method="DELETE").close()


# --------------------------------------------------------------------------------------------- polling
def poll(probe: Callable[[], object], timeout: float, what: str, interval: float = 0.05):
    """Call ``probe`` until it returns something truthy; AssertionError naming ``what`` on timeout."""
    deadline = time.monotonic() + timeout
    while True:
        value = probe()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(interval)


# --------------------------------------------------------------------------------------------- notebooks
def notebook_slider_names(path: Path) -> list[str]:
    """Slider names (``qcsep-slider-<name>``) mentioned in a notebook's source, in order of appearance."""
    names: list[str] = []
    for cell in json.loads(path.read_text())["cells"]:
        for name in SLIDER_CLASS.findall("".join(cell["source"])):
            if name not in names:
                names.append(name)
    return names


_NOTEBOOK_STATE_JS = """
(name) => {
  const app = window.jupyterapp;
  if (!app) return {phase: 'loading'};
  const dialog = document.querySelector('.jp-Dialog');
  const w = app.shell.currentWidget;
  if (!w || !w.context || w.context.path !== name || !w.content || !w.content.widgets)
    return {phase: 'opening', dialog: !!dialog};
  const kernel = w.sessionContext.session && w.sessionContext.session.kernel;
  const unexecuted = [], errors = [];
  w.content.widgets.forEach((cell, i) => {
    if (cell.model.type !== 'code') return;
    if (!cell.model.sharedModel.getSource().trim()) return;  // Lab never executes an empty cell
    if (cell.model.executionCount === null) unexecuted.push(i);
    for (let j = 0; j < cell.model.outputs.length; j++) {
      const out = cell.model.outputs.get(j).toJSON();
      if (out.output_type === 'error') errors.push(`cell ${i}: ${out.ename}: ${out.evalue}`);
    }
  });
  return {phase: 'open', ready: w.context.isReady, kernel: kernel ? kernel.status : null,
          dialog: !!dialog, run: window.__qcsepRun || null, unexecuted, errors};
}
"""


def notebook_state(page, name: str) -> dict:
    """Kernel status, unexecuted code cells and error outputs of the open notebook (from Lab's model)."""
    return page.evaluate(_NOTEBOOK_STATE_JS, name)


def open_notebook(page, server: Server, name: str, timeout: float = 90.0) -> None:
    """Open ``name`` in JupyterLab and wait until its kernel is idle.

    A page that shows this server's Lab already opens the notebook in place (close the previous one with
    :func:`close_all_documents`); any other page loads Lab in a fresh workspace, so it restores nothing.
    A kernel-selection dialog (a notebook without kernelspec metadata) is accepted with the default kernel.
    """
    if page.url.startswith(f"{server.url}/lab") and page.evaluate("() => !!window.jupyterapp"):
        # Lab is already loaded in this tab (a reused page): open the notebook in place, saving a page load.
        page.evaluate("name => window.jupyterapp.commands.execute('docmanager:open', {path: name})", name)
    else:
        workspace = f"qcsep-{uuid.uuid4().hex[:8]}"
        page.goto(server.page_url(f"/lab/workspaces/{workspace}/tree/{name}?reset"), wait_until="domcontentloaded")

    def ready():
        state = notebook_state(page, name)
        if state.get("dialog"):
            accept = page.locator(".jp-Dialog .jp-mod-accept")
            if accept.count():
                accept.first.click()
        return state.get("phase") == "open" and state["ready"] and state["kernel"] == "idle"

    poll(ready, timeout, f"{name} to open with an idle kernel", interval=0.2)


def close_all_documents(page) -> None:
    """Close every document in Lab's main area without "save changes?" dialogs (the files are copies)."""
    page.evaluate("""() => {
      for (const w of Array.from(window.jupyterapp.shell.widgets('main'))) {
        if (w.context && w.context.model) w.context.model.dirty = false;
        w.dispose();
      }
    }""")


def run_all_and_wait(page, name: str, timeout: float = RUN_TIMEOUT_S) -> dict:
    """Run all cells (Lab's own command) and wait until the run finished and the kernel is idle.

    Returns the final :func:`notebook_state`. Lab stops a run at the first error, so a run that ends with an
    error output returns early; :func:`assert_no_errors` then reports it. A finished error-free run with
    unexecuted cells fails here.
    """
    page.evaluate("""() => {
      window.__qcsepRun = {done: false, ok: null};
      window.jupyterapp.commands.execute('notebook:run-all-cells').then(
        ok => { window.__qcsepRun = {done: true, ok: ok}; },
        err => { window.__qcsepRun = {done: true, ok: false, error: String(err)}; });
    }""")

    def finished():
        state = notebook_state(page, name)
        run = state.get("run") or {}
        return state if run.get("done") and state.get("kernel") == "idle" else None

    state = poll(finished, timeout, f"all cells of {name} to run", interval=0.25)
    if not state["errors"] and state["unexecuted"]:
        raise AssertionError(f"{name}: run finished ({state['run']}) but code cells {state['unexecuted']} never executed")
    return state


def page_errors(page, name: str | None = None) -> list[str]:
    """Everything that looks like an error on the page: error outputs in the notebook model (Lab),
    stderr outputs with a traceback, exception or warning (also inside Output widgets), widgets that failed
    to render."""
    problems = []
    if name is not None:
        problems += notebook_state(page, name).get("errors", [])
    for text in page.locator(STDERR_SELECTOR).all_inner_texts():
        if PROBLEM_TEXT.search(text):
            problems.append("stderr output:\n" + text.strip()[-3000:])
    for text in page.locator(".jupyter-widgets, .jp-OutputArea-output").all_inner_texts():
        if text.strip().startswith("Error displaying widget"):
            problems.append(text.strip())
    return problems


def assert_no_errors(page, name: str | None = None) -> None:
    problems = page_errors(page, name)
    assert not problems, f"{len(problems)} error output(s):\n\n" + "\n\n".join(problems)


def write_notebook(path, *sources: str) -> str:
    """A minimal nbformat-4 notebook with these code cells; returns its file name."""
    cells = [{"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [], "source": source} for source in sources]
    path.write_text(
        json.dumps(
            {
                "cells": cells,
                "nbformat": 4,
                "nbformat_minor": 5,
                "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
            }
        )
    )
    return path.name


# A stand-in for a qcsep slider notebook (a figure, an alpha slider, a separation readout), for the harness's
# own tests and the latency benchmark. Written at run time into a server's temporary copy, never into the repo.
DEMO_SLIDER_NOTEBOOK = [
    "%matplotlib widget\nimport numpy as np, matplotlib.pyplot as plt, ipywidgets as widgets\nimport qcsep",
    """\
r = np.linspace(0, 8, 400)
fig, ax = plt.subplots(figsize=(5, 3))
line, = ax.plot(r, qcsep.relative_amplitude(qcsep.Suspension(alpha=6, eps=4, xi=0.4), r))
ax.set_ylim(0, 3)
alpha = widgets.FloatSlider(value=6, min=2, max=12, step=0.1, description="alpha")
alpha.add_class("qcsep-slider-alpha")
readout = widgets.HTML()
readout.add_class("qcsep-readout")

def update(change=None):
    car = qcsep.Suspension(alpha=alpha.value, eps=4, xi=0.4)
    line.set_ydata(qcsep.relative_amplitude(car, r))
    fig.canvas.draw_idle()
    readout.value = "separation points S: r = " + ", ".join(f"{x:.3f}" for x in qcsep.separation_points(car))

alpha.observe(update, "value")
update()
display(widgets.VBox([alpha, readout]))  # ipympl shows the figure itself (interactive mode)""",
]


def open_in_voila(page, server: Server, name: str, timeout: float = RUN_TIMEOUT_S) -> None:
    """Load ``name`` as a Voila app and wait until Voila finished executing it (its spinner is gone).

    Widgets may appear a moment later: poll for what the test needs (:func:`assert_figures_rendered`,
    :func:`poll` on :func:`slider_names`).
    """
    page.goto(server.page_url(f"/voila/render/{name}"), wait_until="domcontentloaded")
    # Voila 0.5 shows "Running ..." in #loading while it executes cells and removes it when done.
    poll(
        lambda: page.evaluate("() => document.readyState === 'complete' && !document.getElementById('loading')"),
        timeout,
        f"Voila to render {name}",
        0.2,
    )


def open_as_served(page, server: Server, name: str) -> None:
    """Open ``name`` as its server shows it: in Lab, Run All and check that no cell failed; in Voila, render it."""
    if server.kind == "lab":
        open_notebook(page, server, name)
        run_all_and_wait(page, name)
        assert_no_errors(page, name)
    else:
        open_in_voila(page, server, name)


class NoChromium(RuntimeError):
    """No Chromium to drive (a benchmark reports it and exits 1)."""


@contextlib.contextmanager
def bench_browser(notebooks: dict[str, list[str]], prefix: str = "qcsep-bench-") -> Iterator[tuple[object, Path, Path]]:
    """For a browser benchmark: headless Chromium and a temporary copy of the notebooks plus ``notebooks``
    (``{name: cell sources}``, e.g. a baseline); yields ``(browser, notebooks_root, tmp)``.

    Raises :class:`NoChromium` when there is no Chromium.
    """
    executable = chromium_executable()
    if executable is None:
        raise NoChromium(f"no Chromium: set {CHROMIUM_ENV} or apt-get install chromium")
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix=prefix) as tmp, sync_playwright() as playwright:
        tmp = Path(tmp)
        root = copy_notebooks(tmp / "notebooks")
        for name, cells in notebooks.items():
            write_notebook(root / name, *cells)
        browser = launch_chromium(playwright, executable)
        try:
            yield browser, root, tmp
        finally:
            browser.close()
