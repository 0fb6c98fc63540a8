"""Binder: repo2docker accepts binder/, installs this package, and pins what the tests run with."""

import re
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
REQUIREMENTS = ROOT / "binder" / "requirements.txt"


def _requirement_lines():
    lines = [line.split("#")[0].strip() for line in REQUIREMENTS.read_text().splitlines()]
    return [line for line in lines if line]


def test_binder_installs_the_package_itself():
    # repo2docker reads only binder/ when it exists, so the package must be installed from there.
    assert "-e ." in _requirement_lines()
    assert (ROOT / "binder" / "runtime.txt").read_text().strip() == "python-3.11"


def test_binder_pins_the_versions_the_tests_run_with():
    pins = dict(line.split("==") for line in _requirement_lines() if "==" in line)
    assert {"numpy", "scipy", "sympy", "matplotlib", "ipywidgets", "ipympl", "jupyterlab"} <= set(pins)
    mismatched = {name: (pin, metadata.version(name)) for name, pin in pins.items() if metadata.version(name) != pin}
    assert not mismatched, f"binder/requirements.txt pins differ from this environment: {mismatched}"


def test_repo2docker_accepts_the_binder_folder():
    exe = shutil.which("jupyter-repo2docker", path=str(Path(sys.executable).parent))
    if exe is None:
        pytest.fail("jupyter-repo2docker is not installed (it is in the 'test' extra)")
    # --no-build --no-run only detects the build pack and prints the Dockerfile (no Docker needed).
    done = subprocess.run([exe, "--no-build", "--no-run", str(ROOT)], capture_output=True, text=True, timeout=300)
    output = done.stdout + done.stderr
    assert done.returncode == 0, output[-3000:]
    assert "python=3.11" in output
    assert re.search(r'pip install .*-r "binder/requirements.txt"', output)
    # The requirements are installed after the repository is copied in, so "-e ." resolves.
    assert output.index("COPY --chown=0:0 src/ ") < output.index('-r "binder/requirements.txt"')
    # The numba kernels are compiled into the image after qcsep is installed (binder/postBuild).
    assert output.index('-r "binder/requirements.txt"') < output.index("RUN ./binder/postBuild")
    assert "tools/compile_kernels.py" in (ROOT / "binder" / "postBuild").read_text()
