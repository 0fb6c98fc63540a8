"""``python -m qcsep atlas``: every bad value ends in one line naming its option and exit code 2, Ctrl-C in one line and 130.

As the figures command does (tests/test_cli.py): no traceback, nothing computed, no store made.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("xarray")

from qcsep.cli.figures import main

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
GOOD = {"--alpha": "3", "--r": "0.5,1", "--eps": "8", "--xi": "0.1", "--workers": "1"}


def run_in_process(capsys, out: Path, **changes) -> tuple[int, str]:
    options = {**GOOD, "--out": str(out), **changes}
    argv = ["atlas", "--no-progress", *[part for key, value in options.items() for part in (key, value)]]
    try:
        code = main(argv)
    except SystemExit as stop:  # argparse's own usage errors
        code = stop.code
    return code, capsys.readouterr().err


def assert_one_line_naming(code: int, err: str, option: str) -> None:
    assert code == 2, err
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if "error:" in line]
    assert len(errors) == 1, err
    assert option in errors[0], err


@pytest.mark.parametrize(
    "option, value",
    [
        ("--alpha", "-1"),
        ("--alpha", "3,2"),  # decreasing: was a ValueError traceback from atlas_to_zarr
        ("--alpha", "1e7"),
        ("--r", "0"),
        ("--r", "nan"),
        ("--r", "1e300"),  # beyond the nonlinear model's range
        ("--r", "0.1:10:0"),
        ("--eps", "inf"),
        ("--xi", "-0.1"),
        ("--y0", "0"),
        ("--y0", "abc"),
        ("--chunk", "0"),
        ("--chunk", "two"),
        ("--workers", "0"),
        ("--out", ""),
        ("--out", "."),
    ],
)
def test_a_bad_value_is_one_line_naming_its_option(capsys, tmp_path, option, value):
    out = tmp_path / "atlas.zarr"
    code, err = run_in_process(capsys, out, **{option: value})
    assert_one_line_naming(code, err, option)
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_store_of_another_grid_is_one_line_naming_out(capsys, tmp_path):
    out = tmp_path / "atlas.zarr"
    assert run_in_process(capsys, out)[0] == 0
    code, err = run_in_process(capsys, out, **{"--r": "0.5,1.1"})
    assert_one_line_naming(code, err, "other r values")


def test_a_bad_value_from_the_command_line_exits_2_without_a_traceback(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "qcsep", "atlas", "--alpha", "3,2", "--r", "0.5", "--eps", "8", "--xi", "0.1", "--out", str(tmp_path / "a.zarr")],
        capture_output=True,
        text=True,
        env=ENV,
        cwd=ROOT,
        timeout=300,
    )
    assert_one_line_naming(done.returncode, done.stderr, "--alpha")


@pytest.mark.slow
def test_ctrl_c_is_one_line_saying_what_is_complete_and_exit_130(tmp_path):
    import zarr

    out = tmp_path / "a.zarr"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "qcsep",
            "atlas",
            # 60 rows: far more than the first complete one the test waits for, so the command is still
            # running when Ctrl-C comes, however fast the machine.
            "--alpha",
            "2:4:60",
            "--r",
            "0.3:3:200",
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
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=ROOT,
    )
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                if zarr.open_group(out, mode="r")["row_complete"][...].sum() >= 1:
                    break
            except Exception:  # not created yet
                pass
            time.sleep(0.2)
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, (proc.returncode, stderr)
    assert "Traceback" not in stderr, stderr
    lines = [line for line in stderr.splitlines() if "interrupted" in line]
    assert len(lines) == 1 and "of 60 rows complete" in lines[0] and "resume" in lines[0], stderr
