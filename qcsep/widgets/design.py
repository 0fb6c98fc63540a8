"""The designer's chart (notebook 14): an ISO 8608 class, a speed, a lift-off limit and a travel limit."""

from __future__ import annotations

import html

import ipywidgets as W

from qcsep import plots, road
from qcsep.widgets.display import new_figure
from qcsep.widgets.panel import SliderPanel

#: The speed slider's range on the designer's chart, km/h.
DESIGN_SPEED_RANGE = (20.0, 200.0)


class DesignPanel(SliderPanel):
    """:class:`SliderPanel` of :func:`qcsep.plots.design_chart_figure` with a road-class choice.

    Attributes
    ----------
    road_class : ipywidgets.ToggleButtons
        The ISO 8608 class A-H (CSS class ``qcsep-road-class``).
    """

    def __init__(self, figure: plots.DesignChartFigure):
        self.road_class = W.ToggleButtons(
            options=list(road.ROAD_CLASSES),
            value=figure.params["road_class"],
            description="ISO 8608 class",
            style={"description_width": "8.5em", "button_width": "2.6em"},
        )
        self.road_class.add_class("qcsep-road-class")
        super().__init__([figure], ["speed_kmh", "max_lift_off_probability", "travel_limit_mm"], ranges={"speed_kmh": DESIGN_SPEED_RANGE})
        self.road_class.observe(self._on_choice, names="value")
        self.widget.children = (self.road_class, *self.widget.children)

    @property
    def figure(self) -> plots.DesignChartFigure:
        return self.figures[0]

    def values(self) -> dict:
        """The slider values and the road class."""
        return {**super().values(), "road_class": self.road_class.value}

    def choose(self, road_class: str | None = None, **sliders: float) -> None:
        """Set the road class and any sliders in code, with one redraw."""
        self._holding = True
        try:
            if road_class is not None:
                self.road_class.value = road_class
        finally:
            self._holding = False
        if sliders:
            self.set(**sliders)
        else:
            self.refresh()

    _holding = False

    def _on_choice(self, change) -> None:
        if not self._holding:
            self.refresh()

    def _readout_html(self, values: dict) -> str:
        title = html.escape(
            f"ISO 8608 class {values['road_class']} at {values['speed_kmh']:g} km/h, lift-off ≤ "
            f"{values['max_lift_off_probability']:g}, travel {values['travel_limit_mm']:g} mm"
        )
        return f"<b>{title}</b><br>{html.escape(self.figure.summary())}"


def design_panel(
    car="sedan",
    road_class: str = "C",
    speed_kmh: float = 100.0,
    max_lift_off_probability: float = 1e-3,
    travel_limit_mm: float = 80.0,
    *,
    harmonic: dict | None = None,
    grid: int = 100,
    figsize=(8.2, 5.2),
) -> DesignPanel:
    """Notebook 14: the designer's chart with sliders for speed, lift-off limit and travel limit, and a class choice.

    Parameters
    ----------
    car : QuarterCar or str, default "sedan"
        Body, wheel and tyre (a preset name or a QuarterCar).
    road_class : str, default "C"
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float, default 100.0
        Driving speed in km/h, in ``DESIGN_SPEED_RANGE`` (20-200).
    max_lift_off_probability : float, default 1e-3
        The lift-off limit, 0.0001-0.05 on the slider.
    travel_limit_mm : float, default 80.0
        Travel to the stops (3 sigma), 20-200 mm on the slider.
    harmonic : dict, optional
        The paper's harmonic road to hatch (see :func:`qcsep.plots.design_chart_figure`).
    grid : int, default 100
        Designs per axis (a redraw computes grid^2 designs).
    figsize : (float, float)

    Returns
    -------
    DesignPanel
        Sliders ``qcsep-slider-speed-kmh``, ``qcsep-slider-max-lift-off-probability``,
        ``qcsep-slider-travel-limit-mm``, class buttons ``qcsep-road-class``, readout ``qcsep-readout``.

    Examples
    --------
    >>> panel = design_panel(grid=30)
    >>> panel.choose(road_class="B", speed_kmh=60.0)
    >>> panel.figure.params["road_class"], panel.figure.data.best is not None
    ('B', True)
    """
    fig = plots.design_chart_figure(
        car, road_class, speed_kmh, max_lift_off_probability, travel_limit_mm, harmonic, grid, figure=new_figure(figsize), figsize=figsize
    )
    return DesignPanel(fig)
