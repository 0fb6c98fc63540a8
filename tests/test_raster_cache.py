"""The Agg raster cache of static texts (qcsep.plots._raster) must not change what is drawn.

Reference: the same figure built with the cache switched off, drawn once; the cached figure
is drawn several times (so every lazy text cache is filled) and after updates.
"""

import io

import numpy as np
import pytest

from qcsep import plots
from qcsep.plots import _raster


def pixels(live, draws=1):
    for _ in range(draws):
        live.figure.canvas.draw()
    return np.asarray(live.figure.canvas.buffer_rgba()).astype(int)


CASES = [
    ("fig2", lambda: plots.frequency_response_figure(nonlinear=False), dict(alpha=3.0, y0=1.5)),
    ("fig3", plots.stiffness_ratio_figure, dict(alpha=5.0)),
    ("fig5", plots.two_branches_figure, dict(alpha=3.0)),
    ("fig6", lambda: plots.mass_ratio_series_figure(alpha=3.0), dict(xi=0.2)),
    ("time", lambda: plots.time_response_figure(r=6.0), dict(r=3.0)),  # axis limits change
]


@pytest.mark.slow
@pytest.mark.parametrize("name, build, changes", CASES, ids=[c[0] for c in CASES])
def test_cached_draws_match_uncached_draws(monkeypatch, name, build, changes):
    cached = build()
    before = pixels(cached, draws=3)
    with monkeypatch.context() as m:
        m.setattr(_raster, "ENABLED", False)  # the documented switch
        plain = build()
    assert np.abs(before - pixels(plain)).max() <= 2
    cached.update(**changes)
    plain.update(**changes)
    after = pixels(cached, draws=3)
    assert np.abs(after - pixels(plain)).max() <= 2
    assert np.abs(after - before).max() > 100  # the update did change the picture


def test_vector_output_has_no_bitmaps():
    fig = plots.two_branches_figure()
    pixels(fig, draws=3)
    svg = io.StringIO()
    fig.figure.savefig(svg, format="svg")
    assert "<image" not in svg.getvalue()


def test_a_changed_tick_layout_is_redrawn():
    fig = plots.frequency_response_figure(nonlinear=False)
    first = pixels(fig, draws=3)
    fig.ax.set_xticks([0, 5, 10])
    with_fewer_ticks = pixels(fig)
    fig.ax.set_xticks([0, 2, 4, 6, 8, 10])
    assert np.abs(pixels(fig) - first).max() <= 2
    assert np.abs(with_fewer_ticks - first).max() > 100


def test_the_switch_and_uninstall_leave_no_cached_artist(monkeypatch):
    def cached_artists(live):
        fig = live.figure
        artists = [a for ax in fig.axes for a in (ax.xaxis, ax.yaxis, ax.title, *ax.texts)]
        return [a for a in artists if "draw" in vars(a)]  # install() shadows the class's draw

    monkeypatch.setattr(_raster, "ENABLED", False)
    assert cached_artists(plots.two_branches_figure()) == []
    monkeypatch.setattr(_raster, "ENABLED", True)
    cached = plots.two_branches_figure()
    assert len(cached_artists(cached)) > 4
    before = pixels(cached, draws=3)
    _raster.uninstall(cached.figure)
    assert cached_artists(cached) == []
    assert np.abs(pixels(cached) - before).max() <= 2
