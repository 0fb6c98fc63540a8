"""``python -m qcsep figures`` as a user runs it (subprocesses): bad options, bad folders, symlinks, Ctrl-C.

Every bad option ends with exit code 2 and one line naming it (no traceback, nothing
drawn); files are written atomically (temporary name in the folder, then renamed), so a planted
symlink is replaced and its target untouched, and a SIGINT mid-run leaves only whole files and
says what was written.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import matplotlib.image as mimage
import pytest

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
FAST = ["--only", "paper", "--format", "svg", "--dpi", "60", "--width", "6", "--no-nonlinear"]


def run(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "qcsep", *args], capture_output=True, text=True, timeout=timeout, env=ENV, cwd=ROOT)


def assert_one_line_error(result, *needles):
    assert result.returncode == 2, result
    assert "Traceback" not in result.stderr
    error_lines = [line for line in result.stderr.splitlines() if "error:" in line]
    assert len(error_lines) == 1, result.stderr
    for needle in needles:
        assert needle in error_lines[0], result.stderr


@pytest.mark.parametrize(
    "option, value",
    [
        ("--dpi", "0.5"),  # was SIGFPE, no message
        ("--dpi", "3"),  # was a FreeType traceback
        ("--dpi", "1e6"),  # was a MemoryError
        ("--dpi", "nan"),
        ("--dpi", "inf"),
        ("--dpi", "ten"),
        ("--width", "1e5"),  # was a ValueError traceback
        ("--width", "0"),
        ("--width", "-7"),
        ("--format", "gif"),
    ],
)
def test_bad_option_values_are_rejected_before_drawing(tmp_path, option, value):
    out = tmp_path / "figs"
    result = run("figures", "--out", str(out), option, value)
    assert_one_line_error(result, option)
    assert not out.exists()


def test_a_raster_too_wide_is_rejected(tmp_path):
    result = run("figures", "--out", str(tmp_path), "--width", "40", "--dpi", "1200")
    assert_one_line_error(result, "--width", "--dpi", "pixels")
    assert not any(tmp_path.iterdir())


def test_out_that_is_a_file(tmp_path):
    target = tmp_path / "a_file"
    target.write_text("keep me")
    assert_one_line_error(run("figures", "--out", str(target), *FAST), "--out", "is a file")
    assert target.read_text() == "keep me"


def test_out_under_a_file(tmp_path):
    (tmp_path / "a_file").write_text("keep me")
    assert_one_line_error(run("figures", "--out", str(tmp_path / "a_file" / "sub"), *FAST), "--out", "under")


def test_out_empty_string():
    assert_one_line_error(run("figures", "--out", "", *FAST), "--out")


@pytest.mark.parametrize("folder", ["/proc", "/sys/qcsep-cannot-exist"])
def test_out_not_writable(folder):
    # chmod does not stop root (the tests may run as root); these folders refuse everyone.
    assert_one_line_error(run("figures", "--out", folder, *FAST), "--out", folder, "not a writable folder")


@pytest.mark.slow
def test_files_are_listed_as_written_and_no_temporary_file_remains(tmp_path):
    result = run("figures", "--out", str(tmp_path), *FAST)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == 6 and all(line.startswith("wrote ") for line in lines)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(Path(line.split()[1]).name for line in lines)


@pytest.mark.slow
def test_a_planted_symlink_is_replaced_and_its_target_untouched(tmp_path):
    out = tmp_path / "figs"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("not a figure")
    (out / "fig1_model.svg").symlink_to(victim)
    result = run("figures", "--out", str(out), *FAST)
    assert result.returncode == 0, result.stderr
    assert victim.read_text() == "not a figure"
    figure = out / "fig1_model.svg"
    assert not figure.is_symlink() and b"<svg" in figure.read_bytes()[:2000]


@pytest.mark.slow
def test_existing_files_are_replaced_whole(tmp_path):
    stale = tmp_path / "fig2_frequency_response.svg"
    stale.write_text("old")
    assert run("figures", "--out", str(tmp_path), *FAST).returncode == 0
    assert stale.read_bytes().rstrip().endswith(b"</svg>")


@pytest.mark.slow
def test_ctrl_c_mid_run_leaves_only_whole_files_and_says_so(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "qcsep", "figures", "--out", str(tmp_path), "--only", "paper", "--format", "png,svg,pdf", "--dpi", "80"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=ROOT,
    )
    listed = []
    deadline = time.monotonic() + 240
    while len(listed) < 2 and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        listed.append(line)
    assert len(listed) == 2, "the command did not start writing"
    proc.send_signal(signal.SIGINT)
    rest, err = proc.communicate(timeout=240)
    listed += rest.splitlines(keepends=True)
    assert proc.returncode == 130, (proc.returncode, err)
    assert "Traceback" not in err and "interrupted" in err
    assert f"{len(listed)} of 18 files written" in err
    assert len(listed) < 18  # it really stopped early (after the file being written when Ctrl-C came)
    assert "stopping after the current file" in err
    names = {Path(line.split()[1]).name: int(line.split("(")[1].split()[0]) for line in listed}
    # Only the listed files exist (no temporary file), each whole at its listed size.
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)
    for name, size in names.items():
        data = (tmp_path / name).read_bytes()
        assert len(data) == size
        if name.endswith(".png"):
            assert mimage.imread(tmp_path / name).shape[0] > 100
        elif name.endswith(".pdf"):
            assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
        else:
            assert data.rstrip().endswith(b"</svg>")


@pytest.mark.slow
def test_a_second_ctrl_c_stops_at_once_and_removes_the_temporary_file(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "qcsep", "figures", "--out", str(tmp_path), "--only", "paper", "--format", "png,svg,pdf", "--dpi", "80"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=ROOT,
    )
    assert proc.stdout.readline().startswith("wrote ")
    proc.send_signal(signal.SIGINT)
    time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=240)
    # Exit code 130, or (Python's own convention after a KeyboardInterrupt) death by SIGINT, which a
    # shell reports as 130 too.
    assert proc.returncode in (130, -signal.SIGINT) and "Traceback" not in err, err
    assert "interrupted" in err
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".part")]


def test_version():
    result = run("--version")
    assert result.returncode == 0 and result.stdout.startswith("qcsep ")
