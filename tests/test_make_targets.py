"""What ``make app`` and ``make binder-link`` do, checked by running them (the Makefile is the user's entry point)."""

import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
VENV = Path(sys.executable).parent.parent
needs_make = pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")


def _app_command(**variables) -> list[str]:
    """The voila command line ``make app`` runs (``make -n``: printed, not run; the install steps are skipped)."""
    args = [f"{k}={v}" for k, v in variables.items()]
    dry = subprocess.run(["make", "-n", "-s", "-C", str(ROOT), "app", *args], capture_output=True, text=True, check=True)
    line = [ln for ln in dry.stdout.splitlines() if "/bin/voila " in ln][-1]
    return shlex.split(line)


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    def redirect_request(self, *args, **kwargs):
        return None  # report the redirect (to the login page) instead of following it


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@needs_make
def test_make_app_uses_its_own_port_a_token_and_loopback():
    command = _app_command()
    assert "--token" in command  # Voila's auto_token: a random token, printed in the URL to open
    port = next(int(a.split("=", 1)[1]) for a in command if a.startswith("--port="))
    assert port != 8888  # Lab's default: the dashboard and Lab run side by side
    assert "--Voila.ip=127.0.0.1" in command
    # Asked for, it serves the class network (the token still guards it).
    assert "--Voila.ip=0.0.0.0" in _app_command(APP_IP="0.0.0.0")
    assert "--port=9001" in _app_command(APP_PORT=9001)


@needs_make
@pytest.mark.slow
def test_make_app_server_refuses_requests_without_its_token(tmp_path):
    port = _free_port()
    command = _app_command(APP_PORT=port)
    command[0] = str(VENV / "bin" / "voila")  # the environment running the tests, not the Makefile's .venv
    env = {**os.environ, "JUPYTER_RUNTIME_DIR": str(tmp_path), "BROWSER": "true"}
    server = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        output, url = "", None
        deadline = time.monotonic() + 120
        while url is None and time.monotonic() < deadline:
            line = server.stdout.readline()
            if not line:
                break
            output += line
            found = re.search(rf"http://127\.0\.0\.1:{port}/\?token=(\w+)", line)
            url = found and found.group(0)
        assert url, output
        assert len(url.split("token=")[1]) >= 32
        # Without the token the dashboard is not rendered (no kernel started): a redirect to the login page.
        opener = urllib.request.build_opener(_NoRedirect)
        with pytest.raises(urllib.error.HTTPError) as refused:
            opener.open(f"http://127.0.0.1:{port}/", timeout=30)
        with refused.value:
            assert refused.value.code == 302 and "/login" in refused.value.headers["Location"]
        # Bound to loopback only: another address of this machine does not answer.
        others = [a[4][0] for a in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET) if not a[4][0].startswith("127.")]
        for address in others:
            with socket.socket() as s, pytest.raises(OSError):
                s.settimeout(2)
                s.connect((address, port))
    finally:
        server.terminate()
        server.wait(timeout=30)
        server.stdout.close()


@needs_make
@pytest.mark.parametrize("remote, slug", [("git@github.com:someone/qcsep.git", "someone/qcsep"),
                                          ("https://github.com/a-b/c.d.git", "a-b/c.d")])
def test_make_binder_link_prints_links_of_the_origin_remote(tmp_path, remote, slug):
    shutil.copy(ROOT / "Makefile", tmp_path / "Makefile")
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    subprocess.run(["git", "-C", str(tmp_path), "remote", "add", "origin", remote], check=True)
    done = subprocess.run(["make", "-s", "-C", str(tmp_path), "binder-link"], capture_output=True, text=True, check=True)
    assert f"https://mybinder.org/v2/gh/{slug}/HEAD?urlpath=lab/tree/notebooks/00_index.ipynb" in done.stdout
    assert f"https://mybinder.org/v2/gh/{slug}/HEAD?urlpath=voila/render/notebooks/09_explorer.ipynb" in done.stdout


@needs_make
def test_make_binder_link_without_a_github_remote_says_how(tmp_path):
    shutil.copy(ROOT / "Makefile", tmp_path / "Makefile")
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    done = subprocess.run(["make", "-s", "-C", str(tmp_path), "binder-link"], capture_output=True, text=True, check=True)
    assert "no GitHub remote" in done.stdout and "mybinder.org" not in done.stdout


def test_no_notebook_links_to_a_placeholder_binder():
    # A badge must work when clicked: no OWNER placeholder anywhere (the index names make binder-link instead).
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        text = path.read_text(encoding="utf-8")
        for link in re.findall(r"https://mybinder\.org/v2/[^)\s\"]*", text):
            assert "OWNER" not in link, (path.name, link)
    index = (ROOT / "notebooks" / "00_index.ipynb").read_text(encoding="utf-8")
    assert "make binder-link" in index


@needs_make
def test_a_first_make_lab_says_what_each_long_step_does():
    # make -n -B prints the install recipe without running it: every slow command follows a line saying what it is.
    dry = subprocess.run(["make", "-n", "-s", "-B", "-C", str(ROOT), ".venv/.installed-lab"], capture_output=True, text=True, check=True)
    lines = dry.stdout.splitlines()
    slow = [i for i, line in enumerate(lines) if "pip install" in line or "compile_kernels.py" in line]
    assert len(slow) >= 3
    for step, i in enumerate(slow, start=1):
        assert lines[i - 1].startswith("echo ") and f"[make lab {step}/{len(slow)}]" in lines[i - 1], lines[i - 1]
    install = next(line for line in lines if "-e '.[lab]'" in line)
    assert "--quiet" not in install  # pip lists what it downloads and installs: the user sees it moving
