"""atlas_figure: the nonlinear atlas over the linear boundary, from a given dataset or computed; no label collides."""

from __future__ import annotations

import importlib

import numpy as np
import pytest
from label_check import collisions

import qcsep
from qcsep import plots
from qcsep.cli.figures import main
from reference import eq5_printed

pytest.importorskip("xarray")

R = np.round(np.arange(0.30, 0.64, 0.04), 10)
GRID = dict(alpha=[2.0, 3.0], r=R, eps=8.0, xi=[0.08, 0.3])


@pytest.fixture(scope="module")
def ds():
    return qcsep.atlas(**GRID, workers=1, progress=False)


@pytest.fixture(scope="module")
def fig(ds):
    return plots.atlas_figure(dataset=ds)


def test_a_given_dataset_is_drawn_without_recomputing(fig, ds, monkeypatch):
    atlas_module = importlib.import_module("qcsep.atlas.compute")  # qcsep.atlas itself is the function

    assert fig.params == {"eps": 8.0, "xi": 0.08, "y0": 1.0} and not fig.data.computed
    monkeypatch.setattr(atlas_module, "atlas", lambda *a, **k: pytest.fail("recomputed a slice the dataset holds"))
    fig.update(xi=0.3)
    assert not fig.data.computed
    np.testing.assert_array_equal(fig.artists["up_mesh"].get_array().reshape(2, R.size), ds.up_flight_fraction.sel(xi=0.3).values[0])
    fig.update(xi=0.08)


def test_the_bistable_band_of_the_hopping_wheel_is_hatched(fig):
    # (3, 8, 0.08): swept down the wheel hops down to r ~ 0.356, swept up it stays on the road
    # below the linear separation point 0.586; at alpha = 3 the band covers 0.40-0.57.
    band = sorted(r for a, r in fig.bistable_cells() if a == 3.0)
    assert band and all(0.35 < r < 0.586 for r in band) and {0.42, 0.46, 0.5, 0.54} <= {round(r, 2) for r in band}
    hatched = fig.artists["up_bistable"].get_paths()
    assert hatched and fig.artists["up_bistable"].get_hatch() and fig.artists["down_bistable"].get_paths()
    labels = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    assert any(s.startswith("bistable") for s in labels)


def test_the_linear_boundary_is_eq5s(fig):
    # On the drawn boundary alpha_b(r) the printed eq. 5 gives |Xt/Y0| = 1.
    r, alpha = fig.artists["up_boundary"].get_data()
    ok = np.isfinite(alpha) & (alpha > 1.0) & (alpha < 10.0)
    assert ok.sum() > 50
    np.testing.assert_allclose(eq5_printed(r[ok], alpha[ok], 8.0, 0.08), 1.0, rtol=1e-6)


def test_legend_lists_only_what_is_drawn(fig, ds):
    for xi in (0.08, 0.3):
        fig.update(xi=xi)
        cut = ds.sel(xi=xi)
        # Entries not drawn stay in the legend with no text and hidden (the legend is made once).
        labels = [t.get_text().split(" (")[0] for t in fig.ax.get_legend().get_texts() if t.get_text()]
        up, down = cut.up_kind.values, cut.down_kind.values
        expected = ["linear separation boundary"]
        expected += ["bistable: up and down sweeps differ"] * bool(cut.bistable.any())
        expected += ["period n ≥ 2"] * bool(
            ((up == 0) & (cut.up_period_multiple.values >= 2)).any() | ((down == 0) & (cut.down_period_multiple.values >= 2)).any()
        )
        expected += [k for c, k in ((1, "quasi-periodic"), (2, "chaotic"), (3, "unconverged")) if ((up == c) | (down == c)).any()]
        assert [s.split(" (eq. 5)")[0] for s in labels] == expected
    # Nothing but the boundary where the wheel stays on the road everywhere.
    calm = plots.atlas_figure(4.0, 0.4, alpha_values=[6.0, 8.0], r_values=[0.5, 1.0, 2.0], workers=1)
    assert calm.counts()["bistable"] == 0 and [t.get_text() for t in calm.ax.get_legend().get_texts() if t.get_text()] == [
        "linear separation boundary (eq. 5): separated below"
    ]
    fig.update(xi=0.08)


def test_marked_cells_follow_the_kinds_of_the_sweeps():
    # (7, 8, 0.02): frequency_sweep meets chaotic motion; the figure marks those cells, and only those.
    r = np.linspace(0.2, 8, 20)
    fig = plots.atlas_figure(8.0, 0.02, alpha_values=[7.0], r_values=r, workers=1)
    car = qcsep.Suspension(7.0, 8.0, 0.02)
    up = qcsep.frequency_sweep(car, r, direction="up", progress=False)
    x, _ = fig.artists["up_chaotic"].get_data()
    np.testing.assert_allclose(np.sort(x), np.sort(r[up.kind == "chaotic"]))
    periodic_n = r[(up.kind == "periodic") & (up.period_multiple >= 2)]
    np.testing.assert_allclose(np.sort(fig.artists["up_period_n"].get_data()[0]), np.sort(periodic_n))
    assert fig.counts()["chaotic"] == int((up.kind == "chaotic").sum()) + int(
        (qcsep.frequency_sweep(car, r, direction="down", progress=False).kind == "chaotic").sum()
    )


def test_use_dataset_switches_to_a_finer_grid(ds):
    fig = plots.atlas_figure(8.0, 0.08, alpha_values=[3.0], r_values=[0.4, 0.5], workers=1)
    assert fig.data.computed and fig.data.r.size == 2
    fig.use_dataset(ds)
    assert not fig.data.computed and fig.data.r.size == R.size
    assert fig.artists["up_mesh"].get_array().size == 2 * R.size


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="dataset"):
        plots.atlas_figure(dataset=qcsep.atlas(3.0, 0.5, eps=8.0, xi=0.2, progress=False).drop_vars("bistable"))
    with pytest.raises(ValueError, match="xi"):
        plots.atlas_figure(8.0, -1.0, alpha_values=[3.0], r_values=[0.5], workers=1)
    with pytest.raises(ValueError, match="r_values"):
        plots.atlas_figure(8.0, 0.2, alpha_values=[3.0], r_values=[], workers=1)


@pytest.mark.parametrize("figsize", [(10.0, 5.2), (12.8, 7.2), (7.5, 4.2), (8.0, 4.5)])
def test_no_label_collides(fig, ds, figsize):
    assert collisions(plots.atlas_figure(dataset=ds, figsize=figsize).figure) == []
    assert collisions(fig.figure) == []


def test_no_text_leaves_the_figure_or_overlaps_another(ds):
    # The fixed layout: titles, axis labels, colour bar label and legend stay inside and apart.
    figure = plots.atlas_figure(dataset=ds, figsize=(7.5, 4.2)).figure
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    frame = figure.bbox
    boxes = {"legend": figure.axes[0].get_legend().get_window_extent(renderer)}
    for i, ax in enumerate(figure.axes):
        for what, text in (("title", ax.title), ("xlabel", ax.xaxis.label), ("ylabel", ax.yaxis.label)):
            if text.get_text():
                boxes[f"{what} {i}"] = text.get_window_extent(renderer)
    boxes["suptitle"] = figure._suptitle.get_window_extent(renderer)
    for name, box in boxes.items():
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1, name
    names = list(boxes)
    clashes = [(a, b) for i, a in enumerate(names) for b in names[i + 1 :] if boxes[a].overlaps(boxes[b])]
    assert clashes == []


def test_the_figures_command_exports_it(tmp_path, monkeypatch):
    import qcsep.plots.atlas_map as maps

    # The command's own grid is ~10 s; the export path is what is tested here.
    monkeypatch.setattr(maps, "ATLAS_ALPHA", np.array([3.0]))
    monkeypatch.setattr(maps, "ATLAS_R", np.array([0.45, 0.5]))
    assert main(["figures", "--out", str(tmp_path), "--only", "atlas", "--dpi", "40"]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["atlas.png"]


# --------------------------------------------------------------------------- the panel of notebook 12

LIVE = dict(alpha_values=[2.0, 3.0], r_values=[0.5, 0.56, 0.62])
FINE = dict(fine_alpha=[2.0, 2.5, 3.0], fine_r=[0.5, 0.53, 0.56, 0.59, 0.62])


@pytest.fixture()
def panel():
    from qcsep import widgets

    return widgets.atlas_panel(**LIVE, **FINE, workers=1)


def test_a_slider_move_recomputes_the_coarse_atlas(panel):
    count = panel.updates
    panel.set(eps=4.0, xi=0.3)
    assert panel.updates == count + 1 and panel.last_error is None
    direct = qcsep.atlas(LIVE["alpha_values"], LIVE["r_values"], eps=4.0, xi=0.3, workers=1, progress=False)
    np.testing.assert_array_equal(panel.figure.artists["down_mesh"].get_array().reshape(2, 3), direct.down_flight_fraction.values[0, 0])
    assert "ε = 4" in panel.readout.value and "bistable" in panel.readout.value


def test_the_button_computes_the_fine_atlas_with_progress(panel):
    import xarray as xr

    assert panel.fine is None and panel.progress.value == 0
    panel.button.click()
    assert panel.progress.value == panel.progress.max == 3 and panel.progress.bar_style == "success"
    direct = qcsep.atlas(FINE["fine_alpha"], FINE["fine_r"], eps=8.0, xi=0.08, chunk=1, workers=1, progress=False)
    xr.testing.assert_identical(panel.fine, direct)
    assert panel.figure.data.r.size == 5 and not panel.figure.data.computed
    assert not panel.button.disabled and panel.last_error is None
    # A slider move leaves the fine atlas for the live grid.
    panel.set(xi=0.1)
    assert panel.fine is None and panel.figure.data.r.size == 3 and panel.figure.data.computed
    assert panel.figure.params["xi"] == 0.1


def test_the_fine_atlas_bar_moves_during_the_first_run_and_the_title_names_it(panel, monkeypatch):
    from qcsep.widgets import atlas as atlas_widget

    seen = []  # (rows asked for, bar value and label while they compute)
    real = atlas_widget.atlas

    def recording(rows, *args, **kwargs):
        seen.append((len(rows), panel.progress.value, panel.progress.description))
        return real(rows, *args, **kwargs)

    monkeypatch.setattr(atlas_widget, "atlas", recording)
    panel.workers = 1
    panel.button.click()
    # One row per worker first (the call that also starts the workers), then two per worker; the bar
    # advances after each call, and says it is starting until the first one returns.
    assert seen == [(1, 0, "starting"), (2, 1, "fine atlas")]
    assert panel.progress.value == 3 and panel.progress.description == "fine atlas"
    title = panel.figure.title.get_text()
    assert "(3 x 5 cells, fine atlas)" in title and "given dataset" not in title


def test_pieces_of_the_fine_atlas_cover_every_row_once():
    from qcsep.widgets.atlas import _pieces

    for rows in (1, 2, 3, 19, 40):
        for workers in (1, 2, 4):
            pieces = _pieces(rows, workers)
            assert sum(pieces) == rows and all(p > 0 for p in pieces)
            assert pieces[0] == min(rows, workers) and all(p <= 2 * workers for p in pieces)


def test_the_panel_checks_its_options():
    from qcsep import widgets

    with pytest.raises(ValueError, match="fine_r"):
        widgets.atlas_panel(**LIVE, fine_r=[], workers=1)
    with pytest.raises(ValueError, match="workers"):
        widgets.atlas_panel(**LIVE, workers=0)
    with pytest.raises(ValueError, match="xi"):
        widgets.atlas_panel(xi=0.0, **LIVE)  # below the slider's range: a coarse atlas there is too slow to be live
