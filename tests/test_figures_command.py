"""``python -m qcsep figures``: every figure written, non-empty, at the stated size."""

import struct
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mimage
import pytest

from qcsep.cli.figures import main

# Integration checks (the figures command writes every figure in every format): `make test` runs them, the fast inner loop does not.
pytestmark = pytest.mark.slow

NAMES = ["fig1_model", "fig2_frequency_response", "fig3_stiffness_ratio", "fig4_separation_boundary", "fig5_two_branches", "fig6_mass_ratio_series"]


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from the PNG header's IHDR chunk."""
    data = path.read_bytes()[:24]
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures") / "new" / "folder"  # created by the command
    assert main(["figures", "--out", str(out), "--only", "paper", "--format", "png,svg,pdf", "--dpi", "60", "--width", "6"]) == 0
    return out


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_every_figure_is_written_and_not_empty(written, fmt):
    files = sorted(p.stem for p in written.glob(f"*.{fmt}"))
    assert files == NAMES
    for name in NAMES:
        assert (written / f"{name}.{fmt}").stat().st_size > 2000


def test_png_pixel_size_is_figsize_times_dpi(written):
    for name in NAMES:
        height_in = 6 * 5 / 8 if name == "fig1_model" else 6 * 4.8 / 7.5
        expected = (round(6 * 60), round(height_in * 60))
        assert png_size(written / f"{name}.png") == expected
        # and the file decodes to that many pixels
        assert mimage.imread(written / f"{name}.png").shape[:2] == expected[::-1]


def test_files_start_like_their_format(written):
    assert (written / "fig4_separation_boundary.pdf").read_bytes()[:5] == b"%PDF-"
    assert b"<svg" in (written / "fig4_separation_boundary.svg").read_bytes()[:2000]


def test_rerun_gives_identical_vector_files(tmp_path):
    # No dates, fixed SVG ids: the same command writes the same bytes (reproducible figures).
    args = ["figures", "--only", "paper", "--format", "svg", "--dpi", "60", "--width", "6", "--no-nonlinear"]
    for run in ("a", "b"):
        assert main([*args, "--out", str(tmp_path / run)]) == 0
    for name in NAMES:
        assert (tmp_path / "a" / f"{name}.svg").read_bytes() == (tmp_path / "b" / f"{name}.svg").read_bytes(), name


def test_module_entry_point_and_bad_arguments(tmp_path):
    ok = subprocess.run([sys.executable, "-m", "qcsep", "figures", "--help"], capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0 and "--format" in ok.stdout
    bad = subprocess.run(
        [sys.executable, "-m", "qcsep", "figures", "--out", str(tmp_path), "--format", "gif"], capture_output=True, text=True, timeout=120
    )
    assert bad.returncode == 2 and "png,svg,pdf" in bad.stderr
    assert not any(tmp_path.iterdir())
    with pytest.raises(SystemExit):
        main(["figures", "--out", str(tmp_path), "--dpi", "-3"])


def test_list_and_help_name_every_figure(capsys):
    from qcsep.cli.figures import FIGURES

    assert main(["figures", "--list"]) == 0
    listed = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert listed == list(FIGURES) and len(listed) == 23
    helped = subprocess.run([sys.executable, "-m", "qcsep", "figures", "--help"], capture_output=True, text=True, timeout=120).stdout
    assert all(name in helped for name in FIGURES)
    version = subprocess.run([sys.executable, "-m", "qcsep", "figures", "--version"], capture_output=True, text=True, timeout=120)
    assert version.returncode == 0 and version.stdout.startswith("qcsep ")


def test_only_picks_figures_and_talk_style_is_16_to_9(tmp_path):
    names = ["time_response_r6", "real_car_sedan", "two_way_spring", "fig4_separation_boundary"]
    assert main(["figures", "--out", str(tmp_path), "--only", ",".join(names), "--style", "talk", "--dpi", "40"]) == 0
    assert sorted(p.stem for p in tmp_path.glob("*.png")) == sorted(names)
    for name in names:
        assert png_size(tmp_path / f"{name}.png") == (320, 180)  # 8 x 4.5 in at 40 dpi


def test_the_road_figures_of_notebook_13_are_exported(tmp_path):
    # the road figures are exported by the figure command like every other figure.
    assert main(["figures", "--out", str(tmp_path), "--only", "lift_off_speed,road_drive", "--format", "png,svg"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lift_off_speed.png", "lift_off_speed.svg", "road_drive.png", "road_drive.svg"]
    assert all(p.stat().st_size > 10_000 for p in tmp_path.iterdir())


def test_unknown_figure_is_a_usage_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["figures", "--out", str(tmp_path), "--only", "fig7"])
    assert exit_info.value.code == 2 and "unknown figure 'fig7'" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_student_subcommand(tmp_path):
    assert main(["student", "--out", str(tmp_path)]) == 0
    assert len(list(tmp_path.glob("*.ipynb"))) >= 12
