"""qcsep.plots: the artists carry what eq. (5) says, and update() changes data, not artists.

Reference values come from tests/reference.py (the printed eq. 5 and a brute-force root
search), never from qcsep.linear, so a drawing bug cannot hide behind the code it draws.
"""

import matplotlib.colors as mcolors
import numpy as np
import pytest
from reference import eq5_printed
from scipy.optimize import brentq

from qcsep import Suspension, plots


def brute_points(alpha, eps, xi, y0=1.0, r_max=60.0):
    """Roots of y0^2 eq5 - 1 by a sign-change scan (fine log grid) and brentq."""
    grid = np.geomspace(1e-4, r_max, 60_000)

    def g(r):
        return y0**2 * eq5_printed(r, alpha, eps, xi) - 1.0

    v = g(grid)
    idx = np.nonzero(np.isfinite(v[:-1]) & np.isfinite(v[1:]) & (np.sign(v[:-1]) * np.sign(v[1:]) < 0))[0]
    return np.array([brentq(g, grid[i], grid[i + 1], xtol=1e-14) for i in idx])


def printed_xt(r, alpha, eps, xi, y0=1.0):
    return y0 * np.sqrt(eq5_printed(r, alpha, eps, xi))


def artist_ids(live):
    """Identity of every artist in the figure: an update must not add or replace any."""
    ids = []
    for ax in live.figure.axes:
        ids += [id(a) for a in ax.get_children()]
    return ids


# --- Fig. 2 --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fig2():
    return plots.frequency_response_figure(nonlinear=False)


def test_fig2_linear_curve_is_printed_eq5(fig2):
    fig2.update(alpha=6, eps=4, xi=0.4, y0=1)
    r, y = fig2.artists["linear"].get_data()
    assert np.allclose(y, printed_xt(r, 6, 4, 0.4), rtol=1e-10, atol=1e-14)
    assert fig2.artists["linear"].get_linestyle() == ":"  # dotted, as in the paper


def test_fig2_marks_S_at_the_paper_value_and_brute_force_root(fig2):
    fig2.update(alpha=6, eps=4, xi=0.4, y0=1)
    s = fig2.separation_points()
    assert s == pytest.approx(brute_points(6, 4, 0.4), abs=1e-9)
    assert s == pytest.approx([4.4], abs=0.05)  # the paper's S, to its printed precision
    assert fig2.artists["separation_points"].get_ydata() == pytest.approx([1.0])
    label = next(t for t in fig2.artists["point_labels"] if t.get_visible())
    assert "4.39574" in label.get_text()


@pytest.mark.parametrize(
    "changes", [dict(alpha=4.0), dict(alpha=2.0, xi=0.2), dict(xi=0.0, alpha=9.0, eps=8.0), dict(y0=0.5), dict(y0=1.7, eps=12.0)]
)
def test_fig2_update_moves_S_as_eq5_says_without_new_artists(fig2, changes):
    fig2.update(alpha=6, eps=4, xi=0.4, y0=1)
    before = artist_ids(fig2)
    fig2.update(**changes)
    p = fig2.params
    assert artist_ids(fig2) == before
    expected = brute_points(p["alpha"], p["eps"], p["xi"], p["y0"], r_max=fig2.r_max)
    assert fig2.separation_points() == pytest.approx(expected, abs=1e-7)
    r, y = fig2.artists["linear"].get_data()
    finite = np.isfinite(printed_xt(r, p["alpha"], p["eps"], p["xi"], p["y0"]))
    assert np.allclose(y[finite], printed_xt(r, p["alpha"], p["eps"], p["xi"], p["y0"])[finite], rtol=1e-9)


def test_fig2_separation_zone_covers_exactly_where_eq5_exceeds_one(fig2):
    fig2.update(alpha=2, eps=4, xi=0.2, y0=1)
    rects = fig2.artists["separation_zone"].get_paths()
    spans = [(p.vertices[:, 0].min(), p.vertices[:, 0].max()) for p in rects]
    probe = np.linspace(0.01, 0.999 * fig2.r_max, 997)
    inside = np.array([any(a < r < b for a, b in spans) for r in probe])
    assert np.array_equal(inside, printed_xt(probe, 2, 4, 0.2) > 1)
    # and the SZ label sits in each separation interval
    labels = [t for t in fig2.artists["zone_labels"] if t.get_visible()]
    assert [t.get_text() for t in labels] == ["SZ"] * len(spans)


def test_fig2_zones_are_two_distinct_colours_with_hatching(fig2):
    sep = fig2.artists["separation_zone"]
    contact = fig2.artists["contact_zone"]
    assert sep.get_hatch()
    sep_rgb = np.array(mcolors.to_rgb(sep.get_facecolor()[0]))
    contact_rgb = np.array(mcolors.to_rgb(contact.get_facecolor()))
    assert np.abs(sep_rgb - contact_rgb).sum() > 0.3
    # blue-ish contact, orange-ish separation (Okabe-Ito hues survive the tint)
    assert contact_rgb[2] > contact_rgb[0] and sep_rgb[0] > sep_rgb[2]


def test_fig2_axes_say_what_is_plotted(fig2):
    ax = fig2.ax
    assert "omega/\\omega_s" in ax.get_xlabel() and "angular" in ax.get_xlabel()
    assert "static tire deflections" in ax.get_ylabel()
    assert ax.get_legend() is not None
    threshold = fig2.artists["threshold"]
    assert list(threshold.get_ydata()) == [1.0, 1.0]
    legend_texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("y = 1" in t for t in legend_texts)


def test_fig2_design_marker_reads_eq5(fig2):
    fig2.update(alpha=6, eps=4, xi=0.4, y0=1, r=3.0)
    x, y = fig2.artists["design_point"].get_data()
    assert x[0] == 3.0 and y[0] == pytest.approx(printed_xt(3.0, 6, 4, 0.4), rel=1e-10)
    assert "in contact" in fig2.summary()
    fig2.update(r=None)
    assert len(fig2.artists["design_point"].get_xdata()) == 0


def test_fig2_undamped_resonance_draws_without_warnings():
    fig = plots.frequency_response_figure(Suspension(9, 8, 0.0), nonlinear=False)
    fig.figure.canvas.draw()
    y = fig.artists["linear"].get_ydata()
    assert np.all(np.isfinite(y)) and y.max() > 10


def test_update_rejects_bad_values_and_leaves_artists(fig2):
    fig2.update(alpha=6, eps=4, xi=0.4, y0=1, r=None)
    before = fig2.artists["linear"].get_ydata().copy()
    with pytest.raises(ValueError, match="xi"):
        fig2.update(xi=-0.1)
    with pytest.raises(ValueError, match="unknown parameter"):
        fig2.update(zeta=0.3)
    assert np.array_equal(fig2.artists["linear"].get_ydata(), before)
    assert fig2.params["xi"] == 0.4


def test_r_zero_is_legal_and_gives_zero():
    fig = plots.frequency_response_figure(nonlinear=False, r=0.0)
    assert fig.artists["linear"].get_ydata()[0] == 0.0
    assert fig.artists["design_point"].get_ydata()[0] == 0.0


def test_fig2_nonlinear_curve_follows_linear_below_S_and_leaves_it_above():
    fig = plots.frequency_response_figure(nonlinear=True, nonlinear_points=25)
    r, y = fig.artists["nonlinear"].get_data()
    assert fig.artists["nonlinear"].get_linestyle() == "-"
    linear_y = printed_xt(r, 6, 4, 0.4)
    below = r < 4.39574
    assert np.allclose(y[below], linear_y[below], rtol=1e-8)
    assert np.max(np.abs(y[~below] - linear_y[~below])) > 0.05


# --- Fig. 3 --------------------------------------------------------------------------


def test_fig3_marks_S1_and_S2():
    fig = plots.stiffness_ratio_figure()
    assert fig.separation_points_ref() == pytest.approx(brute_points(6, 4, 0.4), abs=1e-9)
    assert fig.separation_points() == pytest.approx(brute_points(4, 4, 0.4), abs=1e-9)
    assert fig.separation_points() == pytest.approx([3.0], abs=0.05)  # the paper's S2
    texts = " ".join(t.get_text() for t in fig.artists["point_labels"] if t.get_visible())
    assert "S₁" in texts and "S₂" in texts and "3.02689" in texts
    fig.update(alpha=5.0)
    assert fig.separation_points() == pytest.approx(brute_points(5, 4, 0.4), abs=1e-8)
    legend = [t.get_text() for t in fig.ax.get_legend().get_texts()]
    assert any("= 5" in t for t in legend)


# --- Figs. 4-6 -----------------------------------------------------------------------


def boundary_points(line):
    r, a = (np.asarray(v, dtype=float) for v in line.get_data())
    keep = np.isfinite(r) & np.isfinite(a) & (a > 1e-3)
    return r[keep], a[keep]


@pytest.mark.parametrize("eps, xi, y0", [(4, 0.4, 1), (4, 0.2, 1), (12, 0.1, 1), (4, 0.4, 1.5)])
def test_fig4_boundary_lies_where_printed_eq5_equals_one(eps, xi, y0):
    fig = plots.separation_boundary_figure(eps, xi, y0)
    r, a = boundary_points(fig.artists["boundary"])
    inside = a < fig.alpha_max
    assert inside.sum() > 100
    assert np.allclose(printed_xt(r[inside], a[inside], eps, xi, y0), 1.0, atol=1e-6)


def test_fig4_boundary_follows_every_update_of_eps_xi_y0_and_stays_when_only_p_moves():
    # The figure keeps the band between updates that move only P (alpha, r); each state must still
    # show the boundary of its own (eps, xi, Y0), checked against the printed eq. (5).
    fig = plots.separation_boundary_figure(4, 0.4, 1)
    steps = [dict(alpha=5.0), dict(r=2.0), dict(eps=12.0), dict(alpha=3.0), dict(xi=0.1), dict(y0=1.5), dict(eps=4.0, xi=0.4, y0=1.0)]
    for step in steps:
        fig.update(**step)
        eps, xi, y0 = (fig.params[k] for k in ("eps", "xi", "y0"))
        r, a = boundary_points(fig.artists["boundary"])
        inside = a < fig.alpha_max
        assert inside.sum() > 100, step
        assert np.allclose(printed_xt(r[inside], a[inside], eps, xi, y0), 1.0, atol=1e-6), step
        (pr,), (pa,) = fig.artists["design_point"].get_data()
        assert (pr, pa) == (fig.params["r"], fig.params["alpha"])


@pytest.mark.parametrize(
    "build, steps",
    [
        (plots.separation_boundary_figure, [dict(alpha=5.0), dict(r=2.0), dict(eps=12.0), dict(alpha=3.0), dict(xi=0.1), dict(y0=1.5)]),
        (plots.two_branches_figure, [dict(alpha=3.0), dict(eps=8.0), dict(alpha=1.0), dict(xi=0.4), dict(alpha=2.5), dict(y0=1.5)]),
    ],
    ids=["fig4", "fig5"],
)
def test_shaded_zone_follows_every_update_of_eps_xi_y0(build, steps):
    # Both figures keep their band while only alpha (or r) moves; the shading must still be eq. (5)'s.
    fig = build()
    for step in steps:
        fig.update(**step)
        eps, xi, y0 = (fig.params[k] for k in ("eps", "xi", "y0"))
        rr, aa = np.meshgrid(np.linspace(0.02, fig.r_max - 0.02, 41), np.linspace(0.02, fig.alpha_max - 0.02, 37))
        points = np.column_stack([rr.ravel(), aa.ravel()])
        shaded = np.zeros(len(points), bool)
        for path in fig.artists["separation_zone"].get_paths():
            shaded |= path.contains_points(points)
        xt = printed_xt(points[:, 0], points[:, 1], eps, xi, y0)
        margin = np.abs(xt - 1) > 0.01  # a hair from the boundary, a polygon of chords may fall either way
        assert np.array_equal(shaded[margin], (xt > 1)[margin]), step


def test_fig4_point_P_is_separated_contrary_to_the_paper():
    fig = plots.separation_boundary_figure()
    xt, separated = fig.verdict()
    assert xt == pytest.approx(printed_xt(3, 2, 4, 0.4), rel=1e-12)
    assert xt == pytest.approx(1.156, abs=5e-4) and separated
    text = fig.artists["design_label"].get_text()
    assert "SEPARATED" in text and "paper" in text
    fig.update(alpha=5.0)
    assert "in contact" in fig.artists["design_label"].get_text()
    assert "paper" not in fig.artists["design_label"].get_text()


def test_fig4_shaded_zone_matches_eq5_on_a_grid():
    fig = plots.separation_boundary_figure()
    paths = fig.artists["separation_zone"].get_paths()
    rr, aa = np.meshgrid(np.linspace(0.05, 7.95, 41), np.linspace(0.05, 9.95, 37))
    points = np.column_stack([rr.ravel(), aa.ravel()])
    shaded = np.zeros(len(points), bool)
    for path in paths:
        shaded |= path.contains_points(points)
    truth = printed_xt(points[:, 0], points[:, 1], 4, 0.4) > 1
    # Grid points within a hair of the boundary may fall either way on a polygon of chords.
    margin = np.abs(printed_xt(points[:, 0], points[:, 1], 4, 0.4) - 1) > 0.01
    assert np.array_equal(shaded[margin], truth[margin])


def test_fig5_intersections_and_the_paper_values():
    fig = plots.two_branches_figure()
    expected = brute_points(2, 4, 0.2)
    assert fig.intersections() == pytest.approx(expected, abs=1e-9)
    assert np.round(fig.intersections(), 5).tolist() == [0.55108, 1.07009, 2.39817]
    assert list(fig.artists["paper_points"].get_xdata()) == [0.6, 1.0, 2.6]
    # r3 disagrees with eq. (5) by more than the paper's one printed decimal
    assert abs(2.6 - expected[2]) > 0.1
    text = fig.artists["intervals_text"].get_text()
    assert "separated   0.55108 < r <  1.07009" in text and "in contact  1.07009 < r <  2.39817" in text
    # two branches: the low one ends and the high one starts at alpha ~ 0, a gap between
    low_r, _ = boundary_points(fig.artists["boundary_low"])
    high_r, _ = boundary_points(fig.artists["boundary_high"])
    assert low_r.max() < high_r.min()
    assert printed_xt(0.5 * (low_r.max() + high_r.min()), 1e-3, 4, 0.2) < 1  # contact for every alpha in the gap


def test_fig5_above_critical_damping_is_one_curve_and_hides_paper_points():
    fig = plots.two_branches_figure()
    fig.update(xi=0.3)  # xi_c(4) = 0.27639
    assert len(fig.artists["boundary_high"].get_xdata()) == 0
    assert len(fig.artists["paper_points"].get_xdata()) == 0
    assert "one boundary" in fig.ax.get_title()
    assert fig.intersections() == pytest.approx(brute_points(2, 4, 0.3, r_max=fig.r_max), abs=1e-8)


def test_fig6_two_branches_exactly_where_xi_below_critical():
    fig = plots.mass_ratio_series_figure(alpha=3.0)
    for line, eps in zip(fig.artists["boundaries"], fig.eps_values):
        r, a = (np.asarray(v, dtype=float) for v in line.get_data())
        runs = np.count_nonzero(np.diff(np.isfinite(a).astype(int)) == 1) + int(np.isfinite(a[0]))
        # the gap between the branches is contact for every alpha: the line has a NaN run there
        xi_c = (1 - 1 / np.sqrt(1 + eps)) / 2  # design notes, section 4
        assert (runs == 2) == (0.3 < xi_c), eps
    assert [e for e in fig.eps_values if 0.3 < (1 - 1 / np.sqrt(1 + e)) / 2] == [8.0, 12.0, 20.0]
    assert fig.artists["intersections"].get_xdata() == pytest.approx(brute_points(3, 8, 0.3, r_max=fig.r_max), abs=1e-8)


# --- Fig. 1 and the collection -------------------------------------------------------


def test_fig1_lifts_the_wheel_in_the_flight_panel_only():
    fig = plots.model_figure(gap=0.0)
    contact, flight = fig._panels["contact"], fig._panels["flight"]
    assert contact["wheel"].get_y() == flight["wheel"].get_y()
    fig.update(gap=0.5)
    assert flight["wheel"].get_y() - contact["wheel"].get_y() == pytest.approx(0.5)
    with pytest.raises(ValueError):
        fig.update(gap=-1.0)


def test_paper_figures_numbered_and_drawable():
    figs = plots.paper_figures(figsize=(5, 3.2))
    assert [f.number for f in figs.values()] == [1, 2, 3, 4, 5, 6]
    for live in figs.values():
        live.figure.canvas.draw()
        png = live._repr_png_()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"


# --- bad options: each error names the option the caller gave ------------------


@pytest.mark.parametrize(
    "build, kwargs, match",
    [
        (plots.frequency_response_figure, dict(r_max=-1.0), r"^r_max must be a finite real number > 0; got -1.0"),
        (plots.frequency_response_figure, dict(r_max=0), r"^r_max must be"),
        (plots.stiffness_ratio_figure, dict(r_max=0), r"^r_max must be"),
        (plots.separation_boundary_figure, dict(r_max=0), r"^r_max must be"),
        (plots.separation_boundary_figure, dict(alpha_max=-2), r"^alpha_max must be"),
        (plots.two_branches_figure, dict(r_max=float("nan")), r"^r_max must be"),
        (plots.mass_ratio_series_figure, dict(r_max=0), r"^r_max must be"),
        (plots.damping_invariant_figure, dict(r_max=0), r"^r_max must be"),
        (plots.high_frequency_figure, dict(r_max=1.0), r"^r_max must be a finite real number > 2"),  # below r_min
        (plots.frequency_response_figure, dict(nonlinear_points=0), r"^nonlinear_points must be an integer >= 1; got 0"),
        (plots.frequency_response_figure, dict(n_points=2.5), r"^n_points must be an integer"),
        (plots.frequency_response_figure, dict(figsize=(0, 0)), r"^figsize width must be a finite real number > 0 \(inches\); got 0.0"),
        (plots.two_branches_figure, dict(figsize=(5, -1)), r"^figsize height must be"),
        (plots.model_figure, dict(figsize=7.5), r"^figsize must be a pair"),
        (plots.frequency_response_figure, dict(y_max=-1), r"^y_max must be a finite real number > 0; got -1.0"),
        (plots.model_figure, dict(gap=-1.0), r"^gap must be a finite real number >= 0; got -1.0"),
        (plots.quarter_car_animation, dict(scale=0.0), r"^scale must be"),
    ],
)
def test_bad_options_raise_value_errors_naming_the_option(build, kwargs, match):
    with pytest.raises(ValueError, match=match):
        build(**kwargs)


def test_wrong_object_types_raise_type_errors():
    with pytest.raises(TypeError, match="suspension must be a qcsep.Suspension"):
        plots.frequency_response_figure((6, 4, 0.4))
    with pytest.raises(TypeError, match="nonlinear must be"):
        plots.frequency_response_figure(nonlinear="auto")  # there is no optional nonlinear module any more
    with pytest.raises(TypeError, match="figure must be"):
        plots.two_branches_figure(figure="fig")
