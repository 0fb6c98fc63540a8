"""Time responses of the switching model (qcsep.switching.responses): histories, and the two-way-spring misconception."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from qcsep import linear, paper
from qcsep.switching import responses as nonlinear
from qcsep._validate import check_instance, check_integer, check_parameter
from qcsep.switching.responses import Response
from qcsep.plots._artists import _flight_rects, _runs, _separation_collection
from qcsep.plots.live_figure import LiveFigure, checked_car, paper_car, part_params
from qcsep.plots._style import CONTACT_COLOR, OKABE_ITO, SEPARATION_EDGE, SEPARATION_FILL, SEPARATION_HATCH, THRESHOLD_LABEL, _params_text, _tint
from qcsep.suspension import PART_DEFAULTS, Suspension
from qcsep.switching.time_history import TimeHistory, check_initial, check_periods, check_r_positive, time_history

TAU_LABEL = r"nondimensional time $\tau = \omega_s t$"
DISPLACEMENT_LABEL = "displacement\n(static tire deflections δ)"
TIRE_FORCE_LABEL = "tire force α² max(0, 1 − Xt)\n(nondimensional; static load = α²)"
FLIGHT_LABEL = "in flight (tire off the road, force 0)"
_INITIAL_TEXT = {
    "steady": "steady state of the switching model",
    "rest": "from rest (static equilibrium at τ = 0)",
    "linear": "from the linear steady state at τ = 0",
    "given": "as simulated",
}


def _time_params_text(car: Suspension, r: float) -> str:
    return _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0) + f",  r = {r:g}"


@dataclass(frozen=True)
class TimeResponseData:
    car: Suspension
    r: float
    history: TimeHistory
    first_separation: float | None  # the first separation point of eq. (5), if any
    min_tire_force: float
    lift_offs: np.ndarray
    touch_downs: np.ndarray
    bump_stop_hits: np.ndarray


class TimeResponseFigure(LiveFigure):
    """Time histories of the switching model: Xs, Xu, Y, Xt (top), tire force (bottom), flights shaded.

    ``update(alpha=, eps=, xi=, y0=, r=)`` and the part fields (``tyre_damping=``, ``bump_stop_gap=``,
    ``bump_stop_stiffness=``, ``rebound_ratio=``, see :class:`Suspension`) re-simulate; :attr:`history` holds the result. The
    parameters are those of :func:`time_response_figure`.
    """

    number = 0  # not a figure of the paper (its section 4 mentions time responses)
    name = "time_response"

    _STYLE = {
        "road": dict(color="0.45", lw=1.3, ls="-", label="road Y = Y₀ cos rτ"),
        "xu": dict(color=OKABE_ITO["vermillion"], lw=1.5, ls="-", label="wheel Xu (unsprung mass)"),
        "xs": dict(color=OKABE_ITO["blue"], lw=1.5, ls="-.", label="body Xs (sprung mass)"),
        "xt": dict(color="k", lw=2.0, ls="--", label="relative tire displacement Xt = Xu − Y"),
    }

    def __init__(
        self,
        suspension: Suspension,
        r: float,
        *,
        periods: float = 4,
        initial: str = "steady",
        samples_per_period: int = 128,
        figure: Figure | None = None,
        figsize=(9.5, 5.6),
        title: bool | str = True,
        history: TimeHistory | None = None,
    ):
        check_instance("suspension", suspension, Suspension)
        # A history computed already (a result's .plot()) is drawn as long as the car and r are its own.
        self._given = None if history is None else check_instance("history", history, TimeHistory)
        self.periods = check_periods(periods)
        self.initial = check_initial(initial)
        self.samples_per_period = check_integer("samples_per_period", samples_per_period, 8)
        title = check_instance("title", title, (bool, str), "True for the default title, False for none, or a text")
        self._title = "time response of the switching quarter car" if title is True else (title or "")
        params = dict(alpha=suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0, r=r, **part_params(suspension))
        super().__init__(params, figure=figure, figsize=figsize)

    def _checked(self, params):
        car = checked_car(params)  # checks the part fields too; their values are kept as given (a slider's gap)
        parts = {name: float(params[name]) for name in PART_DEFAULTS}
        return {"alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0, "r": check_r_positive(params["r"]), **parts}

    def _compute(self, params) -> TimeResponseData:
        car = checked_car(params)
        given = self._given
        if given is not None and given.response.car == car and given.response.r == params["r"]:
            hist = given
        else:
            hist = time_history(car, params["r"], periods=self.periods, initial=self.initial, samples_per_period=self.samples_per_period)
        resp = hist.response
        points = linear.separation_points(paper_car(car))  # eq. (5): the paper's car, whatever its parts
        # Exact on a steady orbit (its extremes are solved for), else the sampled minimum.
        exact = hist.start == "steady" and hist.steady is not None and hist.steady.converged
        fmin = float(hist.steady.min_tire_force) if exact else float(resp.tire_force.min())
        ups = np.array([ev.time for ev in resp.events if ev.kind == "lift-off"])
        downs = np.array([ev.time for ev in resp.events if ev.kind == "touch-down"])
        hits = np.array([ev.time for ev in resp.events if ev.kind == "bump stop on"])
        return TimeResponseData(car, params["r"], hist, float(points[0]) if points.size else None, fmin, ups, downs, hits)

    # --- queries
    @property
    def history(self) -> TimeHistory:
        """The time response drawn."""
        return self.data.history

    def suspension(self) -> Suspension:
        """The car currently drawn."""
        return self.data.car

    def flight_intervals(self) -> list[tuple[float, float]]:
        """The (start, end) times of the shaded flight intervals."""
        return self.data.history.flight_intervals()

    def min_tire_force(self) -> float:
        """Smallest tire force of the window: exact on a steady orbit (its extremes are solved for), else the sampled minimum."""
        return self.data.min_tire_force

    def summary(self) -> str:
        d = self.data
        hist, resp, r = d.history, d.history.response, d.r
        if not resp.events and bool(resp.contact.all()):
            fmin = d.min_tire_force
            text = f"r = {r:.3f}: in contact (min tire force {fmin:.4f} = {fmin / d.car.alpha**2:.3f} × static load)"
        else:
            ups = d.lift_offs
            shown = ", ".join(f"{u:.3f}" for u in ups[:4]) + (", ..." if len(ups) > 4 else "")
            text = f"r = {r:.3f}: flight fraction {resp.flight_fraction:.4f}, lift-off at τ = {shown or 'none (starts in flight)'}"
        if hist.start == "steady" and hist.steady is not None and hist.steady.converged:
            text += f"; steady orbit of period {hist.steady.period_multiple} T"
        elif hist.start != "steady":
            text += f"; {_INITIAL_TEXT[hist.start]}"
        if hist.note:
            text += f" ({hist.note})"
        return text

    def _summary_box(self, d: TimeResponseData) -> str:
        resp, s, fmin, steady = d.history.response, d.first_separation, d.min_tire_force, d.history.steady
        lines = [
            f"r = {resp.r:.3f}; first S at r = {s:.3f}" if s is not None else f"r = {resp.r:.3f}; no separation point",
            f"flight fraction   {resp.flight_fraction:.4f}",
            f"min tire force    {fmin:.3f}",
            f"  = {fmin / d.car.alpha**2:.3f} x static load",
            "first lift-off    " + (f"τ = {d.lift_offs[0]:.4f}" if d.lift_offs.size else "none"),
        ]
        if steady is None:
            lines.append("simulated response (no steady-state search)")
        elif d.history.start == "steady":
            lines.append(f"period {steady.period_multiple} x T (T = 2π/r)" if steady.converged else "no periodic steady state")
        else:
            lines.append(f"steady state later: flight {steady.flight_fraction:.4f}" if steady.converged else "steady state later: none found")
        return "\n".join(lines)

    # --- drawing
    def _build(self) -> None:
        # A wider margin: the legend and the box outside the axes must fit at any dpi (glyph widths vary with hinting).
        self.figure.get_layout_engine().set(w_pad=0.2)
        top, bottom = self.figure.subplots(2, 1, sharex=True, gridspec_kw=dict(height_ratios=[2.0, 1.2]))
        self.ax_force = bottom
        a = self.artists
        for ax in (top, bottom):
            ax.grid(True, color="0.85", lw=0.6)
            ax.set_axisbelow(True)
        a["flight_zone"] = _separation_collection(top, transform=top.get_xaxis_transform())
        a["flight_zone_force"] = _separation_collection(bottom, transform=bottom.get_xaxis_transform())
        a["threshold"] = top.axhline(1.0, color="0.35", ls=":", lw=1.2, zorder=2, label="Xt = 1: tire force reaches zero")
        for key in ("road", "xu", "xs", "xt"):
            a[key] = top.plot([], [], zorder=3, **self._STYLE[key])[0]
        a["lift_off"] = top.plot(
            [], [], ls="none", marker="^", ms=8, mfc=OKABE_ITO["vermillion"], mec="k", zorder=6, label="lift-off (Xt rises through 1)"
        )[0]
        a["touch_down"] = top.plot(
            [], [], ls="none", marker="v", ms=8, mfc="white", mec="k", mew=1.4, zorder=6, label="touch-down (Xt falls through 1)"
        )[0]
        # Explained in the title, not the legend: one more entry would push the legend beside the axes into the box.
        a["bump_stop"] = top.plot([], [], ls="none", marker="s", ms=7, mfc=OKABE_ITO["bluish_green"], mec="k", zorder=6, label="_bump stop hit")[0]
        a["tire_force"] = bottom.plot([], [], color="k", lw=1.6, zorder=3, label="tire force α² max(0, 1 − Xt)")[0]
        a["zero_force"] = bottom.axhline(0.0, color="0.2", lw=1.0, zorder=2)
        a["static_load"] = bottom.axhline(
            np.nan, color=OKABE_ITO["bluish_green"], ls="--", lw=1.2, zorder=2, label="static load α² (the car's weight)"
        )
        a["lift_off_force"] = bottom.plot([], [], ls="none", marker="^", ms=7, mfc=OKABE_ITO["vermillion"], mec="k", zorder=6)[0]
        a["touch_down_force"] = bottom.plot([], [], ls="none", marker="v", ms=7, mfc="white", mec="k", mew=1.4, zorder=6)[0]
        a["summary"] = bottom.text(
            1.02,
            1.0,
            "\n" * 5 + " " * 34,
            transform=bottom.transAxes,
            ha="left",
            va="top",
            fontsize=8.5,
            family="monospace",
            bbox=dict(boxstyle="round,pad=0.4", fc="white", ec="0.5"),
        )
        top.set_ylabel(DISPLACEMENT_LABEL)
        bottom.set_ylabel(TIRE_FORCE_LABEL, fontsize=9)
        bottom.set_xlabel(TAU_LABEL)
        flight_patch = Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label=FLIGHT_LABEL)
        self._legend(
            [a["road"], a["xu"], a["xs"], a["xt"], a["threshold"], a["tire_force"], a["static_load"], flight_patch, a["lift_off"], a["touch_down"]],
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            fontsize=8,
        )

    def _draw(self, d: TimeResponseData) -> None:
        resp, a = d.history.response, self.artists
        t = resp.t
        a["road"].set_data(t, resp.y)
        a["xu"].set_data(t, resp.xu)
        a["xs"].set_data(t, resp.xs)
        a["xt"].set_data(t, resp.xt)
        a["tire_force"].set_data(t, resp.tire_force)
        rects = _flight_rects(d.history.flight_intervals())
        a["flight_zone"].set_verts(rects)
        a["flight_zone_force"].set_verts(rects)
        # The force is 0 at a lift-off or touch-down; Xt is 1 there for an undamped tyre, and is read at the switch
        # instants (which the time grid contains) for a damped one, whose force reaches 0 before Xt reaches 1.
        tyre_switch_xt = (lambda times: np.interp(times, t, resp.xt)) if d.car.tyre_damping > 0 else np.ones_like
        a["lift_off"].set_data(d.lift_offs, tyre_switch_xt(d.lift_offs))
        a["touch_down"].set_data(d.touch_downs, tyre_switch_xt(d.touch_downs))
        a["bump_stop"].set_data(d.bump_stop_hits, np.interp(d.bump_stop_hits, t, resp.xt))
        a["lift_off_force"].set_data(d.lift_offs, np.zeros_like(d.lift_offs))
        a["touch_down_force"].set_data(d.touch_downs, np.zeros_like(d.touch_downs))
        a2 = d.car.alpha**2
        a["static_load"].set_ydata([a2, a2])
        top, bottom = self.ax, self.ax_force
        top.set_xlim(float(t[0]), float(t[-1]))
        lo = float(min(resp.xs.min(), resp.xu.min(), resp.y.min(), resp.xt.min(), 0.0))
        hi = float(max(resp.xs.max(), resp.xu.max(), resp.y.max(), resp.xt.max(), 1.0))
        pad = 0.08 * (hi - lo)
        top.set_ylim(lo - pad, hi + pad)
        fmax = float(max(resp.tire_force.max(), a2))
        bottom.set_ylim(-0.06 * fmax, 1.12 * fmax)
        a["summary"].set_text(self._summary_box(d))
        if self._title:
            hits = f";  ■ bump stop hits: {d.bump_stop_hits.size / self.periods:g} per period" if d.bump_stop_hits.size else ""
            top.set_title(f"{self._title}, {_INITIAL_TEXT[d.history.start]}\n{_time_params_text(d.car, d.r)}{hits}", fontsize=10)


def time_response_figure(
    suspension: Suspension | None = None,
    *,
    r: float = 6.0,
    periods: float = 4,
    initial: str = "steady",
    samples_per_period: int = 128,
    title: bool | str = True,
    figure: Figure | None = None,
    figsize=(9.5, 5.6),
    history: TimeHistory | None = None,
) -> TimeResponseFigure:
    """Time histories of the switching quarter car over a few forcing periods (:func:`qcsep.switching.responses.simulate`).

    Top: body Xs, wheel Xu, road Y and the relative tire displacement Xt = Xu − Y with the
    line Xt = 1; bottom: the tire force α² max(0, 1 − Xt) with 0 and the static load α².
    Flight intervals (between a lift-off and the next touch-down) are shaded orange and
    hatched in both panels, lift-offs (▲) and touch-downs (▽) marked; a box gives the flight
    fraction, the minimum tire force and the period multiple of the steady state.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car, (alpha, eps, xi) = (6, 4, 0.4).
    r : float, default 6
        Frequency ratio ω/ω_s (angular), > 0.
    periods : float, default 4
        Window in forcing periods T = 2π/r.
    initial : {"steady", "rest", "linear"}, default "steady"
        See :func:`time_history`: the switching model's steady state, the start-up from
        rest, or the start from the linear steady state.
    samples_per_period : int, default 128
        Output samples per forcing period, >= 8.
    title : bool or str, default True
        False for none, or a replacement for "time response of the switching quarter car".
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into (the widgets pass an ipympl one).
    figsize : (float, float)
        Size in inches of a new figure.
    history : TimeHistory, optional
        A computed :func:`time_history` of this car and r to draw instead of simulating
        (``Response.plot()`` and ``SteadyState.plot()`` pass one); another car or r is simulated as usual.

    Returns
    -------
    TimeResponseFigure
        ``update(alpha=, eps=, xi=, y0=, r=)`` and the suspension's part fields (the switching model takes
        them; the first separation point in the box is eq. (5)'s, the paper's car).

    Examples
    --------
    >>> fig = time_response_figure(r=4.0)  # below S = 4.39574: the linear response, in contact
    >>> fig.flight_intervals()
    []
    >>> print(fig.update(r=6.0).summary())  # doctest: +ELLIPSIS
    r = 6.000: flight fraction 0.3845, lift-off at τ = 0.208, 1.255, 2.302, 3.349; steady orbit of period 1 T
    """
    car = Suspension(**paper.FIG2) if suspension is None else suspension
    return TimeResponseFigure(
        car, r, periods=periods, initial=initial, samples_per_period=samples_per_period, figure=figure, figsize=figsize, title=title, history=history
    )


# --------------------------------------------------------------------------------------
# The two-way-spring misconception (notebook 11)


@dataclass(frozen=True)
class TwoWaySpringData:
    car: Suspension
    r: float
    response: Response  # the switching model on its steady orbit
    t: np.ndarray  # time in forcing periods
    lin_xt: np.ndarray  # Xt of the in-contact linear steady state
    flights: list  # (start, end) of each flight, in forcing periods


class TwoWaySpringFigure(LiveFigure):
    """The misconception of a two-way tire spring: the linear tire force goes negative, the real one stops at 0.

    ``update(alpha=, eps=, xi=, r=)``; the parameters are those of :func:`two_way_spring_figure`.
    """

    name = "two_way_spring"

    def __init__(self, alpha=6.0, eps=4.0, xi=0.4, r=6.0, *, periods=3, figure=None, figsize=(7.5, 6.0)):
        self.periods = check_integer("periods", periods, 1)
        super().__init__(dict(alpha=alpha, eps=eps, xi=xi, r=r), figure=figure, figsize=figsize)

    def _checked(self, params):
        out = {k: check_parameter(k, v) for k, v in params.items() if k != "r"}
        out["r"] = check_r_positive(params["r"])
        return out

    def _compute(self, params) -> TwoWaySpringData:
        car = Suspension(params["alpha"], params["eps"], params["xi"])
        r = params["r"]
        steady = nonlinear.steady_state(car, r)
        resp = nonlinear.simulate(car, r, periods=self.periods, initial=steady.state, samples_per_period=256)
        period = 2.0 * np.pi / r
        # Xt(t) of the in-contact linear steady state under Y = y0 cos(r t).
        _, zu = linear.steady_state_amplitudes(car, r)
        lin_xt = np.real((zu - car.y0) * np.exp(1j * r * resp.t))
        flights = [(lo / period, hi / period) for lo, hi in resp.flight_intervals]
        return TwoWaySpringData(car, r, resp, resp.t / period, lin_xt, flights)

    @property
    def response(self) -> Response:
        """The simulated :class:`qcsep.Response` drawn."""
        return self.data.response

    def flight_intervals(self) -> list[tuple[float, float]]:
        """The shaded (start, end) of each flight, in forcing periods."""
        return self.data.flights

    def summary(self) -> str:
        d = self.data
        return (
            f"linear tire force min {float(np.min(1.0 - d.lin_xt)):.4f} (a pull), unilateral min {float(d.response.tire_force.min()):.4f}; "
            f"flight fraction {d.response.flight_fraction:.4f}"
        )

    def _build(self) -> None:
        ax_f, ax_x = self.figure.subplots(2, 1, sharex=True)
        a = self.artists
        if self.figure.get_figheight() >= 5.0:
            ax_f.set_ylabel("tire force / static wheel load\n" r"$F_t / (m_s + m_u) g = 1 - X_t$ in contact")
            ax_x.set_ylabel("relative tire displacement\n" r"$X_t = X_u - Y$ (static tire deflections)")
        else:  # a short figure (a 16:9 slide): the two-line labels would run into each other
            ax_f.set_ylabel(r"tire force $F_t / (m_s + m_u) g$")
            ax_x.set_ylabel(r"$X_t = X_u - Y$ (static deflections)")
        ax_x.set_xlabel(r"time $t / T$ (forcing periods, $T = 2\pi / r$)")
        for ax in (ax_f, ax_x):
            ax.grid(True, color="0.92")
            a.setdefault("flight", []).append(_separation_collection(ax, transform=ax.get_xaxis_transform()))
        ax_f.axhline(0.0, color="k", lw=1.0, zorder=2)
        ax_f.axhline(1.0, color="0.5", lw=0.8, ls=(0, (1, 2)), zorder=1)
        a["force_linear"] = ax_f.plot(
            [], [], color=OKABE_ITO["vermillion"], ls="--", lw=1.8, zorder=3, label="two-way spring (linear): pulls the wheel down"
        )[0]
        a["force_negative"] = PolyCollection(
            [], facecolors=[_tint(OKABE_ITO["vermillion"], 0.35)], linewidths=0.0, zorder=2.5, label="the pull a real tire cannot give"
        )
        ax_f.add_collection(a["force_negative"], autolim=False)
        a["force_true"] = ax_f.plot([], [], color=CONTACT_COLOR, lw=2.2, zorder=4, label="unilateral tire (simulate): never below 0")[0]
        flight_patch = Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label="tire in the air (simulated)")
        # The curves fill both axes (periodic motion): the legends go beside them, where they hide nothing.
        beside = dict(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5, framealpha=0.92)
        self._legend([a["force_linear"], a["force_negative"], a["force_true"], flight_patch], **beside)
        ax_x.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=THRESHOLD_LABEL)
        a["xt_linear"] = ax_x.plot([], [], color=OKABE_ITO["vermillion"], ls="--", lw=1.8, zorder=3, label="linear model")[0]
        a["xt_true"] = ax_x.plot([], [], color=CONTACT_COLOR, lw=2.2, zorder=4, label="switching model")[0]
        self._legend([a["xt_linear"], a["xt_true"], ax_x.get_lines()[0]], ax=ax_x, **beside)

    def _draw(self, d: TwoWaySpringData) -> None:
        car, resp, t, a = d.car, d.response, d.t, self.artists
        lin_force = 1.0 - d.lin_xt
        a["force_linear"].set_data(t, lin_force)
        a["force_true"].set_data(t, resp.tire_force / car.alpha**2)
        ax_f, ax_x = self.figure.axes[:2]
        pulls = []
        for s, e in _runs(lin_force < 0):
            x, y = t[s:e], lin_force[s:e]
            pulls.append(np.column_stack([np.r_[x[0], x, x[-1]], np.r_[0.0, y, 0.0]]))
        a["force_negative"].set_verts(pulls)
        a["xt_linear"].set_data(t, d.lin_xt)
        a["xt_true"].set_data(t, resp.xt)
        for coll in a["flight"]:
            coll.set_verts(_flight_rects(d.flights))
        ax_f.set_xlim(0.0, self.periods)
        lo = min(float(lin_force.min()), 0.0)
        ax_f.set_ylim(lo - 0.1 * (2.0 - lo), max(2.0, float(lin_force.max()) * 1.05, float(resp.tire_force.max() / car.alpha**2) * 1.05))
        ax_x.set_ylim(
            min(float(d.lin_xt.min()), float(resp.xt.min())) * 1.1 - 0.1, max(float(d.lin_xt.max()), float(resp.xt.max()), 1.0) * 1.15 + 0.1
        )
        ax_f.set_title(
            f"steady state at r = {d.r:g}, "
            + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)
            + f": in the air {100 * resp.flight_fraction:.0f} % of the time",
            fontsize=9.5,
            loc="left",
        )  # from the axes' left edge: wider than the axes, it runs on over the legends' column


def two_way_spring_figure(
    alpha: float = 6.0, eps: float = 4.0, xi: float = 0.4, r: float = 6.0, *, periods: int = 3, figure: Figure | None = None, figsize=(7.5, 6.0)
) -> TwoWaySpringFigure:
    """A linear (two-way) tire spring against the real, unilateral one, over a few steady periods.

    The linear model's tire force, relative to the static load, is 1 - Xt: beyond a
    separation point it dips below 0, i.e. the tire would *pull the wheel down* onto the
    road. The switching model (:func:`qcsep.simulate`, started on its steady orbit) has the
    force max(0, 1 - Xt): it stops at 0 and the wheel flies (shaded).

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1).
    r : float
        Frequency ratio, > 0.
    periods : int, default 3
        Forcing periods shown.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    TwoWaySpringFigure
        ``update(alpha=, eps=, xi=, r=)``; ``response`` is the simulated
        :class:`qcsep.Response`, ``flight_intervals()`` the shaded (start, end) in periods.

    Examples
    --------
    >>> fig = two_way_spring_figure()
    >>> bool(fig.artists["force_linear"].get_ydata().min() < 0 <= fig.response.tire_force.min())
    True
    """
    return TwoWaySpringFigure(alpha, eps, xi, r, periods=periods, figure=figure, figsize=figsize)
