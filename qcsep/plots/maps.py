"""Maps of the switching model: hysteresis of up and down sweeps and the bifurcation diagram (the atlas map is in atlas_map)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from qcsep import linear
from qcsep.switching import responses as nonlinear
from qcsep.paper import LOW_DAMPING as LOW
from qcsep._validate import check_integer, check_parameter, check_real_array
from qcsep.switching.responses import PoincareSamples, Sweep
from qcsep.plots._artists import _runs, _separation_collection
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots._style import (
    FIGSIZE,
    _DRAW_CEILING,
    CONTACT_COLOR,
    OKABE_ITO,
    R_LABEL,
    SEPARATION_EDGE,
    SEPARATION_FILL,
    SEPARATION_HATCH,
    THRESHOLD_LABEL,
    _params_text,
)
from qcsep.suspension import Suspension


def _r_values(r_values, default: np.ndarray) -> np.ndarray:
    if r_values is None:
        return default
    r = np.atleast_1d(check_real_array("r_values", r_values, lower=0.0, inclusive=False)).ravel()
    if r.size == 0:
        raise ValueError("r_values must hold at least one frequency ratio; got none")
    return r


def _sweeps_differ(up: Sweep, down: Sweep, rtol: float) -> np.ndarray:
    down_max = down.max_xt[::-1]
    return np.abs(up.max_xt - down_max) > rtol * np.maximum(1.0, np.abs(down_max))


@dataclass(frozen=True)
class HysteresisData:
    car: Suspension
    up: Sweep
    down: Sweep
    linear_r: np.ndarray
    linear_xt: np.ndarray  # eq. (5) on a fine grid
    points: np.ndarray  # linear separation points in the r range


class HysteresisFigure(LiveFigure):
    """max Xt of an upward and a downward frequency sweep: where they differ, two responses coexist.

    ``update(alpha=, eps=, xi=)``; the parameters are those of :func:`hysteresis_figure`.
    """

    name = "hysteresis"

    def __init__(self, alpha=LOW["alpha"], eps=LOW["eps"], xi=LOW["xi"], *, r_values=None, figure=None, figsize=FIGSIZE):
        self.r_values = np.sort(_r_values(r_values, np.linspace(0.3, 1.1, 33)))
        super().__init__(dict(alpha=alpha, eps=eps, xi=xi), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def _compute(self, params) -> HysteresisData:
        car = Suspension(params["alpha"], params["eps"], params["xi"])
        r = self.r_values
        up = nonlinear.frequency_sweep(car, r, direction="up", progress=False)
        down = nonlinear.frequency_sweep(car, r, direction="down", progress=False)
        fine = np.linspace(r[0], r[-1], 800)
        pts = linear.separation_points(car)
        return HysteresisData(
            car, up, down, fine, np.minimum(linear.relative_amplitude(car, fine), _DRAW_CEILING), pts[(pts >= r[0]) & (pts <= r[-1])]
        )

    @property
    def up(self) -> Sweep:
        """The upward sweep (:class:`qcsep.Sweep`)."""
        return self.data.up

    @property
    def down(self) -> Sweep:
        """The downward sweep, in its own (decreasing) order of r."""
        return self.data.down

    def differ(self, rtol: float = 1e-3) -> np.ndarray:
        """Where the up and the down sweep reach different steady states (by max Xt), on ``r_values``."""
        return _sweeps_differ(self.data.up, self.data.down, rtol)

    def summary(self) -> str:
        differ = self.differ()
        if not differ.any():
            return "up and down sweeps agree everywhere: no hysteresis on this grid"
        r = self.r_values[differ]
        return f"up and down sweeps differ for {r.min():.4f} <= r <= {r.max():.4f} ({np.count_nonzero(differ)} of {differ.size} points)"

    def _build(self) -> None:
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_yscale("log")
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel("largest relative tire displacement\n" r"$\max X_t$ over the steady orbit (static tire deflections)")
        ax.grid(True, which="both", color="0.92")
        a["coexist"] = _separation_collection(ax, transform=ax.get_xaxis_transform())
        a["threshold"] = ax.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=THRESHOLD_LABEL)
        a["linear"] = ax.plot([], [], color="0.35", ls=":", lw=1.6, zorder=2.5, label="linear model (eq. 5)")[0]
        a["up"] = ax.plot([], [], "^-", color=CONTACT_COLOR, ms=5, lw=1.4, zorder=4, label="sweep up (r increasing)")[0]
        a["down"] = ax.plot([], [], "v--", color=OKABE_ITO["vermillion"], ms=5, lw=1.4, zorder=4.5, label="sweep down (r decreasing)")[0]
        a["points"] = ax.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.4, zorder=5, label="linear separation points")[0]
        coexist = Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label="up and down sweeps differ")
        self._legend([a["up"], a["down"], a["linear"], a["threshold"], a["points"], coexist], loc="upper right", fontsize=7.5)

    def _draw(self, d: HysteresisData) -> None:
        r, a, car = self.r_values, self.artists, d.car
        down_max = d.down.max_xt[::-1]
        a["up"].set_data(r, d.up.max_xt)
        a["down"].set_data(r, down_max)
        a["linear"].set_data(d.linear_r, d.linear_xt)
        a["points"].set_data(d.points, np.ones_like(d.points))
        differ = _sweeps_differ(d.up, d.down, 1e-3)
        step = 0.5 * (r[1] - r[0]) if r.size > 1 else 0.01
        a["coexist"].set_verts([np.array([[r[s] - step, 0], [r[e - 1] + step, 0], [r[e - 1] + step, 1], [r[s] - step, 1]]) for s, e in _runs(differ)])
        top = float(np.nanmax(np.r_[d.up.max_xt, down_max]))
        self.ax.set_xlim(r[0], r[-1])
        self.ax.set_ylim(0.5 * min(float(np.nanmin(np.r_[d.up.max_xt, down_max])), 1.0), 2.0 * max(top, 1.0))
        self.ax.set_title("hysteresis: " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0), fontsize=10)


def hysteresis_figure(
    alpha: float = LOW["alpha"], eps: float = LOW["eps"], xi: float = LOW["xi"], *, r_values=None, figure: Figure | None = None, figsize=FIGSIZE
) -> HysteresisFigure:
    """Upward against downward frequency sweep of the switching model (:func:`qcsep.frequency_sweep`).

    Each sweep continues every steady state from the previous one, as a slow physical
    sweep would, so a response that coexists with another shows up as a difference between
    the two (shaded). At low damping a downward sweep can keep the wheel hopping below the
    first separation point of eq. (5), where the upward sweep is still in contact.

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1); default :data:`qcsep.paper.LOW_DAMPING`, (3, 8, 0.08).
    r_values : array_like, optional
        Frequency ratios; default 33 values from 0.3 to 1.1.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    HysteresisFigure
        ``update(alpha=, eps=, xi=)`` (re-runs both sweeps); ``up``, ``down`` (:class:`qcsep.Sweep`),
        ``differ()``.

    Examples
    --------
    >>> fig = hysteresis_figure()
    >>> print(fig.summary())
    up and down sweeps differ for 0.3750 <= r <= 0.5750 (9 of 33 points)
    """
    return HysteresisFigure(alpha, eps, xi, r_values=r_values, figure=figure, figsize=figsize)


@dataclass(frozen=True)
class BifurcationData:
    car: Suspension
    poincare: PoincareSamples
    points: np.ndarray  # linear separation points in the r range


class BifurcationFigure(LiveFigure):
    """Poincare samples of Xt against r: one dot per period-1 orbit, n dots for period n, a cloud otherwise.

    ``update(alpha=, eps=, xi=)``; the parameters are those of :func:`bifurcation_figure`.
    """

    name = "bifurcation"

    def __init__(self, alpha=LOW["alpha"], eps=LOW["eps"], xi=LOW["xi"], *, r_values=None, transient=500, samples=32, figure=None, figsize=FIGSIZE):
        self.r_values = _r_values(r_values, np.linspace(3.4, 5.4, 41))
        self.transient = check_integer("transient", transient, 0)
        self.samples = check_integer("samples", samples, 1)
        super().__init__(dict(alpha=alpha, eps=eps, xi=xi), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def _compute(self, params) -> BifurcationData:
        car = Suspension(params["alpha"], params["eps"], params["xi"])
        poincare = nonlinear.poincare_samples(car, self.r_values, transient=self.transient, samples=self.samples, progress=False)
        pts = linear.separation_points(car)
        return BifurcationData(car, poincare, pts[(pts >= self.r_values.min()) & (pts <= self.r_values.max())])

    @property
    def poincare(self) -> PoincareSamples:
        """The samples drawn (:class:`qcsep.PoincareSamples`)."""
        return self.data.poincare

    def distinct_samples(self, tol: float = 1e-4) -> np.ndarray:
        """Number of distinct Poincare samples at each r (1: period 1, n: period n, many: not periodic).

        Samples closer than ``tol`` (relative to 1 + |Xt|) count as one: at low damping an orbit is
        approached slowly, and 1e-4 is far below what the diagram resolves.
        """
        out = []
        for row in self.data.poincare.xt:
            s = np.sort(row)
            out.append(1 + int(np.count_nonzero(np.diff(s) > tol * (1.0 + np.abs(s[1:])))))
        return np.array(out)

    def _build(self) -> None:
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel("Poincaré samples of $X_t$ (static tire deflections)\n" r"once per forcing period, at $t = kT$")
        ax.grid(True, color="0.92")
        a["threshold"] = ax.axhline(
            1.0, color="k", lw=1.0, ls="--", zorder=2, label=r"$X_t = 1$ (a sample above it: the tire is in the air at $t = kT$)"
        )
        a["sample_dots"] = ax.plot([], [], "o", ms=1.6, color=CONTACT_COLOR, alpha=0.7, zorder=3, label="Xt at t = kT after the transient")[0]
        a["points"] = ax.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.4, zorder=5, label="linear separation points (on y = 1)")[0]
        self._legend([a["sample_dots"], a["threshold"], a["points"]], loc="upper left", fontsize=7.5)

    def _draw(self, d: BifurcationData) -> None:
        r = np.repeat(d.poincare.r, self.samples)
        x = d.poincare.xt.ravel()
        self.artists["sample_dots"].set_data(r, x)
        self.artists["points"].set_data(d.points, np.ones_like(d.points))
        self.ax.set_xlim(self.r_values.min(), self.r_values.max())
        lo, hi = float(x.min()), float(max(x.max(), 1.0))
        pad = 0.08 * (hi - lo)
        self.ax.set_ylim(lo - pad, hi + 3 * pad)
        car = d.car
        self.ax.set_title(
            f"bifurcation diagram ({self.transient} periods of transient, {self.samples} samples): "
            + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi),
            fontsize=9,
        )


def bifurcation_figure(
    alpha: float = LOW["alpha"],
    eps: float = LOW["eps"],
    xi: float = LOW["xi"],
    *,
    r_values=None,
    transient: int = 500,
    samples: int = 32,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> BifurcationFigure:
    """A bifurcation diagram of the switching model from :func:`qcsep.poincare_samples`.

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1); default :data:`qcsep.paper.LOW_DAMPING`, (3, 8, 0.08), which has a period-7 orbit at r = 4.3.
    r_values : array_like, optional
        Frequency ratios in sweep order; default 41 values from 3.4 to 5.4.
    transient : int, default 500
        Periods discarded at each r, each r starting from the previous one's last state. At
        xi ~ 0.08 orbits near a bifurcation are approached slowly: 200 periods leave visible
        transients; for a clean period count at one r use 1000 or more (as in the example).
    samples : int, default 32
        Periods sampled at each r.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    BifurcationFigure
        ``update(alpha=, eps=, xi=)`` (recomputes); ``poincare`` (:class:`qcsep.PoincareSamples`),
        ``distinct_samples()``.

    Examples
    --------
    >>> fig = bifurcation_figure(r_values=[3.4, 4.3], transient=1000, samples=14)
    >>> fig.distinct_samples().tolist()  # period 1, then period 7
    [1, 7]
    """
    return BifurcationFigure(alpha, eps, xi, r_values=r_values, transient=transient, samples=samples, figure=figure, figsize=figsize)


# --------------------------------------------------------------------------- the nonlinear separation atlas
