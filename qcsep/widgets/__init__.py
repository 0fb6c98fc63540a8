"""Slider panels for the notebooks: ipywidgets sliders wired to the figures of :mod:`qcsep.plots`.

The figure is built once; a slider callback only calls the figure's ``update(...)`` (which
changes the artists' data) and then redraws: ``fig.canvas.draw_idle()`` with the ipympl
backend (``%matplotlib widget``), or a fresh PNG in an ``Output`` widget with the inline
backend, so the same notebook runs in JupyterLab, under nbval and where ipympl is missing.

An error inside a callback is not swallowed: its traceback is shown in the panel's error
area (an ``Output`` widget with CSS class ``qcsep-errors``), kept in
:attr:`SliderPanel.last_error`, and re-raised, so a cell that sets a slider fails loudly.

Stable CSS classes for browser tests: each slider ``qcsep-slider-<name>`` (``alpha``,
``alpha-ref``, ``eps``, ``xi``, ``y0``, ``r``, and ``frame`` of an animation player, whose Play
button is ``qcsep-play``), the printed-value readout ``qcsep-readout``,
the error area ``qcsep-errors``, each figure's container ``qcsep-figure`` and the whole
panel ``qcsep-panel`` (also ``qcsep-map-panel`` for the atlas panel of notebook 12, whose
fine-atlas button is ``qcsep-fine-atlas`` and progress bar ``qcsep-atlas-progress``).

Where things are: ``display`` (backend choice, ``redraw``, ``report_errors``), ``sliders``
(:data:`SLIDER_SPECS`, one table of every slider), ``panel`` (:class:`SliderPanel` with its
``hold()``, :class:`AnimationPlayer`), ``paper_panels`` (one panel per paper notebook, from
:data:`PAPER_PANELS`), ``real_car`` (notebook 10), ``explorer`` (notebook 09, ``make app``), ``atlas`` (notebook 12), ``road`` (13), ``design`` (14).

Examples
--------
>>> panel = frequency_response_panel(nonlinear=False)
>>> sorted(panel.sliders)
['alpha', 'eps', 'xi', 'y0']
>>> panel.set(alpha=4)
>>> panel.figures[0].separation_points().round(5)
array([3.02689])
>>> 'qcsep-slider-alpha' in panel.sliders['alpha']._dom_classes
True
"""

from __future__ import annotations

from qcsep.widgets.display import new_figure, use_widget_backend, widget_backend_active
from qcsep.widgets.atlas import ATLAS_XI_RANGE, AtlasPanel, atlas_panel
from qcsep.widgets.explorer import EXPLORER_PART_SLIDERS, EXPLORER_R_RANGE, EXPLORER_SLIDERS, ExplorerPanel, explorer_panel
from qcsep.widgets.panel import AnimationPlayer, SliderPanel, quarter_car_player
from qcsep.widgets.paper_panels import (
    PAPER_PANELS,
    TIME_R_RANGE,
    frequency_response_panel,
    mass_ratio_series_panel,
    separation_boundary_panel,
    stiffness_ratio_panel,
    time_response_panel,
    two_branches_panel,
)
from qcsep.widgets.real_car import REAL_CAR_SLIDERS, RealCarPanel, preset_slider_values, real_car_panel

# A model function the real-car panel calls, re-exported where notebook 10 first met it.
from qcsep.switching import CrossCheck, cross_check
from qcsep.widgets.road import ROAD_SPEED_RANGE, RoadPanel, road_panel
from qcsep.widgets.design import DESIGN_SPEED_RANGE, DesignPanel, design_panel
from qcsep.widgets.sliders import SLIDER_SPECS, SliderSpec, css_class_for, make_slider

__all__ = [
    "css_class_for",
    "SliderSpec",
    "SLIDER_SPECS",
    "SliderPanel",
    "make_slider",
    "use_widget_backend",
    "widget_backend_active",
    "new_figure",
    "frequency_response_panel",
    "stiffness_ratio_panel",
    "separation_boundary_panel",
    "two_branches_panel",
    "mass_ratio_series_panel",
    "time_response_panel",
    "quarter_car_player",
    "AnimationPlayer",
    "TIME_R_RANGE",
    "PAPER_PANELS",
    "real_car_panel",
    "RealCarPanel",
    "CrossCheck",
    "cross_check",
    "preset_slider_values",
    "REAL_CAR_SLIDERS",
    "explorer_panel",
    "ExplorerPanel",
    "EXPLORER_R_RANGE",
    "EXPLORER_SLIDERS",
    "EXPLORER_PART_SLIDERS",
    "road_panel",
    "RoadPanel",
    "ROAD_SPEED_RANGE",
    "design_panel",
    "DesignPanel",
    "DESIGN_SPEED_RANGE",
    "atlas_panel",
    "AtlasPanel",
    "ATLAS_XI_RANGE",
]
