"""Figs. 4-6: the separation boundary in the (r, alpha) plane (xi_c(eps), where it splits, is in ``insights``)."""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from qcsep import linear, paper
from qcsep._validate import check_instance, check_integer, check_parameter, check_real, check_real_array
from qcsep.plots._artists import (
    _band_polygons,
    _boundary_line,
    _contact_background,
    _place_labels,
    _runs,
    _separation_collection,
    _set_texts,
    _text_pool,
)
from qcsep.plots.live_figure import LiveFigure, checked_car
from qcsep.plots._legends import place_corner_text
from qcsep.plots._style import FIGSIZE, _MAX_POINTS, _SUBSCRIPTS, ALPHA_LABEL, OKABE_ITO, R_LABEL, _fmt, _params_text, _zone_legend_handles
from qcsep.suspension import Suspension


def _bands_with_edges(r: np.ndarray, eps_values, xi: float, y0: float, iterations: int = 26):
    """The separation band of several mass ratios on a grid, with the exact ends of every run inserted.

    Where a run of the boundary begins or ends (the gap between the branches of Fig. 5),
    a uniform grid would stop the curve short of alpha = 0; bisection finds the ends, for
    all mass ratios at once (26 halvings of a grid step of ~0.01 leave ~1e-10 in r).

    Returns a list of (r, low, high), one per mass ratio.
    """
    eps_values = np.atleast_1d(np.asarray(eps_values, dtype=float))
    low, high = linear.separation_band(r[None, :], eps_values[:, None], xi=xi, y0=y0)
    exists = ~np.isnan(high)
    rows, cols = np.nonzero(exists[:, :-1] != exists[:, 1:])
    lo, hi = r[cols].copy(), r[cols + 1].copy()
    lo_exists = exists[rows, cols]
    eps_edge = eps_values[rows]
    if rows.size:
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            same = (~np.isnan(linear.separation_band(mid, eps_edge, xi=xi, y0=y0)[1])) == lo_exists
            lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
        r_edge = np.where(lo_exists, lo, hi)  # the point on the existing side of each edge
        e_low, e_high = linear.separation_band(r_edge, eps_edge, xi=xi, y0=y0)
    out = []
    for k in range(eps_values.size):
        mine = rows == k
        if not mine.any():
            out.append((r, low[k], high[k]))
            continue
        order = np.argsort(np.r_[r, r_edge[mine]], kind="stable")
        out.append((np.r_[r, r_edge[mine]][order], np.r_[low[k], e_low[mine]][order], np.r_[high[k], e_high[mine]][order]))
    return out


def _band_with_edges(r: np.ndarray, eps: float, xi: float, y0: float):
    """:func:`_bands_with_edges` for one mass ratio."""
    return _bands_with_edges(r, [eps], xi, y0)[0]


class _BoundaryPlane(LiveFigure):
    """Shared drawing of the (r, alpha) plane: zones, boundary, axes."""

    def __init__(self, params, *, r_max, alpha_max, n_points, figure, figsize):
        self.r_max = check_real("r_max", r_max, lower=0.0, inclusive=False)
        self.alpha_max = check_real("alpha_max", alpha_max, lower=0.0, inclusive=False)
        self.r_grid = np.linspace(0.0, self.r_max, check_integer("n_points", n_points, 2))
        self._band = self._band_key = self._band_drawn = None  # see _band_of
        super().__init__(params, figure=figure, figsize=figsize)

    def _checked(self, params):
        return {key: check_parameter(key, value) for key, value in params.items()}

    def _build_plane(self):
        ax = self.figure.add_subplot()
        ax.set_xlim(0.0, self.r_max)
        ax.set_ylim(0.0, self.alpha_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(ALPHA_LABEL)
        ax.grid(True, color="white", lw=0.8, alpha=0.9)
        ax.set_axisbelow(True)
        self.artists["contact_zone"] = _contact_background(ax)
        self.artists["separation_zone"] = _separation_collection(ax)
        return ax, self.artists

    def _draw_zones(self, band) -> bool:
        """Shade ``band``'s separation zone; False (nothing redrawn) when it is the band drawn last."""
        if band is self._band_drawn:
            return False
        r, low, high = band
        self.artists["separation_zone"].set_verts(_band_polygons(r, low, high, self.alpha_max * 1.05))
        self._band_drawn = band
        return True

    def _band_of(self, car: Suspension):
        """The separation band of ``car``'s (eps, xi, Y0), computed again only when those changed.

        A move of alpha or r only moves the design point (Fig. 4) or the car's line (Fig. 5), and the
        explorer's first frame of a key press is Fig. 4: recomputing the same band (about 15 ms) was a
        third of that frame's work.
        """
        key = (car.eps, car.xi, car.y0)
        if self._band_key != key:
            self._band, self._band_key = _band_with_edges(self.r_grid, car.eps, car.xi, car.y0), key
        return self._band

    def _points_on_axis(self, car: Suspension) -> np.ndarray:
        points = linear.separation_points(car)
        return points[points <= self.r_max]


@dataclass(frozen=True)
class BoundaryData:
    """Fig. 4: the band (r, low, high) and the verdict at the design point P."""

    band: tuple
    car: Suspension  # the car at P
    r: float
    xt: float  # y0 |Xt/Y0| at P (eq. 5)
    separated: bool


class SeparationBoundaryFigure(_BoundaryPlane):
    """Fig. 4: the separation boundary in the (r, alpha) plane and a design point P.

    ``update(eps=, xi=, y0=, r=, alpha=)``; the parameters are those of :func:`separation_boundary_figure`.
    """

    number = 4
    name = "fig4_separation_boundary"

    def __init__(
        self, eps=4.0, xi=0.4, y0=1.0, r=3.0, alpha=2.0, *, r_max=8.0, alpha_max=10.0, n_points=601, figure=None, figsize=FIGSIZE, paper_note=True
    ):
        self._paper_note = bool(check_instance("paper_note", paper_note, (bool, np.bool_)))
        super().__init__(
            dict(eps=eps, xi=xi, y0=y0, r=r, alpha=alpha), r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize
        )

    def _compute(self, params) -> BoundaryData:
        car = checked_car(params)
        r = params["r"]
        band = self._band_of(car)
        xt = float(car.y0 * linear.relative_amplitude(car, r))
        return BoundaryData(band, car, r, xt, bool(linear.is_separated(r, car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)))

    def verdict(self) -> tuple[float, bool]:
        """(|Xt| at P, whether P is separated), from eq. (5)."""
        return self.data.xt, self.data.separated

    def summary(self) -> str:
        d = self.data
        return f"P(r = {d.r:g}, alpha = {d.car.alpha:g}): |Xt| = {d.xt:.5f}, {'separated' if d.separated else 'in contact'}"

    def _build(self) -> None:
        ax, a = self._build_plane()
        a["boundary"] = ax.plot([], [], "k-", lw=2.0, zorder=3, label=r"separation boundary $\alpha_b(r)$ (eq. 5 with $|X_t| = 1$)")[0]
        a["design_point"] = ax.plot([], [], "D", ms=8, mfc=OKABE_ITO["bluish_green"], mec="k", zorder=6, label="design point P")[0]
        a["design_label"] = ax.text(
            0, 0, "", fontsize=9, zorder=7, va="bottom", bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.5", alpha=0.95)
        )
        self._legend([a["boundary"], a["design_point"], *_zone_legend_handles()])

    def _draw(self, d: BoundaryData) -> None:
        if self._draw_zones(d.band):
            self.artists["boundary"].set_data(*_boundary_line(*d.band, self.alpha_max))
        pr, pa, car = d.r, d.car.alpha, d.car
        self.artists["design_point"].set_data([pr], [pa])
        text = f"P(r = {pr:g}, α = {pa:g}): |Xt| = {d.xt:.3f}\n→ {'SEPARATED' if d.separated else 'in contact'} (eq. 5)"
        fig4 = paper.FIG4
        if self._paper_note and (pr, pa, car.eps, car.y0) == (fig4["r"], fig4["alpha"], fig4["eps"], fig4["y0"]):
            text += "\nthe paper's text calls P in contact"
        label = self.artists["design_label"]
        label.set_text(text)
        # Next to P, inside the axes, clear of the boundary, the legend and other labels.
        _place_labels(self.ax, [label], [(pr, pa)])
        self.ax.set_title("Fig. 4  separation boundary: " + _params_text(eps=car.eps, xi=car.xi, y0=car.y0), fontsize=10)


def separation_boundary_figure(
    eps: float = 4.0,
    xi: float = 0.4,
    y0: float = 1.0,
    r: float = 3.0,
    alpha: float = 2.0,
    *,
    r_max: float = 8.0,
    alpha_max: float = 10.0,
    n_points: int = 601,
    paper_note: bool = True,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> SeparationBoundaryFigure:
    """Fig. 4: contact and separation zones in the (r, alpha) plane, and a design point P.

    The wheel separates below the boundary alpha_b(r) (low stiffness ratio), as eq. (5)
    says; the default P(r = 3, alpha = 2), which the paper's text places in the contact
    zone, is separated (|Xt| = 1.156), and the figure says so.

    Parameters
    ----------
    eps, xi, y0 : float
        Mass ratio, damping ratio and road amplitude (paper: 4, 0.4, 1).
    r, alpha : float
        The design point P.
    r_max : float, default 8
        Right end of the r axis, > 0.
    alpha_max : float, default 10
        Top of the alpha axis, > 0.
    n_points : int, default 601
        Grid points of the boundary.
    paper_note : bool, default True
        At the paper's P, say that its text calls P in contact.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    SeparationBoundaryFigure
        ``update(eps=, xi=, y0=, r=, alpha=)``.

    Examples
    --------
    >>> fig = separation_boundary_figure()
    >>> print(fig.summary())
    P(r = 3, alpha = 2): |Xt| = 1.15598, separated
    >>> fig.update(alpha=5).verdict()[1]
    False
    """
    return SeparationBoundaryFigure(
        eps, xi, y0, r, alpha, r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize, paper_note=paper_note
    )


@dataclass(frozen=True)
class TwoBranchesData:
    band: tuple
    car: Suspension
    points: np.ndarray  # separation points on the axis
    all_points: np.ndarray  # every separation point
    intervals: list  # linear.ContactInterval over [0, r_max]
    xi_c: float
    paper_points: tuple  # the paper's printed r1, r2, r3 for its own car, else ()


class TwoBranchesFigure(_BoundaryPlane):
    """Fig. 5: below xi_c the boundary has two branches; a line at alpha cuts them at r1, r2, r3.

    ``update(alpha=, eps=, xi=, y0=)``; the parameters are those of :func:`two_branches_figure`.
    """

    number = 5
    name = "fig5_two_branches"

    def __init__(
        self,
        alpha=2.0,
        eps=4.0,
        xi=0.2,
        y0=1.0,
        *,
        r_max=4.0,
        alpha_max=6.0,
        n_points=801,
        figure=None,
        figsize=FIGSIZE,
        paper_points=paper.PAPER_FIG5_POINTS,
    ):
        self._paper_points = tuple(float(p) for p in check_real_array("paper_points", paper_points, lower=0.0).ravel())
        super().__init__(
            dict(alpha=alpha, eps=eps, xi=xi, y0=y0), r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize
        )

    def _compute(self, params) -> TwoBranchesData:
        car = checked_car(params)
        band = self._band_of(car)
        is_paper = (car.alpha, car.eps, car.xi, car.y0) == tuple(paper.FIG5[k] for k in ("alpha", "eps", "xi", "y0"))
        points = linear.separation_points(car)
        return TwoBranchesData(
            band,
            car,
            points[points <= self.r_max],
            points,
            linear.contact_intervals(car, self.r_max),
            float(linear.critical_damping(car.eps)),
            self._paper_points if is_paper else (),
        )

    def suspension(self) -> Suspension:
        """The car whose horizontal line is drawn."""
        return self.data.car

    def intersections(self) -> np.ndarray:
        """The r of the marked intersection points."""
        return self.data.points

    def summary(self) -> str:
        d = self.data
        return f"xi_c = {d.xi_c:.5f}; r = " + (", ".join(_fmt(p) for p in d.all_points) or "none")

    def _build(self) -> None:
        ax, a = self._build_plane()
        a["boundary_low"] = ax.plot([], [], "k-", lw=2.0, zorder=3, label='"parabolic" branch (low r)')[0]
        a["boundary_high"] = ax.plot([], [], "k-.", lw=2.0, zorder=3, label='"exponential" branch (high r)')[0]
        a["design_line"] = ax.axhline(self.params["alpha"], color=OKABE_ITO["bluish_green"], lw=1.5, zorder=2.5, label=r"line at the car's $\alpha$")
        a["intersections"] = ax.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=6, label="separation points (eq. 5)")[0]
        printed = ", ".join(f"{p:.1f}" for p in self._paper_points)
        self._paper_label = f"the paper's r₁, r₂, r₃ ({printed})"
        a["paper_points"] = ax.plot([], [], "x", ms=8, mew=2.0, color=OKABE_ITO["reddish_purple"], zorder=6.5, label=self._paper_label)[0]
        a["point_labels"] = _text_pool(
            ax, _MAX_POINTS, fontsize=8.5, ha="center", va="top", zorder=7, bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85)
        )
        a["intervals_text"] = ax.text(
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
        self._legend(
            [a["boundary_low"], a["boundary_high"], a["design_line"], a["intersections"], a["paper_points"], *_zone_legend_handles()], fontsize=8
        )

    def _draw(self, d: TwoBranchesData) -> None:
        self._draw_zones(d.band)
        r, low, high = d.band
        car, a = d.car, self.artists
        runs = _runs(~np.isnan(high))
        # With two runs the first is the low-frequency ("parabolic") branch; one run is one curve.
        if len(runs) >= 2:
            (s0, e0), rest = runs[0], runs[1:]
            a["boundary_low"].set_data(*_boundary_line(r[s0:e0], low[s0:e0], high[s0:e0], self.alpha_max))
            keep = np.zeros(r.size, bool)
            for s, e in rest:
                keep[s:e] = True
            a["boundary_high"].set_data(*_boundary_line(r, np.where(keep, low, np.nan), np.where(keep, high, np.nan), self.alpha_max))
            labels = ('"parabolic" branch (low r)', '"exponential" branch (high r)')
        else:
            a["boundary_low"].set_data(*_boundary_line(r, low, high, self.alpha_max))
            a["boundary_high"].set_data([], [])
            labels = (r"separation boundary $\alpha_b(r)$ (one curve)", "_no high branch")  # the legend lists only what is drawn
        a["boundary_low"].set_label(labels[0])
        a["boundary_high"].set_label(labels[1])
        a["design_line"].set_ydata([car.alpha, car.alpha])
        a["intersections"].set_data(d.points, np.full_like(d.points, car.alpha))
        # Each label next to its point where it covers no boundary, no legend and no other label.
        names = ["r" + f"{k + 1}".translate(_SUBSCRIPTS) for k in range(len(d.points))]
        _set_texts(a["point_labels"], [(p, car.alpha, f"{n} = {_fmt(p)}") for n, p in zip(names, d.points)])
        printed = np.array(d.paper_points)
        a["paper_points"].set_data(printed, np.full_like(printed, car.alpha))
        a["paper_points"].set_label(self._paper_label if printed.size else "_no paper points")
        lines = [f"α = {car.alpha:g}: r from 0 to {self.r_max:g}"]
        lines += [f"{'separated ' if iv.separated else 'in contact'} {iv.r_start:8.5f} < r < {iv.r_end:8.5f}" for iv in d.intervals]
        a["intervals_text"].set_text("\n".join(lines))
        short = [f"α = {car.alpha:g}, r in [0, {self.r_max:g}]:"] + [
            f"{'separated' if iv.separated else 'contact':9} {iv.r_start:.5f}-{iv.r_end:.5f}" for iv in d.intervals
        ]
        # The box of intervals where it covers no curve (shorter if need be), then the legend and the point labels around it.
        place_corner_text(self.ax, a["intervals_text"], shorter="\n".join(short))
        _place_labels(self.ax, a["point_labels"], [(p, car.alpha) for p in d.points], short=names)  # the values are in the box too
        branches = "two branches" if car.xi < d.xi_c else "one boundary"
        self.ax.set_title(f"Fig. 5  {branches} (ξc = {d.xi_c:.5f}): " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0), fontsize=10)


def two_branches_figure(
    alpha: float = 2.0,
    eps: float = 4.0,
    xi: float = 0.2,
    y0: float = 1.0,
    *,
    r_max: float = 4.0,
    alpha_max: float = 6.0,
    n_points: int = 801,
    paper_points: Sequence[float] = paper.PAPER_FIG5_POINTS,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> TwoBranchesFigure:
    """Fig. 5: the two branches of the boundary below xi_c, cut by a line at alpha.

    Marks the separation points of the car (alpha, eps, xi, y0) on the line, prints its
    contact intervals, and for the paper's car (2, 4, 0.2, 1) also the paper's printed
    r1, r2, r3 = 0.6, 1.0, 2.6 (eq. 5 gives 0.55108, 1.07009, 2.39817).

    Parameters
    ----------
    alpha, eps, xi, y0 : float
        The car (paper: 2, 4, 0.2, 1).
    r_max : float, default 4
        Right end of the r axis, > 0.
    alpha_max : float, default 6
        Top of the alpha axis, > 0.
    n_points : int, default 801
        Grid points of the boundary.
    paper_points : sequence of float
        The printed r1, r2, r3 marked on the paper's car (:data:`qcsep.paper.PAPER_FIG5_POINTS`).
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    TwoBranchesFigure
        ``update(alpha=, eps=, xi=, y0=)``.

    Examples
    --------
    >>> fig = two_branches_figure()
    >>> fig.intersections().round(5)
    array([0.55108, 1.07009, 2.39817])
    >>> print(fig.summary())
    xi_c = 0.27639; r = 0.55108, 1.07009, 2.39817
    """
    return TwoBranchesFigure(
        alpha, eps, xi, y0, r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize, paper_points=paper_points
    )


@dataclass(frozen=True)
class MassRatioSeriesData:
    xi: float
    y0: float
    eps: float  # the shaded mass ratio
    bands: list  # (r, low, high) per mass ratio of the series
    xi_c: list  # critical damping per mass ratio of the series
    highlight: tuple  # the band of the shaded mass ratio
    alpha: float  # NaN: no car line
    points: np.ndarray  # the car's separation points on the axis


class MassRatioSeriesFigure(_BoundaryPlane):
    """Fig. 6: boundaries for a series of mass ratios at one xi; the highlighted one's zones shaded.

    ``update(xi=, eps=, y0=, alpha=)``; the parameters are those of :func:`mass_ratio_series_figure`.
    """

    number = 6
    name = "fig6_mass_ratio_series"

    _STYLES = (
        (OKABE_ITO["blue"], "-"),
        (OKABE_ITO["vermillion"], "--"),
        (OKABE_ITO["bluish_green"], "-."),
        (OKABE_ITO["reddish_purple"], ":"),
        (OKABE_ITO["black"], (0, (5, 1.5, 1, 1.5, 1, 1.5))),
        (OKABE_ITO["sky_blue"], (0, (8, 2))),
        (OKABE_ITO["yellow"], "-"),
    )

    def __init__(
        self,
        xi=0.3,
        eps_values=paper.FIG6["eps_values"],
        eps=None,
        y0=1.0,
        alpha=None,
        *,
        r_max=7.0,
        alpha_max=10.0,
        n_points=701,
        figure=None,
        figsize=FIGSIZE,
    ):
        eps_values = tuple(float(e) for e in check_real_array("eps_values", eps_values, lower=0.0, inclusive=False).ravel())
        if not 1 <= len(eps_values) <= len(self._STYLES):
            raise ValueError(f"eps_values must hold 1 to {len(self._STYLES)} mass ratios; got {len(eps_values)}")
        self.eps_values = eps_values
        self._with_car_line = alpha is not None
        eps = eps_values[len(eps_values) // 2] if eps is None else eps
        params = dict(xi=xi, eps=eps, y0=y0, alpha=alpha if alpha is not None else np.nan)
        super().__init__(params, r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize)

    def _checked(self, params):
        out = {key: check_parameter(key, params[key]) for key in ("eps", "xi", "y0")}
        alpha = params["alpha"]
        out["alpha"] = np.nan if alpha is None or (isinstance(alpha, float) and np.isnan(alpha)) else check_parameter("alpha", alpha)
        return out

    def _compute(self, params) -> MassRatioSeriesData:
        xi, y0, eps, alpha = params["xi"], params["y0"], params["eps"], params["alpha"]
        # One batched computation for the series and the shaded mass ratio.
        bands = _bands_with_edges(self.r_grid, [*self.eps_values, eps], xi, y0)
        xi_c = [float(linear.critical_damping(e)) for e in self.eps_values]
        points = np.array([]) if np.isnan(alpha) else self._points_on_axis(Suspension(alpha, eps, xi, y0))
        return MassRatioSeriesData(xi, y0, eps, bands[:-1], xi_c, bands[-1], alpha, points)

    def summary(self) -> str:
        d = self.data
        parts = [f"eps = {e:g}: " + ("two branches" if d.xi < xi_c else "one curve") for e, xi_c in zip(self.eps_values, d.xi_c)]
        text = f"xi = {d.xi:g}; " + "; ".join(parts)
        if not np.isnan(d.alpha):
            text += f"; alpha = {d.alpha:g}, eps = {d.eps:g}: r = " + (", ".join(_fmt(p) for p in d.points) or "none")
        return text

    def _build(self) -> None:
        ax, a = self._build_plane()
        a["boundaries"] = [
            ax.plot([], [], color=c, ls=ls, lw=1.7, zorder=3, label=f"ε = {e:g}")[0] for (c, ls), e in zip(self._STYLES, self.eps_values)
        ]
        a["highlight"] = ax.plot([], [], color="k", lw=3.2, alpha=0.35, zorder=2.8, solid_capstyle="round", label="zones shaded")[0]
        a["design_line"] = ax.axhline(np.nan, color=OKABE_ITO["bluish_green"], lw=1.3, zorder=2.5, label=r"line at the car's $\alpha$")
        a["intersections"] = ax.plot([], [], "o", ms=6, mfc="white", mec="k", mew=1.4, zorder=6)[0]
        handles = [*a["boundaries"], a["highlight"], *_zone_legend_handles()]
        if self._with_car_line:
            handles.insert(len(a["boundaries"]) + 1, a["design_line"])
        self._legend(handles, fontsize=7.5)

    def _draw(self, d: MassRatioSeriesData) -> None:
        a = self.artists
        for line, eps, xi_c, band in zip(a["boundaries"], self.eps_values, d.xi_c, d.bands):
            line.set_data(*_boundary_line(*band, self.alpha_max))
            kind = "two branches, ξ < ξc" if d.xi < xi_c else "one curve, ξ ≥ ξc"
            line.set_label(f"ε = {eps:g}: {kind} = {xi_c:.3f}")
        self._draw_zones(d.highlight)
        a["highlight"].set_data(*_boundary_line(*d.highlight, self.alpha_max))
        a["highlight"].set_label(f"zones shaded for ε = {d.eps:g}")
        if np.isnan(d.alpha):
            a["design_line"].set_ydata([np.nan, np.nan])
            a["intersections"].set_data([], [])
        else:
            a["design_line"].set_ydata([d.alpha, d.alpha])
            a["intersections"].set_data(d.points, np.full_like(d.points, d.alpha))
        self.ax.set_title("Fig. 6  series of separation boundaries: " + _params_text(xi=d.xi, y0=d.y0), fontsize=10)


def mass_ratio_series_figure(
    xi: float = 0.3,
    eps_values: Sequence[float] = paper.FIG6["eps_values"],
    eps: float | None = None,
    y0: float = 1.0,
    alpha: float | None = None,
    *,
    r_max: float = 7.0,
    alpha_max: float = 10.0,
    n_points: int = 701,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> MassRatioSeriesFigure:
    """Fig. 6: separation boundaries for a series of mass ratios at one damping ratio.

    A boundary splits into two branches where xi < xi_c(eps), i.e. for xi = 0.3 where
    eps > 5.25. The zones of one mass ratio ``eps`` are shaded; ``alpha`` (optional) draws
    a car's horizontal line and its separation points on that boundary.

    Parameters
    ----------
    xi : float, default 0.3
        Damping ratio of every boundary.
    eps_values : sequence of float, default (2, 4, 8, 12, 20)
        The series (1 to 7 values).
    eps : float, optional
        The mass ratio whose zones are shaded; default the middle of the series.
    y0 : float, default 1
        Road amplitude.
    alpha : float, optional
        A car's stiffness ratio to draw as a horizontal line.
    r_max, alpha_max, n_points
        As for :func:`two_branches_figure` (defaults here 7, 10 and 701 points per boundary).
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    MassRatioSeriesFigure
        ``update(xi=, eps=, y0=, alpha=)``.

    Examples
    --------
    >>> print(mass_ratio_series_figure().summary())
    xi = 0.3; eps = 2: one curve; eps = 4: one curve; eps = 8: two branches; eps = 12: two branches; eps = 20: two branches
    """
    return MassRatioSeriesFigure(xi, eps_values, eps, y0, alpha, r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize)
