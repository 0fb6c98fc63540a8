"""The slider panel (:class:`SliderPanel`) and the animation player (:class:`AnimationPlayer`)."""

from __future__ import annotations

import html
import traceback
from typing import Sequence

import ipywidgets as W
import numpy as np

from qcsep import plots
from qcsep.widgets._display import _canvas_is_widget, redraw
from qcsep.widgets.sliders import SLIDER_SPECS, _check_in_range, css_class_for, make_slider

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
                redraw(fig, view)
            self.readout.value = self._readout_html(values)
        except Exception as exc:
            self.last_error = exc
            self.errors.outputs = ()
            self.errors.append_stderr("The figure could not be updated:\n" + "".join(traceback.format_exception(exc)))
            raise
        self.last_error = None
        self.errors.outputs = ()
        self.updates += 1

    def _readout_html(self, values: dict[str, float]) -> str:
        params = " &nbsp;·&nbsp; ".join(f"{SLIDER_SPECS[n].symbol} = {format(v, SLIDER_SPECS[n].fmt)}" for n, v in values.items())
        lines = [html.escape(fig.summary()) for fig in self.figures if fig.summary()]
        return f"<b>{params}</b><br>" + "<br>".join(lines)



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
            redraw(self.anim, self.view)
        except Exception as exc:
            self.errors.outputs = ()
            self.errors.append_stderr("The animation could not be drawn:\n" + "".join(traceback.format_exception(exc)))
            raise
        self.frames_drawn += 1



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
    >>> from qcsep import plots
    >>> from qcsep.widgets import new_figure
    >>> player = quarter_car_player(plots.quarter_car_animation(r=6.0, periods=1, figure=new_figure((4.2, 5.6))))
    >>> player.frame.value = 10
    >>> player.anim.params["frame"], player.frames_drawn
    (10, 2)
    """
    return AnimationPlayer(anim, interval=interval)
