"""The pinned environment: one lock (constraints.txt) for the tests, Lab, the app and Binder.

``make lock`` writes ``constraints.txt`` from pyproject's bounds; every install (the Makefile's and Binder's)
uses it as a pip constraints file. These tests check that Binder installs through the lock and pins nothing of its
own, that the lock covers what qcsep needs, that the environment the tests run in is the locked one, and that
repo2docker accepts the Binder folder.
"""

import platform
import re
import shutil
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
REQUIREMENTS = ROOT / "binder" / "requirements.txt"
LOCK = ROOT / "constraints.txt"


def _lines(path: Path) -> list[str]:
    lines = [line.split("#")[0].strip() for line in path.read_text().splitlines()]
    return [line for line in lines if line]


def _lock_pins() -> dict[str, str]:
    pins = {}
    for line in _lines(LOCK):
        name, _, version = line.partition("==")
        assert version, f"constraints.txt: {line!r} is not an exact pin (name==version)"
        pins[canonicalize_name(name)] = version
    return pins


def _installed() -> dict[str, str]:
    return {canonicalize_name(dist.metadata["Name"]): dist.version for dist in metadata.distributions()}


def test_binder_installs_the_package_through_the_lock():
    lines = _lines(REQUIREMENTS)
    # repo2docker reads only binder/ when it exists, so the package must be installed from there, with the
    # notebook stack (lab) and the app (Voila), constrained by the very lock the tests run with.
    assert "-c ../constraints.txt" in lines
    assert "-e .[lab,app]" in lines
    assert (ROOT / "binder" / "runtime.txt").read_text().strip() == "python-3.11"


def test_binder_pins_nothing_of_its_own():
    # A version written in binder/requirements.txt could disagree with the lock; every line is the lock,
    # the package, or an option.
    own = [line for line in _lines(REQUIREMENTS) if not line.startswith("-")]
    assert not own, f"binder/requirements.txt names packages outside the lock: {own}"
    # And the lock it points at is the one in the repository.
    (constraint,) = [line.split(None, 1)[1] for line in _lines(REQUIREMENTS) if line.startswith("-c ")]
    assert (REQUIREMENTS.parent / constraint).resolve() == LOCK


def test_every_install_of_the_makefile_goes_through_the_lock():
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(r"^LOCK := constraints\.txt$", makefile, flags=re.M)
    assert re.search(r"^PIP_INSTALL = .*pip install .*--constraint \$\(LOCK\)", makefile, flags=re.M)
    recipes = [line.strip() for line in makefile.splitlines() if line.startswith("\t")]
    # `make lock` alone resolves afresh (in its throw-away venv); every other install is constrained.
    unlocked = [line for line in recipes if "pip install" in line and "$(LOCK_VENV)" not in line]
    assert not unlocked, f"Makefile installs without the lock: {unlocked}"
    assert sum("$(PIP_INSTALL) -e" in line for line in recipes) >= 3  # lab, app, test


def test_lock_says_where_it_comes_from_and_pins_every_dependency():
    text = LOCK.read_text()
    assert "make lock" in text
    pins = _lock_pins()
    # Every requirement of qcsep and of each extra the Makefile or Binder installs is pinned.
    requirements = [Requirement(r) for r in metadata.requires("qcsep") or []]
    extras = {"lab", "app", "test", "atlas", "docs", "lint"}
    wanted = {
        canonicalize_name(req.name)
        for req in requirements
        if req.name != "qcsep" and (req.marker is None or any(req.marker.evaluate({"extra": e}) for e in extras))
    }
    missing = wanted - set(pins)
    assert not missing, f"constraints.txt does not pin {sorted(missing)}: run `make lock`"
    # Each pin satisfies pyproject's bound for it (a lock older than a raised bound is stale).
    for req in requirements:
        name = canonicalize_name(req.name)
        if name in pins and req.specifier:
            assert req.specifier.contains(pins[name], prereleases=True), (
                f"constraints.txt pins {name}=={pins[name]}, outside pyproject's {req.specifier}: run `make lock`"
            )


def test_the_tests_run_in_the_locked_environment():
    pins = _lock_pins()
    installed = _installed()
    mismatched = {name: (pin, installed[name]) for name, pin in pins.items()
                  if name in installed and installed[name] != pin}
    assert not mismatched, (
        f"installed versions differ from constraints.txt (lock, installed): {mismatched}; "
        "reinstall with `make test` (it installs with --constraint constraints.txt)"
    )
    header = re.search(r"Resolved with Python (\S+) on (\S+)", LOCK.read_text())
    assert header, "constraints.txt lacks its 'Resolved with Python ...' line: run `make lock`"
    locked_python, locked_platform = header.groups()
    if (platform.python_version(), f"{sys.platform}-{platform.machine()}") == (locked_python, locked_platform):
        # On the interpreter and platform the lock was made for, everything it names is installed
        # (`make test` installs every extra): a pin nothing installs is a stale lock.
        absent = sorted(set(pins) - set(installed))
        assert not absent, f"constraints.txt pins packages this environment lacks: {absent}"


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
    # The requirements are installed after the repository is copied in, so "-e ." and the lock resolve.
    assert output.index("COPY --chown=0:0 src/ ") < output.index('-r "binder/requirements.txt"')
    # The numba kernels are compiled into the image after qcsep is installed (binder/postBuild).
    assert output.index('-r "binder/requirements.txt"') < output.index("RUN ./binder/postBuild")
    assert "tools/compile_kernels.py" in (ROOT / "binder" / "postBuild").read_text()
