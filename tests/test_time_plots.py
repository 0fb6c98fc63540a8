"""qcsep.plots time responses: the drawn histories, flights and the animation against an independent solve_ivp.

The reference integrates eqs. (1)-(3) as one law (the unsprung equation carries
alpha^2 min(Xt, 1), design notes section 1) with scipy's DOP853 at tight tolerances and
locates the switches as events; it shares nothing with qcsep.switching.responses's matrix
exponentials. Separation points come from the printed eq. (5) (tests/test_plots.py).
"""

import matplotlib.colors as mcolors
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from test_plots import artist_ids, brute_points

from qcsep import Suspension, plots, widgets

CAR = (6.0, 4.0, 0.4, 1.0)  # the paper's Fig. 2 car; S at r = 4.39574


def reference(alpha, eps, xi, y0, r, z0, t_eval):
    """(Xs, Xu, Xt) at t_eval and the switch times (lift-offs, touch-downs), by solve_ivp."""

    def rhs(t, z):
        xs, xu, vs, vu = z
        xt = xu - y0 * np.cos(r * t)
        return [vs, vu, -2 * xi * (vs - vu) - (xs - xu), -2 * eps * xi * (vu - vs) - eps * (xu - xs) - alpha**2 * min(xt, 1.0)]

    def switch(t, z):
        return z[1] - y0 * np.cos(r * t) - 1.0

    sol = solve_ivp(
        rhs, (t_eval[0], t_eval[-1]), z0, method="DOP853", rtol=1e-12, atol=1e-13, dense_output=True, events=switch, max_step=(2 * np.pi / r) / 64
    )
    z = sol.sol(t_eval)
    xt = z[1] - y0 * np.cos(r * t_eval)
    # direction of each switch from the slope of Xt: rising = lift-off
    times = sol.t_events[0]
    residual = np.array([switch(t, sol.sol(t)) for t in times])
    slope = np.array([sol.sol(t)[3] + y0 * r * np.sin(r * t) for t in times])
    assert np.all(np.abs(residual) < 1e-9)
    return z[0], z[1], xt, times[slope > 0], times[slope < 0]


def start_state(fig):
    resp = fig.history.response
    return [resp.xs[0], resp.xu[0], resp.vs[0], resp.vu[0]]


def intervals_from(lift_offs, touch_downs, t0, t1, start_in_flight=False):
    """Flight intervals from switch times: each lift-off to the next touch-down."""
    events = sorted([(t, "up") for t in lift_offs] + [(t, "down") for t in touch_downs])
    out, since = [], (t0 if start_in_flight else None)
    for t, kind in events:
        if kind == "up":
            since = t
        elif since is not None:
            out.append((since, t))
            since = None
    if since is not None:
        out.append((since, t1))
    return out


@pytest.fixture(scope="module")
def fig6():
    return plots.time_response_figure(Suspension(*CAR), r=6.0)


def test_flight_shading_is_the_intervals_between_the_switch_events(fig6):
    fig6.update(r=6.0)
    resp = fig6.history.response
    expected = intervals_from(
        [e.time for e in resp.events if e.kind == "lift-off"], [e.time for e in resp.events if e.kind == "touch-down"], resp.t[0], resp.t[-1]
    )
    assert len(expected) == 4  # one flight per forcing period, 4 periods
    assert np.allclose(fig6.flight_intervals(), expected, rtol=0, atol=1e-12)
    # the same shading in the force panel
    force_spans = [(p.vertices[:, 0].min(), p.vertices[:, 0].max()) for p in fig6.artists["flight_zone_force"].get_paths()]
    assert np.allclose(force_spans, expected, rtol=0, atol=1e-12)
    # and the events are where an independent integration finds Xt = 1
    _, _, _, ups, downs = reference(*CAR, 6.0, start_state(fig6), resp.t)
    assert np.allclose(intervals_from(ups, downs, resp.t[0], resp.t[-1]), fig6.flight_intervals(), rtol=0, atol=1e-7)
    assert list(fig6.artists["lift_off"].get_xdata()) == pytest.approx(ups, abs=1e-7)
    assert list(fig6.artists["touch_down"].get_xdata()) == pytest.approx(downs, abs=1e-7)
    assert set(fig6.artists["lift_off"].get_ydata()) == {1.0} and set(fig6.artists["touch_down_force"].get_ydata()) == {0.0}


@pytest.mark.parametrize("r, initial", [(6.0, "steady"), (4.0, "rest"), (8.0, "linear"), (2.0, "steady")])
def test_tire_force_line_is_never_negative_and_matches_solve_ivp(r, initial):
    fig = plots.time_response_figure(Suspension(*CAR), r=r, initial=initial)
    t, force = (np.asarray(v) for v in fig.artists["tire_force"].get_data())
    assert force.min() >= 0.0
    z0 = [0.0, 0.0, 0.0, 0.0] if initial == "rest" else start_state(fig)
    idx = np.linspace(0, t.size - 1, 9).astype(int)
    _, xu_ref, xt_ref, _, _ = reference(*CAR, r, z0, t)
    assert force[idx] == pytest.approx(CAR[0] ** 2 * np.maximum(0.0, 1.0 - xt_ref[idx]), abs=1e-6)
    assert np.allclose(fig.artists["xt"].get_ydata(), xt_ref, atol=1e-7)
    assert np.allclose(fig.artists["road"].get_ydata(), np.cos(r * t), atol=1e-13)
    assert np.allclose(fig.artists["xu"].get_ydata() - fig.artists["road"].get_ydata(), fig.artists["xt"].get_ydata(), atol=1e-13)


def test_update_changes_data_and_the_shading_vanishes_below_the_first_separation_point(fig6):
    s = brute_points(6, 4, 0.4)[0]  # 4.39574, from the printed eq. (5)
    fig6.update(r=6.0)
    before_ids, before_y = artist_ids(fig6), fig6.artists["xt"].get_ydata().copy()
    assert fig6.flight_intervals()
    fig6.update(r=s - 0.05)
    assert artist_ids(fig6) == before_ids  # same artists, new data
    assert not np.array_equal(fig6.artists["xt"].get_ydata(), before_y)
    assert fig6.flight_intervals() == []
    assert len(fig6.artists["lift_off"].get_xdata()) == 0 and len(fig6.artists["touch_down"].get_xdata()) == 0
    assert fig6.artists["xt"].get_ydata().max() < 1.0
    assert "in contact" in fig6.summary()
    fig6.update(r=s + 0.05)
    assert fig6.flight_intervals()  # just above S the steady state lifts off
    assert "flight fraction" in fig6.summary()
    fig6.update(r=6.0)


def test_from_rest_the_transient_alone_separates_below_the_separation_point():
    steady = plots.time_response_figure(Suspension(*CAR), r=4.0)
    rest = plots.time_response_figure(Suspension(*CAR), r=4.0, initial="rest")
    assert 4.0 < brute_points(6, 4, 0.4)[0]
    assert steady.flight_intervals() == []
    assert rest.flight_intervals()  # the start-up transient lifts the wheel
    assert rest.history.steady.flight_fraction == 0.0  # ... but the steady state does not


def test_axes_legend_and_zone_style(fig6):
    top, bottom = fig6.figure.axes[:2]
    assert bottom.get_xlabel() == r"nondimensional time $\tau = \omega_s t$"
    assert "static tire deflections δ" in top.get_ylabel()
    assert "tire force" in bottom.get_ylabel() and "static load" in bottom.get_ylabel()
    legend = [t.get_text() for t in fig6.ax.get_legend().get_texts()]
    assert any(t.startswith("lift-off") for t in legend) and any(t.startswith("touch-down") for t in legend)
    assert any("Xt = 1" in t for t in legend)
    assert fig6.artists["lift_off"].get_marker() != fig6.artists["touch_down"].get_marker()
    zone = fig6.artists["flight_zone"]
    assert zone.get_hatch() == plots.SEPARATION_HATCH
    rgb = mcolors.to_rgb(zone.get_facecolor()[0])
    assert rgb[0] > rgb[2]  # orange, as the separation zones of Figs. 2-6
    assert list(fig6.artists["threshold"].get_ydata()) == [1.0, 1.0]
    assert list(fig6.artists["zero_force"].get_ydata()) == [0.0, 0.0]
    box = fig6.artists["summary"].get_text()
    assert "flight fraction   0.3845" in box and "period 1 x T" in box


@pytest.mark.parametrize(
    "changes, match",
    [(dict(r=0.0), "r must be"), (dict(r=-1.0), "r must be"), (dict(xi=-0.1), "xi"), (dict(alpha=float("nan")), "alpha"), (dict(zeta=1), "unknown")],
)
def test_bad_input_raises_and_leaves_the_artists(fig6, changes, match):
    fig6.update(r=6.0)
    before = fig6.artists["xt"].get_ydata().copy()
    with pytest.raises(ValueError, match=match):
        fig6.update(**changes)
    assert np.array_equal(fig6.artists["xt"].get_ydata(), before) and fig6.params["r"] == 6.0


def test_bad_options_raise():
    with pytest.raises(ValueError, match="initial"):
        plots.time_response_figure(initial="start")
    with pytest.raises(ValueError, match="periods"):
        plots.time_response_figure(periods=0)
    with pytest.raises(ValueError, match="frame"):
        plots.quarter_car_animation(periods=1).update(frame=37)


def test_undamped_car_draws():
    fig = plots.time_response_figure(Suspension(6, 4, 0.0), r=6.0)
    fig.figure.canvas.draw()
    assert fig.artists["tire_force"].get_ydata().min() >= 0.0
    assert fig.summary().startswith("r = 6.000")


# --- the animation --------------------------------------------------------------------


@pytest.fixture(scope="module")
def anim():
    return plots.quarter_car_animation(Suspension(*CAR), r=6.0, periods=2)


def test_animation_states_match_solve_ivp(anim):
    resp = anim.history.response
    frames = np.arange(0, anim.n_frames, 5)
    taus = np.array([anim.time_of(k) for k in frames])
    assert taus == pytest.approx(frames * (2 * np.pi / 6.0) / anim.frames_per_period)
    xs_ref, xu_ref, xt_ref, _, _ = reference(*CAR, 6.0, [resp.xs[0], resp.xu[0], resp.vs[0], resp.vu[0]], taus)
    states = [anim.state_at(int(k)) for k in frames]
    assert [s["xs"] for s in states] == pytest.approx(xs_ref, abs=1e-6)
    assert [s["xt"] for s in states] == pytest.approx(xt_ref, abs=1e-6)


def test_the_wheel_leaves_the_drawn_road_exactly_in_flight(anim):
    car, s = anim.artists["car"], anim.scale
    seen = set()
    for k in range(anim.n_frames):
        anim.update(frame=k)
        st = anim.state_at(k)
        tire_y = np.asarray(car["tire"].get_ydata())
        tire_bottom = tire_y.min()
        road_top = anim._ROAD + s * st["y"] + 0.03
        wheel_y = car["wheel"].get_y()
        assert wheel_y == pytest.approx(anim._ROAD + 0.03 + anim._TIRE_LEN + s * st["xu"], abs=1e-12)
        if st["xt"] > 1:
            seen.add("flight")
            assert tire_bottom - road_top == pytest.approx(s * (st["xt"] - 1), abs=1e-12)  # the gap, to scale
            assert car["gap_arrow"].get_visible() and len(car["contact_patch"].get_xdata()) == 0
            assert wheel_y - tire_bottom == pytest.approx(anim._TIRE_LEN + s)  # tire spring at free length
        else:
            seen.add("contact")
            assert tire_bottom == pytest.approx(road_top, abs=1e-12)
            assert not car["gap_arrow"].get_visible() and len(car["contact_patch"].get_xdata()) == 2
        # the drawn road passes under the wheel: its height at x = 0 is the road Y
        x, y = (np.asarray(v) for v in anim.artists["road"].get_data())
        assert np.interp(0.0, x, y) == pytest.approx(anim._ROAD + s * st["y"], abs=2e-3 * s)
    assert seen == {"flight", "contact"}
    assert "1 δ" in anim.artists["scale_label"].get_text()
    bar_y = anim.artists["scale_bar"].get_ydata()
    assert bar_y[1] - bar_y[0] == pytest.approx(s)


def test_animation_below_separation_never_flies():
    a = plots.quarter_car_animation(Suspension(*CAR), r=4.0, periods=1)
    assert all(a.state_at(k)["xt"] < 1 for k in range(a.n_frames))
    a.update(r=6.0)  # re-simulates
    assert any(a.state_at(k)["xt"] > 1 for k in range(a.n_frames))


# --- the panel ------------------------------------------------------------------------


def test_time_response_panel_sliders_readout_and_player():
    panel = widgets.time_response_panel()
    assert list(panel.sliders) == ["alpha", "eps", "xi", "y0", "r"]
    for name in panel.sliders:
        assert widgets.css_class_for(name) in panel.sliders[name]._dom_classes
    assert panel.sliders["r"].min > 0  # a time response needs a forcing period
    assert "flight fraction 0.3845" in panel.readout.value
    fig, anim = panel.figures
    panel.set(r=4.0)
    assert "r = 4.000: in contact" in panel.readout.value
    assert fig.flight_intervals() == [] and anim.params["r"] == 4.0
    player = panel.player
    assert "qcsep-play" in player.play._dom_classes and "qcsep-slider-frame" in player.frame._dom_classes
    assert player.frame.max == anim.n_frames - 1
    drawn = player.frames_drawn
    player.frame.value = 20
    assert anim.params["frame"] == 20 and player.frames_drawn == drawn + 1
    figures_box = next(
        b for b in panel.widget.children if any(panel.player.controls in getattr(c, "children", ()) for c in getattr(b, "children", ()))
    )
    assert figures_box is not None  # the Play controls sit right above the animation


def test_min_tire_force_in_contact_is_eq5s():
    from test_plots import printed_xt

    fig = plots.time_response_figure(Suspension(*CAR), r=4.0)
    expected = CAR[0] ** 2 * (1.0 - printed_xt(4.0, 6, 4, 0.4))  # the linear response, in contact
    assert fig.min_tire_force() == pytest.approx(expected, abs=1e-8)
    assert f"{expected:.3f}" in fig.artists["summary"].get_text()


# Notebook 07's output area in JupyterLab at 1280 x 720 with the file browser open (Playwright):
# a wider canvas is cut at its right, where the legend and the summary box are.
LAB_OUTPUT_WIDTH_1280 = 848


@pytest.mark.slow
@pytest.mark.parametrize("params", [dict(r=6.0), dict(r=10.0), dict(r=4.0), dict(alpha=1.0, eps=20.0, xi=0.0, y0=2.0, r=0.1)])
def test_time_response_panel_fits_lab_at_1280_and_its_box_is_inside_the_figure(params):
    panel = widgets.time_response_panel(animation=False)
    panel.set(**params)
    fig = panel.figures[0]
    figure = fig.figure
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    assert figure.bbox.width <= LAB_OUTPUT_WIDTH_1280 - 40  # room for ipympl's toolbar on the right
    box = fig.artists["summary"].get_bbox_patch().get_window_extent(renderer)
    legend = fig.ax.get_legend().get_window_extent(renderer)
    for name, bb in (("summary box", box), ("legend", legend)):
        assert figure.bbox.x0 <= bb.x0 and bb.x1 <= figure.bbox.x1 and figure.bbox.y0 <= bb.y0 and bb.y1 <= figure.bbox.y1, (name, bb)
        for ax in (fig.ax, fig.ax_force):
            assert not bb.overlaps(ax.bbox), (name, "covers the curves")
    assert not box.overlaps(legend)
