"""A real car (notebook 10): sliders in physical units and a preset dropdown."""

from __future__ import annotations

import html

import ipywidgets as W
import numpy as np

from qcsep import dimensional, plots
from qcsep.switching import CrossCheck, cross_check
from qcsep.widgets.display import new_figure
from qcsep.widgets.panel import SliderPanel
from qcsep.widgets.sliders import SLIDER_SPECS

REAL_CAR_SLIDERS = ("ms_kg", "mu_kg", "ks_n_per_mm", "kt_n_per_mm", "cs_n_s_per_m", "amplitude_mm", "wavelength_m", "speed_kmh")
CUSTOM = "custom"


def preset_slider_values(name: str) -> dict[str, float]:
    """The car sliders' values (kg, N/mm, N s/m) of a preset of :data:`qcsep.PRESETS`.

    Examples
    --------
    >>> preset_slider_values("sedan")
    {'ms_kg': 400.0, 'mu_kg': 50.0, 'ks_n_per_mm': 25.6, 'kt_n_per_mm': 200.0, 'cs_n_s_per_m': 1920.0}
    """
    car = dimensional.preset(name)
    return {"ms_kg": car.ms, "mu_kg": car.mu, "ks_n_per_mm": car.ks / 1e3, "kt_n_per_mm": car.kt / 1e3, "cs_n_s_per_m": car.cs}


class RealCarPanel(SliderPanel):
    """:class:`SliderPanel` of :func:`qcsep.plots.real_car_figure` plus a preset dropdown.

    Attributes
    ----------
    preset : ipywidgets.Dropdown
        The names of :data:`qcsep.PRESETS` and ``"custom"``; choosing a preset sets the five
        car sliders at once. It shows ``"custom"`` as soon as the sliders leave every preset.
    answer : ipywidgets.HTML
        The answer in km/h (CSS class ``qcsep-answer``): the separation speeds and the
        contact state of each speed interval.
    """

    def __init__(self, figure: plots.RealCarFigure, preset: str | None):
        self.preset = W.Dropdown(
            options=[*dimensional.PRESETS, CUSTOM],
            value=preset or CUSTOM,
            description="preset car",
            style={"description_width": "8.5em"},
            layout=W.Layout(width="26em"),
        )
        self.preset.add_class("qcsep-preset")
        super().__init__([figure], REAL_CAR_SLIDERS, continuous_update=True, header=[self.preset])
        # Labels with units ("cₛ damper, N s/m") need a wider description than the paper's symbols.
        for slider in self.sliders.values():
            slider.style.description_width = "11em"
            slider.layout.width = "30em"
        self._grid.layout.grid_template_columns = "repeat(auto-fill, 31em)"
        self.preset.observe(self._on_preset, names="value")

    @property
    def figure(self) -> plots.RealCarFigure:
        return self.figures[0]

    def _on_preset(self, change) -> None:
        # Ignored while the panel moves the dropdown itself (it follows the sliders, see refresh).
        if change["new"] != CUSTOM and not self._held:
            self.set(**preset_slider_values(change["new"]))

    def choose(self, name: str, **road_and_speed: float) -> None:
        """Pick a preset and optionally the road and speed, with one redraw (``amplitude_mm=``, ``wavelength_m=``, ``speed_kmh=``)."""
        unknown = sorted(set(road_and_speed) - {"amplitude_mm", "wavelength_m", "speed_kmh"})
        if unknown:
            raise ValueError(f"choose() sets the road and speed only; got {unknown}")
        values = {**preset_slider_values(name), **road_and_speed}
        with self.hold():
            self.preset.value = name
            self.set(**values)

    def refresh(self) -> None:
        super().refresh()
        # The dropdown follows the sliders: a preset's name while they match it, else "custom".
        values = self.values()
        match = next((n for n in dimensional.PRESETS if all(np.isclose(values[k], v, rtol=1e-9) for k, v in preset_slider_values(n).items())), CUSTOM)
        with self.hold(refresh_after=False):
            self.preset.value = match

    def separation_speeds(self) -> np.ndarray:
        """The answer: speeds (km/h) where the wheel starts or stops leaving the road."""
        return self.figure.separation_speeds()

    def speed_intervals(self) -> list:
        """0 km/h to infinity split at the separation speeds, with the contact state of each interval."""
        return self.figure.speed_intervals()

    def answer_text(self) -> str:
        """The printed answer (the panel's readout), in km/h."""
        return self.figure.summary()

    def cross_check(self, relative_margin: float = 0.01) -> list[CrossCheck]:
        """The switching model just below and just above every separation speed (:func:`cross_check`)."""
        p = self.figure.params
        return cross_check(self.figure.quarter_car(), p["wavelength_m"], amplitude_mm=p["amplitude_mm"], relative_margin=relative_margin)

    def _readout_html(self, values: dict[str, float]) -> str:
        params = " &nbsp;·&nbsp; ".join(f"{SLIDER_SPECS[n].symbol} = {format(v, SLIDER_SPECS[n].fmt)}" for n, v in values.items())
        car = self.figure.suspension()
        nondim = html.escape(f"α = {car.alpha:.4f}, ε = {car.eps:.4f}, ξ = {car.xi:.4f}, Y₀ = {car.y0:.4f}")
        return f"<b>{params}</b><br>{nondim}<pre class='qcsep-answer' style='margin:0.3em 0'>{html.escape(self.answer_text())}</pre>"


def real_car_panel(
    preset: str | None = "sedan", *, amplitude_mm: float = 20.0, wavelength_m: float = 1.0, speed_kmh: float = 60.0, figsize=(7.5, 8.0), **car
) -> RealCarPanel:
    """Notebook 10: a real car on a washboard road, with sliders in physical units.

    Parameters
    ----------
    preset : str or None, default "sedan"
        A name of :data:`qcsep.PRESETS` for the starting car; None to give the car in ``car``.
    amplitude_mm, wavelength_m, speed_kmh : float
        Road amplitude (mm), wavelength (m) and driving speed (km/h).
    figsize : (float, float)
    **car : float
        ``ms_kg``, ``mu_kg`` (kg), ``ks_n_per_mm``, ``kt_n_per_mm`` (N/mm), ``cs_n_s_per_m`` (N s/m), overriding the preset.

    Returns
    -------
    RealCarPanel
        Sliders ``ms_kg mu_kg ks_n_per_mm kt_n_per_mm cs_n_s_per_m amplitude_mm wavelength_m speed_kmh`` (CSS classes
        ``qcsep-slider-<name>``), the dropdown ``preset`` (``qcsep-preset``) and the answer in
        the readout (``qcsep-readout``, the speeds in ``qcsep-answer``).

    Examples
    --------
    >>> panel = real_car_panel()
    >>> panel.separation_speeds().round(1)
    array([ 28.8, 116.5])
    >>> panel.choose("truck_axle", amplitude_mm=30.0, wavelength_m=10.0, speed_kmh=50.0)
    >>> panel.separation_speeds().round(1), panel.preset.value
    (array([ 49.2,  55.3, 286.6]), 'truck_axle')
    >>> panel.set(cs_n_s_per_m=12000.0)  # no longer the preset
    >>> panel.preset.value
    'custom'
    """
    values = preset_slider_values(preset) if preset is not None else {}
    unknown = sorted(set(car) - set(REAL_CAR_SLIDERS[:5]))
    if unknown:
        raise ValueError(f"unknown car parameter(s) {unknown}; allowed: ms_kg, mu_kg, ks_n_per_mm, kt_n_per_mm, cs_n_s_per_m")
    values.update(car)
    missing = sorted(set(REAL_CAR_SLIDERS[:5]) - set(values))
    if missing:
        raise ValueError(f"preset=None needs every car parameter; missing {missing}")
    fig = plots.real_car_figure(
        **values, amplitude_mm=amplitude_mm, wavelength_m=wavelength_m, speed_kmh=speed_kmh, figure=new_figure(figsize), figsize=figsize
    )
    matching = preset if preset is not None and not car else None
    return RealCarPanel(fig, matching)
