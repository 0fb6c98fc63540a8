"""The paper's figures keep their pixels: ``python -m qcsep figures`` against PNGs rendered before the figures were refactored.

tests/data/paper_figures/ holds the output of ``python -m qcsep figures --dpi 60`` at commit
539123e, before plots.py became a package with one figure lifecycle. A change of what a figure
shows must be deliberate: re-render them (same command) and say why in the commit message.
Tolerance as in test_raster_cache.py: 2/255 per channel.
"""

from pathlib import Path

import matplotlib.image as mimage
import numpy as np
import pytest

from qcsep.cli.figures import write_figures

BASELINE = Path(__file__).parent / "data" / "paper_figures"
NAMES = sorted(p.stem for p in BASELINE.glob("*.png"))


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    write_figures(out, ["png"], dpi=60)
    return out


def test_every_paper_figure_has_a_baseline():
    assert NAMES == [
        "fig1_model",
        "fig2_frequency_response",
        "fig3_stiffness_ratio",
        "fig4_separation_boundary",
        "fig5_two_branches",
        "fig6_mass_ratio_series",
    ]


@pytest.mark.parametrize("name", NAMES)
def test_pixels_unchanged_since_before_the_restructuring(rendered, name):
    before = np.round(255 * mimage.imread(BASELINE / f"{name}.png")).astype(int)
    now = np.round(255 * mimage.imread(rendered / f"{name}.png")).astype(int)
    assert now.shape == before.shape
    assert np.abs(now - before).max() <= 2
