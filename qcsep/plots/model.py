"""Fig. 1 (the quarter car in contact and in flight) and the quarter car animated through a time response."""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from qcsep import paper
from qcsep._validate import check_instance, check_integer, check_real
from qcsep.plots._artists import _car_parts, _place_car
from qcsep.plots.live_figure import LiveFigure, checked_car
from qcsep.switching.time_history import TimeHistory, check_initial, check_periods, check_r_positive, time_history
from qcsep.suspension import Suspension


@dataclass(frozen=True)
class ModelData:
    gap: float  # tire-road clearance of the flight panel, drawing units


class ModelFigure(LiveFigure):
    """Fig. 1: the quarter car in contact (eqs. 1, 2) and in free flight (eqs. 1, 3).

    ``update(gap=)``; the parameters are those of :func:`model_figure`.
    """

    number = 1
    name = "fig1_model"

    # Drawing heights of the contact panel (arbitrary drawing units).
    _ROAD, _TIRE_LEN, _WHEEL_H, _SUSP_LEN, _BODY_H = 0.0, 0.9, 0.45, 1.2, 0.6

    def __init__(self, gap: float = 0.35, figure: Figure | None = None, figsize=(8.0, 5.0)):
        super().__init__({"gap": gap}, figure=figure, figsize=figsize)

    def _checked(self, params):
        return {"gap": check_real("gap", params["gap"], lower=0.0)}

    def _compute(self, params) -> ModelData:
        return ModelData(params["gap"])

    def _build(self) -> None:
        axes = self.figure.subplots(1, 2, sharey=True)
        self._panels = {}
        for ax, state in zip(axes, ("contact", "flight")):
            ax.set_xlim(-1.3, 1.4)
            ax.set_ylim(-0.5, 4.0)
            ax.set_aspect("equal")
            ax.axis("off")
            self._panels[state] = self._build_panel(ax)
        axes[0].set_title("in contact: eqs. (1) and (2)\n" r"$X_t = X_u - Y \leq 1$, tire force $\alpha^2(1 - X_t) \geq 0$", fontsize=10)
        axes[1].set_title("free flight: eqs. (1) and (3)\n" r"$X_t > 1$, tire force $= 0$ (the wheel has left the road)", fontsize=10)
        self.figure.suptitle("Fig. 1  quarter-car model with in-contact and free-flight states", fontsize=12)

    def _build_panel(self, ax) -> dict:
        x = np.linspace(-1.2, 1.2, 200)
        road_y = 0.06 * np.sin(2 * np.pi * x / 1.2)
        ax.plot(x, road_y, color="0.25", lw=1.5)
        ax.fill_between(x, road_y, -0.35, facecolor="0.88", edgecolor="0.55", hatch="////", lw=0)
        ax.text(0.0, -0.42, r"road $Y = Y_0\cos r\tau$", fontsize=9, va="top", ha="center")
        return _car_parts(ax, self._WHEEL_H, self._BODY_H)

    def _draw(self, d: ModelData) -> None:
        for state, parts in self._panels.items():
            lift = d.gap if state == "flight" else 0.0
            tire_bottom = self._ROAD + 0.03 + lift
            wheel_bottom = tire_bottom + self._TIRE_LEN
            body_bottom = wheel_bottom + self._WHEEL_H + self._SUSP_LEN
            _place_car(
                parts,
                self._ROAD + 0.03,
                tire_bottom,
                wheel_bottom,
                body_bottom,
                self._WHEEL_H,
                self._BODY_H,
                in_contact=state == "contact",
                show_gap=state == "flight",
            )


def model_figure(gap: float = 0.35, *, figure: Figure | None = None, figsize=(8.0, 5.0)) -> ModelFigure:
    """Fig. 1: the quarter car drawn in contact and in free flight.

    Parameters
    ----------
    gap : float, default 0.35
        Clearance between tire and road in the free-flight panel (drawing units, >= 0);
        ``update(gap=...)`` lifts the wheel assembly.
    figure : matplotlib.figure.Figure, optional
        Draw into this (empty) figure, e.g. an ipympl one; default a new Agg figure.
    figsize : (float, float)
        Size in inches of a new figure.

    Returns
    -------
    ModelFigure

    Examples
    --------
    >>> fig = model_figure()
    >>> [ax.get_title().splitlines()[0] for ax in fig.figure.axes]
    ['in contact: eqs. (1) and (2)', 'free flight: eqs. (1) and (3)']
    >>> fig.update(gap=0.5).params
    {'gap': 0.5}
    """
    return ModelFigure(gap, figure=figure, figsize=figsize)


@dataclass(frozen=True)
class Motion:
    """A simulated time response ready to animate: the history, interpolants of Xs and Xu, the drawing scale."""

    history: TimeHistory
    splines: tuple  # CubicHermiteSpline of Xs and Xu
    scale: float  # drawing units per static tire deflection
    ylim: tuple  # (low, high) of the axes
    road_bottom: float


@dataclass(frozen=True)
class AnimationFrame:
    motion: Motion
    r: float
    y0: float
    alpha: float
    frame: int
    state: dict  # :meth:`QuarterCarAnimation.state_at` of the frame


class QuarterCarAnimation(LiveFigure):
    """The quarter car of Fig. 1 moving through a time response: ``update(frame=k)`` shows one instant.

    Displacements are drawn to one scale (``scale`` drawing units per static tire
    deflection δ, shown by a scale bar); sizes of masses and springs are not to scale. The
    wheel leaves the road exactly when Xt > 1: the tire spring is then at its free length
    and the gap is (Xt − 1) δ. The parameters are those of :func:`quarter_car_animation`.
    """

    number = 0
    name = "quarter_car_animation"

    _ROAD, _TIRE_LEN, _WHEEL_H, _SUSP_LEN, _BODY_H = (
        ModelFigure._ROAD,
        ModelFigure._TIRE_LEN,
        ModelFigure._WHEEL_H,
        ModelFigure._SUSP_LEN,
        ModelFigure._BODY_H,
    )
    _XLIM = (-1.35, 1.45)
    _WAVELENGTH = 4.0  # drawing units per road wavelength (longer than the view, so the wave reads as a gentle road)

    def __init__(
        self,
        suspension: Suspension,
        r: float,
        *,
        periods: float = 4,
        initial: str = "steady",
        frames_per_period: int = 36,
        scale: float | None = None,
        figure: Figure | None = None,
        figsize=(4.2, 5.6),
    ):
        check_instance("suspension", suspension, Suspension)
        self.periods = check_periods(periods)
        self.initial = check_initial(initial)
        self.frames_per_period = check_integer("frames_per_period", frames_per_period, 2)
        self._fixed_scale = None if scale is None else check_real("scale", scale, lower=0.0, inclusive=False)
        self.n_frames = int(round(self.periods * self.frames_per_period)) + 1
        params = dict(alpha=suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0, r=r, frame=0)
        super().__init__(params, figure=figure, figsize=figsize)

    # -- parameters and data
    def _checked(self, params):
        car = checked_car(params)
        frame = check_integer("frame", params["frame"], 0, self.n_frames - 1)
        return {"alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0, "r": check_r_positive(params["r"]), "frame": frame}

    def _compute(self, params) -> AnimationFrame:
        previous = self.data
        car = checked_car(params)
        # Moving only the frame reuses the simulation.
        if previous is not None and previous.motion.history.response.car == car and previous.r == params["r"]:
            motion = previous.motion
        else:
            motion = self._motion(time_history(car, params["r"], periods=self.periods, initial=self.initial))
        return AnimationFrame(motion, params["r"], car.y0, car.alpha, params["frame"], self._state(motion, params["r"], params["frame"]))

    def _motion(self, hist: TimeHistory) -> Motion:
        resp = hist.response
        from scipy.interpolate import CubicHermiteSpline  # here: scipy.interpolate costs half a second of every import

        splines = (CubicHermiteSpline(resp.t, resp.xs, resp.vs), CubicHermiteSpline(resp.t, resp.xu, resp.vu))
        s = self._choose_scale(resp)
        low = self._ROAD + s * float(resp.y.min()) - 0.45
        high = self._ROAD + 0.03 + self._TIRE_LEN + self._WHEEL_H + self._SUSP_LEN + self._BODY_H + s * max(float(resp.xs.max()), 0.0) + 0.25
        return Motion(hist, splines, s, (low, high), low + 0.05)

    def _choose_scale(self, resp) -> float:
        if self._fixed_scale is not None:
            return self._fixed_scale
        # As large as possible up to 0.3 units per δ, while the tire keeps >= 0.25 units
        # and the suspension >= 0.35 units of length at the extremes of this response.
        limits = [0.3]
        if resp.xt.min() < 0:
            limits.append((self._TIRE_LEN - 0.25) / -resp.xt.min())
        spread = np.abs(resp.xs - resp.xu).max()
        if spread > 0:
            limits.append((self._SUSP_LEN - 0.35) / spread)
        return float(min(limits))

    def _time(self, motion: Motion, r: float, frame: int) -> float:
        return float(motion.history.response.t[0]) + frame * (2 * np.pi / r) / self.frames_per_period

    def _state(self, motion: Motion, r: float, frame: int) -> dict[str, float]:
        resp = motion.history.response
        tau = min(self._time(motion, r, frame), float(resp.t[-1]))
        xs, xu = (float(spline(tau)) for spline in motion.splines)
        y = resp.car.y0 * float(np.cos(resp.r * tau))
        xt = xu - y
        return {"tau": tau, "xs": xs, "xu": xu, "y": y, "xt": xt, "tire_force": resp.car.alpha**2 * max(0.0, 1.0 - xt)}

    # -- queries
    @property
    def history(self) -> TimeHistory:
        """The time response being animated."""
        return self.data.motion.history

    @property
    def scale(self) -> float:
        """Drawing units per static tire deflection δ."""
        return self.data.motion.scale

    def time_of(self, frame: int) -> float:
        """Nondimensional time τ of a frame (frames are uniform, ``frames_per_period`` per forcing period)."""
        return self._time(self.data.motion, self.data.r, frame)

    def state_at(self, frame: int) -> dict[str, float]:
        """Xs, Xu, Y, Xt and the tire force at a frame.

        Between the response's samples, Xs and Xu are cubic Hermite interpolants of the
        displacements and velocities (error ~1e-8 δ; switch instants are samples, so no
        interval straddles a kink); the road is exact.
        """
        return self._state(self.data.motion, self.data.r, frame)

    # -- drawing
    def _build(self) -> None:
        ax = self.figure.add_subplot()
        ax.set_xlim(*self._XLIM)
        ax.set_aspect("equal")  # one scale for x and y, so the drawing is not distorted
        ax.axis("off")
        a = self.artists
        a["road_fill"] = Polygon(np.zeros((3, 2)), closed=True, facecolor="0.88", edgecolor="0.55", hatch="////", lw=0)
        ax.add_patch(a["road_fill"])
        a["road"] = ax.plot([], [], color="0.25", lw=1.5)[0]
        a["road_rest"] = ax.axhline(self._ROAD, color="0.6", lw=0.7, ls=":", zorder=0.5)
        a["car"] = _car_parts(ax, self._WHEEL_H, self._BODY_H)
        a["scale_bar"] = ax.plot([], [], color="k", lw=2.0, solid_capstyle="butt")[0]
        a["scale_label"] = ax.text(0, 0, "", fontsize=8, va="center", ha="left")
        a["clock"] = ax.text(0.0, 1.01, "", transform=ax.transAxes, fontsize=9, va="bottom", ha="left", family="monospace")
        a["note"] = ax.text(
            0.0,
            -0.01,
            "displacements to scale (bar = 1 δ);\nsizes of masses and springs not to scale",
            transform=ax.transAxes,
            fontsize=7.5,
            va="top",
            ha="left",
            color="0.3",
        )

    def _draw(self, d: AnimationFrame) -> None:
        st, m = d.state, d.motion
        s, a, parts = m.scale, self.artists, self.artists["car"]
        r, y0 = d.r, d.y0
        self.ax.set_ylim(*m.ylim)
        # The road profile passes under the wheel: the point x ahead of it arrives after x / speed.
        speed = self._WAVELENGTH * r / (2 * np.pi)
        x = np.linspace(*self._XLIM, 160)
        road_y = self._ROAD + s * y0 * np.cos(r * (st["tau"] + x / speed))
        a["road"].set_data(x, road_y)
        a["road_fill"].set_xy(np.column_stack([np.r_[x, x[::-1]], np.r_[road_y, np.full_like(x, m.road_bottom)]]))
        road_top = self._ROAD + s * st["y"] + 0.03  # the tire's contact point (0.03: the road line's width, as in Fig. 1)
        wheel_bottom = self._ROAD + 0.03 + self._TIRE_LEN + s * st["xu"]
        in_contact = st["xt"] <= 1.0
        # In contact the tire spring is compressed by (1 - Xt) δ; in flight it has its free length TIRE_LEN + δ.
        tire_bottom = road_top if in_contact else wheel_bottom - self._TIRE_LEN - s
        body_bottom = self._ROAD + 0.03 + self._TIRE_LEN + self._WHEEL_H + self._SUSP_LEN + s * st["xs"]
        _place_car(
            parts,
            road_top,
            tire_bottom,
            wheel_bottom,
            body_bottom,
            self._WHEEL_H,
            self._BODY_H,
            in_contact=in_contact,
            show_gap=not in_contact,
            gap_x=0.0,
            gap_label_x=0.12,
        )
        if not in_contact:
            parts["gap_label"].set_text(f"gap {st['xt'] - 1:.2f} δ")
        x_bar, y_bar = self._XLIM[0] + 0.05, m.road_bottom + 0.12
        a["scale_bar"].set_data([x_bar, x_bar], [y_bar, y_bar + s])
        a["scale_label"].set_position((x_bar + 0.06, y_bar + s / 2))
        a["scale_label"].set_text("1 δ")
        state = f"IN FLIGHT, gap {st['xt'] - 1:.3f} δ" if not in_contact else f"in contact, force {st['tire_force'] / d.alpha**2:.2f} × static"
        a["clock"].set_text(f"τ = {st['tau']:7.3f}  ({st['tau'] * r / (2 * np.pi):5.2f} T)\nr = {r:g}: {state}")

    def to_animation(self, interval: float = 60, frames: Sequence[int] | None = None):
        """A :class:`matplotlib.animation.FuncAnimation` over the frames (for ``to_jshtml`` or saving).

        Not cheap: ``to_jshtml()`` of the default 145 frames takes seconds and ~5 MB of PNGs;
        in a notebook the ipywidgets player of :func:`qcsep.widgets.quarter_car_player` is lighter.
        """
        from matplotlib.animation import FuncAnimation

        frames = range(self.n_frames) if frames is None else frames
        return FuncAnimation(self.figure, lambda k: self.update(frame=int(k)) and [], frames=frames, interval=interval, blit=False)


def quarter_car_animation(
    suspension: Suspension | None = None,
    r: float = 6.0,
    *,
    periods: float = 4,
    initial: str = "steady",
    frames_per_period: int = 36,
    scale: float | None = None,
    figure: Figure | None = None,
    figsize=(4.2, 5.6),
) -> QuarterCarAnimation:
    """The quarter car (drawn as in Fig. 1) moving through the time response of :func:`time_history`.

    ``update(frame=k)`` moves body, wheel and road to frame k (τ = k T / frames_per_period
    from the window's start); ``update(alpha=, eps=, xi=, y0=, r=)`` re-simulates. All
    displacements share one scale, shown by a bar of one static tire deflection δ; the
    wheel is drawn off the road exactly when Xt > 1, with the gap (Xt − 1) δ.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car.
    r : float, default 6
        Frequency ratio, > 0.
    periods : float, default 4
        Window in forcing periods, > 0.
    initial : {"steady", "rest", "linear"}, default "steady"
        As for :func:`time_history`.
    frames_per_period : int, default 36
        Frames per forcing period, >= 2.
    scale : float, optional
        Drawing units per δ; default the largest up to 0.3 that keeps springs visible.
    figure, figsize
        As for :func:`time_response_figure`.

    Returns
    -------
    QuarterCarAnimation
        ``n_frames``, ``update(frame=, alpha=, eps=, xi=, y0=, r=)``, ``to_animation()``.

    Examples
    --------
    >>> anim = quarter_car_animation(r=6.0, periods=1)
    >>> anim.n_frames
    37
    >>> flying = [k for k in range(anim.n_frames) if anim.state_at(k)["xt"] > 1]
    >>> anim.update(frame=flying[0]).artists["car"]["gap_arrow"].get_visible()
    True
    """
    car = Suspension(**paper.FIG2) if suspension is None else suspension
    return QuarterCarAnimation(
        car, r, periods=periods, initial=initial, frames_per_period=frames_per_period, scale=scale, figure=figure, figsize=figsize
    )
