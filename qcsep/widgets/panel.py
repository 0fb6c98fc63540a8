"""The slider panel (:class:`SliderPanel`) and the animation player (:class:`AnimationPlayer`).

The wiring is written once here: a slider change calls :meth:`SliderPanel.refresh` unless the
panel is held (:meth:`SliderPanel.hold`, the one guard against re-entrant updates), which pushes
the values into each figure's ``update`` and redraws it (:func:`qcsep.widgets.display.redraw`);
any error is shown by :func:`qcsep.widgets.display.report_errors` and re-raised.

Bursts coalesce. In a kernel, a slider change from the browser does not redraw at once: the
panel notes it and schedules one redraw on the kernel's event loop :data:`COALESCE_SECONDS`
later (:attr:`SliderPanel.coalesce_seconds`; the explorer, whose redraw takes about a second,
waits 0.25 s), moving that deadline on with every newer change (but never more than
:data:`MAX_WAIT_SECONDS` past the first one). Changes that queued up while a slow redraw ran are
therefore all taken in before the next redraw starts, and only the latest values are drawn: 30
fast arrow presses cost one or two redraws, not 30. Outside a kernel (scripts, tests) and for
:meth:`SliderPanel.set` the redraw is immediate.

No change is ever lost, also when slider messages arrive on two threads: ipykernel 7 handles a
widget's comm messages on a kernel *subshell* thread (with its own event loop) as well as on the
main thread, so two redraws could run at once, and the one that started first (older values)
finished last, overwriting the figures and the readout with a car the sliders no longer showed.
Drawing is therefore serialised by one lock (re-entrant: a redraw nested in the same thread is
allowed), and a redraw that finds the sliders changed while it drew makes sure the latest values are
drawn after it (by the newer change's burst timer, else at once).
Holds (:meth:`SliderPanel.hold`) are per thread: code holding the panel in one thread never makes
it ignore a browser change arriving on another.

``continuous_update``: with True a slider sends values while it is dragged (linear figures,
cheap); with False only on release (panels with the switching model). Arrow keys and the
editable number next to a slider (click it, type a value, Enter: the way to make a coarse jump)
send one value each.
"""

from __future__ import annotations

import asyncio
import html
import threading
import time
from contextlib import contextmanager
from collections.abc import Iterator, Sequence

import ipywidgets as W
import numpy as np

from qcsep import plots
from qcsep.widgets.display import redraw, report_errors, view_for, with_static_snapshot
from qcsep.widgets.sliders import SLIDER_SPECS, check_slider_value, css_class_for, make_slider


#: Quiet time after the last slider change before the panel redraws (seconds), in a kernel.
COALESCE_SECONDS = 0.05
#: A redraw runs at the latest this long after the first change of a burst (seconds).
MAX_WAIT_SECONDS = 1.0


def _clean(value: float, step: float) -> float:
    text = f"{step:g}"
    digits = len(text.split(".")[1]) if "." in text and "e" not in text else 0
    return round(value, digits + 3) + 0.0


def _kernel_loop() -> asyncio.AbstractEventLoop | None:
    """The running event loop of a Jupyter kernel (slider messages arrive on it), else None."""
    try:
        from IPython import get_ipython

        shell = get_ipython()
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return None
    if shell is None or getattr(shell, "kernel", None) is None:
        return None  # plain Python, or IPython without a kernel: the redraw is immediate
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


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
    header : sequence of ipywidgets.Widget, optional
        Widgets shown above the sliders (e.g. a preset dropdown).

    Attributes
    ----------
    sliders : dict of str to ipywidgets.FloatSlider
    views : list of ipywidgets.Widget
        The widget showing each figure (its ipympl canvas, or an ``Output`` of PNGs).
    readout : ipywidgets.HTML
        The printed values (CSS class ``qcsep-readout``).
    errors : ipywidgets.Output
        Tracebacks of failed updates and rejected values (CSS class ``qcsep-errors``).
    last_error : Exception or None
    widget : ipywidgets.VBox
        The whole panel; displaying the panel displays this.
    updates : int
        How many redraws have run (a test can check that a slider change redrew).
    coalesced : int
        How many slider changes were taken into a later redraw instead of one of their own.
    player : AnimationPlayer or None
        The Play button and frame slider of an animated figure (:meth:`add_player`).
    coalesce_seconds : float
        Quiet time before a burst is drawn (class default :data:`COALESCE_SECONDS`).
    """

    #: Quiet time after the last slider change before a redraw, in a kernel (a slow panel waits longer).
    coalesce_seconds = COALESCE_SECONDS

    def __init__(
        self,
        figures: Sequence[plots.LiveFigure],
        names: Sequence[str],
        *,
        ranges: dict | None = None,
        continuous_update: bool = True,
        header: Sequence[W.Widget] = (),
    ):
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
        self._holds = threading.local()  # per-thread hold depth (see hold())
        # One redraw at a time across threads; re-entrant so a redraw nested in the same thread (a
        # callback run inside a draw) does not deadlock: the outer one then redraws the latest values.
        self._draw_lock = threading.RLock()
        self._state_lock = threading.Lock()  # guards the burst bookkeeping below (never held while drawing)
        self._drawn: dict[str, float] | None = None
        self._burst_start: float | None = None  # first change of the burst not drawn yet, None when none
        self._last_change = 0.0
        self.coalesced = 0
        self.player: AnimationPlayer | None = None
        self.views = [view_for(fig) for fig in self.figures]
        self._grid = W.GridBox(list(self.sliders.values()), layout=W.Layout(grid_template_columns="repeat(auto-fill, 27em)", grid_gap="0.1em 1em"))
        figures_box = W.HBox(self.views, layout=W.Layout(flex_flow="row wrap", align_items="flex-start"))
        self.widget = W.VBox([*header, self._grid, figures_box, self.readout, self.errors])
        self.widget.add_class("qcsep-panel")
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        self.refresh()

    # Displaying the panel displays its widget (and, for a static page, a PNG of its figures).
    def _repr_mimebundle_(self, **kwargs):
        return with_static_snapshot(self.widget._repr_mimebundle_(**kwargs), self.figures)

    def add_controls(self, *controls: W.Widget) -> None:
        """Show more controls (e.g. an animation player's) right under the sliders."""
        children = list(self.widget.children)
        at = children.index(self._grid) + 1
        self.widget.children = (*children[:at], *controls, *children[at:])

    def add_player(self, anim: plots.QuarterCarAnimation, *, interval: int = 60) -> AnimationPlayer:
        """Give one of :attr:`figures`, an animation, a Play button and frame slider under the sliders."""
        view = self.views[self.figures.index(anim)]
        # The player draws with the panel's lock: a frame and a slider redraw never move the same figure at once.
        self.player = AnimationPlayer(anim, view=view, errors=self.errors, interval=interval, lock=self._draw_lock)
        # The Play controls sit right above the moving car, not above the sliders.
        figures_box = next(box for box in self.widget.children if isinstance(box, W.Box) and view in box.children)
        column = W.VBox([self.player.controls, view], layout=W.Layout(flex="0 0 auto"))
        figures_box.children = tuple(column if child is view else child for child in figures_box.children)
        return self.player

    def values(self) -> dict[str, float]:
        """The current slider values, without the float noise of the browser's step arithmetic.

        A browser slider sends back ``min + k * step`` computed in floating point (3.9999999999999996
        for 4.0 on a 0.01 step from 1), so values are rounded to three digits below the step.
        """
        return {name: _clean(float(s.value), s.step) for name, s in self.sliders.items()}

    @contextmanager
    def hold(self, refresh_after: bool = True) -> Iterator[None]:
        """Change sliders (or other controls) inside the block without a redraw per change.

        Slider callbacks are ignored while held; when the outermost block ends (without an
        error) the panel refreshes once, unless ``refresh_after`` is False. A hold covers the
        thread that holds: a browser change handled on another thread meanwhile is not ignored.
        """
        self._holds.depth = self._held + 1
        try:
            yield
        finally:
            self._holds.depth -= 1
        if refresh_after and self._held == 0:
            self.refresh()

    @property
    def _held(self) -> int:
        """How deep the current thread holds the panel (0: not held)."""
        return getattr(self._holds, "depth", 0)

    def set(self, **values: float) -> None:
        """Set several sliders at once, then redraw once (as a user would, but in code).

        Raises
        ------
        ValueError
            For an unknown name or a value outside a slider's range, naming the slider and its
            range (a FloatSlider would clamp it silently); also shown in :attr:`errors`.
        """
        with report_errors(self.errors, "Slider value rejected", on_error=self._failed, brief=True):
            unknown = sorted(set(values) - set(self.sliders))
            if unknown:
                raise ValueError(f"no slider for {unknown}; sliders: {sorted(self.sliders)}")
            checked = {name: check_slider_value(name, value, self.sliders[name].min, self.sliders[name].max) for name, value in values.items()}
        with self.hold():
            for name, value in checked.items():
                self.sliders[name].value = value

    def _on_change(self, change) -> None:
        if self._held:
            return
        loop = _kernel_loop()
        if loop is None:
            self.refresh()
            return
        now = time.monotonic()
        with self._state_lock:
            self._last_change = now
            first = self._burst_start is None
            if first:
                self._burst_start = now
            else:
                self.coalesced += 1
        if first:  # one timer per burst, on the loop of the thread that got its first change
            loop.call_later(self.coalesce_seconds, self._flush)
            self._preview_burst()

    def _preview_burst(self) -> None:
        """At the first change of a burst, before its coalesced redraw: draw the cheap figures at once.

        The default draws nothing; a panel with a slow redraw (the explorer) shows one cheap figure at the new
        values right away, so a key press is seen within a frame or two, and the rest follow the burst's timer.
        Skipped while another thread draws (that redraw is followed by the burst's own).
        """

    def _draw_figures(self, values: dict[str, float]) -> None:
        """Push ``values`` into every figure and redraw it (inside :meth:`refresh`, which holds the lock)."""
        for fig, view in zip(self.figures, self.views):
            fig.update(**{k: v for k, v in values.items() if k in fig.params})
            redraw(fig, view)

    def _flush(self) -> None:
        """The burst's timer: redraw once the sliders were quiet for :attr:`coalesce_seconds` (or the
        burst is :data:`MAX_WAIT_SECONDS` old), else look again when that will be the case."""
        now = time.monotonic()
        with self._state_lock:
            if self._burst_start is None:
                return  # a refresh (any thread) took the burst in meanwhile
            quiet, waited = now - self._last_change, now - self._burst_start
            if quiet < self.coalesce_seconds and waited < MAX_WAIT_SECONDS:
                asyncio.get_running_loop().call_later(min(self.coalesce_seconds - quiet, MAX_WAIT_SECONDS - waited), self._flush)
                return
        with self._draw_lock:  # waits for a redraw running on another thread, then sees what it drew
            with self._state_lock:
                if self._burst_start is None:
                    return
            if self.values() == self._drawn:  # the browser echoed values already drawn (up to float noise)
                with self._state_lock:
                    self._burst_start = None
                return
            self.refresh()

    @property
    def pending(self) -> bool:
        """Whether a burst of slider changes is waiting for its redraw."""
        return self._burst_start is not None

    def _failed(self, exc: Exception) -> None:
        self.last_error = exc

    def refresh(self) -> None:
        """Push the slider values into every figure and redraw; show any error, then re-raise it.

        Thread-safe: one redraw at a time. When the sliders moved while it drew (a message handled on
        another thread), the newer change's burst timer draws them; without one (a change made in the
        same thread, or a timer already spent) this redraw draws again. The figures end on the latest values.
        """
        with self._draw_lock:
            with self._state_lock:
                self._burst_start = None  # this redraw takes every change so far in
            values = self.values()
            while True:
                with report_errors(self.errors, "The figure could not be updated", on_error=self._failed):
                    self._draw_figures(values)
                    self.readout.value = self._readout_html(values)
                self.last_error = None
                self.errors.outputs = ()
                self.updates += 1
                self._drawn = values
                latest = self.values()
                if latest == values:
                    return
                with self._state_lock:
                    timer_pending = self._burst_start is not None
                if timer_pending:
                    return  # the newer change's own timer draws it once the sliders are quiet (a burst coalesces)
                values = latest  # moved while drawing, and nothing else will draw it: draw the newest car now

    def _readout_html(self, values: dict[str, float]) -> str:
        params = " &nbsp;·&nbsp; ".join(f"{SLIDER_SPECS[n].symbol} = {format(v, SLIDER_SPECS[n].fmt)}" for n, v in values.items())
        lines = [html.escape(fig.summary()) for fig in self.figures if fig.summary()]
        return f"<b>{params}</b><br>" + "<br>".join(lines)


class AnimationPlayer:
    """An ipywidgets ``Play`` button jslinked to a frame ``IntSlider`` that drives ``anim.update(frame=...)``.

    The link runs in the browser (JupyterLab, Voila); each frame change calls the kernel,
    which moves the artists and redraws (ipympl ``draw_idle``, or a PNG in an ``Output``).
    No ffmpeg, no pre-rendered frames. ``lock`` (a panel's drawing lock, see
    :meth:`SliderPanel.add_player`) keeps a frame from being drawn while a slider redraw moves
    the same figure on another thread.

    Attributes
    ----------
    anim : qcsep.plots.QuarterCarAnimation
    play : ipywidgets.Play
        The browser-side timer, hidden (CSS class ``qcsep-play``).
    play_button, stop_button, repeat_button : ipywidgets.ToggleButton, Button, ToggleButton
        The visible controls, with tooltips (CSS classes ``qcsep-play-button``, ``-stop-button``,
        ``-repeat-button``): play/pause, stop (back to frame 0), repeat at the end.
    frame : ipywidgets.IntSlider
        CSS class ``qcsep-slider-frame``.
    view : ipywidgets.Widget
        The animation's canvas (ipympl) or ``Output``.
    controls : ipywidgets.HBox
        The buttons and the frame slider.
    widget : ipywidgets.VBox
        Controls above the view (when the player owns the view).
    errors : ipywidgets.Output
    frames_drawn : int
    """

    def __init__(
        self,
        anim: plots.QuarterCarAnimation,
        *,
        view: W.Widget | None = None,
        errors: W.Output | None = None,
        interval: int = 60,
        lock: threading.RLock | None = None,
    ):
        self.anim = anim
        self._lock = lock if lock is not None else threading.RLock()
        # The Play widget's own buttons carry no tooltips (ipywidgets 8 renders none), so it runs hidden, as the
        # browser-side timer, and the visible buttons are ours, each with its tooltip, linked to it in the browser.
        self.play = W.Play(
            value=0, min=0, max=anim.n_frames - 1, step=1, interval=int(interval), repeat=True, description="play", layout=W.Layout(display="none")
        )
        self.play.add_class("qcsep-play")
        self.play_button = W.ToggleButton(
            value=False,
            description="▶ play",
            icon="",
            layout=W.Layout(width="6.5em"),
            tooltip="play the animation; click again to pause (the frames run in the browser)",
        )
        self.stop_button = W.Button(description="■ stop", layout=W.Layout(width="6em"), tooltip="stop: pause and go back to frame 0")
        self.repeat_button = W.ToggleButton(
            value=True, description="↻ repeat", layout=W.Layout(width="7em"), tooltip="repeat: start again from frame 0 at the end"
        )
        for button, name in ((self.play_button, "play"), (self.stop_button, "stop"), (self.repeat_button, "repeat")):
            button.add_class(f"qcsep-{name}-button")
        W.jslink((self.play_button, "value"), (self.play, "playing"))
        W.jslink((self.repeat_button, "value"), (self.play, "repeat"))
        self.stop_button.on_click(self._stop)
        self.frame = W.IntSlider(
            value=0,
            min=0,
            max=anim.n_frames - 1,
            step=1,
            description="frame",
            tooltip="the animation frame (drag, or the arrow keys)",
            continuous_update=True,
            layout=W.Layout(width="18em"),
        )
        self.frame.add_class(css_class_for("frame"))
        W.jslink((self.play, "value"), (self.frame, "value"))
        own_view = view is None
        self.view = view_for(anim) if own_view else view
        self.errors = errors if errors is not None else W.Output()
        self.frames_drawn = 0
        self.controls = W.HBox([self.play, self.play_button, self.stop_button, self.repeat_button, self.frame], layout=W.Layout(align_items="center"))
        self.widget = W.VBox([self.controls, self.view, self.errors] if own_view else [self.controls])
        self.frame.observe(self._on_frame, names="value")
        self.show(0)

    def _repr_mimebundle_(self, **kwargs):
        return with_static_snapshot(
            self.widget._repr_mimebundle_(**kwargs), [self.anim] if self.view is not None and self.view in self.widget.children else []
        )

    def _stop(self, _button=None) -> None:
        self.play_button.value = False  # pauses the Play timer (jslinked to its "playing")
        self.play.playing = False
        self.frame.value = 0

    def _on_frame(self, change) -> None:
        self.show(int(change["new"]))

    def show(self, frame: int) -> None:
        """Draw one frame; an error is shown in :attr:`errors` and re-raised."""
        with self._lock, report_errors(self.errors, "The animation could not be drawn"):
            self.anim.update(frame=frame)
            redraw(self.anim, self.view)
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
