"""A real road (notebook 13): a preset car, an ISO 8608 road class and a speed; the linear and exact answers."""

from __future__ import annotations

import html

import ipywidgets as W

from qcsep import dimensional, plots, road
from qcsep.widgets.display import new_figure
from qcsep.widgets.panel import SliderPanel

#: The speed slider's range, km/h: 5 cm road samples resolve every preset's wheel hop above 27 km/h.
ROAD_SPEED_RANGE = (30.0, 200.0)


class RoadPanel(SliderPanel):
    """:class:`SliderPanel` of :func:`qcsep.plots.road_drive_figure` with a preset and a road-class choice.

    Attributes
    ----------
    preset : ipywidgets.Dropdown
        The car, one of :data:`qcsep.PRESETS` (CSS class ``qcsep-preset``).
    road_class : ipywidgets.ToggleButtons
        The ISO 8608 class A-H (CSS class ``qcsep-road-class``).
    """

    def __init__(self, figure: plots.RoadDriveFigure, preset: str):
        self.preset = W.Dropdown(
            options=list(dimensional.PRESETS),
            value=preset,
            description="preset car",
            style={"description_width": "8.5em"},
            layout=W.Layout(width="26em"),
        )
        self.preset.add_class("qcsep-preset")
        self.road_class = W.ToggleButtons(
            options=list(road.ROAD_CLASSES),
            value=figure.params["road_class"],
            description="ISO 8608 class",
            style={"description_width": "8.5em", "button_width": "2.6em"},
        )
        self.road_class.add_class("qcsep-road-class")
        super().__init__([figure], ["speed_kmh"], ranges={"speed_kmh": ROAD_SPEED_RANGE}, continuous_update=False)
        self.preset.observe(self._on_choice, names="value")
        self.road_class.observe(self._on_choice, names="value")
        self.widget.children = (W.HBox([self.preset, self.road_class]), *self.widget.children)

    @property
    def figure(self) -> plots.RoadDriveFigure:
        return self.figures[0]

    def values(self) -> dict:
        """The slider value (``speed``, km/h) and the choices (``car``, ``road_class``)."""
        return {**super().values(), "car": self.preset.value, "road_class": self.road_class.value}

    def choose(self, preset: str | None = None, road_class: str | None = None, speed_kmh: float | None = None) -> None:
        """Set the car, the road class and the speed in code, with one redraw."""
        self._holding = True
        try:
            if preset is not None:
                self.preset.value = preset
            if road_class is not None:
                self.road_class.value = road_class
        finally:
            self._holding = False
        if speed_kmh is not None:
            self.set(speed_kmh=speed_kmh)
        else:
            self.refresh()

    def _on_choice(self, change) -> None:
        if not self._holding:
            self.refresh()

    def answers(self) -> dict[str, float]:
        """DLC, the Gaussian share of time off the road, the exact one, and lift-offs per km (Rice, exact)."""
        d = self.figure.data
        return {
            "dlc": d.dlc,
            "gaussian": d.gaussian,
            "exact": d.response.flight_fraction,
            "rice_per_km": d.rice_per_km,
            "exact_per_km": d.response.lift_offs_per_km,
        }

    def _readout_html(self, values: dict) -> str:
        a = self.answers()
        cells = [
            ("dynamic load coefficient", f"DLC = {a['dlc']:.3f}"),
            ("Gaussian estimate Φ(−1/DLC)", f"{100 * a['gaussian']:.2f} % off the road<br>{a['rice_per_km']:.1f} lift-offs/km (Rice)"),
            ("exact switching (Monte Carlo)", f"{100 * a['exact']:.2f} % off the road<br>{a['exact_per_km']:.1f} lift-offs/km"),
        ]
        head = "".join(f"<th style='padding:0 1.2em 0 0;text-align:left'>{html.escape(h)}</th>" for h, _ in cells)
        body = "".join(f"<td style='padding:0 1.2em 0 0'>{v}</td>" for _, v in cells)
        title = html.escape(f"{values['car']} on ISO 8608 class {values['road_class']} at {values['speed_kmh']:g} km/h")
        return f"<b>{title}</b><table class='qcsep-answer'><tr>{head}</tr><tr>{body}</tr></table>"


def road_panel(
    preset: str = "sedan", road_class: str = "D", speed_kmh: float = 100.0, *, length_m: float = 2000.0, seed: int = 0, figsize=(7.5, 6.0)
) -> RoadPanel:
    """Notebook 13: a preset car on an ISO 8608 road; DLC, the Gaussian estimate and the exact answer side by side.

    Parameters
    ----------
    preset : str, default "sedan"
        A name of :data:`qcsep.PRESETS`.
    road_class : str, default "D"
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float, default 100.0
        Driving speed in km/h, in ``ROAD_SPEED_RANGE`` (30-200).
    length_m : float, default 2000.0
        Road simulated at every change, m (about 0.05-0.5 s per change).
    seed : int, default 0
        Seed of the profile.
    figsize : (float, float)

    Returns
    -------
    RoadPanel
        The speed slider (``qcsep-slider-speed-kmh``), the preset dropdown (``qcsep-preset``), the class
        buttons (``qcsep-road-class``) and the answers in the readout (``qcsep-readout``).

    Examples
    --------
    >>> panel = road_panel(length_m=500.0)
    >>> round(panel.answers()["dlc"], 3)
    0.444
    >>> panel.choose(road_class="B", speed_kmh=60.0)
    >>> panel.answers()["exact"]
    0.0
    """
    fig = plots.road_drive_figure(preset, road_class, speed_kmh, length_m=length_m, seed=seed, figure=new_figure(figsize), figsize=figsize)
    return RoadPanel(fig, preset)
