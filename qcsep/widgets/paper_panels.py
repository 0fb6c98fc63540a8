"""One slider panel per notebook of the paper's figures (02-07), from one table."""

from __future__ import annotations

from collections.abc import Sequence

from qcsep import paper, plots
from qcsep._validate import check_instance
from qcsep.suspension import Suspension
from qcsep.widgets.display import new_figure
from qcsep.widgets.panel import SliderPanel
from qcsep.plots import FIGSIZE

#: Frequency-ratio range of the time-response sliders: a time response needs r > 0.
TIME_R_RANGE = (0.1, 10.0)

#: Each panel, by its figure's name: the sliders in display order, and the companion drawn
#: beside the figure: the frequency response of the car on the figure's horizontal line
#: ("line"), or at its design point P with P's r marked ("point"), or none.
PAPER_PANELS: dict[str, tuple[tuple[str, ...], str | None]] = {
    plots.FrequencyResponseFigure.name: (("alpha", "eps", "xi", "y0"), None),
    plots.StiffnessRatioFigure.name: (("alpha", "alpha_ref", "eps", "xi", "y0"), None),
    plots.SeparationBoundaryFigure.name: (("alpha", "eps", "xi", "y0", "r"), "point"),
    plots.TwoBranchesFigure.name: (("alpha", "eps", "xi", "y0"), "line"),
    plots.MassRatioSeriesFigure.name: (("alpha", "eps", "xi", "y0"), "line"),
    plots.TimeResponseFigure.name: (("alpha", "eps", "xi", "y0", "r"), None),
}


def _panel(fig: plots.LiveFigure, *, companion: bool = True, figsize=(6.4, 4.3), ranges: dict | None = None, **options) -> SliderPanel:
    names, kind = PAPER_PANELS[fig.name]
    figures = [fig]
    if kind is not None and check_instance("companion", companion, bool):
        p = fig.params
        figures.append(
            plots.frequency_response_figure(
                Suspension(p["alpha"], p["eps"], p["xi"], p["y0"]),
                r_max=fig.r_max,
                nonlinear=False,
                r=p["r"] if kind == "point" else None,
                figure=new_figure(figsize),
                figsize=figsize,
                title="frequency response of the car on the line",
            )
        )
    if kind == "point":
        ranges = {"r": (0.0, fig.r_max), **(ranges or {})}
    return SliderPanel(figures, names, ranges=ranges, **options)


def frequency_response_panel(
    suspension: Suspension | None = None, *, nonlinear: bool = True, r_max: float = 10.0, figsize=FIGSIZE, continuous_update: bool | None = None
) -> SliderPanel:
    """Fig. 2 with sliders for alpha, eps, xi and Y0.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's (6, 4, 0.4).
    nonlinear : bool, default True
        Draw the switching model's max Xt (see :func:`qcsep.plots.frequency_response_figure`).
    r_max : float, default 10
        Right end of the r axis.
    figsize : (float, float)
        Inches.
    continuous_update : bool, optional
        Default: while dragging for the linear curve only, on release with the nonlinear one.

    Returns
    -------
    SliderPanel
    """
    fig = plots.frequency_response_figure(suspension, r_max=r_max, nonlinear=nonlinear, figure=new_figure(figsize), figsize=figsize)
    return _panel(fig, continuous_update=not fig.nonlinear if continuous_update is None else continuous_update)


def stiffness_ratio_panel(
    alpha: float = 4.0, alpha_ref: float = 6.0, eps: float = 4.0, xi: float = 0.4, y0: float = 1.0, *, figsize=FIGSIZE
) -> SliderPanel:
    """Fig. 3 with sliders for both stiffness ratios, eps, xi and Y0.

    Parameters
    ----------
    alpha, alpha_ref, eps, xi, y0 : float
        As for :func:`qcsep.plots.stiffness_ratio_figure`.
    figsize : (float, float)
        Inches.

    Returns
    -------
    SliderPanel

    Examples
    --------
    >>> panel = stiffness_ratio_panel()
    >>> list(panel.sliders)
    ['alpha', 'alpha_ref', 'eps', 'xi', 'y0']
    """
    return _panel(plots.stiffness_ratio_figure(alpha, alpha_ref, eps, xi, y0, figure=new_figure(figsize), figsize=figsize))


def separation_boundary_panel(
    eps: float = 4.0, xi: float = 0.4, y0: float = 1.0, r: float = 3.0, alpha: float = 2.0, *, figsize=(6.4, 4.3), companion: bool = True
) -> SliderPanel:
    """Fig. 4 with a movable design point P (sliders r, alpha) and sliders eps, xi, Y0.

    Parameters
    ----------
    eps, xi, y0, r, alpha : float
        As for :func:`qcsep.plots.separation_boundary_figure`.
    figsize : (float, float)
        Inches, of each figure.
    companion : bool, default True
        Draw the frequency response of the car at P beside it, with P's r marked, so the
        verdict can be read off both figures.

    Returns
    -------
    SliderPanel

    Examples
    --------
    >>> panel = separation_boundary_panel()
    >>> panel.figures[0].verdict()[1]  # the paper's P(3, 2) is separated
    True
    """
    fig = plots.separation_boundary_figure(eps, xi, y0, r, alpha, figure=new_figure(figsize), figsize=figsize)
    return _panel(fig, companion=companion, figsize=figsize)


def two_branches_panel(
    alpha: float = 2.0, eps: float = 4.0, xi: float = 0.2, y0: float = 1.0, *, figsize=(6.4, 4.3), companion: bool = True
) -> SliderPanel:
    """Fig. 5 with sliders alpha (the horizontal line), eps, xi and Y0.

    Parameters
    ----------
    alpha, eps, xi, y0 : float
        As for :func:`qcsep.plots.two_branches_figure`.
    figsize : (float, float)
        Inches, of each figure.
    companion : bool, default True
        Draw the frequency response of the car on the line beside it.

    Returns
    -------
    SliderPanel

    Examples
    --------
    >>> panel = two_branches_panel(companion=False)
    >>> panel.figures[0].intersections().round(5)
    array([0.55108, 1.07009, 2.39817])
    """
    return _panel(plots.two_branches_figure(alpha, eps, xi, y0, figure=new_figure(figsize), figsize=figsize), companion=companion, figsize=figsize)


def mass_ratio_series_panel(
    xi: float = 0.3,
    eps_values: Sequence[float] = paper.FIG6["eps_values"],
    eps: float = 8.0,
    y0: float = 1.0,
    alpha: float = 3.0,
    *,
    figsize=(6.4, 4.3),
    companion: bool = True,
) -> SliderPanel:
    """Fig. 6 with sliders xi (all curves), eps (the shaded one), alpha (a car's line) and Y0.

    Parameters
    ----------
    xi, eps_values, eps, y0, alpha
        As for :func:`qcsep.plots.mass_ratio_series_figure`.
    figsize, companion
        As for :func:`two_branches_panel`.

    Returns
    -------
    SliderPanel

    Examples
    --------
    >>> panel = mass_ratio_series_panel(companion=False)
    >>> panel.set(xi=0.25)
    >>> panel.figures[0].summary().split("; ")[1:3]
    ['eps = 2: one curve', 'eps = 4: two branches']
    """
    fig = plots.mass_ratio_series_figure(xi, eps_values, eps, y0, alpha, figure=new_figure(figsize), figsize=figsize)
    return _panel(fig, companion=companion, figsize=figsize)


def time_response_panel(
    suspension: Suspension | None = None,
    *,
    r: float = 6.0,
    periods: float = 4,
    initial: str = "steady",
    animation: bool = True,
    figsize=(8.0, 5.6),
    animation_figsize=(4.2, 5.6),
    continuous_update: bool = False,
) -> SliderPanel:
    """Time histories (:func:`qcsep.plots.time_response_figure`) with sliders alpha, eps, xi, Y0, r.

    With ``animation`` the quarter car is drawn beside them
    (:func:`qcsep.plots.quarter_car_animation`), with a Play button and frame slider
    (:attr:`SliderPanel.player`); the sliders update both. The readout says whether the
    wheel stays in contact or gives the flight fraction and the lift-off times.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car (6, 4, 0.4).
    r : float, default 6
        Initial frequency ratio, in :data:`TIME_R_RANGE`.
    periods : float, default 4
        Window in forcing periods.
    initial : {"steady", "rest", "linear"}
        See :func:`qcsep.plots.time_history`.
    animation : bool, default True
        Add the animated quarter car and its player.
    figsize, animation_figsize : (float, float)
        Inches (100 px each), of the time response and of the animation. The default 800 px
        fits a notebook's output area in JupyterLab at 1280 x 720 with the file browser open
        (848 px): a wider canvas is cut at the right, where its legend and summary box are.
    continuous_update : bool, default False
        Each step re-simulates (~0.1 s with the redraws): on release by default.

    Returns
    -------
    SliderPanel
        ``figures`` = [time response] (+ [animation]); ``player`` the AnimationPlayer or None.

    Examples
    --------
    >>> panel = time_response_panel(animation=False)
    >>> list(panel.sliders)
    ['alpha', 'eps', 'xi', 'y0', 'r']
    >>> panel.set(r=4.0)
    >>> panel.figures[0].summary().split(";")[0]
    'r = 4.000: in contact (min tire force 7.3441 = 0.204 × static load)'
    """
    car = Suspension(**paper.FIG2) if suspension is None else suspension
    fig = plots.time_response_figure(car, r=r, periods=periods, initial=initial, figure=new_figure(figsize), figsize=figsize)
    if not check_instance("animation", animation, bool):
        return _panel(fig, ranges={"r": TIME_R_RANGE}, continuous_update=continuous_update)
    anim = plots.quarter_car_animation(car, r, periods=periods, initial=initial, figure=new_figure(animation_figsize), figsize=animation_figsize)
    names, _ = PAPER_PANELS[fig.name]
    panel = SliderPanel([fig, anim], names, ranges={"r": TIME_R_RANGE}, continuous_update=continuous_update)
    panel.add_player(anim)
    return panel
