"""qcsep.widgets.explorer_panel (notebook 09, ``make app``): three figures, one verdict, against the printed eq. (5)."""

import html
import re

import ipywidgets as W
import numpy as np
import pytest
from reference import eq5_printed, separation_points_brute_force

from qcsep import widgets

# Integration checks (the explorer panel built and driven): `make test` runs them, the fast inner loop does not.
pytestmark = pytest.mark.slow

DEFAULT = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0, r=6.0)
PARTS = ("tyre_damping", "bump_stop_gap", "bump_stop_stiffness", "rebound_ratio")
PARTS_OFF = dict(tyre_damping=0.0, bump_stop_gap=1.0, bump_stop_stiffness=0.0, rebound_ratio=1.0)


@pytest.fixture(scope="module")
def panel():
    return widgets.explorer_panel()


@pytest.fixture
def default_panel(panel):
    panel.set(**DEFAULT, **PARTS_OFF)
    yield panel
    panel.set(**DEFAULT, **PARTS_OFF)
    panel.parts_toggle.value = False


def expected_verdict_head(alpha, eps, xi, y0):
    """The separation intervals from an independent root scan of the printed eq. (5)."""
    roots, _ = separation_points_brute_force(alpha, eps, xi, y0)
    edges = [0.0, *roots, np.inf]
    parts = []
    for a, b in zip(edges[:-1], edges[1:]):
        mid = a + 1.0 if np.isinf(b) else 0.5 * (a + b)
        if y0**2 * eq5_printed(mid, alpha, eps, xi) > 1:
            parts.append(f"[{a:.5f}, " + ("∞)" if np.isinf(b) else f"{b:.5f}]"))
    return ("separates for r in " + " and ".join(parts)) if parts else "in contact for every r", roots


def readout_lines(panel):
    """The readout as a browser shows it: one line per block element, entities decoded."""
    text = re.sub(r"</(div|li)>", "\n", panel.readout.value)
    return [html.unescape(line).strip() for line in re.sub(r"<[^>]+>", "", text).splitlines() if line.strip()]


def artist_data(panel):
    """Per figure, the data of one artist that depends on the car and one that depends on r."""
    f, m, t = panel.figures
    return [
        (f.artists["linear"].get_ydata().copy(), np.asarray(f.artists["design_line"].get_xdata(), float)),
        (m.artists["separation_zone"].get_paths()[0].vertices.copy(), m.artists["design_point"].get_xydata().copy()),
        (t.artists["xt"].get_ydata().copy(), t.artists["xs"].get_ydata().copy()),
    ]


def changed(before, after):
    return [any(a.shape != b.shape or not np.array_equal(a, b) for a, b in zip(x, y)) for x, y in zip(before, after)]


def test_sliders_classes_and_layout(panel):
    assert list(panel.sliders) == ["alpha", "eps", "xi", "y0", "r", *PARTS]
    for name, css in [("alpha", "alpha"), ("eps", "eps"), ("xi", "xi"), ("y0", "y0"), ("r", "r")]:
        assert f"qcsep-slider-{css}" in panel.sliders[name]._dom_classes
    assert (panel.sliders["r"].min, panel.sliders["r"].max) == widgets.EXPLORER_R_RANGE
    assert "qcsep-readout" in panel.readout._dom_classes and "qcsep-errors" in panel.errors._dom_classes
    assert "qcsep-panel" in panel.widget._dom_classes
    style, errors, body = panel.widget.children
    controls, figures_box = body.children
    # The car and the answer in the left column, the three figure views to the right: Fig. 2 and the map
    # over the time response, scaled to the window by the panel's CSS.
    car_sliders = {panel.sliders[name] for name in ("alpha", "eps", "xi", "y0", "r")}
    assert car_sliders < set(controls.children) and panel.readout in controls.children
    # The parts' sliders are behind the toggle, off the page until it is on.
    assert panel.parts_toggle in controls.children and panel.parts_box in controls.children
    assert not panel.parts_toggle.value and panel.parts_box.children == ()
    assert list(figures_box.children) == panel.views and len(panel.views) == 3
    assert [v.layout.grid_area for v in panel.views] == ["response", "map", "time"]
    assert "qcsep-explorer-figures" in figures_box._dom_classes and "max-height" in style.value
    assert errors is panel.errors
    assert isinstance(panel.widget, W.VBox)


def test_default_verdict_is_what_the_printed_eq5_says(default_panel):
    head, roots = expected_verdict_head(6, 4, 0.4, 1.0)
    assert head == "separates for r in [4.39574, ∞)"  # S of Fig. 2, and the wheel stays off beyond it
    assert default_panel.verdict() == head + "; at r = 6.00 the wheel is in flight 38.45 % of the time"
    assert default_panel.separation_points() == pytest.approx(roots, abs=1e-9)


@pytest.mark.parametrize(
    "values",
    [
        dict(alpha=2.0, xi=0.2, r=1.5),  # Fig. 5's car between its branches: on the road
        dict(alpha=2.0, xi=0.2, r=0.8),  # ... and on the low branch: in flight
        dict(alpha=4.0, y0=0.8, r=3.0),  # Y0 < 1: the last interval ends
        dict(alpha=10.0, eps=20.0, xi=2.0, r=9.5),
        dict(alpha=1.0, y0=2.0, r=0.1),  # slider ends
    ],
)
def test_verdict_and_readout_follow_eq5(default_panel, values):
    panel = default_panel
    panel.set(**values)
    p = {**DEFAULT, **values}
    head, roots = expected_verdict_head(p["alpha"], p["eps"], p["xi"], p["y0"])
    xt = p["y0"] * np.sqrt(eq5_printed(p["r"], p["alpha"], p["eps"], p["xi"]))
    flying = xt > 1  # from the linear steady state, the switching model flies exactly where the linear wheel pulls
    verdict = panel.verdict()
    assert verdict.startswith(head + f"; at r = {p['r']:.2f} the wheel " + ("is in flight" if flying else "stays on the road"))
    assert panel.in_flight() == flying == (panel.time_response.flight_intervals() != [])
    lines = readout_lines(panel)
    assert lines[0] == verdict[0].upper() + verdict[1:]
    points = "none" if roots.size == 0 else ", ".join(f"{x:.5f}" for x in roots)
    assert lines[1] == f"separation points S: r = {points}"
    assert lines[2].startswith(f"at r = {p['r']:.2f}: |Xt| = {xt:.4f} (linear, eq. 5)")
    assert lines[3].startswith(f"switching model, r = {p['r']:.3f}: ")


def test_one_slider_move_updates_all_three_figures(default_panel):
    panel = default_panel
    f, m, t = panel.figures
    before, updates = artist_data(panel), panel.updates
    panel.sliders["xi"].value = 0.25  # as the browser does: one trait change
    assert panel.updates == updates + 1
    assert changed(before, artist_data(panel)) == [True, True, True]
    assert all(fig.params["xi"] == 0.25 for fig in panel.figures)
    r, y = f.artists["linear"].get_data()
    assert np.allclose(y, np.sqrt(eq5_printed(r, 6, 4, 0.25)), rtol=1e-9)
    roots, _ = separation_points_brute_force(6, 4, 0.25)
    assert f.separation_points() == pytest.approx(roots[roots <= f.r_max], abs=1e-8)
    # The map's boundary passes through (r, alpha) pairs where the printed eq. (5) gives |Xt| = 1.
    rb, ab = m.artists["boundary"].get_data()
    ok = np.isfinite(ab) & (ab > 1.5) & (ab < m.alpha_max) & (rb > 0.5)
    assert np.allclose(eq5_printed(rb[ok], ab[ok], 4, 0.25), 1.0, rtol=1e-6)

    before = artist_data(panel)
    sweep = f.sweep
    panel.sliders["r"].value = 5.0
    assert changed(before, artist_data(panel)) == [True, True, True]
    assert f.sweep is sweep  # the car did not change: the nonlinear sweep is kept
    assert list(m.artists["design_point"].get_xydata()[0]) == [5.0, 6.0]
    assert f.artists["design_line"].get_xdata()[0] == 5.0 and t.params["r"] == 5.0


def test_bad_values_raise_and_are_shown(default_panel):
    panel = default_panel
    for bad, match in [
        (dict(alpha=0.5), "alpha = 0.5 is outside the slider range"),
        (dict(r=0.0), "r = 0.0 is outside the slider range"),
        (dict(speed=3.0), "no slider for"),
    ]:
        with pytest.raises(ValueError, match=match):
            panel.set(**bad)
        shown = "".join(o.get("text", "") for o in panel.errors.outputs)
        assert match.split(" is ")[0] in shown and "rejected" in shown
        assert isinstance(panel.last_error, ValueError)
    assert panel.values() == {**DEFAULT, **PARTS_OFF}  # nothing was clamped or half-applied
    panel.set(r=6.5)
    assert panel.last_error is None and panel.errors.outputs == ()


def test_callback_errors_are_shown_not_swallowed(default_panel, monkeypatch):
    panel = default_panel

    def broken(**_):
        raise RuntimeError("boom in the time response")

    monkeypatch.setattr(panel.time_response, "update", broken)
    with pytest.raises(RuntimeError, match="boom"):
        panel.sliders["alpha"].value = 5.0
    shown = "".join(o.get("text", "") for o in panel.errors.outputs)
    assert "boom in the time response" in shown and "Traceback" in shown
    assert isinstance(panel.last_error, RuntimeError)
    assert panel.status.value == ""  # the "computing" note does not stick after a failure
    monkeypatch.undo()
    panel.sliders["alpha"].value = 5.5
    assert panel.last_error is None and panel.errors.outputs == ()


def test_explorer_rejects_a_start_outside_the_sliders():
    with pytest.raises(ValueError, match="r = 0.0 is outside the slider range"):
        widgets.explorer_panel(r=0.0)


def _box_flight_fraction(panel):
    """The flight fraction the time response figure's own summary box prints."""
    box = panel.time_response.artists["summary"].get_text()
    return float(re.search(r"flight fraction\s+([0-9.]+)", box).group(1))


@pytest.mark.parametrize(
    "values",
    [
        dict(),  # Fig. 2's car: a period-1 steady orbit
        dict(xi=0.1, r=5.0),  # no periodic steady state found: the headline once printed the search's share, the box the window's
        dict(xi=0.0),  # undamped (once "in flight 77.24 %" in the headline, 0.9559 in the box)
        dict(alpha=2.0, xi=0.2, r=1.5),  # on the road
    ],
)
def test_headline_readout_and_time_figure_print_the_same_flight_share(default_panel, values):
    panel = default_panel
    panel.set(**values)
    box = _box_flight_fraction(panel)
    text = "\n".join(readout_lines(panel))
    shares = [float(x) / 100 for x in re.findall(r"in flight ([0-9.]+) %", text)]
    shares += [float(x) for x in re.findall(r"flight fraction ([0-9.]+)", text)]
    shares += [float(x) for x in re.findall(r"in flight ([0-9.]+) of its window", text)]
    assert shares or (box == 0 and "stays on the road" in text), text
    assert all(abs(share - box) <= 1e-4 for share in shares), (shares, box, text)
    assert panel.in_flight() == (box > 0)


@pytest.mark.parametrize("r", [6.0, 2.0, 1.0])
def test_undamped_explorer_gives_the_linear_answer_and_says_no_steady_state_attracts(default_panel, r):
    # xi = 0 is legal. No damping: no steady state attracts, the switching model's long-run answer depends on
    # the start, so the verdict gives eq. (5)'s answer (|Xt| from the printed formula) and says so.
    panel = default_panel
    panel.set(xi=0.0, r=r)
    head, _ = expected_verdict_head(6, 4, 0.0, 1.0)
    xt = float(np.sqrt(eq5_printed(r, 6, 4, 0.0)))
    verdict = panel.verdict()
    assert verdict.startswith(head + f"; at r = {r:.2f} the linear wheel ")
    assert verdict.endswith("; no attracting steady state at ξ = 0")
    assert f"(|Xt| = {xt:.4f})" in verdict
    state = "just grazes the road" if abs(xt - 1) < 5e-5 else "would leave the road" if xt > 1 else "stays on the road"
    assert state in verdict
    assert "% of the time" not in verdict  # no flight share claimed for a car that never settles
    lines = readout_lines(panel)
    assert lines[3].startswith("switching model at ξ = 0: no attracting steady state (undamped)")
    assert panel.undamped() and not default_panel.suspension().xi


def test_undamped_car_on_a_separation_point_is_reported_as_grazing(default_panel):
    # At r = 1 the undamped car sits exactly on a separation point (eq. 5 gives |Xt| = 1).
    panel = default_panel
    panel.set(xi=0.0, r=1.0)
    assert np.sqrt(eq5_printed(1.0, 6, 4, 0.0)) == pytest.approx(1.0, abs=1e-12)
    head, _ = expected_verdict_head(6, 4, 0.0, 1.0)
    assert panel.verdict() == head + "; at r = 1.00 the linear wheel just grazes the road (|Xt| = 1.0000); no attracting steady state at ξ = 0"


def test_the_parts_toggle_shows_their_sliders_and_hides_them_again(default_panel):
    panel = default_panel
    panel.parts_toggle.value = True
    shown = [c for c in panel.parts_box.children if isinstance(c, W.FloatSlider)]
    assert shown == [panel.sliders[name] for name in PARTS] and list(panel.part_sliders) == list(PARTS)
    assert [(s.min, s.max) for s in shown] == [(0.0, 0.1), (0.2, 5.0), (0.0, 20.0), (0.5, 4.0)]
    assert "paper's linear car" in panel.parts_box.children[0].value
    panel.parts_toggle.value = False
    assert panel.parts_box.children == ()


@pytest.mark.parametrize(
    "move, part",
    [
        (dict(tyre_damping=0.05), dict(tyre_damping=0.05)),
        (dict(bump_stop_stiffness=5.0), dict(bump_stop_gap=1.0, bump_stop_stiffness=5.0)),
        (dict(rebound_ratio=2.5), dict(rebound_ratio=2.5)),
    ],
)
def test_a_part_slider_changes_the_car_and_the_switching_figures_only(default_panel, move, part):
    from qcsep import Suspension, steady_state

    panel = default_panel
    panel.parts_toggle.value = True
    before = artist_data(panel)
    flight_before = panel.time_response.history.response.flight_fraction
    panel.sliders[next(iter(move))].value = next(iter(move.values()))  # as the browser does: one trait change
    car = Suspension(6, 4, 0.4, **part)
    assert panel.suspension() == car and panel.paper_car() == Suspension(6, 4, 0.4)
    # Fig. 2's switching curve and the time response are redrawn with the part; eq. (5) and the map are not.
    assert panel.frequency_response.sweep.car == car and panel.time_response.history.response.car == car
    assert changed(before, artist_data(panel)) == [False, False, True]
    assert not np.array_equal(panel.frequency_response.artists["nonlinear"].get_ydata(), before[0][0])
    # The flight share the verdict prints is the part's steady state (an independent steady-state call).
    flight = panel.time_response.history.response.flight_fraction
    assert flight == pytest.approx(steady_state(car, 6.0).flight_fraction, abs=1e-9) and flight != pytest.approx(flight_before, abs=1e-4)
    verdict = panel.verdict()
    assert verdict.startswith(expected_verdict_head(6.0, 4.0, 0.4, 1.0)[0] + " (eq. 5, without the parts)")
    assert verdict.endswith(f"{100 * flight:.2f} % of the time with the parts")
    labels = [t.get_text() for t in panel.frequency_response.ax.get_legend().get_texts()]
    assert "linear, eq. (5): the paper's car, no parts" in labels


def test_a_bump_stop_without_stiffness_is_no_part(default_panel):
    panel = default_panel
    panel.set(bump_stop_gap=0.5)
    from qcsep import Suspension

    assert panel.suspension() == Suspension(6, 4, 0.4) and "parts" not in panel.verdict()
