"""The paper's figures (Figs. 1-6) and the notebooks' other figures, each built once and then updated in place.

Every figure is built by one function (``model_figure``, ``frequency_response_figure``,
``stiffness_ratio_figure``, ``separation_boundary_figure``, ``two_branches_figure``,
``mass_ratio_series_figure``) that returns a :class:`LiveFigure`: the matplotlib
``Figure`` plus an ``update(**params)`` method that only changes the data of the existing
artists (``set_data``, ``set_verts``, ``set_position``, ``set_text``). The slider panels of
:mod:`qcsep.widgets` and the ``python -m qcsep figures`` command share this one drawing path.

Conventions on every figure:

* the frequency ratio r = omega / omega_s is a ratio of *angular* frequencies;
* displacements are in static tire deflections, so the wheel separates where the linear
  relative tire displacement |Xt| = Y0 |Xt/Y0| exceeds the line y = 1 (paper, section 2.2);
* contact and separation zones are shaded in Okabe-Ito blue and orange, the separation zone
  also hatched, so the two stay distinct in grey scale and for colour-blind readers.

Figures are plain :class:`matplotlib.figure.Figure` objects with an Agg canvas unless a
figure is passed in (the widgets pass an ipympl one), so nothing here touches pyplot state.

Where things are: ``live_figure`` (the :class:`LiveFigure` lifecycle every figure follows),
``_raster`` (the Agg raster cache of static texts; ``qcsep.plots._raster.ENABLED = False``
before building a figure switches it off), ``_style`` (palette, labels), ``_artists``
(drawing helpers), then one module per family: ``model`` (Fig. 1, the animation),
``frequency`` (Figs. 2-3), ``insights`` (damping-invariant points, high-frequency limit, xi_c),
``boundary`` (Figs. 4-6), ``time`` (time responses),
``maps`` (hysteresis, bifurcation, the nonlinear atlas), ``real_car``, ``road`` (notebook 13),
``design`` (the designer's chart of notebook 14), ``parts`` and ``parts_response`` (the suspension parts of
notebook 15), ``results`` (the figures of computed results:
``Sweep.plot()`` and the like). The paper's parameters come from
:mod:`qcsep.paper`.

Examples
--------
>>> fig = frequency_response_figure(Suspension(alpha=6, eps=4, xi=0.4), nonlinear=False)
>>> fig.separation_points().round(5)
array([4.39574])
>>> fig.update(alpha=4).separation_points().round(5)
array([3.02689])
"""

from __future__ import annotations

from collections.abc import Callable

from qcsep.plots.live_figure import LiveFigure
from qcsep.plots._style import FIGSIZE, ALPHA_LABEL, CONTACT_COLOR, OKABE_ITO, R_LABEL, SEPARATION_COLOR, SEPARATION_HATCH, XT_LABEL
from qcsep.plots.boundary import (
    MassRatioSeriesFigure,
    SeparationBoundaryFigure,
    TwoBranchesFigure,
    mass_ratio_series_figure,
    separation_boundary_figure,
    two_branches_figure,
)
from qcsep.plots.frequency import FrequencyResponseFigure, StiffnessRatioFigure, frequency_response_figure, stiffness_ratio_figure
from qcsep.plots.insights import (
    CriticalDampingFigure,
    DampingInvariantFigure,
    HighFrequencyFigure,
    critical_damping_figure,
    damping_invariant_figure,
    high_frequency_figure,
)
from qcsep.plots.atlas_map import AtlasFigure, atlas_figure
from qcsep.plots.maps import BifurcationFigure, HysteresisFigure, bifurcation_figure, hysteresis_figure
from qcsep.plots.model import ModelFigure, QuarterCarAnimation, model_figure, quarter_car_animation
from qcsep.plots.real_car import REAL_CAR_UNITS, RealCarFigure, real_car_figure
from qcsep.plots.time import TimeResponseFigure, TwoWaySpringFigure, time_response_figure, two_way_spring_figure

# Model functions the figures draw, re-exported here where notebooks first met them.
from qcsep.linear import SpeedInterval, speed_intervals
from qcsep.switching.time_history import TimeHistory, time_history
from qcsep.plots.road import LiftOffSpeedFigure, RoadDriveFigure, lift_off_speed_figure, road_drive_figure
from qcsep.plots.design import DesignChartFigure, design_chart_figure
from qcsep.plots.parts import TyreDampingBoundaryFigure, tyre_damping_boundary_figure
from qcsep.plots.parts_response import PartsResponseFigure, PartsSweepFigure, parts_response_figure, parts_sweep_figure
from qcsep.suspension import Suspension  # noqa: F401  (the module docstring's example uses it)

#: Every public figure: its class and the function that builds it (tests loop over this).
FIGURES: dict[type, Callable[..., LiveFigure]] = {
    ModelFigure: model_figure,
    FrequencyResponseFigure: frequency_response_figure,
    StiffnessRatioFigure: stiffness_ratio_figure,
    SeparationBoundaryFigure: separation_boundary_figure,
    TwoBranchesFigure: two_branches_figure,
    MassRatioSeriesFigure: mass_ratio_series_figure,
    TimeResponseFigure: time_response_figure,
    QuarterCarAnimation: quarter_car_animation,
    RealCarFigure: real_car_figure,
    DampingInvariantFigure: damping_invariant_figure,
    HighFrequencyFigure: high_frequency_figure,
    CriticalDampingFigure: critical_damping_figure,
    TwoWaySpringFigure: two_way_spring_figure,
    HysteresisFigure: hysteresis_figure,
    BifurcationFigure: bifurcation_figure,
    AtlasFigure: atlas_figure,
    LiftOffSpeedFigure: lift_off_speed_figure,
    RoadDriveFigure: road_drive_figure,
    DesignChartFigure: design_chart_figure,
    TyreDampingBoundaryFigure: tyre_damping_boundary_figure,
    PartsResponseFigure: parts_response_figure,
    PartsSweepFigure: parts_sweep_figure,
}

__all__ = [  # noqa: PLE0604  (built from FIGURES: a figure added there is public at once)
    "LiveFigure",
    "FIGURES",
    *(cls.__name__ for cls in FIGURES),
    *(build.__name__ for build in FIGURES.values()),
    "time_history",
    "TimeHistory",
    "speed_intervals",
    "SpeedInterval",
    "REAL_CAR_UNITS",
    "PAPER_FIGURES",
    "paper_figures",
    "OKABE_ITO",
    "CONTACT_COLOR",
    "SEPARATION_COLOR",
    "SEPARATION_HATCH",
    "R_LABEL",
    "XT_LABEL",
    "ALPHA_LABEL",
]

# --------------------------------------------------------------------------------------
# All figures of the paper, for the figure command.

PAPER_FIGURES: dict[str, Callable[..., LiveFigure]] = {
    ModelFigure.name: model_figure,
    FrequencyResponseFigure.name: frequency_response_figure,
    StiffnessRatioFigure.name: stiffness_ratio_figure,
    SeparationBoundaryFigure.name: separation_boundary_figure,
    TwoBranchesFigure.name: two_branches_figure,
    MassRatioSeriesFigure.name: mass_ratio_series_figure,
}


def paper_figures(figsize: tuple[float, float] = FIGSIZE) -> dict[str, LiveFigure]:
    """Build every figure of the paper with its parameters (:data:`qcsep.paper.FIGURE_PARAMETERS`).

    Parameters
    ----------
    figsize : (float, float)
        Size in inches of each figure (Fig. 1 keeps its own aspect, scaled to this width).

    Returns
    -------
    dict of str to LiveFigure
        Keyed by file-name stem, in figure order.

    Examples
    --------
    >>> list(paper_figures())  # doctest: +NORMALIZE_WHITESPACE
    ['fig1_model', 'fig2_frequency_response', 'fig3_stiffness_ratio', 'fig4_separation_boundary',
     'fig5_two_branches', 'fig6_mass_ratio_series']
    """
    width = figsize[0]
    out = {}
    for name, build in PAPER_FIGURES.items():
        size = (width, width * 5.0 / 8.0) if build is model_figure else figsize
        out[name] = build(figsize=size)
    return out
