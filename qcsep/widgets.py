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
panel ``qcsep-panel``.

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

import base64
import html
import traceback
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import ipywidgets as W
import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qcsep import dimensional, linear, nonlinear, plots
from qcsep._validate import TABLE1_RANGES
from qcsep.suspension import Suspension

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
]


@dataclass(frozen=True)
class SliderSpec:
    """How a parameter is shown as a slider: symbol, meaning, range (Table 1), step, format."""

    symbol: str
    meaning: str
    low: float
    high: float
    step: float
    fmt: str


def _table1(name: str) -> tuple[float, float]:
    return TABLE1_RANGES[name]


SLIDER_SPECS: dict[str, SliderSpec] = {
    "alpha": SliderSpec("α", "stiffness ratio ωu/ωs", *_table1("alpha"), 0.01, ".2f"),
    "alpha_ref": SliderSpec("α_ref", "stiffness ratio of the reference car", *_table1("alpha"), 0.01, ".2f"),
    "eps": SliderSpec("ε", "mass ratio ms/mu", *_table1("eps"), 0.1, ".1f"),
    "xi": SliderSpec("ξ", "damping ratio", *_table1("xi"), 0.01, ".2f"),
    # Table 1 fixes Y0 = 1; the slider lets a class see what a rougher or smoother road does.
    "y0": SliderSpec("Y₀", "road amplitude (static tire deflections; paper: 1)", 0.2, 2.0, 0.01, ".2f"),
    # The paper's r range is 0-200; the slider covers the plotted range (set per panel).
    "r": SliderSpec("r", "frequency ratio ω/ωs (angular)", 0.0, 8.0, 0.01, ".2f"),
}

_SHORT = {"alpha": "stiffness", "alpha_ref": "ref. stiffness", "eps": "mass ratio", "xi": "damping", "y0": "road ampl.", "r": "freq. ratio"}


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
    _check_in_range(name, value, low, high)
    slider = W.FloatSlider(
        value=float(value),
        min=low,
        max=high,
        step=spec.step,
        description=f"{spec.symbol} {_SHORT[name]}",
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


def _check_in_range(name: str, value: float, low: float, high: float) -> None:
    if not (low <= float(value) <= high):
        raise ValueError(f"{name} = {float(value)!r} is outside the slider range [{low:g}, {high:g}]")


# --------------------------------------------------------------------------------------
# Backends


def _ipython():
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return None
    return get_ipython()


def widget_backend_active() -> bool:
    """Whether matplotlib's current backend is ipympl (``%matplotlib widget``).

    Examples
    --------
    >>> widget_backend_active()  # doctests run with Agg
    False
    """
    backend = matplotlib.get_backend().lower()
    return "ipympl" in backend or backend in ("widget", "ipympl")


def use_widget_backend() -> str:
    """Switch an IPython kernel to ``%matplotlib widget`` (ipympl), falling back to inline.

    Call it in a notebook's first cell. Outside IPython it changes nothing.

    Returns
    -------
    str
        ``"widget"``, ``"inline"``, or the unchanged backend name outside IPython.

    Examples
    --------
    >>> use_widget_backend() == matplotlib.get_backend()  # not in IPython: unchanged
    True
    """
    ip = _ipython()
    if ip is None:
        return matplotlib.get_backend()
    try:
        import ipympl  # noqa: F401  (the magic fails late and obscurely without it)

        ip.run_line_magic("matplotlib", "widget")
        return "widget"
    except Exception:  # no ipympl, or no widget support in this front end
        ip.run_line_magic("matplotlib", "inline")
        return "inline"


def new_figure(figsize: tuple[float, float] = (7.5, 4.8)) -> Figure:
    """An empty figure for a panel: an ipympl canvas widget if that backend is active, else Agg.

    Parameters
    ----------
    figsize : (float, float)
        Inches.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> type(new_figure().canvas).__name__
    'FigureCanvasAgg'
    """
    if widget_backend_active():
        import matplotlib.pyplot as plt

        with plt.ioff():  # shown only through the panel, never auto-displayed
            fig = plt.figure(figsize=figsize)
        canvas = fig.canvas
        canvas.header_visible = False
        canvas.footer_visible = False
        canvas.toolbar_position = "right"
        canvas.resizable = False
        return fig
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def _canvas_is_widget(fig: Figure) -> bool:
    return isinstance(fig.canvas, W.DOMWidget)


# --------------------------------------------------------------------------------------
# The panel


class SliderPanel:
    """Sliders wired to the ``update`` of one or more :class:`qcsep.plots.LiveFigure`.

    Parameters
    ----------
    figures : sequence of LiveFigure
        Every slider value goes to each figure that has a parameter of that name.
    names : sequence of str
        The parameters that get sliders (keys of :data:`SLIDER_SPECS`), in display order.
    ranges : dict, optional
        ``{name: (low, high)}`` overriding the default ranges.
    continuous_update : bool
        Redraw while dragging.

    Attributes
    ----------
    sliders : dict of str to ipywidgets.FloatSlider
    readout : ipywidgets.HTML
        The printed values (CSS class ``qcsep-readout``).
    errors : ipywidgets.Output
        Tracebacks of failed updates (CSS class ``qcsep-errors``).
    last_error : Exception or None
    widget : ipywidgets.VBox
        The whole panel; displaying the panel displays this.
    updates : int
        How many redraws have run (a test can check that a slider change redrew).
    """

    def __init__(self, figures: Sequence[plots.LiveFigure], names: Sequence[str], *, ranges: dict | None = None, continuous_update: bool = True):
        self.figures = list(figures)
        ranges = dict(ranges or {})
        self.sliders: dict[str, W.FloatSlider] = {}
        for name in names:
            value = next((fig.params[name] for fig in self.figures if name in fig.params and fig.params[name] is not None), None)
            if value is None or (isinstance(value, float) and np.isnan(value)):
                raise ValueError(f"no figure of this panel has a value for {name!r}")
            low, high = ranges.get(name, (None, None))
            self.sliders[name] = make_slider(name, value, low=low, high=high, continuous_update=continuous_update)
        self.readout = W.HTML(layout=W.Layout(margin="0.3em 0 0 0.5em"))
        self.readout.add_class("qcsep-readout")
        self.errors = W.Output()
        self.errors.add_class("qcsep-errors")
        self.last_error: Exception | None = None
        self.updates = 0
        self._holding = False
        self._views = [self._view(fig) for fig in self.figures]
        grid = W.GridBox(list(self.sliders.values()), layout=W.Layout(grid_template_columns="repeat(auto-fill, 27em)", grid_gap="0.1em 1em"))
        figures_box = W.HBox(self._views, layout=W.Layout(flex_flow="row wrap", align_items="flex-start"))
        self.widget = W.VBox([grid, figures_box, self.readout, self.errors])
        self.widget.add_class("qcsep-panel")
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        self.refresh()

    def _view(self, fig: plots.LiveFigure) -> W.Widget:
        if _canvas_is_widget(fig.figure):
            view = fig.figure.canvas
        else:
            view = W.Output()
        view.add_class("qcsep-figure")
        return view

    # Displaying the panel displays its widget.
    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def values(self) -> dict[str, float]:
        """The current slider values."""
        return {name: float(s.value) for name, s in self.sliders.items()}

    def set(self, **values: float) -> None:
        """Set several sliders at once, then redraw once (as a user would, but in code).

        Raises
        ------
        ValueError
            For an unknown name or a value outside a slider's range (a FloatSlider would
            clamp it silently).
        """
        unknown = sorted(set(values) - set(self.sliders))
        if unknown:
            raise ValueError(f"no slider for {unknown}; sliders: {sorted(self.sliders)}")
        for name, value in values.items():
            _check_in_range(name, value, self.sliders[name].min, self.sliders[name].max)
        self._holding = True
        try:
            for name, value in values.items():
                self.sliders[name].value = float(value)
        finally:
            self._holding = False
        self.refresh()

    def _on_change(self, change) -> None:
        if not self._holding:
            self.refresh()

    def refresh(self) -> None:
        """Push the slider values into every figure and redraw; show any error, then re-raise it."""
        values = self.values()
        try:
            for fig, view in zip(self.figures, self._views):
                fig.update(**{k: v for k, v in values.items() if k in fig.params})
                self._redraw(fig, view)
            self.readout.value = self._readout_html(values)
        except Exception as exc:
            self.last_error = exc
            self.errors.outputs = ()
            self.errors.append_stderr("The figure could not be updated:\n" + "".join(traceback.format_exception(exc)))
            raise
        self.last_error = None
        self.errors.outputs = ()
        self.updates += 1

    def _redraw(self, fig: plots.LiveFigure, view: W.Widget) -> None:
        if view is fig.figure.canvas:
            fig.figure.canvas.draw_idle()
        else:
            # Inline backend: a new PNG replaces the old one in the Output widget.
            png = base64.b64encode(fig._repr_png_()).decode("ascii")
            view.outputs = ({"output_type": "display_data", "data": {"image/png": png, "text/plain": f"<{fig.name}>"}, "metadata": {}},)

    def _readout_html(self, values: dict[str, float]) -> str:
        params = " &nbsp;·&nbsp; ".join(f"{SLIDER_SPECS[n].symbol} = {format(v, SLIDER_SPECS[n].fmt)}" for n, v in values.items())
        lines = [html.escape(fig.summary()) for fig in self.figures if fig.summary()]
        return f"<b>{params}</b><br>" + "<br>".join(lines)


# --------------------------------------------------------------------------------------
# One panel per slider notebook


def _companion(figsize, r_max: float, car: Suspension, r: float | None = None) -> plots.FrequencyResponseFigure:
    """The frequency response of the car on the boundary figure's line or point, same r axis."""
    return plots.frequency_response_figure(
        car, r_max=r_max, nonlinear=False, r=r, figure=new_figure(figsize), figsize=figsize,
        title="frequency response of the car on the line",
    )


def frequency_response_panel(suspension: Suspension | None = None, *, nonlinear: bool | str = "auto", r_max: float = 10.0, figsize=(7.5, 4.8), continuous_update: bool | None = None) -> SliderPanel:
    """Fig. 2 with sliders for alpha, eps, xi and Y0.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's (6, 4, 0.4).
    nonlinear : bool or "auto"
        Draw the switching model's max Xt (see :func:`qcsep.plots.frequency_response_figure`).
    r_max : float
    figsize : (float, float)
    continuous_update : bool, optional
        Default: while dragging for the linear curve only, on release with the nonlinear one.

    Returns
    -------
    SliderPanel
    """
    fig = plots.frequency_response_figure(suspension, r_max=r_max, nonlinear=nonlinear, figure=new_figure(figsize), figsize=figsize)
    if continuous_update is None:
        continuous_update = not fig.nonlinear
    return SliderPanel([fig], ["alpha", "eps", "xi", "y0"], continuous_update=continuous_update)


def stiffness_ratio_panel(alpha: float = 4.0, alpha_ref: float = 6.0, eps: float = 4.0, xi: float = 0.4, y0: float = 1.0, *, figsize=(7.5, 4.8)) -> SliderPanel:
    """Fig. 3 with sliders for both stiffness ratios, eps, xi and Y0.

    Examples
    --------
    >>> panel = stiffness_ratio_panel()
    >>> list(panel.sliders)
    ['alpha', 'alpha_ref', 'eps', 'xi', 'y0']
    """
    fig = plots.stiffness_ratio_figure(alpha, alpha_ref, eps, xi, y0, figure=new_figure(figsize), figsize=figsize)
    return SliderPanel([fig], ["alpha", "alpha_ref", "eps", "xi", "y0"])


def separation_boundary_panel(eps: float = 4.0, xi: float = 0.4, y0: float = 1.0, r: float = 3.0, alpha: float = 2.0, *, figsize=(6.4, 4.3), companion: bool = True) -> SliderPanel:
    """Fig. 4 with a movable design point P (sliders r, alpha) and sliders eps, xi, Y0.

    With ``companion`` the frequency response of the car at P is drawn beside it, with
    P's r marked, so the verdict can be read off both figures.

    Examples
    --------
    >>> panel = separation_boundary_panel()
    >>> panel.figures[0].verdict()[1]  # the paper's P(3, 2) is separated
    True
    """
    fig = plots.separation_boundary_figure(eps, xi, y0, r, alpha, figure=new_figure(figsize), figsize=figsize)
    figures = [fig]
    if companion:
        figures.append(_companion(figsize, fig.r_max, Suspension(alpha, eps, xi, y0), r=r))
    return SliderPanel(figures, ["alpha", "eps", "xi", "y0", "r"], ranges={"r": (0.0, fig.r_max)})


def two_branches_panel(alpha: float = 2.0, eps: float = 4.0, xi: float = 0.2, y0: float = 1.0, *, figsize=(6.4, 4.3), companion: bool = True) -> SliderPanel:
    """Fig. 5 with sliders alpha (the horizontal line), eps, xi and Y0.

    Examples
    --------
    >>> panel = two_branches_panel(companion=False)
    >>> panel.figures[0].intersections().round(5)
    array([0.55108, 1.07009, 2.39817])
    """
    fig = plots.two_branches_figure(alpha, eps, xi, y0, figure=new_figure(figsize), figsize=figsize)
    figures = [fig]
    if companion:
        figures.append(_companion(figsize, fig.r_max, Suspension(alpha, eps, xi, y0)))
    return SliderPanel(figures, ["alpha", "eps", "xi", "y0"])


def mass_ratio_series_panel(xi: float = 0.3, eps_values: Sequence[float] = (2.0, 4.0, 8.0, 12.0, 20.0), eps: float = 8.0, y0: float = 1.0, alpha: float = 3.0, *, figsize=(6.4, 4.3), companion: bool = True) -> SliderPanel:
    """Fig. 6 with sliders xi (all curves), eps (the shaded one), alpha (a car's line) and Y0.

    Examples
    --------
    >>> panel = mass_ratio_series_panel(companion=False)
    >>> panel.set(xi=0.25)
    >>> panel.figures[0].summary().split("; ")[1:3]
    ['eps = 2: one curve', 'eps = 4: two branches']
    """
    fig = plots.mass_ratio_series_figure(xi, eps_values, eps, y0, alpha, figure=new_figure(figsize), figsize=figsize)
    figures = [fig]
    if companion:
        figures.append(_companion(figsize, fig.r_max, Suspension(alpha, eps, xi, y0)))
    return SliderPanel(figures, ["alpha", "eps", "xi", "y0"])



# --------------------------------------------------------------------------------------
# Time responses (notebook 07): sliders for the car and r, a player for the animation

#: Frequency-ratio range of the time-response sliders: a time response needs r > 0.
TIME_R_RANGE = (0.1, 10.0)


class AnimationPlayer:
    """An ipywidgets ``Play`` button jslinked to a frame ``IntSlider`` that drives ``anim.update(frame=...)``.

    The link runs in the browser (JupyterLab, Voila); each frame change calls the kernel,
    which moves the artists and redraws (ipympl ``draw_idle``, or a PNG in an ``Output``).
    No ffmpeg, no pre-rendered frames.

    Attributes
    ----------
    anim : qcsep.plots.QuarterCarAnimation
    play : ipywidgets.Play
        CSS class ``qcsep-play``.
    frame : ipywidgets.IntSlider
        CSS class ``qcsep-slider-frame``.
    view : ipywidgets.Widget
        The animation's canvas (ipympl) or ``Output``.
    controls : ipywidgets.HBox
        Play button and frame slider.
    widget : ipywidgets.VBox
        Controls above the view (when the player owns the view).
    errors : ipywidgets.Output
    frames_drawn : int
    """

    def __init__(self, anim, *, view: W.Widget | None = None, errors: W.Output | None = None, interval: int = 60):
        self.anim = anim
        self.play = W.Play(value=0, min=0, max=anim.n_frames - 1, step=1, interval=int(interval), repeat=True,
                           description="play", tooltip="play the animation (frames run in the browser)")
        self.play.add_class("qcsep-play")
        self.frame = W.IntSlider(value=0, min=0, max=anim.n_frames - 1, step=1, description="frame",
                                 continuous_update=True, layout=W.Layout(width="26em"))
        self.frame.add_class(css_class_for("frame"))
        W.jslink((self.play, "value"), (self.frame, "value"))
        own_view = view is None
        if own_view:
            view = anim.figure.canvas if _canvas_is_widget(anim.figure) else W.Output()
            view.add_class("qcsep-figure")
        self.view = view
        self.errors = errors if errors is not None else W.Output()
        self.frames_drawn = 0
        self.controls = W.HBox([self.play, self.frame])
        self.widget = W.VBox([self.controls, self.view, self.errors] if own_view else [self.controls])
        self.frame.observe(self._on_frame, names="value")
        self.show(0)

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    def _on_frame(self, change) -> None:
        self.show(int(change["new"]))

    def show(self, frame: int) -> None:
        """Draw one frame; an error is shown in :attr:`errors` and re-raised."""
        try:
            self.anim.update(frame=frame)
            _redraw_view(self.anim, self.view)
        except Exception as exc:
            self.errors.outputs = ()
            self.errors.append_stderr("The animation could not be drawn:\n" + "".join(traceback.format_exception(exc)))
            raise
        self.frames_drawn += 1


def _redraw_view(fig: plots.LiveFigure, view: W.Widget) -> None:
    if view is fig.figure.canvas:
        fig.figure.canvas.draw_idle()
    else:
        png = base64.b64encode(fig._repr_png_()).decode("ascii")
        view.outputs = ({"output_type": "display_data", "data": {"image/png": png, "text/plain": f"<{fig.name}>"}, "metadata": {}},)


def quarter_car_player(anim, *, interval: int = 60) -> AnimationPlayer:
    """A Play button and frame slider for a :func:`qcsep.plots.quarter_car_animation`.

    Parameters
    ----------
    anim : qcsep.plots.QuarterCarAnimation
        Build it with ``figure=new_figure(...)`` to get an ipympl canvas in JupyterLab.
    interval : int, default 60
        Milliseconds between frames while playing.

    Returns
    -------
    AnimationPlayer

    Examples
    --------
    >>> player = quarter_car_player(plots.quarter_car_animation(r=6.0, periods=1, figure=new_figure((4.2, 5.6))))
    >>> player.frame.value = 10
    >>> player.anim.params["frame"], player.frames_drawn
    (10, 2)
    """
    return AnimationPlayer(anim, interval=interval)


def time_response_panel(suspension: Suspension | None = None, *, r: float = 6.0, periods: float = 4, initial: str = "steady",
                        animation: bool = True, figsize=(9.5, 5.6), animation_figsize=(4.2, 5.6),
                        continuous_update: bool = False) -> SliderPanel:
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
    figsize, animation_figsize : (float, float)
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
    car = Suspension(**plots.FIG2) if suspension is None else suspension
    figures = [plots.time_response_figure(car, r=r, periods=periods, initial=initial, figure=new_figure(figsize), figsize=figsize)]
    if animation:
        figures.append(plots.quarter_car_animation(car, r, periods=periods, initial=initial, figure=new_figure(animation_figsize), figsize=animation_figsize))
    panel = SliderPanel(figures, ["alpha", "eps", "xi", "y0", "r"], ranges={"r": TIME_R_RANGE}, continuous_update=continuous_update)
    panel.player = None
    if animation:
        panel.player = AnimationPlayer(figures[1], view=panel._views[1], errors=panel.errors)
        grid, figures_box, *rest = panel.widget.children
        panel.widget.children = (grid, panel.player.controls, figures_box, *rest)
    return panel


# --------------------------------------------------------------------------------------
# A real car (notebook 10): sliders in physical units and a preset dropdown

# Slider ranges cover every preset of qcsep.dimensional.PRESETS with room to explore.
SLIDER_SPECS.update(
    {
        "ms": SliderSpec("mₛ", "sprung mass on this wheel, kg", 50.0, 5000.0, 5.0, ".0f"),
        "mu": SliderSpec("mᵤ", "unsprung mass (wheel, tire, brake), kg", 10.0, 600.0, 1.0, ".0f"),
        "ks": SliderSpec("kₛ", "suspension stiffness at the wheel, N/mm", 5.0, 600.0, 0.1, ".1f"),
        "kt": SliderSpec("kₜ", "tire vertical stiffness, N/mm", 50.0, 2000.0, 1.0, ".0f"),
        "cs": SliderSpec("cₛ", "suspension damping at the wheel, N s/m", 0.0, 15000.0, 10.0, ".0f"),
        "amplitude": SliderSpec("y₀", "road amplitude (half peak-to-peak), mm", 0.5, 60.0, 0.5, ".1f"),
        "wavelength": SliderSpec("λ", "road wavelength, m", 0.2, 30.0, 0.05, ".2f"),
        "speed": SliderSpec("v", "driving speed, km/h", 0.0, 250.0, 0.5, ".1f"),
    }
)
_SHORT.update(
    {
        "ms": "body, kg",
        "mu": "wheel, kg",
        "ks": "spring, N/mm",
        "kt": "tire, N/mm",
        "cs": "damper, N s/m",
        "amplitude": "road ampl., mm",
        "wavelength": "wavelength, m",
        "speed": "speed, km/h",
    }
)
REAL_CAR_SLIDERS = ("ms", "mu", "ks", "kt", "cs", "amplitude", "wavelength", "speed")
CUSTOM = "custom"


def preset_slider_values(name: str) -> dict[str, float]:
    """The car sliders' values (kg, N/mm, N s/m) of a preset of :data:`qcsep.PRESETS`.

    Examples
    --------
    >>> preset_slider_values("sedan")
    {'ms': 400.0, 'mu': 50.0, 'ks': 25.6, 'kt': 200.0, 'cs': 1920.0}
    """
    car = dimensional.preset(name)
    return {"ms": car.ms, "mu": car.mu, "ks": car.ks / 1e3, "kt": car.kt / 1e3, "cs": car.cs}


class CrossCheck(NamedTuple):
    """The switching model's steady state just below or just above a separation speed."""

    speed_kmh: float
    r: float
    side: str  # "below" or "above" the separation speed
    linear_separated: bool
    flight_fraction: float
    max_xt: float

    def __str__(self) -> str:
        state = f"in the air {100 * self.flight_fraction:.2f} % of the time" if self.flight_fraction > 0 else "always in contact"
        return f"{self.speed_kmh:7.2f} km/h (r = {self.r:.4f}), just {self.side:5s}: max Xt = {self.max_xt:.4f}, {state}"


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
        self.preset = W.Dropdown(options=[*dimensional.PRESETS, CUSTOM], value=preset or CUSTOM, description="preset car",
                                 style={"description_width": "8.5em"}, layout=W.Layout(width="26em"))
        self.preset.add_class("qcsep-preset")
        self._following = False
        super().__init__([figure], REAL_CAR_SLIDERS, continuous_update=True)
        self.preset.observe(self._on_preset, names="value")
        self.widget.children = (self.preset, *self.widget.children)

    @property
    def figure(self) -> plots.RealCarFigure:
        return self.figures[0]

    def _on_preset(self, change) -> None:
        if change["new"] != CUSTOM and not self._following:
            self.set(**preset_slider_values(change["new"]))

    def choose(self, name: str, **road_and_speed: float) -> None:
        """Pick a preset and optionally the road and speed, with one redraw (``amplitude=``, ``wavelength=``, ``speed=``)."""
        unknown = sorted(set(road_and_speed) - {"amplitude", "wavelength", "speed"})
        if unknown:
            raise ValueError(f"choose() sets the road and speed only; got {unknown}")
        values = {**preset_slider_values(name), **road_and_speed}
        self._following = True
        try:
            self.preset.value = name
        finally:
            self._following = False
        self.set(**values)

    def refresh(self) -> None:
        super().refresh()
        # The dropdown follows the sliders: a preset's name while they match it, else "custom".
        values = self.values()
        match = next((n for n in dimensional.PRESETS if all(np.isclose(values[k], v, rtol=1e-9) for k, v in preset_slider_values(n).items())), CUSTOM)
        if hasattr(self, "preset") and self.preset.value != match:
            self._following = True
            try:
                self.preset.value = match
            finally:
                self._following = False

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
        """The switching model just below and just above every separation speed.

        Each steady state starts from the linear (in-contact) one, so below a speed where the
        linear wheel starts to separate it stays in contact (flight fraction 0), and just
        above it the wheel flies (flight fraction > 0); at a speed where separation ends it
        is the other way round.

        Parameters
        ----------
        relative_margin : float, default 0.01
            "Just below/above" is this fraction of the speed away (capped at a quarter of
            the distance to the neighbouring separation speed).

        Returns
        -------
        list of CrossCheck
            Two per separation speed, in speed order.
        """
        car, p = self.figure.suspension(), self.figure.params
        scales = self.figure.quarter_car().scales
        speeds = self.separation_speeds()
        out = []
        for i, v in enumerate(speeds):
            gaps = np.diff(np.r_[0.0, speeds, np.inf])[i : i + 2]
            dv = min(relative_margin * v, 0.25 * float(gaps.min()))
            for side, speed in (("below", v - dv), ("above", v + dv)):
                r = float(dimensional.frequency_ratio(speed, p["wavelength"], scales))
                st = nonlinear.steady_state(car, r)
                sep = bool(linear.is_separated(r, car.alpha, car.eps, car.xi, car.y0))
                out.append(CrossCheck(float(speed), r, side, sep, float(st.flight_fraction), float(st.max_xt)))
        return out

    def _readout_html(self, values: dict[str, float]) -> str:
        params = " &nbsp;·&nbsp; ".join(f"{SLIDER_SPECS[n].symbol} = {format(v, SLIDER_SPECS[n].fmt)}" for n, v in values.items())
        car = self.figure.suspension()
        nondim = html.escape(f"α = {car.alpha:.4f}, ε = {car.eps:.4f}, ξ = {car.xi:.4f}, Y₀ = {car.y0:.4f}")
        return f"<b>{params}</b><br>{nondim}<pre class='qcsep-answer' style='margin:0.3em 0'>{html.escape(self.answer_text())}</pre>"


def real_car_panel(preset: str | None = "sedan", *, amplitude: float = 20.0, wavelength: float = 1.0, speed: float = 60.0, figsize=(7.5, 8.0), **car) -> RealCarPanel:
    """Notebook 10: a real car on a washboard road, with sliders in physical units.

    Parameters
    ----------
    preset : str or None, default "sedan"
        A name of :data:`qcsep.PRESETS` for the starting car; None to give the car in ``car``.
    amplitude, wavelength, speed : float
        Road amplitude (mm), wavelength (m) and driving speed (km/h).
    figsize : (float, float)
    **car : float
        ``ms``, ``mu`` (kg), ``ks``, ``kt`` (N/mm), ``cs`` (N s/m), overriding the preset.

    Returns
    -------
    RealCarPanel
        Sliders ``ms mu ks kt cs amplitude wavelength speed`` (CSS classes
        ``qcsep-slider-<name>``), the dropdown ``preset`` (``qcsep-preset``) and the answer in
        the readout (``qcsep-readout``, the speeds in ``qcsep-answer``).

    Examples
    --------
    >>> panel = real_car_panel()
    >>> panel.separation_speeds().round(1)
    array([ 28.8, 116.5])
    >>> panel.choose("truck_axle", amplitude=30.0, wavelength=10.0, speed=50.0)
    >>> panel.separation_speeds().round(1), panel.preset.value
    (array([ 49.2,  55.3, 286.6]), 'truck_axle')
    >>> panel.set(cs=12000.0)  # no longer the preset
    >>> panel.preset.value
    'custom'
    """
    values = preset_slider_values(preset) if preset is not None else {}
    unknown = sorted(set(car) - set(REAL_CAR_SLIDERS[:5]))
    if unknown:
        raise ValueError(f"unknown car parameter(s) {unknown}; allowed: ms, mu, ks, kt, cs")
    values.update(car)
    missing = sorted(set(REAL_CAR_SLIDERS[:5]) - set(values))
    if missing:
        raise ValueError(f"preset=None needs every car parameter; missing {missing}")
    fig = plots.real_car_figure(**values, amplitude=amplitude, wavelength=wavelength, speed=speed, figure=new_figure(figsize), figsize=figsize)
    matching = preset if preset is not None and not car else None
    return RealCarPanel(fig, matching)


__all__ += ["real_car_panel", "RealCarPanel", "CrossCheck", "preset_slider_values", "REAL_CAR_SLIDERS"]


# --------------------------------------------------------------------------------------
# The explorer dashboard (notebook 09, ``make app``): one car, three figures, one verdict

#: Frequency-ratio range of the explorer's r slider: the time response needs r > 0.
EXPLORER_R_RANGE = TIME_R_RANGE
EXPLORER_SLIDERS = ("alpha", "eps", "xi", "y0", "r")


def _fmt_r(x: float) -> str:
    return "∞" if np.isinf(x) else f"{x:.5f}".rstrip("0").rstrip(".") if x == 0 else f"{x:.5f}"


class ExplorerPanel(SliderPanel):
    """The explorer dashboard: sliders alpha, eps, xi, Y0, r driving three figures and a verdict.

    ``figures`` = [frequency response (linear and nonlinear, r marked), (r, alpha) separation map
    (the car marked as P), time response at r]; one slider move updates all three. The verdict
    (:meth:`verdict`, first line of :attr:`readout`) lists the separation intervals of the
    linear criterion (eq. 5, :func:`qcsep.contact_intervals`) and says whether the wheel is in
    flight at the chosen r in the switching model's steady state.

    Attributes
    ----------
    frequency_response, separation_map, time_response : qcsep.plots.LiveFigure
        The three figures (also ``figures[0..2]``).
    status : ipywidgets.HTML
        "computing ..." while an update runs (CSS class ``qcsep-status``).
    """

    def __init__(self, figures: Sequence[plots.LiveFigure], *, continuous_update: bool = False):
        self.status = W.HTML(layout=W.Layout(min_height="1.6em", margin="0.2em 0 0 0.5em"))
        self.status.add_class("qcsep-status")
        if len(figures) != 3:
            raise ValueError(f"an explorer has three figures (response, map, time response); got {len(figures)}")
        super().__init__(figures, EXPLORER_SLIDERS, ranges={"r": EXPLORER_R_RANGE}, continuous_update=continuous_update)
        # Projector layout: the car (sliders) and the answer (verdict) in a left column, the figures to its
        # right, side by side while they fit and wrapping on a narrower screen; errors across the top.
        for slider in self.sliders.values():
            slider.layout = W.Layout(width="100%")
            slider.style.description_width = "7.5em"
        self.readout.layout = W.Layout(margin="0.8em 0 0 0.2em")
        self.errors.layout = W.Layout(width="100%")
        title = W.HTML("<b style='font-size:1.15em'>The car and the road</b><br><span style='font-size:0.9em'>"
                       "r = ω/ω<sub>s</sub> (angular frequencies); displacements in static tire deflections δ</span>")
        controls = W.VBox([title, *self.sliders.values(), self.status, self.readout],
                          layout=W.Layout(flex="0 0 auto", width="25em", margin="0 1em 0 0"))
        controls.add_class("qcsep-controls")
        figures_box = W.HBox(self._views, layout=W.Layout(flex="1 1 0%", flex_flow="row wrap", align_items="flex-start", min_width="0"))
        for view in self._views:
            view.layout.flex = "0 0 auto"  # a figure keeps its size: no stretching to fill a row
        body = W.HBox([controls, figures_box], layout=W.Layout(align_items="flex-start", width="100%"))
        self.widget.children = (self.errors, body)
        self.widget.layout = W.Layout(width="100%")

    def refresh(self) -> None:
        status = getattr(self, "status", None)
        if status is not None:
            status.value = "<i>computing the switching model ...</i>"
        try:
            super().refresh()
        finally:
            if status is not None:
                status.value = ""

    def set(self, **values: float) -> None:
        """As :meth:`SliderPanel.set`; a rejected value is also shown in :attr:`errors`."""
        try:
            super().set(**values)
        except ValueError as exc:
            if exc is not self.last_error:  # rejected before any redraw: refresh() did not show it
                self.last_error = exc
                self.errors.outputs = ()
                self.errors.append_stderr(f"Slider value rejected: {exc}\n")
            raise

    @property
    def frequency_response(self) -> plots.FrequencyResponseFigure:
        return self.figures[0]

    @property
    def separation_map(self) -> plots.SeparationBoundaryFigure:
        return self.figures[1]

    @property
    def time_response(self) -> plots.TimeResponseFigure:
        return self.figures[2]

    # --- the answer

    def suspension(self) -> Suspension:
        """The car of the sliders."""
        return self.frequency_response.suspension()

    def separation_points(self) -> np.ndarray:
        """Every r > 0 where y0 |Xt/Y0| = 1 (eq. 5), not only those on the plotted axis."""
        return linear.separation_points(self.suspension())

    def separation_intervals(self) -> list[tuple[float, float]]:
        """The r-intervals where the linear wheel would pull on the road (eq. 5); ``inf`` for open ends.

        From :func:`qcsep.contact_intervals` up to beyond the last separation point, past
        which the state cannot change.
        """
        car = self.suspension()
        points = self.separation_points()
        r_end = max(float(EXPLORER_R_RANGE[1]), 2.0 * float(points[-1]) + 1.0 if points.size else 0.0)
        intervals = linear.contact_intervals(car, r_end)
        out = [(iv.r_start, iv.r_end) for iv in intervals if iv.separated]
        if out and intervals[-1].separated:
            out[-1] = (out[-1][0], np.inf)
        return out

    def in_flight(self) -> bool:
        """Whether the wheel leaves the road at the chosen r in the switching model's steady state."""
        return self.time_response.history.steady.flight_fraction > 0

    def verdict(self) -> str:
        """One line: where the car separates, and whether the wheel flies at the chosen r.

        ``"separates for r in [4.39574, ∞); at r = 6.00 the wheel is in flight 38.45 % of the time"``,
        ``"in contact for every r; at r = 6.00 the wheel stays on the road"``.
        """
        intervals = self.separation_intervals()
        if intervals:
            text = "separates for r in " + " and ".join(f"[{_fmt_r(a)}, {_fmt_r(b)}{')' if np.isinf(b) else ']'}" for a, b in intervals)
        else:
            text = "in contact for every r"
        r = self.chosen_r()
        steady = self.time_response.history.steady
        if self.in_flight() and steady.flight_fraction < 5e-5:
            # On a separation point the orbit only touches Xt = 1 (grazing): say so rather than "0.00 %".
            text += f"; at r = {r:.2f} the wheel just grazes the road (in flight < 0.01 % of the time)"
        elif self.in_flight():
            text += f"; at r = {r:.2f} the wheel is in flight {100 * steady.flight_fraction:.2f} % of the time"
        else:
            text += f"; at r = {r:.2f} the wheel stays on the road"
        if not steady.converged:
            text += " (no periodic steady state found)"
        return text

    def chosen_r(self) -> float:
        """The frequency ratio the figures show (the r slider's value at the last update)."""
        return float(self.time_response.params["r"])

    def details(self) -> list[str]:
        """The numbers behind the verdict: separation points, |Xt| at r (eq. 5), the switching model at r."""
        car, r = self.suspension(), self.chosen_r()
        points = self.separation_points()
        xt = float(car.y0 * linear.relative_amplitude(r, car))
        linear_state = "> 1: the linear wheel would pull on the road" if xt > 1 else "≤ 1: the tire presses on the road"
        return [
            "separation points S: r = " + (", ".join(f"{p:.5f}" for p in points) if points.size else "none"),
            f"at r = {r:.2f}: |Xt| = {xt:.4f} (linear, eq. 5) {linear_state}",
            "switching model, " + self.time_response.summary(),
        ]

    def _readout_html(self, values: dict[str, float]) -> str:
        verdict = html.escape(self.verdict())
        verdict = verdict[0].upper() + verdict[1:]
        colour = "#A64B00" if self.separation_intervals() else "#005A8C"  # dark Okabe-Ito orange / blue
        details = "".join(f"<li>{html.escape(line)}</li>" for line in self.details())
        return (f"<div class='qcsep-verdict' style='font-size:1.3em;font-weight:bold;color:{colour};line-height:1.3'>{verdict}</div>"
                f"<ul style='font-size:0.92em;line-height:1.35;margin:0.4em 0 0 0;padding-left:1.1em'>{details}</ul>")


def explorer_panel(suspension: Suspension | None = None, *, r: float = 6.0, periods: float = 4, r_max: float = 10.0,
                   response_figsize=(7.0, 4.1), map_figsize=(7.0, 4.1), time_figsize=(14.0, 4.5),
                   continuous_update: bool = False) -> ExplorerPanel:
    """Notebook 09 and ``make app``: the whole story of one car on one screen.

    Sliders alpha, eps, xi, Y0 and r (CSS classes ``qcsep-slider-alpha``, ``-eps``, ``-xi``,
    ``-y0``, ``-r``) in a left column drive three figures: the frequency response (eq. 5
    dotted, the switching model's max Xt solid, the chosen r marked), the (r, alpha)
    separation map with the car as the design point P(r, alpha), and the time response of
    the switching model at r. The readout (``qcsep-readout``, under the sliders) is the
    verdict and the numbers behind it, one line each (separation ratios to 5 decimals)::

        Separates for r in [4.39574, ∞); at r = 6.00 the wheel is in flight 38.45 % of the time
        separation points S: r = 4.39574
        at r = 6.00: |Xt| = 1.9990 (linear, eq. 5) > 1: the linear wheel would pull on the road
        switching model, r = 6.000: flight fraction 0.3845, lift-off at τ = 0.208, ...; steady orbit of period 1 T

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car (6, 4, 0.4), Y0 = 1.
    r : float, default 6
        Initial frequency ratio, in :data:`EXPLORER_R_RANGE`.
    periods : float, default 4
        Window of the time response, in forcing periods.
    r_max : float, default 10
        Right end of the r axes of the frequency response and the map.
    response_figsize, map_figsize, time_figsize : (float, float)
        Inches (100 px each): next to the sliders, the first two side by side and the time
        response below them fill a 1920 x 1080 projector; on a narrower screen they wrap.
    continuous_update : bool, default False
        Each step re-runs the nonlinear sweep (0.2 s, seconds at low damping): on release.

    Returns
    -------
    ExplorerPanel

    Examples
    --------
    >>> panel = explorer_panel()
    >>> list(panel.sliders)
    ['alpha', 'eps', 'xi', 'y0', 'r']
    >>> panel.verdict()
    'separates for r in [4.39574, ∞); at r = 6.00 the wheel is in flight 38.45 % of the time'
    >>> panel.set(r=3.0)
    >>> panel.verdict()
    'separates for r in [4.39574, ∞); at r = 3.00 the wheel stays on the road'
    """
    car = Suspension(**plots.FIG2) if suspension is None else suspension
    _check_in_range("r", r, *EXPLORER_R_RANGE)
    figures = [
        plots.frequency_response_figure(car, r_max=r_max, r=r, figure=new_figure(response_figsize), figsize=response_figsize),
        plots.separation_boundary_figure(car.eps, car.xi, car.y0, r, car.alpha, r_max=r_max, alpha_max=SLIDER_SPECS["alpha"].high,
                                         paper_note=False, figure=new_figure(map_figsize), figsize=map_figsize),
        plots.time_response_figure(car, r=r, periods=periods, figure=new_figure(time_figsize), figsize=time_figsize),
    ]
    # The full tire-force label is taller than the force axes of a short figure and runs into the
    # displacement label; the formula stays in the legend.
    figures[2].ax_force.set_ylabel("tire force\n(static load α²)", fontsize=9)
    return ExplorerPanel(figures, continuous_update=continuous_update)


__all__ += ["explorer_panel", "ExplorerPanel", "EXPLORER_R_RANGE", "EXPLORER_SLIDERS"]
