"""The atlas's size is estimated before anything is allocated, and its pool workers die with their caller.

What will not fit in memory is refused with how much it needs and how to run it instead
(``atlas_to_zarr`` block by block, a cluster); an axis of a billion values is refused before it
is made; after a SIGKILL of ``python -m qcsep atlas`` no worker keeps computing for nobody.
The memory limits are real ones (``RLIMIT_DATA`` of a subprocess), not a patched estimate.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

pytest.importorskip("xarray")

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
GIB = 2**30


def limit_data(extra_bytes: int):
    """A preexec_fn: the child may allocate ``extra_bytes`` of data beyond what Python and qcsep take (~1-2 GB)."""

    def apply():
        import resource

        resource.setrlimit(resource.RLIMIT_DATA, (3 * GIB + extra_bytes, resource.RLIM_INFINITY))

    return apply


def run_python(code: str, *, preexec_fn=None, timeout=300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, env=ENV, cwd=ROOT, timeout=timeout, preexec_fn=preexec_fn
    )


@pytest.mark.slow
def test_an_atlas_too_large_for_memory_is_refused_before_it_is_allocated():
    # 1e4 x 1e4 cells: 6.2 GB of variables. With ~1 GB to spare the old code died of a MemoryError
    # in np.full; now the estimate refuses it and says how to compute it instead.
    done = run_python(
        """
        import resource, numpy as np, qcsep
        status = dict(line.split(":", 1) for line in open("/proc/self/status"))
        used = int(status["VmData"].split()[0]) * 1024
        resource.setrlimit(resource.RLIMIT_DATA, (used + 2**30, resource.RLIM_INFINITY))
        try:
            qcsep.atlas(alpha=np.linspace(1, 10, 10_000), r=np.linspace(0.1, 10, 10_000), eps=8, xi=0.1, progress=False)
        except ValueError as exc:
            print(exc)
        """
    )
    assert done.returncode == 0, done.stderr
    message = done.stdout
    assert "100000000 cells" in message and "6.32 GB" in message, message
    assert "atlas_to_zarr" in message and "cluster" in message, message


@pytest.mark.slow
def test_a_block_too_large_for_memory_is_refused_by_atlas_to_zarr(tmp_path):
    # Every block holds whole r-rows: 16 rows of a million r values are 4 GB each, however the store is written.
    store = tmp_path / "big.zarr"
    done = run_python(
        f"""
        import resource, numpy as np, qcsep
        status = dict(line.split(":", 1) for line in open("/proc/self/status"))
        used = int(status["VmData"].split()[0]) * 1024
        resource.setrlimit(resource.RLIMIT_DATA, (used + 2**30, resource.RLIM_INFINITY))
        try:
            qcsep.atlas_to_zarr({str(store)!r}, alpha=np.linspace(1, 10, 64), r=np.linspace(0.1, 10, 1_000_000), eps=8,
                                xi=0.1, workers=2, progress=False)
        except ValueError as exc:
            print(exc)
        """
    )
    assert done.returncode == 0, done.stderr
    assert "a block of 16 alpha x 1000000 r values needs about 4 GB" in done.stdout, done.stdout
    assert "fewer r values" in done.stdout
    assert not store.exists()  # refused before the store was made


@pytest.mark.slow
def test_a_billion_r_values_are_refused_in_one_line_before_they_are_made(tmp_path):
    # np.linspace of 1e9 values alone is 8 GB: the old command allocated 7.45 GiB and died with a traceback.
    out = tmp_path / "atlas.zarr"
    done = subprocess.run(
        [sys.executable, "-m", "qcsep", "atlas", "--alpha", "3", "--r", "0.1:10:1000000000", "--eps", "8", "--xi", "0.1", "--out", str(out)],
        capture_output=True,
        text=True,
        env=ENV,
        cwd=ROOT,
        timeout=300,
        preexec_fn=limit_data(GIB),
    )
    assert done.returncode == 2, done
    assert "Traceback" not in done.stderr
    errors = [line for line in done.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and "--r" in errors[0] and "1000000" in errors[0], done.stderr
    assert not out.exists()


def test_the_python_api_refuses_an_axis_beyond_max_axis_values():
    import numpy as np

    import qcsep
    from qcsep.atlas import MAX_AXIS_VALUES

    with pytest.raises(ValueError, match="^r must have at most MAX_AXIS_VALUES"):
        qcsep.atlas(3.0, np.linspace(0.1, 10, MAX_AXIS_VALUES + 1), eps=8.0, xi=0.1, progress=False)


def descendants(pid: int) -> set[int]:
    """Every live descendant of ``pid``, from /proc (Linux)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            children.setdefault(int(fields[1]), []).append(int(entry))
    found, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in found:
                found.add(child)
                todo.append(child)
    return found


def alive(pid: int) -> bool:
    """Running (a zombie no one reaps in a container counts as gone: it computes nothing)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except OSError:
        return False


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG and /proc are Linux's")
def test_pool_workers_die_with_the_atlas_command_after_sigkill(tmp_path):
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "qcsep",
            "atlas",
            # Far more work than the test waits for (~400 000 cells, minutes on two cores): the command
            # must still be computing when it is killed, however fast the machine.
            "--alpha",
            "2:4:200",
            "--r",
            "0.3:3:2000",
            "--eps",
            "8",
            "--xi",
            "0.08",
            "--chunk",
            "1",
            "--workers",
            "2",
            "--no-progress",
            "--out",
            str(tmp_path / "a.zarr"),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env=ENV,
        cwd=ROOT,
    )
    try:
        # Wait for the forkserver and both workers (and whatever else the pool starts) to be up and busy.
        deadline, seen, stable_since = time.monotonic() + 240, set(), None
        while time.monotonic() < deadline and proc.poll() is None:
            now = descendants(proc.pid)
            if now - seen:
                seen |= now
                stable_since = time.monotonic()
            if len(seen) >= 3 and stable_since is not None and time.monotonic() - stable_since > 5:
                break
            time.sleep(0.2)
        assert proc.poll() is None, proc.stderr.read()
        assert len(seen) >= 3, seen  # forkserver + 2 workers
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        time.sleep(3)
        left = sorted(pid for pid in seen if alive(pid))
        assert left == [], f"still running 3 s after SIGKILL of their caller: {left}"
    finally:
        if proc.poll() is None:
            proc.kill()
        for pid in descendants(proc.pid) | locals().get("seen", set()):
            if alive(pid):
                os.kill(pid, signal.SIGKILL)  # only processes this test started
        proc.stderr.close()
