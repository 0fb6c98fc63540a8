"""Figs. 2 and 3: frequency responses of one car, and of two stiffness ratios."""

from __future__ import annotations

from dataclasses import dataclass
import numpy as np
from matplotlib.figure import Figure

from qcsep import linear, paper
from qcsep.switching import responses as nonlinear
from qcsep._validate import check_instance, check_integer, check_parameter, check_real
from qcsep.switching.responses import Sweep
from qcsep.plots._artists import _contact_background, _interval_rectangles, _place_labels, _separation_collection, _set_texts, _text_pool
from qcsep.plots._legends import curve_points, place_corner_text
from qcsep.plots.live_figure import LiveFigure, checked_car, paper_car, part_params
from qcsep.plots._style import (
    FIGSIZE,
    _DRAW_CEILING,
    _MAX_POINTS,
    _SUBSCRIPTS,
    OKABE_ITO,
    R_LABEL,
    THRESHOLD_LABEL,
    XT_LABEL,
    _fmt,
    _params_text,
    _zone_legend_handles,
)
from qcsep.suspension import Suspension


#: Artist name -> the Sweep.kind it marks, and its marker, colour and legend label.
_MOTION_KINDS = {"nonlinear_quasi": "quasi-periodic", "nonlinear_chaotic": "chaotic", "nonlinear_unsettled": "unconverged"}
_MOTION_MARKERS = {
    "nonlinear_quasi": ("o", OKABE_ITO["blue"], "nonlinear: quasi-periodic, no steady max $X_t$"),
    "nonlinear_chaotic": ("x", OKABE_ITO["vermillion"], "nonlinear: chaotic"),
    "nonlinear_unsettled": ("|", OKABE_ITO["reddish_purple"], "nonlinear: not settled (no steady state found)"),
}
_FOOT = 0.03  # height of those marks, in axes units


#: Tops the y axis takes when it follows the data (|Xt| in static deflections): round numbers, so it moves in steps.
_Y_TOPS = (1.6, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)
#: An undamped car's resonance peaks are infinite: its axis stops at 6, which keeps the threshold y = 1 readable.
_Y_TOP_UNDAMPED = 6.0
_HEADROOM = 1.1  # the top is at least 10 % above the highest point drawn
_SHRINK_BELOW = 0.5  # ... and moves down only when everything drawn is under half of it


def _following_top(current: float, peak: float, cap: float) -> float:
    """The y-axis top for data reaching ``peak``: up a step as soon as the data would leave the axes, down only
    when they use less than half of it (hysteresis, so the axis does not jump on every slider step)."""
    wanted = next((t for t in _Y_TOPS if t >= _HEADROOM * peak), _Y_TOPS[-1])
    wanted = min(wanted, cap)
    if _HEADROOM * peak > current or _HEADROOM * peak < _SHRINK_BELOW * current:
        return wanted
    return min(current, cap)


_NONLINEAR_LABEL = r"nonlinear (switching): $\max X_t$ in steady state"


def _check_title(title) -> bool | str:
    return check_instance("title", title, (bool, str), "True for the default title, False for none, or a text")


def _y_max(value) -> float | None:
    return None if value is None else check_real("y_max", value, lower=0.0, inclusive=False)


@dataclass(frozen=True)
class ResponseCurve:
    """One car's linear response on the figure's r grid, and its separation points."""

    car: Suspension
    amplitude: np.ndarray  # y0 |Xt/Y0| (eq. 5), capped for drawing
    points: np.ndarray  # every separation point (r > 0)
    shown: np.ndarray  # those on the axis (r <= r_max)

    @classmethod
    def of(cls, car: Suspension, r_grid: np.ndarray) -> ResponseCurve:
        points = linear.separation_points(car)
        amplitude = np.minimum(car.y0 * linear.relative_amplitude(car, r_grid), _DRAW_CEILING)
        return cls(car, amplitude, points, points[points <= r_grid[-1]])


@dataclass(frozen=True)
class FrequencyResponseData:
    """What Figs. 2 and 3 draw: the curve(s), the contact intervals of the shaded car, the design ratio."""

    curve: ResponseCurve
    intervals: list  # linear.ContactInterval over [0, r_max]
    r: float | None
    design_xt: float | None  # y0 |Xt/Y0| at r (eq. 5)
    design_separated: bool | None
    sweep: Sweep | None = None  # the switching model's max Xt (Fig. 2 with nonlinear=True)
    reference: ResponseCurve | None = None  # Fig. 3's reference car
    car: Suspension | None = None  # the switching model's car, with its parts (curve.car is the paper's car of eq. 5)


class FrequencyResponseFigure(LiveFigure):
    """Fig. 2: linear |Xt| (eq. 5, dotted), nonlinear max Xt (solid), the line y = 1, S and SZ.

    ``update(alpha=, eps=, xi=, y0=, r=)`` (with ``nonlinear`` also the part fields of :class:`Suspension`, which
    only the switching curve takes); the parameters are those of :func:`frequency_response_figure`.
    """

    number = 2
    name = "fig2_frequency_response"

    def __init__(
        self,
        suspension: Suspension,
        *,
        r_max: float = 10.0,
        n_points: int = 801,
        nonlinear: bool = True,
        nonlinear_points: int = 61,
        nonlinear_max_periods: int = 2000,
        r: float | None = None,
        y_max: float | None = None,
        figure: Figure | None = None,
        figsize=FIGSIZE,
        title: bool | str = True,
        sweep: Sweep | None = None,
    ):
        check_instance("suspension", suspension, Suspension)
        # A sweep computed already (Sweep.plot()) is drawn for as long as the car is its own.
        self._given = None if sweep is None else check_instance("sweep", sweep, Sweep)
        self.r_max = check_real("r_max", r_max, lower=0.0, inclusive=False)
        self.r_grid = np.linspace(0.0, self.r_max, check_integer("n_points", n_points, 2))
        self.nonlinear = bool(check_instance("nonlinear", nonlinear, (bool, np.bool_)))
        points = check_integer("nonlinear_points", nonlinear_points, 1)
        # The switching simulation needs r > 0 (a finite forcing period).
        self.r_nonlinear = np.linspace(self.r_max / points, self.r_max, points)
        self.nonlinear_max_periods = check_integer("nonlinear_max_periods", nonlinear_max_periods, 1)
        self._y_max = _y_max(y_max)
        self._title = "Fig. 2  relative frequency response" if title is True else (_check_title(title) or "")
        params = dict(alpha=suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0, r=r)
        # The switching curve takes the suspension parts; the linear curve (eq. 5) is the paper's car whatever they are.
        params.update(part_params(suspension) if self.nonlinear else {})
        super().__init__(params, figure=figure, figsize=figsize)

    # --- parameters and data
    def _checked(self, params):
        car = checked_car(params)
        r = params["r"]
        return {**params, "alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0, "r": None if r is None else check_parameter("r", r)}

    def _compute(self, params) -> FrequencyResponseData:
        car = checked_car(params)
        sweep = None
        if self.nonlinear:
            # Moving only the design ratio r leaves the car, hence the sweep (seconds at low damping), unchanged.
            previous = self.data
            if self._given is not None and self._given.car == car:
                sweep = self._given
            elif previous is not None and previous.car == car:
                sweep = previous.sweep
            else:
                sweep = nonlinear.frequency_sweep(car, self.r_nonlinear, direction="up", max_periods=self.nonlinear_max_periods, progress=False)
        return self._response_data(car, params["r"], sweep=sweep)

    def _response_data(self, with_parts: Suspension, r: float | None, **extra) -> FrequencyResponseData:
        car, xt, separated = paper_car(with_parts), None, None
        if r is not None:
            xt = float(car.y0 * linear.relative_amplitude(car, r))
            separated = bool(linear.is_separated(r, car.alpha, eps=car.eps, xi=car.xi, y0=car.y0))
        curve = ResponseCurve.of(car, self.r_grid)
        return FrequencyResponseData(curve, linear.contact_intervals(car, self.r_max), r, xt, separated, car=with_parts, **extra)

    # --- queries
    def suspension(self) -> Suspension:
        """The car currently drawn, with the parts the switching curve takes."""
        return self.data.car

    def separation_points(self) -> np.ndarray:
        """The separation points marked on the axis (from :func:`qcsep.linear.separation_points`)."""
        return self.data.curve.shown

    @property
    def sweep(self) -> Sweep | None:
        """The switching model's frequency sweep drawn (None without the nonlinear curve)."""
        return self.data.sweep

    def summary(self) -> str:
        d = self.data
        points = d.curve.points
        text = "separation points S: r = " + (", ".join(_fmt(p) for p in points) if points.size else "none")
        if d.r is not None:
            text += f"; at r = {d.r:.3f}: |Xt| = {d.design_xt:.4f}, {'separated' if d.design_separated else 'in contact'}"
        return text

    # --- drawing
    def _build(self) -> None:
        ax = self.figure.add_subplot()
        ax.set_xlim(0.0, self.r_max)
        ax.set_ylim(0.0, self._default_y_max() if self._y_max is None else self._y_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(XT_LABEL)
        ax.grid(True, color="white", lw=0.8, alpha=0.9, zorder=0.2)
        ax.set_axisbelow(True)
        a = self.artists
        a["contact_zone"] = _contact_background(ax)
        a["separation_zone"] = _separation_collection(ax, transform=ax.get_xaxis_transform())
        a["zone_labels"] = _text_pool(
            ax,
            _MAX_POINTS,
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=12,
            fontweight="bold",
            color=OKABE_ITO["vermillion"],
            zorder=4,
        )
        a["threshold"] = ax.axhline(1.0, color="0.35", ls="--", lw=1.0, zorder=2, label=THRESHOLD_LABEL)
        self._build_curves(ax)
        a["design_line"] = ax.axvline(np.nan, color=OKABE_ITO["bluish_green"], lw=1.2, zorder=2.5)
        a["design_point"] = ax.plot([], [], "o", color=OKABE_ITO["bluish_green"], ms=6, zorder=5)[0]
        self._legend([*self._curve_handles(), a["threshold"], *_zone_legend_handles()])

    def _default_y_max(self) -> float:
        # The first top (the paper's figures are drawn with it); later draws follow the data from there.
        car = checked_car(self.params)
        peak = float(np.nanmax(car.y0 * linear.relative_amplitude(car, self.r_grid)))
        return float(np.clip(1.25 * peak, 1.6, 6.0))

    def _curves(self, d: FrequencyResponseData) -> list[ResponseCurve]:
        return [d.curve]

    def _data_peak(self, d: FrequencyResponseData) -> float:
        """The highest finite point the figure draws."""
        values = [c.amplitude for c in self._curves(d)]
        if d.sweep is not None:
            kind = np.asarray(d.sweep.kind)
            values.append(np.asarray(d.sweep.max_xt)[kind == "periodic"])
        if d.design_xt is not None:
            values.append(np.array([d.design_xt]))
        finite = np.concatenate([np.ravel(v) for v in values])
        finite = finite[np.isfinite(finite) & (finite < _DRAW_CEILING)]
        return float(finite.max()) if finite.size else 1.0

    def _y_cap(self, d: FrequencyResponseData) -> float:
        return _Y_TOP_UNDAMPED if any(c.car.xi == 0 for c in self._curves(d)) else _Y_TOPS[-1]

    # The curves of one car; Fig. 3 overrides these for two.
    def _build_curves(self, ax) -> None:
        a = self.artists
        a["linear"] = ax.plot([], [], ls=":", lw=2.0, color="k", zorder=3, label="linear, in contact: eq. (5)")[0]
        if self.nonlinear:
            a["nonlinear"] = ax.plot([], [], ls="-", lw=1.6, color="k", marker=".", ms=3, zorder=3.2, label=_NONLINEAR_LABEL)[0]
            # r values with no steady orbit have no steady max Xt to draw: they are marked by kind
            # along the foot of the axes (x in data, y in axes units) instead.
            foot = dict(ls="none", ms=7, mew=1.5, zorder=3.3, transform=ax.get_xaxis_transform())
            for name, (marker, colour, label) in _MOTION_MARKERS.items():
                face = "none" if marker == "o" else colour
                a[name] = ax.plot([], [], marker=marker, color=colour, mfc=face, label=label, **foot)[0]
        a["separation_points"] = ax.plot([], [], "o", mfc="white", mec="k", mew=1.5, ms=7, zorder=6, label="_S")[0]
        a["point_labels"] = _text_pool(ax, _MAX_POINTS, fontsize=10, ha="left", va="bottom", zorder=6)
        a["points_box"] = ax.text(
            0.985,
            0.03,
            "",
            transform=ax.transAxes,
            ha="right",
            va="bottom",
            fontsize=8.5,
            family="monospace",
            zorder=7,
            bbox=dict(boxstyle="round,pad=0.4", fc="white", ec="0.5", alpha=0.95),
        )

    def _curve_handles(self) -> list:
        # Every kind of motion has an entry; the legend lists only the kinds drawn (an empty line is not listed).
        names = ["linear", "nonlinear", *_MOTION_MARKERS] if self.nonlinear else ["linear"]
        return [self.artists[n] for n in names]

    def _draw(self, d: FrequencyResponseData) -> None:
        if self._y_max is None:
            # The axis follows the data (the curves, the switching model's max Xt, the design point), in steps.
            self.ax.set_ylim(0.0, _following_top(self.ax.get_ylim()[1], self._data_peak(d), self._y_cap(d)))
        anchors = self._draw_curves(d)
        self._draw_zones(d)
        self._draw_design(d)
        if self._title:
            self.ax.set_title(self._title_text(d), fontsize=10)
        # Last, against everything drawn: the box of values in a free corner, then the legend and
        # the point labels where they cover no curve, no zone label and no other label.
        curves = curve_points(self.ax)
        place_corner_text(self.ax, self.artists["points_box"], curves=curves)
        self._clear_zone_labels_of(self.artists["points_box"], d)
        _place_labels(self.ax, self.artists["point_labels"], anchors)

    def _clear_zone_labels_of(self, box, d: FrequencyResponseData) -> None:
        # The axis follows the data, so the box of values can land at the top, where "SZ" stands: move that
        # label along its zone off the box (and off the curves), or hide it (the legend explains the hatching).
        if not box.get_visible() or not box.get_text():
            return
        renderer = self.figure.canvas.get_renderer()
        blocked = box.get_window_extent(renderer)
        zones = [iv for iv in d.intervals if iv.separated and iv.r_end - iv.r_start > 0.03 * self.r_max]
        for text, iv in zip(self.artists["zone_labels"], zones):
            if text.get_visible() and text.get_window_extent(renderer).overlaps(blocked):
                self._move_zone_label(text, iv, blocked)

    def _draw_curves(self, d: FrequencyResponseData) -> list[tuple[float, float]]:
        a, points = self.artists, d.curve.shown
        a["linear"].set_data(self.r_grid, d.curve.amplitude)
        a["separation_points"].set_data(points, np.ones_like(points))
        for text in a["point_labels"]:
            text.set_va("bottom")
        if points.size == 1:
            _set_texts(a["point_labels"], [(points[0] + 0.01 * self.r_max, 1.04, f"S  r = {_fmt(points[0])}")])
            a["points_box"].set_text("")
        else:
            # Several points can be close together: short names at the markers, values in a box.
            names = ["S" + f"{k + 1}".translate(_SUBSCRIPTS) for k in range(points.size)]
            _set_texts(a["point_labels"], [(p, 1.0, n) for p, n in zip(points, names)])
            a["points_box"].set_text("\n".join(f"{n}: r = {_fmt(p)}" for n, p in zip(names, points)))
        if d.sweep is not None:
            r, max_xt = np.asarray(d.sweep.r), np.minimum(np.asarray(d.sweep.max_xt), _DRAW_CEILING)
            kind = np.asarray(d.sweep.kind)
            # The curve only through verified steady orbits; a gap where there is none.
            a["nonlinear"].set_data(r, np.where(kind == "periodic", max_xt, np.nan))
            # With suspension parts only the switching curve takes them: the legend says which car each curve is.
            parts = d.car is not None and d.car.has_parts
            a["nonlinear"].set_label(_NONLINEAR_LABEL.replace(":", ", with the parts:") if parts else _NONLINEAR_LABEL)
            a["linear"].set_label("linear, eq. (5): the paper's car, no parts" if parts else "linear, in contact: eq. (5)")
            for name, motion in _MOTION_KINDS.items():
                at = r[kind == motion]
                a[name].set_data(at, np.full(at.size, _FOOT))
        return [(p, 1.0) for p in points]

    def _draw_zones(self, d: FrequencyResponseData) -> None:
        self.artists["separation_zone"].set_verts(_interval_rectangles(d.intervals, separated=True))
        zones = [iv for iv in d.intervals if iv.separated and iv.r_end - iv.r_start > 0.03 * self.r_max]
        texts = self.artists["zone_labels"]
        _set_texts(texts, [(0.5 * (iv.r_start + iv.r_end), 0.97, "SZ") for iv in zones])
        # "SZ" at the top of its zone, moved along it off a curve (a resonance peak can reach the top);
        # none where the zone has no clear spot (the legend says what the hatching means).
        for text, iv in zip(texts, zones):
            self._move_zone_label(text, iv)

    def _move_zone_label(self, text, iv, blocked=None) -> None:
        """Put a zone's "SZ" at the first spot along the zone that covers no curve (nor ``blocked``), else hide it."""
        renderer, curves = self.figure.canvas.get_renderer(), curve_points(self.ax)
        for f in (0.5, 0.3, 0.7, 0.15, 0.85):
            text.set_x(iv.r_start + f * (iv.r_end - iv.r_start))
            box = text.get_window_extent(renderer)
            on_curve = np.any((curves[:, 0] > box.x0) & (curves[:, 0] < box.x1) & (curves[:, 1] > box.y0) & (curves[:, 1] < box.y1))
            if not on_curve and (blocked is None or not box.overlaps(blocked)):
                return
        text.set_visible(False)

    def _draw_design(self, d: FrequencyResponseData) -> None:
        line, point = self.artists["design_line"], self.artists["design_point"]
        if d.r is None:
            line.set_xdata([np.nan, np.nan])
            point.set_data([], [])
        else:
            line.set_xdata([d.r, d.r])
            point.set_data([d.r], [min(d.design_xt, _DRAW_CEILING)])

    def _title_text(self, d: FrequencyResponseData) -> str:
        car = d.curve.car
        return self._title + ": " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)


def frequency_response_figure(
    suspension: Suspension | None = None,
    *,
    r_max: float = 10.0,
    nonlinear: bool = True,
    r: float | None = None,
    n_points: int = 801,
    nonlinear_points: int = 61,
    nonlinear_max_periods: int = 2000,
    y_max: float | None = None,
    title: bool | str = True,
    figure: Figure | None = None,
    figsize=FIGSIZE,
    sweep: Sweep | None = None,
) -> FrequencyResponseFigure:
    """Fig. 2: the relative frequency response of one car, linear and nonlinear.

    Draws the linear |Xt| = Y0 |Xt/Y0| of eq. (5) dotted, the nonlinear steady-state
    max Xt of the switching model solid, the line y = 1, every separation point S and the
    separation zone SZ. The solid curve passes only through verified steady orbits
    (``Sweep.kind == "periodic"``); an r where the motion is quasi-periodic, chaotic or did not
    settle has no steady max Xt, and is marked by its kind along the foot of the axes instead
    (the legend lists only the kinds present). Coexisting responses at one r:
    :func:`qcsep.attractors`.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car, (alpha, eps, xi) = (6, 4, 0.4).
    r_max : float, default 10
        Right end of the frequency-ratio axis, > 0.
    nonlinear : bool, default True
        Draw the switching model's max Xt (:func:`qcsep.frequency_sweep`; about 0.1 s per update).
    r : float, optional
        A design frequency ratio to mark (vertical line and its |Xt|).
    n_points : int, default 801
        Points of the linear curve.
    nonlinear_points : int, default 61
        Frequency ratios of the nonlinear sweep.
    nonlinear_max_periods : int, default 2000
        The sweep's limit of forcing periods per frequency ratio.
    y_max : float, optional
        Top of the y axis, > 0, fixed. Default: the axis follows what is drawn (the curves, the
        switching model's max Xt, the design point), in steps of 1.6, 2, 2.5, 3, 4, 5, 6, 8, 10 with
        10 % headroom; it grows as soon as the data would leave it and shrinks only when they use less
        than half of it (so it does not jump on every slider step). An undamped car (ξ = 0, infinite
        resonance peaks) stops at 6.
    title : bool or str, default True
        False for none, or a replacement for "Fig. 2  relative frequency response".
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into (the widgets pass an ipympl one).
    figsize : (float, float)
        Size in inches of a new figure.
    sweep : Sweep, optional
        A computed :func:`qcsep.frequency_sweep` of this car to draw as the solid curve instead of
        sweeping (``Sweep.plot()`` passes it); a new car is swept as usual.

    Returns
    -------
    FrequencyResponseFigure
        ``update(alpha=, eps=, xi=, y0=, r=)``.

    Examples
    --------
    >>> fig = frequency_response_figure(nonlinear=False)
    >>> print(fig.summary())
    separation points S: r = 4.39574
    >>> fig.update(alpha=2, xi=0.2).separation_points().size
    3
    """
    car = Suspension(**paper.FIG2) if suspension is None else suspension
    return FrequencyResponseFigure(
        car,
        r_max=r_max,
        n_points=n_points,
        nonlinear=nonlinear,
        nonlinear_points=nonlinear_points,
        nonlinear_max_periods=nonlinear_max_periods,
        r=r,
        y_max=y_max,
        figure=figure,
        figsize=figsize,
        title=title,
        sweep=sweep,
    )


class StiffnessRatioFigure(FrequencyResponseFigure):
    """Fig. 3: two stiffness ratios at the same eps, xi: S1 on the reference car, S2 on the softer one.

    ``alpha`` is the car whose separation zone is shaded (S2), ``alpha_ref`` the reference (S1);
    the parameters are those of :func:`stiffness_ratio_figure`.
    """

    number = 3
    name = "fig3_stiffness_ratio"

    def __init__(
        self,
        alpha: float,
        alpha_ref: float,
        eps: float,
        xi: float,
        y0: float = 1.0,
        *,
        r_max: float = 10.0,
        n_points: int = 801,
        r: float | None = None,
        y_max: float | None = None,
        figure: Figure | None = None,
        figsize=FIGSIZE,
        title: bool | str = True,
    ):
        self._alpha_ref = alpha_ref
        super().__init__(
            Suspension(alpha, eps, xi, y0),
            r_max=r_max,
            n_points=n_points,
            nonlinear=False,
            r=r,
            y_max=y_max,
            figure=figure,
            figsize=figsize,
            title=title,
        )

    def _checked(self, params):
        params = super()._checked({**params, "alpha_ref": params.get("alpha_ref", self._alpha_ref)})
        params["alpha_ref"] = checked_car(params, "alpha_ref").alpha
        return params

    def _compute(self, params) -> FrequencyResponseData:
        ref = ResponseCurve.of(checked_car(params, "alpha_ref"), self.r_grid)
        return self._response_data(checked_car(params), params["r"], reference=ref)

    def separation_points_ref(self) -> np.ndarray:
        """The separation points marked on the reference curve (S1)."""
        return self.data.reference.shown

    def summary(self) -> str:
        join = lambda p: ", ".join(_fmt(x) for x in p) or "none"  # noqa: E731
        d = self.data
        return f"S1 (alpha_ref = {d.reference.car.alpha:g}): r = {join(d.reference.points)}; S2 (alpha = {d.curve.car.alpha:g}): r = {join(d.curve.points)}"

    def _default_y_max(self) -> float:
        car = checked_car(self.params)
        grid = np.linspace(0.0, self.r_max, 801)
        peak = max(float(np.nanmax(car.y0 * linear.relative_amplitude(c, grid))) for c in (car, car.replace(alpha=self.params["alpha_ref"])))
        return float(np.clip(1.2 * peak, 1.6, 6.0))

    def _curves(self, d: FrequencyResponseData) -> list[ResponseCurve]:
        return [d.reference, d.curve]

    def _build_curves(self, ax) -> None:
        a = self.artists
        a["linear_ref"] = ax.plot([], [], ls="-", lw=1.8, color="k", zorder=3, label="reference")[0]
        a["linear"] = ax.plot([], [], ls="--", lw=2.0, color=OKABE_ITO["vermillion"], zorder=3.1, label="softer")[0]
        a["separation_points_ref"] = ax.plot([], [], "s", mfc="white", mec="k", mew=1.5, ms=7, zorder=6)[0]
        a["separation_points"] = ax.plot([], [], "o", mfc="white", mec=OKABE_ITO["vermillion"], mew=1.6, ms=7, zorder=6)[0]
        a["point_labels"] = _text_pool(ax, 2 * _MAX_POINTS, fontsize=10, ha="left", va="bottom", zorder=6)
        a["points_box"] = ax.text(0, 0, "", visible=False)

    def _curve_handles(self) -> list:
        return [self.artists["linear_ref"], self.artists["linear"]]

    def _draw_curves(self, d: FrequencyResponseData) -> list[tuple[float, float]]:
        a = self.artists
        labels = []
        for key, curve, name in (("_ref", d.reference, "S1"), ("", d.curve, "S2")):
            points = curve.shown
            a["linear" + key].set_data(self.r_grid, curve.amplitude)
            a["linear" + key].set_label(f"linear, eq. (5): α = {curve.car.alpha:g}" + (" (reference)" if key else ""))
            a["separation_points" + key].set_data(points, np.ones_like(points))
            suffixes = [""] if points.size == 1 else list("abcd")
            va_name = name.translate(_SUBSCRIPTS)
            labels += [(p, 1.0, f"{va_name}{sfx}  r = {_fmt(p)}") for p, sfx in zip(points, suffixes)]
        _set_texts(a["point_labels"], labels)
        return [(x, y) for x, y, _ in labels]

    def _title_text(self, d: FrequencyResponseData) -> str:
        car, ref = d.curve.car, d.reference.car
        return "Fig. 3  two stiffness ratios, zones of the softer car: " + _params_text(
            alpha=car.alpha, alpha_ref=ref.alpha, eps=car.eps, xi=car.xi, y0=car.y0
        )


def stiffness_ratio_figure(
    alpha: float = 4.0,
    alpha_ref: float = 6.0,
    eps: float = 4.0,
    xi: float = 0.4,
    y0: float = 1.0,
    *,
    r_max: float = 10.0,
    r: float | None = None,
    n_points: int = 801,
    y_max: float | None = None,
    title: bool | str = True,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> StiffnessRatioFigure:
    """Fig. 3: lowering the stiffness ratio moves the separation point to lower r.

    Parameters
    ----------
    alpha : float, default 4
        The softer car (dashed curve, S2, its zones shaded).
    alpha_ref : float, default 6
        The reference car (solid curve, S1).
    eps, xi, y0 : float
        Mass ratio, damping ratio, road amplitude of both cars.
    r_max, r, n_points, y_max, title, figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    StiffnessRatioFigure
        ``update(alpha=, alpha_ref=, eps=, xi=, y0=, r=)``.

    Examples
    --------
    >>> fig = stiffness_ratio_figure()
    >>> fig.separation_points_ref().round(5), fig.separation_points().round(5)
    (array([4.39574]), array([3.02689]))
    """
    return StiffnessRatioFigure(
        alpha, alpha_ref, eps, xi, y0, r_max=r_max, n_points=n_points, r=r, y_max=y_max, figure=figure, figsize=figsize, title=title
    )
