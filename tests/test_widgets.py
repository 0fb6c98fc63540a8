"""qcsep.widgets: sliders (Table 1 ranges, symbols, CSS classes) drive the figures' update path."""

import subprocess
import sys
import textwrap

import ipywidgets as W
import numpy as np
import pytest
from test_plots import brute_points, printed_xt

from qcsep import widgets
from qcsep._validate import TABLE1_RANGES

# Integration checks (every panel built and driven): `make test` runs them, the fast inner loop does not.
pytestmark = pytest.mark.slow


@pytest.fixture
def panel():
    return widgets.frequency_response_panel(nonlinear=False)


def test_sliders_have_table1_ranges_symbols_and_css_classes(panel):
    for name in ("alpha", "eps", "xi"):
        slider = panel.sliders[name]
        assert isinstance(slider, W.FloatSlider)
        assert (slider.min, slider.max) == TABLE1_RANGES[name]
        assert f"qcsep-slider-{name}" in slider._dom_classes
    assert panel.sliders["alpha"].description.startswith("α")
    assert panel.sliders["eps"].description.startswith("ε")
    assert panel.sliders["xi"].description.startswith("ξ")
    assert panel.sliders["y0"].description.startswith("Y₀")
    assert "qcsep-readout" in panel.readout._dom_classes
    assert "qcsep-errors" in panel.errors._dom_classes
    assert "qcsep-panel" in panel.widget._dom_classes


def test_moving_a_slider_redraws_S_where_eq5_says(panel):
    count = panel.updates
    panel.sliders["alpha"].value = 4.0  # as the browser does: one trait change
    assert panel.updates == count + 1
    fig = panel.figures[0]
    assert fig.separation_points() == pytest.approx(brute_points(4, 4, 0.4), abs=1e-8)
    assert "3.02689" in panel.readout.value
    assert "α = 4.00" in panel.readout.value


def test_set_changes_several_sliders_with_one_redraw(panel):
    count = panel.updates
    panel.set(alpha=2.0, xi=0.2)
    assert panel.updates == count + 1
    assert panel.figures[0].separation_points() == pytest.approx(brute_points(2, 4, 0.2, r_max=10), abs=1e-8)
    r, y = panel.figures[0].artists["linear"].get_data()
    assert np.allclose(y, printed_xt(r, 2, 4, 0.2), rtol=1e-9)


def test_inline_fallback_shows_a_png_per_update(panel):
    view = panel.views[0]
    assert isinstance(view, W.Output)  # Agg here: no ipympl canvas
    first = view.outputs[0]["data"]["image/png"]
    panel.set(xi=0.8)
    assert view.outputs[0]["data"]["image/png"] != first


def test_set_rejects_out_of_range_and_unknown_names(panel):
    with pytest.raises(ValueError, match="outside the slider range"):
        panel.set(alpha=0.5)  # a FloatSlider would clamp to 1 silently
    with pytest.raises(ValueError, match="no slider"):
        panel.set(r=2.0)
    assert panel.sliders["alpha"].value == 6.0


def test_an_error_in_the_callback_is_shown_and_raised(panel, monkeypatch):
    def broken(**_):
        raise RuntimeError("boom in update")

    monkeypatch.setattr(panel.figures[0], "update", broken)
    with pytest.raises(RuntimeError, match="boom"):
        panel.sliders["xi"].value = 0.5
    assert isinstance(panel.last_error, RuntimeError)
    shown = "".join(o.get("text", "") for o in panel.errors.outputs)
    assert "boom in update" in shown and "Traceback" in shown
    monkeypatch.undo()
    panel.sliders["xi"].value = 0.6
    assert panel.last_error is None and panel.errors.outputs == ()


@pytest.mark.parametrize(
    "build, names",
    [
        (widgets.stiffness_ratio_panel, ["alpha", "alpha_ref", "eps", "xi", "y0"]),
        (widgets.separation_boundary_panel, ["alpha", "eps", "xi", "y0", "r"]),
        (widgets.two_branches_panel, ["alpha", "eps", "xi", "y0"]),
        (widgets.mass_ratio_series_panel, ["alpha", "eps", "xi", "y0"]),
    ],
)
def test_every_panel_has_its_sliders_and_redraws(build, names):
    panel = build()
    assert list(panel.sliders) == names
    for name in names:
        assert widgets.css_class_for(name) in panel.sliders[name]._dom_classes
    panel.set(xi=0.25)
    assert all(fig.params["xi"] == 0.25 for fig in panel.figures)
    assert panel.readout.value


def test_boundary_panel_moves_P_and_the_companion_response_together():
    panel = widgets.separation_boundary_panel()
    plane, response = panel.figures
    assert plane.verdict()[1] is True  # the paper's P(3, 2): separated
    panel.set(r=2.0, alpha=5.0)
    assert list(plane.artists["design_point"].get_xdata()) == [2.0]
    assert response.params["alpha"] == 5.0 and response.params["r"] == 2.0
    xt, separated = plane.verdict()
    assert xt == pytest.approx(printed_xt(2.0, 5.0, 4, 0.4), rel=1e-12)
    assert separated == (xt > 1)
    assert response.artists["design_point"].get_ydata()[0] == pytest.approx(xt, rel=1e-12)


def test_use_widget_backend_outside_ipython_changes_nothing():
    import matplotlib

    before = matplotlib.get_backend()
    assert widgets.use_widget_backend() == before
    assert matplotlib.get_backend() == before


def test_with_ipympl_the_canvas_is_the_view():
    # In a subprocess: switching this process to ipympl would leak into other tests.
    code = textwrap.dedent(
        """
        import matplotlib
        matplotlib.use("module://ipympl.backend_nbagg")
        import ipywidgets as W
        from qcsep import widgets
        assert widgets.widget_backend_active()
        panel = widgets.frequency_response_panel(nonlinear=False)
        fig = panel.figures[0].figure
        assert panel.views[0] is fig.canvas and isinstance(fig.canvas, W.DOMWidget)
        assert fig.canvas in panel.widget.children[1].children
        panel.sliders["alpha"].value = 4.0
        print(round(float(panel.figures[0].separation_points()[0]), 5))
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "3.02689"


@pytest.mark.parametrize("bad", ["3", None, float("nan"), True, 3j])
def test_set_rejects_values_that_are_not_real_numbers_naming_the_slider_and_range(panel, bad):
    # A FloatSlider would turn "3" into 3.0 and fail on None with a bare TypeError.
    with pytest.raises(ValueError, match=r"^alpha must be a finite real number in \[1, 10\] \(the slider's range\); got"):
        panel.set(alpha=bad)
    assert panel.sliders["alpha"].value == 6.0
    assert "alpha must be" in "".join(o.get("text", "") for o in panel.errors.outputs)
    panel.set(alpha=6.0)
    assert panel.last_error is None
