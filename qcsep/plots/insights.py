"""Notebook 11's insights on eq. (5): the damping-invariant points, the high-frequency limit and xi_c(eps), where the boundary splits."""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Sequence

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure

from qcsep import linear, paper
from qcsep._validate import check_integer, check_parameter, check_real, check_real_array
from qcsep.plots._artists import _place_labels, _runs, _set_texts, _text_pool
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots._style import (
    FIGSIZE,
    _DRAW_CEILING,
    _XI_LINE_STYLES,
    ALPHA_LABEL,
    CONTACT_COLOR,
    CONTACT_FILL,
    OKABE_ITO,
    R_LABEL,
    SEPARATION_EDGE,
    SEPARATION_FILL,
    SEPARATION_HATCH,
    _cividis,
    _params_text,
)
from qcsep.suspension import Suspension


@dataclass(frozen=True)
class DampingInvariantData:
    alpha: float
    eps: float
    curves: list  # |Xt/Y0| on the r grid, one per xi
    r: np.ndarray  # the damping-invariant points
    value: np.ndarray  # |Xt/Y0| there (the same for every xi)


class DampingInvariantFigure(LiveFigure):
    """|Xt/Y0| for many damping ratios: every curve passes through the same points.

    ``update(alpha=, eps=)``; the parameters are those of :func:`damping_invariant_figure`.
    """

    name = "damping_invariant_points"

    def __init__(
        self,
        alpha=9.0,
        eps=8.0,
        xi_values=(0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0),
        *,
        r_max=10.0,
        y_max=3.0,
        n_points=2001,
        figure=None,
        figsize=FIGSIZE,
    ):
        self.xi_values = tuple(float(x) for x in check_real_array("xi_values", xi_values, lower=0.0).ravel())
        if not 1 <= len(self.xi_values) <= len(_XI_LINE_STYLES):
            raise ValueError(f"xi_values must hold 1 to {len(_XI_LINE_STYLES)} damping ratios; got {len(self.xi_values)}")
        self.r_max = check_real("r_max", r_max, lower=0.0, inclusive=False)
        self.y_max = check_real("y_max", y_max, lower=0.0, inclusive=False)
        self.r_grid = np.linspace(0.0, self.r_max, check_integer("n_points", n_points, 2))
        super().__init__(dict(alpha=alpha, eps=eps), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def _compute(self, params) -> DampingInvariantData:
        alpha, eps = params["alpha"], params["eps"]
        curves = [np.minimum(linear.relative_amplitude(Suspension(alpha, eps, xi), self.r_grid), _DRAW_CEILING) for xi in self.xi_values]
        r_inv = linear.damping_invariant_points(alpha, eps)
        # The value there is the same for every xi; xi = 1 avoids any undamped resonance.
        return DampingInvariantData(alpha, eps, curves, r_inv, linear.relative_amplitude(Suspension(alpha, eps, 1.0), r_inv))

    def invariant_points(self) -> tuple[np.ndarray, np.ndarray]:
        """(r, |Xt/Y0|) of the marked points."""
        return self.data.r, self.data.value

    def summary(self) -> str:
        r, y = self.invariant_points()
        return "damping-invariant points: " + ", ".join(f"r = {a:.4f} (|Xt/Y0| = {b:.4f})" for a, b in zip(r, y))

    def _build(self) -> None:
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlim(0.0, self.r_max)
        ax.set_ylim(0.0, self.y_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(r"amplitude ratio $|X_t/Y_0|$ (eq. 5)")
        ax.grid(True, color="0.9")
        ax.axhline(1.0, color="k", lw=0.8, ls=(0, (1, 2)), zorder=1, label=r"$|X_t/Y_0| = 1$ (separation at $Y_0 = 1$)")
        a["curves"] = [
            ax.plot([], [], color=c, ls=ls, lw=1.5, zorder=2, label=f"ξ = {x:g}")[0]
            for c, ls, x in zip(_cividis(len(self.xi_values)), _XI_LINE_STYLES, self.xi_values)
        ]
        a["points"] = ax.plot([], [], "o", ms=10, mfc="none", mec=OKABE_ITO["vermillion"], mew=2.2, zorder=5, label="damping-invariant points")[0]
        a["point_labels"] = _text_pool(
            ax, 4, fontsize=8.5, zorder=6, ha="left", va="bottom", bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.6", alpha=0.95)
        )
        self._legend([*a["curves"], a["points"], ax.get_lines()[0]], loc="upper right", fontsize=7.5, ncols=2)

    def _draw(self, d: DampingInvariantData) -> None:
        for line, y in zip(self.artists["curves"], d.curves):
            line.set_data(self.r_grid, y)
        self.artists["points"].set_data(d.r, d.value)
        # Every curve passes through the points: each label beside its point where it covers none of
        # them (points outside the axes get none).
        shown = [(r, y) for r, y in zip(d.r, d.value) if 0.0 <= r <= self.r_max and 0.0 <= y <= self.y_max]
        _set_texts(self.artists["point_labels"], [(r, y, f"r = {r:.4f}\n|Xt/Y0| = {y:.4f}") for r, y in shown])
        _place_labels(self.ax, self.artists["point_labels"], shown, short=[f"r = {r:.4f}" for r, _ in shown])
        self.ax.set_title("every damping ratio gives a curve through the same points: " + _params_text(alpha=d.alpha, eps=d.eps), fontsize=9.5)


def damping_invariant_figure(
    alpha: float = 9.0,
    eps: float = 8.0,
    xi_values: Sequence[float] = (0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0),
    *,
    r_max: float = 10.0,
    y_max: float = 3.0,
    n_points: int = 2001,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> DampingInvariantFigure:
    """Eq. (5) for many damping ratios, with the damping-invariant points marked.

    Parameters
    ----------
    alpha, eps : float
        Stiffness and mass ratio.
    xi_values : sequence of float
        The damping ratios drawn (1 to 8).
    r_max : float, default 10
        Right end of the r axis, > 0.
    y_max : float, default 3
        Top of the y axis, > 0.
    n_points : int, default 2001
        Points per curve.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    DampingInvariantFigure
        ``update(alpha=, eps=)``; ``invariant_points()``.

    Examples
    --------
    >>> print(damping_invariant_figure().summary())
    damping-invariant points: r = 1.2426 (|Xt/Y0| = 0.2071), r = 7.2426 (|Xt/Y0| = 1.2071)
    """
    return DampingInvariantFigure(alpha, eps, xi_values, r_max=r_max, y_max=y_max, n_points=n_points, figure=figure, figsize=figsize)


@dataclass(frozen=True)
class HighFrequencyData:
    car: Suspension
    excess: np.ndarray  # |Xt/Y0| - 1 on the r grid (eq. 5)
    boundary: np.ndarray  # alpha_b(r) at Y0 = 1


class HighFrequencyFigure(LiveFigure):
    """Why every car separates at high r when Y0 = 1: |Xt/Y0| -> 1 from above, alpha_b ~ sqrt(2) r.

    ``update(alpha=, eps=, xi=)``; the parameters are those of :func:`high_frequency_figure`.
    """

    name = "high_frequency_limit"

    def __init__(self, alpha=6.0, eps=4.0, xi=0.4, *, r_min=2.0, r_max=200.0, n_points=800, figure=None, figsize=(9.0, 4.2)):
        r_min = check_real("r_min", r_min, lower=0.0, inclusive=False)
        r_max = check_real("r_max", r_max, lower=r_min, inclusive=False)
        self.r_grid = np.geomspace(r_min, r_max, check_integer("n_points", n_points, 2))
        super().__init__(dict(alpha=alpha, eps=eps, xi=xi), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def _compute(self, params) -> HighFrequencyData:
        car = Suspension(params["alpha"], params["eps"], params["xi"])
        return HighFrequencyData(car, linear.relative_amplitude(car, self.r_grid) - 1.0, linear.separation_boundary(self.r_grid, car.eps, xi=car.xi))

    def _build(self) -> None:
        ax1, ax2 = self.figure.subplots(1, 2)
        a = self.artists
        for ax in (ax1, ax2):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(R_LABEL.replace(" (angular frequencies)", "\n(angular frequencies)"))
            ax.grid(True, which="both", color="0.92")
        ax1.set_ylabel(r"excess over 1: $|X_t/Y_0| - 1$")
        a["excess"] = ax1.plot([], [], color=CONTACT_COLOR, lw=2.0, label=r"eq. (5), where $|X_t/Y_0| > 1$")[0]
        a["excess_asymptote"] = ax1.plot([], [], color="k", ls="--", lw=1.2, label=r"$\alpha^2 / r^2$")[0]
        a["below_one"] = PolyCollection(
            [],
            facecolors=[CONTACT_FILL],
            edgecolors=[CONTACT_COLOR],
            linewidths=0.8,
            zorder=0.5,
            transform=ax1.get_xaxis_transform(),
            label=r"$|X_t/Y_0| < 1$: in contact",
        )
        ax1.add_collection(a["below_one"], autolim=False)
        self._legend([a["excess"], a["excess_asymptote"], a["below_one"]], loc="lower left", fontsize=7.5, framealpha=None)
        ax2.set_ylabel(ALPHA_LABEL + "\n" + r"on the boundary, $\alpha_b(r)$ at $Y_0 = 1$")
        a["boundary"] = ax2.plot([], [], color="k", lw=2.0, label=r"separation boundary $\alpha_b(r)$")[0]
        a["boundary_asymptote"] = ax2.plot([], [], color=OKABE_ITO["vermillion"], ls="--", lw=1.4, label=r"$\sqrt{2}\, r$")[0]
        ax2.legend(loc="upper left", fontsize=7.5)

    def _draw(self, d: HighFrequencyData) -> None:
        r, a, car = self.r_grid, self.artists, d.car
        above = d.excess > 0
        a["excess"].set_data(r[above], d.excess[above])
        a["excess_asymptote"].set_data(r, car.alpha**2 / r**2)
        a["below_one"].set_verts([np.array([[r[s], 0.0], [r[e - 1], 0.0], [r[e - 1], 1.0], [r[s], 1.0]]) for s, e in _runs(~above)])
        ax1, ax2 = self.figure.axes[:2]
        ax1.set_xlim(r[0], r[-1])
        ax1.set_ylim(0.3 * car.alpha**2 / r[-1] ** 2, 3.0 * car.alpha**2 / r[0] ** 2)
        finite = np.isfinite(d.boundary)
        a["boundary"].set_data(r[finite], d.boundary[finite])
        a["boundary_asymptote"].set_data(r, np.sqrt(2.0) * r)
        ax2.set_xlim(r[0], r[-1])
        ax2.set_ylim(0.5 * r[0], 2.0 * np.sqrt(2.0) * r[-1])
        self.figure.suptitle(
            "Y₀ = 1: at high r the tire force swings more than the static load, " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi),
            fontsize=9.5,
        )


def high_frequency_figure(
    alpha: float = 6.0,
    eps: float = 4.0,
    xi: float = 0.4,
    *,
    r_min: float = 2.0,
    r_max: float = 200.0,
    n_points: int = 800,
    figure: Figure | None = None,
    figsize=(9.0, 4.2),
) -> HighFrequencyFigure:
    """The high-frequency limit: |Xt/Y0| - 1 ~ alpha^2 / r^2 > 0 and alpha_b(r) ~ sqrt(2) r.

    Left: the excess of eq. (5) over 1 on log axes with its asymptote alpha^2 / r^2 (from
    |Xt/Y0|^2 = 1 + 2 alpha^2 / r^2 + O(r^-4)). Right: the closed-form boundary at Y0 = 1
    with its asymptote sqrt(2) r.

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1).
    r_min, r_max : float, default 2 and 200
        The r range (log axis), 0 < r_min < r_max.
    n_points : int, default 800
        Points per curve.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    HighFrequencyFigure
        ``update(alpha=, eps=, xi=)``.

    Examples
    --------
    >>> fig = high_frequency_figure()
    >>> r, excess = fig.artists["excess"].get_data()
    >>> bool(abs(excess[-1] * r[-1] ** 2 / 36 - 1) < 0.01)  # alpha^2 / r^2 at r = 200
    True
    """
    return HighFrequencyFigure(alpha, eps, xi, r_min=r_min, r_max=r_max, n_points=n_points, figure=figure, figsize=figsize)


# --------------------------------------------------------------------------------------
# xi_c(eps) (notebook 11)


@dataclass(frozen=True)
class CriticalDampingData:
    xi: float
    crossing: float  # the mass ratio where xi_c(eps) = xi (linear.critical_mass_ratio)
    xi_c: list  # xi_c of each marked mass ratio


class CriticalDampingFigure(LiveFigure):
    """xi_c(eps): below it the separation boundary splits into two branches (Figs. 5 and 6).

    ``update(xi=)``; the parameters are those of :func:`critical_damping_figure`.
    """

    name = "critical_damping"

    def __init__(self, xi=0.3, eps_values=paper.FIG6["eps_values"], *, eps_max=25.0, n_points=600, figure=None, figsize=(7.5, 4.6)):
        self.eps_values = tuple(float(e) for e in check_real_array("eps_values", eps_values, lower=0.0, inclusive=False).ravel())
        self.eps_max = check_real("eps_max", eps_max, lower=0.0, inclusive=False)
        n_points = check_integer("n_points", n_points, 2)
        self.eps_grid = np.linspace(self.eps_max / n_points, self.eps_max, n_points)
        super().__init__(dict(xi=xi), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {"xi": check_parameter("xi", params["xi"])}

    def _compute(self, params) -> CriticalDampingData:
        xi = params["xi"]
        return CriticalDampingData(xi, float(linear.critical_mass_ratio(xi)), [float(linear.critical_damping(e)) for e in self.eps_values])

    def crossing(self) -> float:
        """The mass ratio where xi_c(eps) = xi (:func:`qcsep.linear.critical_mass_ratio`; inf for xi >= 1/2)."""
        return self.data.crossing

    def summary(self) -> str:
        d = self.data
        parts = [f"eps = {e:g}: " + ("two branches" if d.xi < xi_c else "one curve") for e, xi_c in zip(self.eps_values, d.xi_c)]
        return f"xi = {d.xi:g}: xi_c(eps) = xi at eps = {d.crossing:.4f}; " + "; ".join(parts)

    def _build(self) -> None:
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlim(0.0, self.eps_max)
        ax.set_ylim(0.0, 0.6)
        ax.set_xlabel(r"mass ratio $\varepsilon = m_s/m_u$")
        ax.set_ylabel(r"damping ratio $\xi$")
        ax.grid(True, color="0.92")
        xi_c = linear.critical_damping(self.eps_grid)
        a["one_zone"] = ax.fill_between(self.eps_grid, xi_c, 0.6, color=CONTACT_FILL, zorder=0.2, label="ξ ≥ ξc: one boundary curve (Fig. 4)")
        a["two_zone"] = ax.fill_between(
            self.eps_grid,
            0.0,
            xi_c,
            facecolor=SEPARATION_FILL,
            edgecolor=SEPARATION_EDGE,
            hatch=SEPARATION_HATCH,
            lw=0,
            zorder=0.2,
            label="ξ < ξc: two branches and a contact gap (Fig. 5)",
        )
        a["curve"] = ax.plot(self.eps_grid, xi_c, "k-", lw=2.0, zorder=3, label=r"$\xi_c(\varepsilon) = (1 - 1/\sqrt{1+\varepsilon})/2$")[0]
        ax.axhline(0.5, color="k", lw=0.8, ls=(0, (1, 2)), zorder=1)
        ax.text(self.eps_max * 0.99, 0.505, "limit ½ as ε → ∞", ha="right", va="bottom", fontsize=8)
        a["xi_line"] = ax.axhline(self.params["xi"], color=OKABE_ITO["bluish_green"], lw=1.5, zorder=2.5, label="ξ of Fig. 6")
        a["series"] = ax.plot([], [], "o", ms=7, mec="k", mfc="white", zorder=5, label="Fig. 6's mass ratios")[0]
        a["crossing"] = ax.plot([], [], "v", ms=9, color=OKABE_ITO["vermillion"], mec="k", zorder=6, label="ξc(ε) = ξ")[0]
        a["crossing_label"] = ax.text(
            0, 0, "", fontsize=8.5, zorder=7, ha="left", va="top", bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.6", alpha=0.95)
        )
        self._legend([a["curve"], a["one_zone"], a["two_zone"], a["xi_line"], a["series"], a["crossing"]], loc="upper left", fontsize=7.5)

    def _draw(self, d: CriticalDampingData) -> None:
        xi, a = d.xi, self.artists
        a["xi_line"].set_ydata([xi, xi])
        a["xi_line"].set_label(f"ξ = {xi:g}")
        eps = np.asarray(self.eps_values)
        a["series"].set_data(eps, np.full_like(eps, xi))
        if np.isfinite(d.crossing):
            a["crossing"].set_data([d.crossing], [xi])
            a["crossing_label"].set_text(f"ε = {d.crossing:.4g}: two branches for ε > {d.crossing:.4g}")
            a["crossing_label"].set_position((min(d.crossing, 0.6 * self.eps_grid[-1]) + 0.4, xi - 0.02))
        else:
            a["crossing"].set_data([], [])
            a["crossing_label"].set_text("")
        self.ax.set_title("critical damping ξc(ε): where the separation boundary splits", fontsize=10)


def critical_damping_figure(
    xi: float = 0.3,
    eps_values: Sequence[float] = paper.FIG6["eps_values"],
    *,
    eps_max: float = 25.0,
    n_points: int = 600,
    figure: Figure | None = None,
    figsize=(7.5, 4.6),
) -> CriticalDampingFigure:
    """xi_c(eps) in the (eps, xi) plane, with Fig. 6's damping ratio and mass ratios on it.

    Parameters
    ----------
    xi : float, default 0.3
        The damping ratio of a horizontal line (Fig. 6's).
    eps_values : sequence of float
        Mass ratios marked on the line (Fig. 6's 2, 4, 8, 12, 20).
    eps_max : float, default 25
        Right end of the eps axis, > 0.
    n_points : int, default 600
        Points of the xi_c curve.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    CriticalDampingFigure
        ``update(xi=)``; ``crossing()`` is the mass ratio where xi_c = xi.

    Examples
    --------
    >>> fig = critical_damping_figure()
    >>> round(fig.crossing(), 4)  # Fig. 6: two branches for eps > 5.25 at xi = 0.3
    5.25
    """
    return CriticalDampingFigure(xi, eps_values, eps_max=eps_max, n_points=n_points, figure=figure, figsize=figsize)
