"""What each suspension part does when it is switched on alone: the time response and the frequency sweep.

Both figures compare the paper's car with copies that differ by one part (a tyre damper, a bump stop, a damper
stiffer in rebound), computed by the exact switching engine (:func:`qcsep.switching.time_history`,
:func:`qcsep.frequency_sweep`). The parts change nothing while the car stays in contact and away from the stop
in the linear model's sense, so their effect is read off the nonlinear response.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from qcsep import linear
from qcsep.linear import tyre_damping
from qcsep.paper import FIGURE_PARAMETERS
from qcsep._validate import check_instance, check_integer, check_real
from qcsep.plots._artists import _flight_rects, _separation_collection
from qcsep.plots._style import OKABE_ITO, R_LABEL, SEPARATION_EDGE, SEPARATION_FILL, SEPARATION_HATCH, _params_text
from qcsep.plots.live_figure import LiveFigure, checked_car
from qcsep.suspension import PART_DEFAULTS, Suspension
from qcsep.switching import responses
from qcsep.switching.time_history import TimeHistory, check_periods, check_r_positive, time_history

#: Each part alone, at a typical size in the paper's units, for the Fig. 2 car (6, 4, 0.4) at r = 5 each of them acts: a strongly
#: damped tyre (passenger tyres are 0.004-0.02; 0.05 makes the effect visible), a bump stop one static tyre
#: deflection of compression away with five times the spring's stiffness, a damper 2.5 times harder in rebound.
TYPICAL_PARTS: dict[str, dict[str, float]] = {
    "tyre damper": {"tyre_damping": 0.05},
    "bump stop": {"bump_stop_gap": 1.0, "bump_stop_stiffness": 5.0},
    "rebound damping": {"rebound_ratio": 2.5},
}
PAPER_CASE = "paper's car"
XT_AXIS_LABEL = "Xt (static tyre deflections)"
TAU_AXIS_LABEL = r"nondimensional time $\tau = \omega_s t$"

#: How each switch event is marked: (legend text, marker, face colour, size).
EVENT_STYLE: dict[str, tuple[str, str, str, float]] = {
    "lift-off": ("lift-off (tyre force reaches 0)", "^", OKABE_ITO["vermillion"], 7.5),
    "touch-down": ("touch-down", "v", "white", 7.5),
    "tyre clears the road": ("tyre clears the road (damped tyre)", "D", OKABE_ITO["yellow"], 6.0),
    "bump stop on": ("bump stop hit (engages)", "s", OKABE_ITO["bluish_green"], 8.0),
    "bump stop off": ("bump stop releases", "s", "white", 6.5),
    "damper to rebound": ("damper turns to rebound", "o", OKABE_ITO["reddish_purple"], 6.0),
    "damper to bump": ("damper turns to bump", "o", "white", 6.0),
}
_CASE_COLORS = ("k", OKABE_ITO["blue"], OKABE_ITO["bluish_green"], OKABE_ITO["reddish_purple"], OKABE_ITO["orange"], OKABE_ITO["vermillion"])
_CASE_STYLES = ("-", "--", "-.", (0, (5, 1.5, 1, 1.5)), ":", (0, (8, 2)))


def check_parts(parts) -> dict[str, dict[str, float]]:
    """``{label: {part field: value}}`` with 1 to 5 entries, each a valid set of :class:`Suspension` part fields.

    Examples
    --------
    >>> check_parts({"stop": {"bump_stop_gap": 1, "bump_stop_stiffness": 5}})
    {'stop': {'bump_stop_gap': 1.0, 'bump_stop_stiffness': 5.0}}
    >>> check_parts({"soft": {"xi": 0.2}})
    Traceback (most recent call last):
    ...
    ValueError: parts['soft'] may set only tyre_damping, bump_stop_gap, bump_stop_stiffness, rebound_ratio; got ['xi']
    """
    check_instance("parts", parts, Mapping, "pass {label: {part field: value}}, e.g. qcsep.plots.parts_response.TYPICAL_PARTS")
    if not 1 <= len(parts) <= len(_CASE_COLORS) - 1:
        raise ValueError(f"parts must hold 1 to {len(_CASE_COLORS) - 1} cases; got {len(parts)}")
    out = {}
    for label, fields in parts.items():
        check_instance(f"parts[{label!r}]", fields, Mapping, "a dict of part fields")
        unknown = sorted(set(fields) - set(PART_DEFAULTS))
        if unknown:
            raise ValueError(f"parts[{label!r}] may set only {', '.join(PART_DEFAULTS)}; got {unknown}")
        car = Suspension(6.0, 4.0, 0.4, **fields)  # validates each value with the car's own rules
        out[str(label)] = {name: getattr(car, name) for name in fields}
    return out


def _cases(car: Suspension, parts: dict[str, dict[str, float]]) -> dict[str, Suspension]:
    return {PAPER_CASE: car, **{label: car.replace(**fields) for label, fields in parts.items()}}


def _part_text(label: str, fields: Mapping[str, float]) -> str:
    symbols = {"tyre_damping": "η_t", "bump_stop_gap": "gap", "bump_stop_stiffness": "κ", "rebound_ratio": "ρ"}
    return f"{label} ({', '.join(f'{symbols[k]} = {v:g}' for k, v in fields.items())})" if fields else label


def _events(history: TimeHistory) -> dict[str, np.ndarray]:
    resp = history.response
    return {kind: np.array([ev.time for ev in resp.events if ev.kind == kind]) for kind in EVENT_STYLE}


@dataclass(frozen=True)
class PartsResponseData:
    car: Suspension
    r: float
    histories: dict  # case label -> TimeHistory
    events: dict  # case label -> {event kind: times}


class PartsResponseFigure(LiveFigure):
    """Xt over a few forcing periods for the paper's car and for each part alone, one row each, every switch marked.

    ``update(alpha=, eps=, xi=, y0=, r=)``; the parameters are those of :func:`parts_response_figure`.
    """

    name = "parts_response"

    def __init__(self, car: Suspension, r: float, parts, *, periods: float = 3, samples_per_period: int = 160, figure=None, figsize=(10.0, 7.0)):
        check_instance("car", car, Suspension)
        if car.has_parts:
            raise ValueError(f"car must be the paper's car (each part is added to it alone); got the parts {car.parts}")
        self.parts = check_parts(parts)
        self.periods = check_periods(periods)
        self.samples_per_period = check_integer("samples_per_period", samples_per_period, 8)
        super().__init__(dict(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0, r=r), figure=figure, figsize=figsize)

    def _checked(self, params):
        car = checked_car(params)
        return {"alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0, "r": check_r_positive(params["r"])}

    def _compute(self, params) -> PartsResponseData:
        car, r = checked_car(params), params["r"]
        histories = {
            label: time_history(c, r, periods=self.periods, samples_per_period=self.samples_per_period)
            for label, c in _cases(car, self.parts).items()
        }
        return PartsResponseData(car, r, histories, {label: _events(h) for label, h in histories.items()})

    # --- queries
    def flight_fraction(self, case: str = PAPER_CASE) -> float:
        """Share of the window in flight for one case (``"paper's car"`` or a label of ``parts``)."""
        return float(self.data.histories[case].response.flight_fraction)

    def event_times(self, case: str, kind: str) -> np.ndarray:
        """The times of the switches of one kind (a key of :data:`EVENT_STYLE`) in the window of one case."""
        return self.data.events[case][kind]

    def events_per_period(self, case: str, kind: str) -> float:
        """How many switches of one kind happen per forcing period in the window of one case."""
        return len(self.event_times(case, kind)) / self.periods

    def summary(self) -> str:
        rows = []
        for label in self.data.histories:
            first = self.event_times(label, "lift-off")
            hits = self.events_per_period(label, "bump stop on")
            rows.append(
                f"{label}: flight fraction {self.flight_fraction(label):.4f}, first lift-off "
                + (f"τ = {first[0]:.4f}" if first.size else "none")
                + (f", bump-stop hits per period: {hits:g}" if hits else "")
            )
        return "\n".join(rows)

    # --- drawing
    def _build(self) -> None:
        n = 1 + len(self.parts)
        axes = self.figure.subplots(n, 1, sharex=True)
        a = self.artists
        a["rows"] = []
        for i, ax in enumerate(axes):
            ax.grid(True, color="0.88", lw=0.6)
            ax.set_axisbelow(True)
            row = {
                "flight": _separation_collection(ax, transform=ax.get_xaxis_transform()),
                "line": ax.plot([], [], color=_CASE_COLORS[i], ls=_CASE_STYLES[i], lw=1.7, zorder=3, label="Xt = Xu − Y")[0],
                "marks": {
                    kind: ax.plot([], [], ls="none", marker=m, ms=ms, mfc=fc, mec="k", mew=1.2, zorder=6, label=text)[0]
                    for kind, (text, m, fc, ms) in EVENT_STYLE.items()
                },
            }
            row["threshold"] = ax.axhline(1.0, color="0.35", ls=":", lw=1.1, zorder=2, label="Xt = 1 (undamped tyre: no force)")
            a["rows"].append(row)
        self.figure.supylabel(XT_AXIS_LABEL, fontsize=10)
        axes[-1].set_xlabel(TAU_AXIS_LABEL)
        first = a["rows"][0]
        # The legend's markers stand for every row: proxies outside the axes, listed while some row has that switch.
        a["event_keys"] = {
            kind: Line2D([], [], ls="none", marker=m, ms=ms, mfc=fc, mec="k", mew=1.2, label=text) for kind, (text, m, fc, ms) in EVENT_STYLE.items()
        }
        flight_patch = Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label="in flight (no tyre force)")
        # One legend for every row, beside the top axes: the markers mean the same in each row and cover no data there.
        self._legend(
            [first["threshold"], flight_patch, *a["event_keys"].values()], ax=axes[0], loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8
        )
        # Taller than the top row: kept out of the layout (which would open a gap under that row) in a right margin
        # of its own, as wide as the legend with every entry listed (its widest) at this figure's size.
        legend = axes[0].get_legend()
        legend.set_in_layout(False)
        width = legend.get_window_extent(self.figure.canvas.get_renderer()).width / self.figure.bbox.width
        self.figure.get_layout_engine().set(rect=(0.0, 0.0, 0.98 - width, 1.0))

    def _draw(self, d: PartsResponseData) -> None:
        lo, hi = 0.0, 1.0
        for row, (label, hist), ax in zip(self.artists["rows"], d.histories.items(), self.figure.axes):
            resp = hist.response
            row["line"].set_data(resp.t, resp.xt)
            row["flight"].set_verts(_flight_rects(hist.flight_intervals()))
            for kind, mark in row["marks"].items():
                times = d.events[label][kind]
                # At the switch instants, which the response's time grid contains, Xt is exact.
                mark.set_data(times, np.interp(times, resp.t, resp.xt))
            lo, hi = min(lo, float(resp.xt.min())), max(hi, float(resp.xt.max()))
            hits = len(d.events[label]["bump stop on"]) / self.periods
            text = _part_text(label, self.parts.get(label, {}))
            text += f": flight fraction {resp.flight_fraction:.3f}" + (f", bump-stop hits per period: {hits:g}" if hits else "")
            ax.set_title(text, loc="left", fontsize=9, pad=3)
        for kind, key in self.artists["event_keys"].items():
            drawn = any(d.events[label][kind].size for label in d.events)
            key.set_label(EVENT_STYLE[kind][0] if drawn else "_" + EVENT_STYLE[kind][0])
        pad = 0.1 * (hi - lo)
        for ax in self.figure.axes:
            ax.set_ylim(lo - pad, hi + pad)
        t = next(iter(d.histories.values())).response.t
        self.ax.set_xlim(float(t[0]), float(t[-1]))
        self.figure.suptitle(
            f"each suspension part alone, steady state of the switching model\n{_params_text(alpha=d.car.alpha, eps=d.car.eps, xi=d.car.xi, y0=d.car.y0)},  r = {d.r:g}",
            fontsize=9.5,
        )


def parts_response_figure(
    car: Suspension | None = None,
    *,
    r: float = 5.0,
    parts: Mapping[str, Mapping[str, float]] = TYPICAL_PARTS,
    periods: float = 3,
    samples_per_period: int = 160,
    figure: Figure | None = None,
    figsize=(10.0, 7.0),
) -> PartsResponseFigure:
    """The steady time response Xt of the paper's car and of the same car with one part added, one row per car.

    Each row shades the flights and marks every switch of the exact engine: lift-off (the tyre force reaches 0)
    and touch-down, a damped tyre clearing the road, the bump stop engaging (filled squares) and releasing, the
    damper changing between bump and rebound. Each row's title gives its flight fraction and its bump-stop hits
    per forcing period.

    Parameters
    ----------
    car : Suspension, optional
        The paper's car (no parts); default the Fig. 2 car (6, 4, 0.4).
    r : float, default 5
        Frequency ratio omega / omega_s, > 0 (at 5 each part of :data:`TYPICAL_PARTS` acts on the Fig. 2 car).
    parts : mapping, default :data:`TYPICAL_PARTS`
        ``{label: {part field: value}}``, 1 to 5 cases, each added alone to ``car``.
    periods : float, default 3
        Window in forcing periods 2 pi / r, > 0.
    samples_per_period : int, default 160
        Output samples per forcing period, >= 8.
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into.
    figsize : (float, float), default (10, 7)
        Inches.

    Returns
    -------
    PartsResponseFigure

    Examples
    --------
    >>> fig = parts_response_figure(r=5.0)
    >>> round(fig.flight_fraction(), 4), fig.events_per_period("bump stop", "bump stop on")
    (0.3292, 1.0)
    """
    return PartsResponseFigure(
        FIGURE_PARAMETERS["Fig. 2"] if car is None else car,
        r,
        parts,
        periods=periods,
        samples_per_period=samples_per_period,
        figure=figure,
        figsize=figsize,
    )


# --------------------------------------------------------------------------------------
# Where the wheel separates: the frequency sweep of each case


@dataclass(frozen=True)
class PartsSweepData:
    car: Suspension
    sweeps: dict  # case label -> Sweep
    s_paper: np.ndarray  # the separation points of eq. (5) of the paper's car
    s_tyre: np.ndarray  # those of the first case with a tyre damper (closed form), empty if none
    least_force: dict  # case label -> least tyre force of each steady state (in alpha^2 units of the sweep)


class PartsSweepFigure(LiveFigure):
    """Flight fraction (top) and least tyre force (bottom) of the steady state against r, one curve per case.

    ``update(alpha=, eps=, xi=, y0=)``; the parameters are those of :func:`parts_sweep_figure`.
    """

    name = "parts_sweep"

    def __init__(self, car: Suspension, parts, *, r_min: float = 0.5, r_max: float = 10.0, n_points: int = 40, figure=None, figsize=(9.0, 6.0)):
        check_instance("car", car, Suspension)
        if car.has_parts:
            raise ValueError(f"car must be the paper's car (each part is added to it alone); got the parts {car.parts}")
        self.parts = check_parts(parts)
        r_min = check_real("r_min", r_min, lower=0.0, inclusive=False)
        r_max = check_real("r_max", r_max, lower=r_min, inclusive=False)
        self.r_grid = np.linspace(r_min, r_max, check_integer("n_points", n_points, 2))
        super().__init__(dict(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0), figure=figure, figsize=figsize)

    def _checked(self, params):
        car = checked_car(params)
        return {"alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0}

    def _compute(self, params) -> PartsSweepData:
        car = checked_car(params)
        cases = _cases(car, self.parts)
        sweeps = {label: responses.frequency_sweep(c, self.r_grid, direction="up", progress=False) for label, c in cases.items()}
        least = {}
        for label, c in cases.items():
            s = sweeps[label]
            values = np.array(s.min_tire_force, dtype=float)
            # A damped tyre's least force in contact is NaN in the sweep (its measures, the extremes of Xt, do
            # not give the damper's share): it is read off the steady orbit itself, 512 points per period.
            for i in np.flatnonzero(np.isnan(values) & (s.period_multiple == 1)):
                orbit = responses.simulate(c, float(s.r[i]), periods=1, initial=s.state[i], samples_per_period=512)
                values[i] = float(orbit.tire_force.min())
            least[label] = values
        eta = next((fields["tyre_damping"] for fields in self.parts.values() if fields.get("tyre_damping", 0.0) > 0), None)
        s_tyre = np.array([]) if eta is None else tyre_damping.separation_points_with_tyre_damping(car, eta)
        return PartsSweepData(car, sweeps, linear.separation_points(car), s_tyre, least)

    # --- queries
    def first_flight_r(self, case: str = PAPER_CASE) -> float:
        """The smallest r of the grid whose steady state flies (NaN if none): where this car starts to separate."""
        sweep = self.data.sweeps[case]
        flying = sweep.r[sweep.flight_fraction > 0]
        return float(flying.min()) if flying.size else float("nan")

    def summary(self) -> str:
        step = self.r_grid[1] - self.r_grid[0]
        return "\n".join(
            f"{label}: first steady flight at r = {self.first_flight_r(label):.2f} (grid step {step:.2f}), largest flight fraction {np.nanmax(s.flight_fraction):.3f}"
            for label, s in self.data.sweeps.items()
        )

    def _build(self) -> None:
        top, bottom = self.figure.subplots(2, 1, sharex=True)
        self.ax_force = bottom
        a = self.artists
        labels = [PAPER_CASE, *(_part_text(label, fields) for label, fields in self.parts.items())]
        a["flight"], a["force"] = [], []
        for i, text in enumerate(labels):
            style = dict(color=_CASE_COLORS[i], ls=_CASE_STYLES[i], lw=1.7, marker="o", ms=3.0)
            a["flight"].append(top.plot([], [], label=text, **style)[0])
            a["force"].append(bottom.plot([], [], label=text, **style)[0])
        for ax in (top, bottom):
            ax.grid(True, color="0.88", lw=0.6)
            ax.set_xlim(0.0, self.r_grid[-1])
        top.set_ylabel("flight fraction\n(share of a period in the air)", fontsize=9)
        bottom.axhline(0.0, color="0.3", lw=1.0)
        bottom.set_ylabel("least tyre force\n(static loads)", fontsize=9)
        bottom.set_xlabel(R_LABEL)
        top.set_ylim(-0.03, 0.7)
        bottom.set_ylim(-0.05, 1.05)
        # Where the linear in-contact model says the tyre force first reaches 0 (eq. 5; with a tyre damper, its closed form).
        a["s_paper"] = top.axvline(np.nan, color="k", ls=":", lw=1.2, label="S of eq. (5), paper's car (linear)")
        a["s_tyre"] = top.axvline(np.nan, color=OKABE_ITO["blue"], ls=":", lw=1.2, label="S with the tyre damper (linear, closed form)")
        # In the lower axes, whose upper right stays empty (the tyre force is 0 where the wheels fly): the curves of
        # the flight fractions rise steeply next to one another and leave the upper axes no free corner.
        self._legend([*a["flight"], a["s_paper"], a["s_tyre"]], ax=bottom, loc="upper right", fontsize=8.5)

    def _draw(self, d: PartsSweepData) -> None:
        a2 = d.car.alpha**2
        top_flight = 0.0
        for label, flight, force in zip(d.sweeps, self.artists["flight"], self.artists["force"]):
            s = d.sweeps[label]
            flight.set_data(s.r, s.flight_fraction)
            force.set_data(s.r, d.least_force[label] / a2)
            top_flight = max(top_flight, float(np.nanmax(s.flight_fraction)))
        self.ax.set_ylim(-0.03, max(0.1, 1.25 * top_flight))
        for key, s_points in (("s_paper", d.s_paper), ("s_tyre", d.s_tyre)):
            first = s_points[0] if s_points.size and s_points[0] <= self.r_grid[-1] else np.nan
            self.artists[key].set_xdata([first, first])
            label = self.artists[key].get_label().lstrip("_")
            self.artists[key].set_label(label if np.isfinite(first) else "_" + label)
        self.ax.set_title(
            "where the wheel separates with each part alone (frequency sweep up, switching model):\n"
            + _params_text(alpha=d.car.alpha, eps=d.car.eps, xi=d.car.xi, y0=d.car.y0),
            fontsize=9.5,
        )


def parts_sweep_figure(
    car: Suspension | None = None,
    *,
    parts: Mapping[str, Mapping[str, float]] = TYPICAL_PARTS,
    r_min: float = 0.5,
    r_max: float = 10.0,
    n_points: int = 40,
    figure: Figure | None = None,
    figsize=(9.0, 6.0),
) -> PartsSweepFigure:
    """Flight fraction and least tyre force of the steady state against r, for the paper's car and each part alone.

    Every curve is one :func:`qcsep.frequency_sweep` upwards. Where a curve leaves 0 (top) or touches 0
    (bottom) that car starts to separate: the part's effect on the separation point S of Fig. 2.

    Parameters
    ----------
    car : Suspension, optional
        The paper's car (no parts); default the Fig. 2 car (6, 4, 0.4).
    parts : mapping, default :data:`TYPICAL_PARTS`
        ``{label: {part field: value}}``, 1 to 5 cases, each added alone to ``car``.
    r_min, r_max : float, default 0.5 and 10
        The swept frequency ratios, 0 < r_min < r_max.
    n_points : int, default 40
        Points of the sweep, >= 2.
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into.
    figsize : (float, float), default (9, 6)
        Inches.

    Returns
    -------
    PartsSweepFigure

    Examples
    --------
    >>> fig = parts_sweep_figure(n_points=20)
    >>> round(fig.first_flight_r(), 2)  # the grid point after S = 4.39574 of eq. (5)
    4.5
    """
    return PartsSweepFigure(
        FIGURE_PARAMETERS["Fig. 2"] if car is None else car, parts, r_min=r_min, r_max=r_max, n_points=n_points, figure=figure, figsize=figsize
    )
