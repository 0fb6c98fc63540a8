"""The explorer dashboard (notebook 09, ``make app``): one car, three figures, one verdict."""

from __future__ import annotations

import html
from collections.abc import Sequence

import ipywidgets as W
import numpy as np

from qcsep import linear, paper, plots
from qcsep.plots.live_figure import paper_car
from qcsep.suspension import Suspension
from qcsep.widgets.display import fit_width_css, new_figure, redraw, report_errors
from qcsep.widgets.panel import SliderPanel
from qcsep.widgets.paper_panels import TIME_R_RANGE
from qcsep.widgets.sliders import SLIDER_SPECS, check_slider_value

#: Frequency-ratio range of the explorer's r slider: the time response needs r > 0.
EXPLORER_R_RANGE = TIME_R_RANGE
EXPLORER_SLIDERS = ("alpha", "eps", "xi", "y0", "r")
#: The suspension parts' sliders, behind the "more" toggle (hidden at first: the class screen is the paper's car).
EXPLORER_PART_SLIDERS = ("tyre_damping", "bump_stop_gap", "bump_stop_stiffness", "rebound_ratio")
#: The gap the bump-stop slider shows while the stop is off (stiffness 0): one static tyre deflection.
EXPLORER_GAP_OFF = 1.0
PARTS_NOTE = (
    "<div style='font-size:0.85em;line-height:1.3;margin:0.2em 0'>The parts act on the switching model: the solid curve "
    "of Fig. 2 and the time response. Eq. (5), S and the map stay the paper's linear car. κ = 0: no bump stop.</div>"
)


def _fmt_r(x: float) -> str:
    return "∞" if np.isinf(x) else f"{x:.5f}".rstrip("0").rstrip(".") if x == 0 else f"{x:.5f}"


#: Pixels per inch of Fig. 2, the map and the time response: at 1920 x 1080 their default sizes then fill the
#: screen beside the slider column without being drawn above their own size; on smaller screens they scale down.
EXPLORER_DPI = (130.0, 130.0, 130.0)
#: Below this width of the explorer (CSS px) its sliders go above the figures, which then take one row each.
NARROW_PX = 1100

#: The explorer uses the screen it is given (Lab's output area or Voila's page): its text grows with the window
#: width (13 px at 1280, 20 px from 1900), the slider column is 17 of those em wide, and the figures share the rest:
#: Fig. 2 and the map side by side over the time response. An ipympl canvas (or inline PNG) scales down to its grid
#: cell's width and a share of the window height (half of it, less the page's title and margins), keeping
#: its aspect ratio and never drawn above its own size; the figures are drawn with more pixels than a 1280 x 720
#: screen shows (:func:`explorer_panel`), so they grow up to a 1920 x 1080 projector. Narrower than
#: :data:`NARROW_PX` (Lab at 1280 x 720 with its file browser open) the sliders go on top and every figure gets the
#: whole width. The ipympl toolbar is hidden (its coordinates would not scale).
EXPLORER_CSS = (
    fit_width_css("qcsep-explorer-figures")
    + f"""<style>
.qcsep-explorer {{ container-type: inline-size; font-size: clamp(13px, 1.05vw, 20px); }}
.qcsep-explorer .qcsep-controls {{ --jp-widgets-font-size: 1em; --jp-widgets-inline-height: 2em;
  --jp-widgets-slider-handle-size: 1.1em; flex: 0 0 17em !important; width: 17em !important; }}
.qcsep-explorer-figures .jupyter-matplotlib-canvas-div canvas:first-child, .qcsep-explorer-figures .qcsep-figure img {{
  max-height: calc(50vh - 80px) !important; }}
.qcsep-explorer-figures > :nth-child(3) .jupyter-matplotlib-canvas-div canvas:first-child,
.qcsep-explorer-figures > :nth-child(3) img {{ max-height: calc(50vh - 50px) !important; }}
@container (max-width: {NARROW_PX}px) {{
  .qcsep-explorer-body {{ flex-direction: column !important; }}
  .qcsep-explorer .qcsep-controls {{ flex: 0 0 auto !important; width: 100% !important; max-width: 34em; }}
  .qcsep-explorer-figures {{ width: 100% !important; grid-template-columns: minmax(0, 1fr) !important;
    grid-template-areas: "response" "map" "time" !important; }}
}}
</style>"""
)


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

    #: The browser sends a slider's next value only after the kernel answered the previous one, so in a burst of
    #: arrow presses values reach the kernel 0.1-0.2 s apart; with 50 ms of quiet the first one started a redraw
    #: (about 1 s of rendering here, during which the last value waits), so the explorer waits 0.25 s.
    coalesce_seconds = 0.25
    #: The order the figures are drawn in, each sent to the browser as soon as it is drawn: the map first (about
    #: 20 ms when alpha or r moves, which only moves P; it is also what the first change of a burst draws at
    #: once), then Fig. 2 (the switching model's sweep) and the time response (the longest to render). A figure
    #: whose inputs did not change is not redrawn.
    draw_order = (1, 0, 2)

    def __init__(self, figures: Sequence[plots.LiveFigure], *, continuous_update: bool = False):
        self._figure_values: list[dict | None] = [None] * len(figures)  # the inputs each figure was last drawn at
        self.status = W.HTML(layout=W.Layout(min_height="1.6em", margin="0.2em 0 0 0.5em"))
        self.status.add_class("qcsep-status")
        if len(figures) != 3:
            raise ValueError(f"an explorer has three figures (response, map, time response); got {len(figures)}")
        super().__init__(figures, EXPLORER_SLIDERS + EXPLORER_PART_SLIDERS, ranges={"r": EXPLORER_R_RANGE}, continuous_update=continuous_update)
        # Projector layout: the car (sliders) and the answer (verdict) in a left column; to its right Fig. 2 and
        # the map side by side over the time response. The figures scale down with the window (CSS below: their
        # canvases keep their aspect ratio inside the grid cells and half the window height), so at 1280 x 720
        # and 1920 x 1080 everything shows without scrolling. Errors across the top.
        for slider in self.sliders.values():
            slider.layout = W.Layout(width="100%")
            slider.style.description_width = "7em"
        self.readout.layout = W.Layout(margin="0.6em 0 0 0.2em")
        self.errors.layout = W.Layout(width="100%")
        title = W.HTML(
            "<b style='font-size:1.1em'>The car and the road</b><br><span style='font-size:0.85em'>"
            "r = ω/ω<sub>s</sub> (angular frequencies); displacements in static tire deflections δ</span>"
        )
        # The parts' sliders exist from the start (their values reach the figures) but are put on the page only
        # while the toggle is on, so the class screen (and a browser looking for sliders) sees the paper's five;
        # the toggle goes under the verdict, which therefore stays where it was.
        self.parts_toggle = W.ToggleButton(
            value=False,
            description="more: suspension parts",
            tooltip="show sliders for a tyre damper, a bump stop and a damper stiffer in rebound",
            layout=W.Layout(width="100%", margin="0.4em 0 0.2em 0"),
        )
        self.parts_toggle.add_class("qcsep-parts-toggle")
        self.parts_box = W.VBox([], layout=W.Layout(width="100%"))
        self.parts_box.add_class("qcsep-parts")
        self.parts_toggle.observe(lambda change: self._show_parts(bool(change["new"])), names="value")
        car_sliders = [self.sliders[name] for name in EXPLORER_SLIDERS]
        controls = W.VBox([title, *car_sliders, self.status, self.readout, self.parts_toggle, self.parts_box], layout=W.Layout(margin="0 0.8em 0 0"))
        controls.add_class("qcsep-controls")
        for view, area in zip(self.views, ("response", "map", "time")):
            view.layout.grid_area = area
            view.layout.min_width = "0"
        figures_box = W.GridBox(
            self.views,
            layout=W.Layout(
                flex="1 1 0%",
                min_width="0",
                grid_gap="0.3em 0.5em",
                grid_template_columns="minmax(0, 1fr) minmax(0, 1fr)",
                grid_template_areas='"response map" "time time"',
            ),
        )
        figures_box.add_class("qcsep-explorer-figures")
        body = W.HBox([controls, figures_box], layout=W.Layout(align_items="flex-start", width="100%"))
        body.add_class("qcsep-explorer-body")
        self.widget.children = (W.HTML(EXPLORER_CSS), self.errors, body)
        self.widget.layout = W.Layout(width="100%")
        self.widget.add_class("qcsep-explorer")

    def _show_parts(self, shown: bool) -> None:
        self.parts_box.children = (W.HTML(PARTS_NOTE), *(self.sliders[name] for name in EXPLORER_PART_SLIDERS)) if shown else ()

    @property
    def part_sliders(self) -> dict[str, W.FloatSlider]:
        """The sliders of the suspension parts (shown while :attr:`parts_toggle` is on)."""
        return {name: self.sliders[name] for name in EXPLORER_PART_SLIDERS}

    def _draw_figures(self, values: dict[str, float]) -> None:
        for index in self.draw_order:
            self._draw_one(index, values)

    def _draw_one(self, index: int, values: dict[str, float]) -> None:
        fig, view = self.figures[index], self.views[index]
        wanted = {k: v for k, v in values.items() if k in fig.params}
        if self._figure_values[index] == wanted:
            return  # drawn at these values already (by the burst's preview, or the last redraw)
        self._figure_values[index] = None  # until it is drawn: an update that fails is tried again
        fig.update(**wanted)
        redraw(fig, view, now=True)
        self._figure_values[index] = wanted

    def _preview_burst(self) -> None:
        # The map at the new values at once; Fig. 2, the time response and the verdict after the burst's timer.
        if not self._draw_lock.acquire(blocking=False):
            return  # another thread is drawing: its redraw and then the burst's own show the new values
        try:
            with report_errors(self.errors, "The figure could not be updated", on_error=self._failed):
                self._draw_one(self.draw_order[0], self.values())
        finally:
            self._draw_lock.release()

    def refresh(self) -> None:
        self.status.value = "<i>computing the switching model ...</i>"
        try:
            super().refresh()
        finally:
            self.status.value = ""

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
        """The car of the sliders, with the parts the switching model takes (none while they are off)."""
        return self.frequency_response.suspension()

    def paper_car(self) -> Suspension:
        """The car of the sliders without its parts: the car of eq. (5), the separation points and the map."""
        return paper_car(self.suspension())

    def separation_points(self) -> np.ndarray:
        """Every r > 0 where y0 |Xt/Y0| = 1 (eq. 5), not only those on the plotted axis."""
        return linear.separation_points(self.paper_car())

    def separation_intervals(self) -> list[tuple[float, float]]:
        """The r-intervals where the linear wheel would pull on the road (eq. 5); ``inf`` for an open end.

        From :func:`qcsep.linear.all_contact_intervals`.
        """
        return [(iv.r_start, iv.r_end) for iv in linear.all_contact_intervals(self.paper_car()) if iv.separated]

    def in_flight(self) -> bool:
        """Whether the wheel leaves the road in the time response the figure shows (its shaded flights)."""
        return self._window_flight_fraction() > 0

    def _window_flight_fraction(self) -> float:
        # The one source of every flight number the explorer prints: the time response figure's data, the
        # window it draws and its summary box prints (on a steady orbit that is the orbit's flight fraction).
        return float(self.time_response.data.history.response.flight_fraction)

    def undamped(self) -> bool:
        """ξ = 0: no damping, so no steady state attracts; the explorer then gives the linear answer only."""
        return self.suspension().xi == 0

    def _linear_xt(self) -> float:
        car = self.paper_car()
        return float(car.y0 * linear.relative_amplitude(car, self.chosen_r()))

    def verdict(self) -> str:
        """One line: where the car separates, and whether the wheel flies at the chosen r.

        ``"separates for r in [4.39574, ∞); at r = 6.00 the wheel is in flight 38.45 % of the time"``,
        ``"in contact for every r; at r = 6.00 the wheel stays on the road"``. The flight share is the
        time response's (what its figure shades and its box prints). At ξ = 0 no steady state attracts
        (the switching model's answer depends on the start): the verdict gives the linear answer and says so.
        """
        intervals = self.separation_intervals()
        if intervals:
            text = "separates for r in " + " and ".join(f"[{_fmt_r(a)}, {_fmt_r(b)}{')' if np.isinf(b) else ']'}" for a, b in intervals)
        else:
            text = "in contact for every r"
        parts = self.suspension().has_parts
        if parts:  # eq. (5) knows no parts: the intervals are the paper's car's, the flight share the car's with its parts
            text += " (eq. 5, without the parts)"
        r = self.chosen_r()
        if self.undamped():
            xt = self._linear_xt()
            if np.isinf(xt):
                linear_state = "the linear wheel has no steady state (an undamped resonance, |Xt| = ∞)"
            elif np.isclose(xt, 1.0, rtol=0, atol=5e-5):
                linear_state = f"the linear wheel just grazes the road (|Xt| = {xt:.4f})"
            elif xt > 1:
                linear_state = f"the linear wheel would leave the road (|Xt| = {xt:.4f})"
            else:
                linear_state = f"the linear wheel stays on the road (|Xt| = {xt:.4f})"
            return text + f"; at r = {r:.2f} {linear_state}; no attracting steady state at ξ = 0"
        steady = self.time_response.history.steady
        fraction = self._window_flight_fraction()
        shown = "" if steady.converged else " shown"
        if fraction > 0 and fraction < 5e-5:
            # On a separation point the orbit only touches Xt = 1 (grazing): say so rather than "0.00 %".
            text += f"; at r = {r:.2f} the wheel just grazes the road (in flight < 0.01 % of the time{shown})"
        elif fraction > 0:
            text += f"; at r = {r:.2f} the wheel is in flight {100 * fraction:.2f} % of the time{shown}"
        else:
            text += f"; at r = {r:.2f} the wheel stays on the road"
        if parts:
            text += " with the parts"
        if not steady.converged:
            text += " (no periodic steady state found)"
        return text

    def chosen_r(self) -> float:
        """The frequency ratio the figures show (the r slider's value at the last update)."""
        return float(self.time_response.params["r"])

    def details(self) -> list[str]:
        """The numbers behind the verdict: separation points, |Xt| at r (eq. 5), the switching model at r."""
        r = self.chosen_r()
        points = self.separation_points()
        xt = self._linear_xt()
        linear_state = "> 1: the linear wheel would pull on the road" if xt > 1 else "≤ 1: the tire presses on the road"
        if self.undamped():
            # No steady state attracts at xi = 0: the window depends on where the simulation started, so it
            # is described as one start, not as the car's answer (the time figure's box prints the same share).
            switching = (
                f"switching model at ξ = 0: no attracting steady state (undamped); the time response "
                f"shows one start, in flight {self._window_flight_fraction():.4f} of its window"
            )
        else:
            switching = "switching model, " + self.time_response.summary()
        return [
            "separation points S: r = " + (", ".join(f"{p:.5f}" for p in points) if points.size else "none"),
            f"at r = {r:.2f}: |Xt| = {xt:.4f} (linear, eq. 5) {linear_state}",
            switching,
        ]

    def _readout_html(self, values: dict[str, float]) -> str:
        verdict = html.escape(self.verdict())
        verdict = verdict[0].upper() + verdict[1:]
        colour = "#A64B00" if self.separation_intervals() else "#005A8C"  # dark Okabe-Ito orange / blue
        details = "".join(f"<li>{html.escape(line)}</li>" for line in self.details())
        return (
            f"<div class='qcsep-verdict' style='font-size:1.3em;font-weight:bold;color:{colour};line-height:1.3'>{verdict}</div>"
            f"<ul style='font-size:0.92em;line-height:1.35;margin:0.4em 0 0 0;padding-left:1.1em'>{details}</ul>"
        )


def explorer_panel(
    suspension: Suspension | None = None,
    *,
    r: float = 6.0,
    periods: float = 4,
    r_max: float = 10.0,
    response_figsize=(6.2, 3.6),
    map_figsize=(6.2, 3.6),
    time_figsize=(10.0, 3.7),
    continuous_update: bool = False,
) -> ExplorerPanel:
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

    Under the five sliders a toggle ``more: suspension parts`` (CSS class ``qcsep-parts-toggle``) shows four
    more (``qcsep-slider-tyre-damping``, ``-bump-stop-gap``, ``-bump-stop-stiffness``, ``-rebound-ratio``): a
    tyre damper, a bump stop (stiffness 0: none) and a damper stiffer in rebound. They act on the switching
    model (Fig. 2's solid curve, the time response, the flight share of the verdict); eq. (5), S and the map
    stay the paper's linear car, and the panel says so while a part is on.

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
        Inches. The figures are drawn at :data:`EXPLORER_DPI` (more pixels than a 1280 x 720 screen shows:
        they scale down to it, and fill a 1920 x 1080 projector next to the sliders, the first two side by
        side over the time response).
    continuous_update : bool, default False
        Each step re-runs the nonlinear sweep (0.2 s, seconds at low damping): on release.

    Returns
    -------
    ExplorerPanel

    Examples
    --------
    >>> panel = explorer_panel()
    >>> list(panel.sliders)
    ['alpha', 'eps', 'xi', 'y0', 'r', 'tyre_damping', 'bump_stop_gap', 'bump_stop_stiffness', 'rebound_ratio']
    >>> panel.parts_box.children  # the parts' sliders show once panel.parts_toggle is on
    ()
    >>> panel.verdict()
    'separates for r in [4.39574, ∞); at r = 6.00 the wheel is in flight 38.45 % of the time'
    >>> panel.set(r=3.0)
    >>> panel.verdict()
    'separates for r in [4.39574, ∞); at r = 3.00 the wheel stays on the road'
    """
    car = Suspension(**paper.FIG2) if suspension is None else suspension
    if not car.has_bump_stop:  # an absent stop is shown as stiffness 0 at a gap its slider can show
        car = car.replace(bump_stop_gap=EXPLORER_GAP_OFF, bump_stop_stiffness=0.0)
    check_slider_value("r", r, *EXPLORER_R_RANGE)
    figures = [
        plots.frequency_response_figure(car, r_max=r_max, r=r, figure=new_figure(response_figsize, dpi=EXPLORER_DPI[0]), figsize=response_figsize),
        plots.separation_boundary_figure(
            car.eps,
            car.xi,
            car.y0,
            r,
            car.alpha,
            r_max=r_max,
            alpha_max=SLIDER_SPECS["alpha"].high,
            paper_note=False,
            figure=new_figure(map_figsize, dpi=EXPLORER_DPI[1]),
            figsize=map_figsize,
        ),
        plots.time_response_figure(car, r=r, periods=periods, figure=new_figure(time_figsize, dpi=EXPLORER_DPI[2]), figsize=time_figsize),
    ]
    # The full tire-force label is taller than the force axes of a short figure and runs into the
    # displacement label; the formula stays in the legend.
    figures[2].ax_force.set_ylabel("tire force\n(static load α²)", fontsize=9)
    return ExplorerPanel(figures, continuous_update=continuous_update)
