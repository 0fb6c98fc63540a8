"""Sliders: how each parameter is shown (:data:`SLIDER_SPECS`, one table) and :func:`make_slider`."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import ipywidgets as W

from qcsep._validate import TABLE1_RANGES, check_real


@dataclass(frozen=True)
class SliderSpec:
    """How a parameter is shown as a slider: symbol, short label, meaning, range, step, format."""

    symbol: str
    short: str
    meaning: str
    low: float
    high: float
    step: float
    fmt: str


_ALPHA, _EPS, _XI = TABLE1_RANGES["alpha"], TABLE1_RANGES["eps"], TABLE1_RANGES["xi"]

#: Every slider of every panel: nondimensional ranges from Table 1 of the paper, physical ones
#: covering every preset of :data:`qcsep.PRESETS` with room to explore.
SLIDER_SPECS: dict[str, SliderSpec] = {
    "alpha": SliderSpec("α", "stiffness", "stiffness ratio ωu/ωs", *_ALPHA, 0.01, ".2f"),
    "alpha_ref": SliderSpec("α_ref", "ref. stiffness", "stiffness ratio of the reference car", *_ALPHA, 0.01, ".2f"),
    "eps": SliderSpec("ε", "mass ratio", "mass ratio ms/mu", *_EPS, 0.1, ".1f"),
    "xi": SliderSpec("ξ", "damping", "damping ratio", *_XI, 0.01, ".2f"),
    # Table 1 fixes Y0 = 1; the slider lets a class see what a rougher or smoother road does.
    "y0": SliderSpec("Y₀", "road ampl.", "road amplitude (static tire deflections; paper: 1)", 0.2, 2.0, 0.01, ".2f"),
    # The paper's r range is 0-200; the slider covers the plotted range (set per panel).
    "r": SliderSpec("r", "freq. ratio", "frequency ratio ω/ωs (angular)", 0.0, 8.0, 0.01, ".2f"),
    # A real car (notebook 10), in physical units.
    "ms_kg": SliderSpec("mₛ", "body, kg", "sprung mass on this wheel, kg", 50.0, 5000.0, 5.0, ".0f"),
    "mu_kg": SliderSpec("mᵤ", "wheel, kg", "unsprung mass (wheel, tire, brake), kg", 10.0, 600.0, 1.0, ".0f"),
    "ks_n_per_mm": SliderSpec("kₛ", "spring, N/mm", "suspension stiffness at the wheel, N/mm", 5.0, 600.0, 0.1, ".1f"),
    "kt_n_per_mm": SliderSpec("kₜ", "tire, N/mm", "tire vertical stiffness, N/mm", 50.0, 2000.0, 1.0, ".0f"),
    "cs_n_s_per_m": SliderSpec("cₛ", "damper, N s/m", "suspension damping at the wheel, N s/m", 0.0, 15000.0, 10.0, ".0f"),
    "amplitude_mm": SliderSpec("y₀", "road ampl., mm", "road amplitude (half peak-to-peak), mm", 0.5, 60.0, 0.5, ".1f"),
    "wavelength_m": SliderSpec("λ", "wavelength, m", "road wavelength, m", 0.2, 30.0, 0.05, ".2f"),
    "speed_kmh": SliderSpec("v", "speed, km/h", "driving speed, km/h", 0.0, 250.0, 0.5, ".1f"),
    # The suspension parts (the explorer's "more" controls, notebook 15), in the paper's units.
    "tyre_damping": SliderSpec("ηₜ", "tyre damp.", "tyre damping ct ωs / kt (passenger tyres: 0.004-0.02)", 0.0, 0.1, 0.001, ".3f"),
    "bump_stop_gap": SliderSpec("g", "stop gap", "compression Xu − Xs where the stop engages (in δ)", 0.2, 5.0, 0.05, ".2f"),
    "bump_stop_stiffness": SliderSpec("κ", "bump stop", "bump stop stiffness k_bump / ks (0: no bump stop)", 0.0, 20.0, 0.5, ".1f"),
    "rebound_ratio": SliderSpec("ρ", "rebound", "damping in rebound over damping in bump, cs_rebound / cs (1: symmetric)", 0.5, 4.0, 0.05, ".2f"),
    # The designer's chart (notebook 14).
    "max_lift_off_probability": SliderSpec("P", "lift-off ≤", "largest Gaussian share of time with a pulling tyre", 0.0001, 0.05, 0.0001, ".4f"),
    "travel_limit_mm": SliderSpec("s", "travel, mm", "suspension travel to the stops (3 sigma), mm", 20.0, 200.0, 1.0, ".0f"),
}


def css_class_for(name: str) -> str:
    """The stable CSS class of the slider for ``name``, e.g. ``qcsep-slider-alpha-ref``.

    Examples
    --------
    >>> css_class_for("alpha_ref")
    'qcsep-slider-alpha-ref'
    """
    return "qcsep-slider-" + name.replace("_", "-")


def make_slider(name: str, value: float, *, low: float | None = None, high: float | None = None, continuous_update: bool = True) -> W.FloatSlider:
    """A FloatSlider for one parameter, with its symbol, meaning (tooltip), Table 1 range and CSS class.

    Parameters
    ----------
    name : str
        A key of :data:`SLIDER_SPECS`.
    value : float
        Initial value; must lie in the range (a slider would silently clamp it).
    low, high : float, optional
        Override the range.
    continuous_update : bool
        Update while dragging (linear figures) or on release (nonlinear ones).

    Returns
    -------
    ipywidgets.FloatSlider

    Examples
    --------
    >>> s = make_slider("xi", 0.4)
    >>> s.description, s.min, s.max, s.value
    ('ξ damping', 0.0, 2.0, 0.4)
    >>> make_slider("xi", 3.0)
    Traceback (most recent call last):
    ...
    ValueError: xi = 3.0 is outside the slider range [0, 2]
    """
    if name not in SLIDER_SPECS:
        raise ValueError(f"no slider for parameter {name!r}; known: {sorted(SLIDER_SPECS)}")
    spec = SLIDER_SPECS[name]
    low = spec.low if low is None else low
    high = spec.high if high is None else high
    value = check_slider_value(name, value, low, high)
    slider = W.FloatSlider(
        value=float(value),
        min=low,
        max=high,
        step=spec.step,
        description=f"{spec.symbol} {spec.short}",
        tooltip=f"{spec.symbol}: {spec.meaning}",
        readout=True,
        readout_format=spec.fmt,
        continuous_update=continuous_update,
        style={"description_width": "8.5em"},
        layout=W.Layout(width="26em"),
    )
    slider.add_class(css_class_for(name))
    slider.add_class("qcsep-slider")
    return slider


def check_slider_value(name: str, value: object, low: float, high: float) -> float:
    """``value`` as a float inside the slider range, or a ``ValueError`` naming the slider and its range.

    A ``FloatSlider`` would clamp an out-of-range value silently, and turn ``"3"`` into 3.

    Examples
    --------
    >>> check_slider_value("alpha", 3, 1.0, 10.0)
    3.0
    >>> check_slider_value("alpha", "3", 1.0, 10.0)
    Traceback (most recent call last):
    ...
    ValueError: alpha must be a finite real number in [1, 10] (the slider's range); got '3' of type str
    """
    if isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(float(value)) and not low <= float(value) <= high:
        raise ValueError(f"{name} = {float(value)!r} is outside the slider range [{low:g}, {high:g}]")
    return check_real(name, value, lower=low, upper=high, unit="the slider's range")
