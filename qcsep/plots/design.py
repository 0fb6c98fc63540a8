"""The designer's chart (notebook 14): comfort against road holding over the spring and the damper.

Left, the (ks, cs) plane: contours of the ISO 2631-1 weighted acceleration a_w at the comfort
reactions of its Annex C, the lift-off limit (Gaussian share of time with a pulling tyre) and a
few DLC contours, the travel limit, the designs that meet both shaded, the designs the paper's
linear model separates on a harmonic road hatched, the car's own design and the best feasible
design of the chart marked. Right, the conflict diagram: every design's a_w against its DLC,
the Pareto front and the lift-off limit. ``_compute`` calls :mod:`qcsep.design` and nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import contourpy
import numpy as np
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.path import Path

from qcsep import design, road
from qcsep._validate import check_integer, check_real
from qcsep.dimensional import QuarterCar
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots.road import _car_name, _checked_car  # a preset name or a QuarterCar, as notebook 13 takes it
from qcsep.plots._style import OKABE_ITO, SEPARATION_EDGE, SEPARATION_HATCH

#: a_w levels drawn: the boundaries of the comfort reactions of ISO 2631-1 Annex C (m/s^2).
COMFORT_LEVELS = (0.315, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5)
FEASIBLE_FILL = (0.86, 0.95, 0.90)
LIFT_OFF_COLOR = OKABE_ITO["vermillion"]
TRAVEL_COLOR = OKABE_ITO["blue"]
COMFORT_COLOR = "0.35"
_DLC_LEVELS = 4


@dataclass(frozen=True)
class DesignChartData:
    car: QuarterCar
    chart: object  # xarray.Dataset of qcsep.design_chart
    front: object  # xarray.Dataset of qcsep.pareto_front
    feasible: np.ndarray  # (K, C) bool
    best: tuple | None  # (ks, cs) of the best feasible design of the chart, or None
    best_metrics: dict | None
    dlc_max: float
    comfort_lines: dict  # level -> list of (N, 2) arrays in (N/mm, N s/m)
    lift_off_lines: list
    dlc_lines: dict
    travel_lines: list
    feasible_paths: list
    harmonic_paths: list
    max_lift_off_probability: float
    travel_limit_mm: float


def _lines(gen, level) -> list[np.ndarray]:
    return [seg for seg in gen.lines(level) if len(seg) > 1]


def _filled_paths(x, y, mask) -> list[Path]:
    if not mask.any():
        return []
    gen = contourpy.contour_generator(x, y, mask.astype(float).T, fill_type="OuterCode")
    points, codes = gen.filled(0.5, 1.5)
    return [Path(p, c) for p, c in zip(points, codes)]


class DesignChartFigure(LiveFigure):
    """The designer's chart and the conflict diagram; ``update(road_class=, speed_kmh=, max_lift_off_probability=, travel_limit_mm=)``.

    See :func:`design_chart_figure`.
    """

    name = "design_chart"

    def __init__(self, car, road_class, speed_kmh, max_lift_off_probability, travel_limit_mm, harmonic, grid, *, figure=None, figsize=(10.0, 5.6)):
        self.car = _checked_car(car)
        self.grid = check_integer("grid", grid, 20, 400)
        critical = 2.0 * math.sqrt(self.car.ks * self.car.ms)
        lo, hi = (self.car.ms * (2 * math.pi * f) ** 2 for f in (0.6, 2.5))
        self.ks = np.geomspace(max(lo, 0.3 * self.car.ks), min(hi, 3.0 * self.car.ks), self.grid)
        self.cs = np.geomspace(0.08 * critical, 1.5 * critical, self.grid)
        self.harmonic = harmonic
        # The harmonic check depends only on the car and the road: computed once, not per slider move.
        self._separates = None
        if harmonic is not None:
            if not isinstance(harmonic, dict):
                raise ValueError(f"harmonic must be a dict(amplitude_mm=, wavelength_m=, speed_kmh=(low, high)); got {harmonic!r}")
            self._separates = design.harmonic_separates(self.car, self.ks, self.cs, **harmonic)
        super().__init__(
            dict(road_class=road_class, speed_kmh=speed_kmh, max_lift_off_probability=max_lift_off_probability, travel_limit_mm=travel_limit_mm),
            figure=figure,
            figsize=figsize,
        )

    @property
    def ax_chart(self):
        """The (ks, cs) chart."""
        return self.figure.axes[0]

    @property
    def ax_conflict(self):
        """The conflict diagram (a_w against DLC)."""
        return self.figure.axes[1]

    def _checked(self, params):
        road_class = params["road_class"]
        road.iso8608_psd(road.N0, road_class)  # the class message for an unknown class
        p = check_real("max_lift_off_probability", params["max_lift_off_probability"], lower=0.0, upper=0.5, inclusive=False)
        if p >= 0.5:
            raise ValueError(f"max_lift_off_probability must be a finite real number in (0, 0.5); got {p!r}")
        return dict(
            road_class=road_class,
            speed_kmh=check_real("speed_kmh", params["speed_kmh"], lower=0.0, inclusive=False, unit="km/h"),
            max_lift_off_probability=p,
            travel_limit_mm=check_real("travel_limit_mm", params["travel_limit_mm"], lower=0.0, inclusive=False, upper=2000.0, unit="mm"),
        )

    def _compute(self, params) -> DesignChartData:
        limit = params["travel_limit_mm"] / 1e3
        chart = design.design_chart(
            self.car, params["road_class"], speed_kmh=params["speed_kmh"], ks_n_per_m=self.ks, cs_n_s_per_m=self.cs, travel_limit_m=limit
        )
        p_travel = design.TRAVEL_EXCEEDANCE_PROBABILITY
        p = params["max_lift_off_probability"]
        lift = chart.lift_off_probability.values
        travel = chart.travel_exceedance_probability.values
        feasible = (lift <= p) & (travel <= p_travel)
        front = design.pareto_front(chart, "dlc", max_travel_exceedance_probability=p_travel)
        best = best_metrics = None
        if feasible.any():
            i, j = np.unravel_index(int(np.argmin(np.where(feasible, chart.a_w_m_per_s2.values, np.inf))), feasible.shape)
            best = (float(self.ks[i]), float(self.cs[j]))
            best_metrics = {k: float(chart[k].values[i, j]) for k in ("a_w_m_per_s2", "dlc", "lift_off_probability", "travel_rms_m")}
        x, y = self.ks / 1e3, self.cs
        gen = lambda z: contourpy.contour_generator(x, y, np.asarray(z).T)  # noqa: E731  (contourpy wants z[y, x])
        a_w, dlc = chart.a_w_m_per_s2.values, chart.dlc.values
        comfort = gen(a_w)
        dlc_gen = gen(dlc)
        dlc_levels = _nice_levels(float(dlc.min()), float(dlc.max()))
        # Both limits as contours of smooth functions: the lift-off limit is DLC = -1 / Phi^-1(p).
        dlc_max = -1.0 / float(_ndtri(p))
        travel_max = limit / float(_ndtri(1.0 - 0.5 * p_travel))
        return DesignChartData(
            car=self.car,
            chart=chart,
            front=front,
            feasible=feasible,
            best=best,
            best_metrics=best_metrics,
            dlc_max=dlc_max,
            comfort_lines={lv: _lines(comfort, lv) for lv in COMFORT_LEVELS},
            lift_off_lines=_lines(dlc_gen, dlc_max),
            dlc_lines={lv: _lines(dlc_gen, lv) for lv in dlc_levels},
            travel_lines=_lines(gen(chart.travel_rms_m.values), travel_max),
            feasible_paths=_filled_paths(x, y, feasible),
            harmonic_paths=[] if self._separates is None else _filled_paths(x, y, self._separates),
            max_lift_off_probability=p,
            travel_limit_mm=params["travel_limit_mm"],
        )

    def _build(self) -> None:
        ax, ax2 = self.figure.subplots(1, 2, width_ratios=[1.5, 1.0])
        a = self.artists
        for axis in (ax,):
            axis.set_xscale("log")
            axis.set_yscale("log")
            axis.set_xlim(self.ks[0] / 1e3, self.ks[-1] / 1e3)
            axis.set_ylim(self.cs[0], self.cs[-1])
        ax.set_xlabel("spring stiffness $k_s$ (N/mm, at the wheel)")
        ax.set_ylabel("damping $c_s$ (N s/m, at the wheel)")
        _plain_log_ticks(ax)
        a["feasible"] = PathCollection([], facecolor=FEASIBLE_FILL, edgecolor="none", zorder=0)
        ax.add_collection(a["feasible"])
        a["harmonic"] = PathCollection([], facecolor="none", edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, lw=0.0, zorder=1)
        ax.add_collection(a["harmonic"])
        a["comfort"] = LineCollection([], colors=COMFORT_COLOR, linewidths=0.9, zorder=2)
        ax.add_collection(a["comfort"])
        a["comfort_labels"] = [
            ax.text(
                0,
                0,
                "",
                fontsize=7.5,
                color=COMFORT_COLOR,
                ha="center",
                va="center",
                zorder=5,
                visible=False,
                bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8),
            )
            for _ in COMFORT_LEVELS
        ]
        a["dlc"] = LineCollection([], colors=LIFT_OFF_COLOR, linewidths=0.7, linestyles=(0, (4, 3)), zorder=2)
        ax.add_collection(a["dlc"])
        a["dlc_labels"] = [
            ax.text(
                0,
                0,
                "",
                fontsize=7,
                color=LIFT_OFF_COLOR,
                ha="center",
                va="center",
                zorder=5,
                visible=False,
                bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8),
            )
            for _ in range(_DLC_LEVELS + 2)
        ]
        a["lift_off"] = LineCollection([], colors=LIFT_OFF_COLOR, linewidths=2.2, zorder=3)
        ax.add_collection(a["lift_off"])
        a["travel"] = LineCollection([], colors=TRAVEL_COLOR, linewidths=2.2, linestyles=(0, (6, 2)), zorder=3)
        ax.add_collection(a["travel"])
        a["car"] = ax.plot([], [], ls="none", marker="o", ms=8, mfc="white", mec="k", mew=1.8, zorder=6)[0]
        a["best"] = ax.plot([], [], ls="none", marker="*", ms=14, mfc=OKABE_ITO["bluish_green"], mec="k", mew=0.8, zorder=6)[0]
        a["title"] = ax.set_title("\n", fontsize=9, loc="left")
        # The conflict diagram.
        ax2.set_xlabel("road holding: DLC")
        ax2.set_ylabel(r"comfort: $a_w$ (m/s$^2$, ISO 2631-1)")
        ax2.grid(True, color="0.92", lw=0.8)
        a["cloud"] = ax2.plot([], [], ls="none", marker=".", ms=1.5, color="0.75", rasterized=True, zorder=1)[0]
        a["front"] = ax2.plot([], [], color=OKABE_ITO["black"], lw=2.0, zorder=3)[0]
        a["dlc_max"] = ax2.axvline(1.0, color=LIFT_OFF_COLOR, lw=2.0, zorder=2)
        a["car2"] = ax2.plot([], [], ls="none", marker="o", ms=8, mfc="white", mec="k", mew=1.8, zorder=6)[0]
        a["best2"] = ax2.plot([], [], ls="none", marker="*", ms=14, mfc=OKABE_ITO["bluish_green"], mec="k", mew=0.8, zorder=6)[0]
        a["title2"] = ax2.set_title("\n", fontsize=9, loc="left")
        handles = [
            Patch(facecolor=FEASIBLE_FILL, edgecolor="none", label="meets lift-off and travel limits"),
            Line2D([], [], color=COMFORT_COLOR, lw=0.9, label=r"$a_w$ at ISO 2631-1 comfort bounds (m/s$^2$)"),
            Line2D([], [], color=LIFT_OFF_COLOR, lw=2.2, label="lift-off limit"),
            Line2D([], [], color=LIFT_OFF_COLOR, lw=0.7, ls=(0, (4, 3)), label="DLC contours"),
            Line2D([], [], color=TRAVEL_COLOR, lw=2.2, ls=(0, (6, 2)), label="travel limit (3 sigma)"),
            Line2D([], [], ls="none", marker="o", ms=8, mfc="white", mec="k", mew=1.8, label="the car's design"),
            Line2D([], [], ls="none", marker="*", ms=12, mfc=OKABE_ITO["bluish_green"], mec="k", mew=0.8, label="best feasible design"),
            Line2D([], [], color=OKABE_ITO["black"], lw=2.0, label="Pareto front (within the travel limit)"),
        ]
        if self.harmonic is not None:
            handles.insert(
                1, Patch(facecolor="none", edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label="separates on the harmonic road (eq. 5)")
            )
        self.figure.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=8, frameon=False)

    def _draw(self, data: DesignChartData) -> None:
        a = self.artists
        chart = data.chart
        a["feasible"].set_paths(data.feasible_paths)
        a["harmonic"].set_paths(data.harmonic_paths)
        segs, labels = [], []
        for level, lines in data.comfort_lines.items():
            segs += lines
            labels.append((f"{level:g}", lines))
        a["comfort"].set_segments(segs)
        _place_labels(a["comfort_labels"], labels)
        dsegs, dlabels = [], []
        for level, lines in data.dlc_lines.items():
            dsegs += lines
            dlabels.append((f"DLC {level:g}", lines))
        a["dlc"].set_segments(dsegs)
        _place_labels(a["dlc_labels"], dlabels, where=0.3)
        a["lift_off"].set_segments(data.lift_off_lines)
        a["travel"].set_segments(data.travel_lines)
        car = data.car
        a["car"].set_data([car.ks / 1e3], [car.cs])
        own = design.ride_metrics(car, chart.attrs["road_class"], speed_kmh=chart.attrs["speed_kmh"])
        a["car2"].set_data([float(own.dlc)], [float(own.a_w_m_per_s2)])
        if data.best is not None:
            a["best"].set_data([data.best[0] / 1e3], [data.best[1]])
            a["best2"].set_data([data.best_metrics["dlc"]], [data.best_metrics["a_w_m_per_s2"]])
        else:
            a["best"].set_data([], [])
            a["best2"].set_data([], [])
        dlc, a_w = chart.dlc.values.ravel(), chart.a_w_m_per_s2.values.ravel()
        a["cloud"].set_data(dlc, a_w)
        a["front"].set_data(data.front.dlc.values, data.front.a_w_m_per_s2.values)
        a["dlc_max"].set_xdata([data.dlc_max, data.dlc_max])
        ax2 = self.ax_conflict
        ax2.set_xlim(0.0, max(float(np.percentile(dlc, 99)), data.dlc_max) * 1.08)
        ax2.set_ylim(0.0, float(np.percentile(a_w, 99)) * 1.08)
        a["title"].set_text(
            f"{_car_name(car)}, ISO 8608 class {chart.attrs['road_class']} at {chart.attrs['speed_kmh']:g} km/h\n"
            f"limits: lift-off probability {data.max_lift_off_probability:.2g}, travel {data.travel_limit_mm:g} mm (3 sigma)"
        )
        if data.best is not None:
            m = data.best_metrics
            a["title2"].set_text(
                f"best feasible: {data.best[0] / 1e3:.1f} N/mm, {data.best[1]:.0f} N s/m\na_w {m['a_w_m_per_s2']:.2f} m/s², DLC {m['dlc']:.3f}"
            )
        else:
            a["title2"].set_text("no design on the chart\nmeets both limits")

    def summary(self) -> str:
        d = self.data
        if d.best is None:
            return "no design on the chart meets the lift-off and travel limits"
        m = d.best_metrics
        return (
            f"best feasible design: ks = {d.best[0] / 1e3:.1f} N/mm, cs = {d.best[1]:.0f} N s/m: a_w = {m['a_w_m_per_s2']:.3f} m/s^2, "
            f"DLC = {m['dlc']:.3f}, lift-off {m['lift_off_probability']:.2e}"
        )


def _ndtri(p):
    import scipy.special

    return scipy.special.ndtri(p)


def _nice_levels(lo: float, hi: float) -> list[float]:
    from matplotlib.ticker import MaxNLocator

    levels = MaxNLocator(_DLC_LEVELS, steps=[1, 2, 5, 10]).tick_values(lo, hi)
    return [float(v) for v in levels if lo < v < hi]


def _place_labels(texts, labels, where: float = 0.5) -> None:
    """Put each level's text on its longest line, at ``where`` of its length; hide the rest."""
    for text in texts:
        text.set_visible(False)
    for text, (label, lines) in zip(texts, labels):
        if not lines:
            continue
        longest = max(lines, key=len)
        x, y = longest[int(where * (len(longest) - 1))]
        text.set_position((x, y))
        text.set_text(label)
        text.set_visible(True)


def _plain_log_ticks(ax) -> None:
    from matplotlib.ticker import FuncFormatter, LogLocator

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(fmt)
        axis.set_minor_formatter(FuncFormatter(lambda v, _: ""))


def design_chart_figure(
    car="sedan",
    road_class: str = "C",
    speed_kmh: float = 100.0,
    max_lift_off_probability: float = 1e-3,
    travel_limit_mm: float = 80.0,
    harmonic: dict | None = None,
    grid: int = 120,
    *,
    figure=None,
    figsize=(10.0, 5.6),
) -> DesignChartFigure:
    """The designer's chart over (ks, cs) and the conflict diagram of comfort against road holding.

    Parameters
    ----------
    car : QuarterCar or str, default "sedan"
        Body, wheel and tyre (a preset name of :data:`qcsep.PRESETS` or a QuarterCar); its
        own ks and cs are marked.
    road_class : str, default "C"
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float, default 100.0
        Driving speed in km/h.
    max_lift_off_probability : float, default 1e-3
        The lift-off limit: largest Gaussian share of time with a pulling tyre, in (0, 0.5).
    travel_limit_mm : float, default 80.0
        Suspension travel to the stops in mm; the limit is 3 sigma (exceeded 0.27 % of the time).
    harmonic : dict, optional
        ``dict(amplitude_mm=, wavelength_m=, speed_kmh=(low, high))``: hatch the designs that the
        paper's linear model separates somewhere in that band (computed once).
    grid : int, default 120
        Designs per axis (20-400), geometric from 0.3 to 3 times the car's ks (body frequencies
        0.6-2.5 Hz) and from 0.08 to 1.5 times the critical damping at the car's ks.
    figure : matplotlib.figure.Figure, optional
    figsize : (float, float)

    Returns
    -------
    DesignChartFigure

    Examples
    --------
    >>> fig = design_chart_figure(grid=40)
    >>> fig.data.best is not None
    True
    >>> fig.update(road_class="F").data.best is None  # no design keeps a rough road's lift-off below 1e-3
    True
    """
    return DesignChartFigure(car, road_class, speed_kmh, max_lift_off_probability, travel_limit_mm, harmonic, grid, figure=figure, figsize=figsize)
