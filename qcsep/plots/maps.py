"""Maps of the switching model: hysteresis of up and down sweeps, the bifurcation diagram, the nonlinear separation atlas."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from qcsep import linear, nonlinear
from qcsep._validate import check_instance, check_integer, check_parameter, check_real_array
from qcsep.nonlinear import PoincareSamples, Sweep
from qcsep.plots._artists import _boundary_line, _runs, _separation_collection
from qcsep.plots._base import LiveFigure
from qcsep.plots.boundary import _band_with_edges
from qcsep.plots._style import (
    _DRAW_CEILING,
    ALPHA_LABEL,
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

    def __init__(self, alpha=3.0, eps=8.0, xi=0.08, *, r_values=None, figure=None, figsize=(7.5, 4.8)):
        self.r_values = np.sort(_r_values(r_values, np.linspace(0.3, 1.1, 33)))
        super().__init__(dict(alpha=alpha, eps=eps, xi=xi), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def _compute(self, params) -> HysteresisData:
        car = Suspension(params["alpha"], params["eps"], params["xi"])
        r = self.r_values
        up = nonlinear.frequency_sweep(car, r, "up", progress=False)
        down = nonlinear.frequency_sweep(car, r, "down", progress=False)
        fine = np.linspace(r[0], r[-1], 800)
        pts = linear.separation_points(car)
        return HysteresisData(car, up, down, fine, np.minimum(linear.relative_amplitude(fine, car), _DRAW_CEILING), pts[(pts >= r[0]) & (pts <= r[-1])])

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


def hysteresis_figure(alpha: float = 3.0, eps: float = 8.0, xi: float = 0.08, *, r_values=None, figure: Figure | None = None, figsize=(7.5, 4.8)) -> HysteresisFigure:
    """Upward against downward frequency sweep of the switching model (:func:`qcsep.frequency_sweep`).

    Each sweep continues every steady state from the previous one, as a slow physical
    sweep would, so a response that coexists with another shows up as a difference between
    the two (shaded). At low damping a downward sweep can keep the wheel hopping below the
    first separation point of eq. (5), where the upward sweep is still in contact.

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1); default (3, 8, 0.08).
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

    def __init__(self, alpha=3.0, eps=8.0, xi=0.08, *, r_values=None, transient=500, samples=32, figure=None, figsize=(7.5, 4.8)):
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
        a["threshold"] = ax.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=r"$X_t = 1$ (a sample above it: the tire is in the air at $t = kT$)")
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
        self.ax.set_title(f"bifurcation diagram ({self.transient} periods of transient, {self.samples} samples): "
                          + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi), fontsize=9)


def bifurcation_figure(alpha: float = 3.0, eps: float = 8.0, xi: float = 0.08, *, r_values=None, transient: int = 500, samples: int = 32, figure: Figure | None = None, figsize=(7.5, 4.8)) -> BifurcationFigure:
    """A bifurcation diagram of the switching model from :func:`qcsep.poincare_samples`.

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1); default (3, 8, 0.08), which has a period-7 orbit at r = 4.3.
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

#: Default grid of :func:`atlas_figure` when no dataset is given (the figures command's): coarse,
#: a few seconds; r denser at low r, where the bistable band of the hopping wheel lies.
ATLAS_ALPHA = np.linspace(1.0, 10.0, 10)
ATLAS_R = np.round(np.geomspace(0.25, 6.0, 20), 4)
_NON_PERIODIC = (("quasi-periodic", 1, "^", OKABE_ITO["bluish_green"]), ("chaotic", 2, "X", OKABE_ITO["vermillion"]),
                 ("unconverged", 3, "s", "0.55"))


@dataclass(frozen=True)
class AtlasData:
    """One (eps, xi) slice of an atlas: 2-D arrays (alpha, r), and the linear boundary on a fine r grid."""

    eps: float
    xi: float
    y0: float
    alpha: np.ndarray
    r: np.ndarray
    cells: dict  # variable name -> 2-D array (alpha, r)
    boundary: tuple  # (r, alpha) of the linear separation boundary, NaN-separated
    computed: bool  # True: computed here; False: read from the given dataset


def _edges(x: np.ndarray, log: bool = False) -> np.ndarray:
    """Cell edges around centres ``x`` (midpoints, geometric with ``log``; half a step beyond the ends)."""
    if x.size == 1:
        return np.array([x[0] * 0.9, x[0] * 1.1])
    if log:
        return np.exp(_edges(np.log(x)))
    mid = 0.5 * (x[1:] + x[:-1])
    return np.r_[2 * x[0] - mid[0], mid, 2 * x[-1] - mid[-1]]


_TICKS = (0.1, 0.25, 0.5, 1, 2, 4, 6, 10, 20, 50, 100, 200)
_FINE_TICKS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1, 1.5, 2, 3, 4, 5, 6, 8, 10, 15, 20, 30, 50, 100, 200)


def _log_ticks(low: float, high: float) -> list[float]:
    """Round r ticks for a log axis from ``low`` to ``high``: at least three where the range allows."""
    coarse = [t for t in _TICKS if low <= t <= high]
    return coarse if len(coarse) >= 3 else [t for t in _FINE_TICKS if low <= t <= high]


def _cells(n: int) -> str:
    return f"{n} cell" if n == 1 else f"{n} cells"


def _cell_runs(mask: np.ndarray, r_edges: np.ndarray, a_edges: np.ndarray) -> list[np.ndarray]:
    """Rectangles over the True cells of ``mask`` (alpha, r), merged along r."""
    polys = []
    for i, row in enumerate(mask):
        for s, e in _runs(row):
            x0, x1, y0, y1 = r_edges[s], r_edges[e], a_edges[i], a_edges[i + 1]
            polys.append(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]))
    return polys


class AtlasFigure(LiveFigure):
    """The nonlinear separation atlas in the (r, alpha) plane, swept up and down, over the linear boundary.

    ``update(eps=, xi=, y0=)``; the parameters are those of :func:`atlas_figure`.
    """

    name = "atlas"

    def __init__(self, eps=None, xi=None, y0=None, *, dataset=None, alpha_values=None, r_values=None, workers=None,
                 figure=None, figsize=(10.0, 5.2)):
        self.dataset = None if dataset is None else self._checked_dataset(dataset)
        self.dataset_source = "read from a dataset"
        ds = self.dataset
        self.alpha_values = np.asarray(ds.alpha.values if ds is not None else _r_values(alpha_values, ATLAS_ALPHA), float)
        self.r_values = np.asarray(ds.r.values if ds is not None else _r_values(r_values, ATLAS_R), float)
        if ds is not None and (alpha_values is not None or r_values is not None):
            raise ValueError("alpha_values and r_values come from the dataset; give one or the other")
        self.workers = None if workers is None else check_integer("workers", workers, 1)
        self._cache: dict = {}
        defaults = (float(ds.eps[0]), float(ds.xi[0]), float(ds.attrs.get("y0", 1.0))) if ds is not None else (8.0, 0.08, 1.0)
        params = {k: d if v is None else v for k, v, d in zip(("eps", "xi", "y0"), (eps, xi, y0), defaults)}
        super().__init__(params, figure=figure, figsize=figsize)

    @staticmethod
    def _checked_dataset(ds):
        missing = [v for v in ("up_flight_fraction", "down_flight_fraction", "bistable", "up_kind", "down_kind", "up_period", "down_period")
                   if v not in getattr(ds, "data_vars", ())]
        if missing:
            raise ValueError(f"dataset must be a qcsep.atlas Dataset; it lacks {missing}")
        return ds

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def use_dataset(self, dataset, *, alpha_values=None, r_values=None, source: str = "read from a dataset") -> AtlasFigure:
        """Draw from ``dataset`` (a :func:`qcsep.atlas` result, e.g. a finer one) from now on, and update.

        With ``dataset=None`` the figure computes again, on ``alpha_values`` x ``r_values``
        (default: the current grid). ``source`` says in the title where the dataset came from
        (the notebook-12 panel: "fine atlas"). Returns ``self``.
        """
        self.dataset_source = check_instance("source", source, str)
        if dataset is None:
            self.dataset = None
            self.alpha_values = np.asarray(_r_values(alpha_values, self.alpha_values), float)
            self.r_values = np.asarray(_r_values(r_values, self.r_values), float)
            return self.update()
        ds = self._checked_dataset(dataset)
        if alpha_values is not None or r_values is not None:
            raise ValueError("alpha_values and r_values come from the dataset; give one or the other")
        self.dataset, self.alpha_values, self.r_values = ds, ds.alpha.values.astype(float), ds.r.values.astype(float)
        eps, xi = self.params["eps"], self.params["xi"]
        if not (np.isclose(ds.eps.values, eps).any() and np.isclose(ds.xi.values, xi).any()):
            eps, xi = float(ds.eps[0]), float(ds.xi[0])
        return self.update(eps=eps, xi=xi, y0=float(ds.attrs.get("y0", 1.0)))

    def _slice(self, params):
        """The (eps, xi) slice of the given dataset, or None if it does not hold those values."""
        ds = self.dataset
        if ds is None or not np.isclose(float(ds.attrs.get("y0", 1.0)), params["y0"]):
            return None
        ie, ix = np.flatnonzero(np.isclose(ds.eps.values, params["eps"])), np.flatnonzero(np.isclose(ds.xi.values, params["xi"]))
        return ds.isel(eps=int(ie[0]), xi=int(ix[0])) if ie.size and ix.size else None

    def _compute(self, params) -> AtlasData:
        from qcsep.atlas import atlas

        key = (params["eps"], params["xi"], params["y0"])
        cache_key = (*key, self.alpha_values.tobytes(), self.r_values.tobytes())
        cut = self._slice(params)
        computed = cut is None
        if computed:
            if cache_key not in self._cache:  # the last 8 atlases computed: a slider moved back costs nothing
                ds = atlas(self.alpha_values, self.r_values, params["eps"], params["xi"], params["y0"], workers=self.workers, progress=False)
                self._cache = {**dict(list(self._cache.items())[-7:]), cache_key: ds.isel(eps=0, xi=0)}
            cut = self._cache[cache_key]
        cells = {name: np.asarray(cut[name].values) for name in ("up_flight_fraction", "down_flight_fraction", "bistable", "up_kind",
                                                                  "down_kind", "up_period", "down_period", "linear_separated")}
        top = 1.05 * float(_edges(self.alpha_values)[-1])
        r_edges = _edges(self.r_values, log=True)
        fine = np.geomspace(max(float(r_edges[0]), 1e-3), float(r_edges[-1]), 800)
        r, low, high = _band_with_edges(fine, params["eps"], params["xi"], params["y0"])
        return AtlasData(*key, self.alpha_values, self.r_values, cells, _boundary_line(r, low, high, top), computed)

    # --- queries
    def bistable_cells(self) -> list[tuple[float, float]]:
        """(alpha, r) of every cell where the up and down sweeps reach different steady states."""
        d = self.data
        ia, ir = np.nonzero(d.cells["bistable"])
        return [(float(d.alpha[i]), float(d.r[j])) for i, j in zip(ia, ir)]

    def counts(self) -> dict[str, int]:
        """Cells per kind over both sweeps: bistable, period n >= 2, quasi-periodic, chaotic, unconverged."""
        c = self.data.cells
        out = {"cells": int(c["bistable"].size), "bistable": int(np.count_nonzero(c["bistable"]))}
        out["period n >= 2"] = sum(int(np.count_nonzero((c[f"{d}_kind"] == 0) & (c[f"{d}_period"] >= 2))) for d in ("up", "down"))
        for kind, code, _, _ in _NON_PERIODIC:
            out[kind] = sum(int(np.count_nonzero(c[f"{d}_kind"] == code)) for d in ("up", "down"))
        return out

    def summary(self) -> str:
        n = self.counts()
        band = self.bistable_cells()
        text = f"{n['bistable']} of {n['cells']} cells bistable"
        if band:
            r = [rb for _, rb in band]
            text += f" (r from {min(r):.3g} to {max(r):.3g})"
        others = ", ".join(f"{v} {k}" for k, v in n.items() if k not in ("cells", "bistable") and v)
        return text + "; " + (others + " (cells of both sweeps)" if others else "every steady state of period 1")

    # --- lifecycle
    def _build(self) -> None:
        from matplotlib import colormaps
        from matplotlib.cm import ScalarMappable
        from matplotlib.collections import PolyCollection
        from matplotlib.colors import Normalize

        from matplotlib.ticker import FuncFormatter, NullLocator

        # Fixed fractions instead of constrained layout: the legend sits below both maps, and
        # constrained layout would count it as the left map's and push the maps apart.
        self.figure.set_layout_engine("none")
        width, gap, left, bottom, height = 0.37, 0.02, 0.085, 0.28, 0.59  # room for 3 legend rows below
        up = self.figure.add_axes((left, bottom, width, height))
        down = self.figure.add_axes((left + width + gap, bottom, width, height), sharey=up)
        cax = self.figure.add_axes((left + 2 * width + gap + 0.015, bottom, 0.015, height))
        a = self.artists
        self._cmap, self._norm = colormaps["YlOrBr"], Normalize(0.0, 1.0)
        for ax, d, title in ((up, "up", "swept up (r increasing)"), (down, "down", "swept down (r decreasing)")):
            ax.set_xlabel(R_LABEL if d == "up" else r"frequency ratio $r = \omega/\omega_s$")
            # Log r: the bistable band (r < 1) and the period-n cells (r ~ 4-6) both get room.
            ax.set_xscale("log")
            ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
            ax.xaxis.set_minor_locator(NullLocator())
            ax.set_title(title, fontsize=10)
            a[f"{d}_mesh"] = None
            a[f"{d}_bistable"] = PolyCollection([], facecolors="none", edgecolors="k", hatch="xxx", linewidths=0.0, zorder=3)
            ax.add_collection(a[f"{d}_bistable"], autolim=False)
            a[f"{d}_boundary"] = ax.plot([], [], color="k", lw=1.8, zorder=4, label="linear separation boundary (eq. 5): separated below")[0]
            a[f"{d}_period_n"] = ax.plot([], [], "o", ms=6, mfc="white", mec="k", mew=1.1, ls="none", zorder=5, label="period n ≥ 2")[0]
            for kind, _, marker, color in _NON_PERIODIC:
                a[f"{d}_{kind}"] = ax.plot([], [], marker, ms=6, mfc=color, mec="k", mew=0.7, ls="none", zorder=5, label=kind)[0]
        up.set_ylabel(ALPHA_LABEL)
        down.tick_params(labelleft=False)
        bar = self.figure.colorbar(ScalarMappable(self._norm, self._cmap), cax=cax)
        bar.set_label("flight fraction\n(share of the period with the tire off the road)", fontsize=9)
        self._bistable_handle = Patch(facecolor="white", edgecolor="k", hatch="xxx", label="bistable: up and down sweeps differ")
        # Legend keys stand apart from the maps' artists (a kind may be drawn on the down map only,
        # with no data on the up map's line): each lists what either map draws.
        self._keys = {"period_n": Line2D([], [], marker="o", ms=6, mfc="white", mec="k", mew=1.1, ls="none", label="_period_n")}
        for kind, _, marker, color in _NON_PERIODIC:
            self._keys[kind] = Line2D([], [], marker=marker, ms=6, mfc=color, mec="k", mew=0.7, ls="none", label=f"_{kind}")
        handles = [a["up_boundary"], self._bistable_handle, *self._keys.values()]
        ncols = 3 if self.figure.get_figwidth() >= 9.0 else 2  # a narrow figure: two columns fit
        self._legend(handles, loc="lower center", bbox_to_anchor=(0.5, 0.01), bbox_transform=self.figure.transFigure, ncols=ncols,
                     fontsize=8, framealpha=1.0)
        self.title = self.figure.suptitle("", fontsize=10.5)

    def _draw(self, d: AtlasData) -> None:
        a, c = self.artists, d.cells
        r_edges, a_edges = _edges(d.r, log=True), _edges(d.alpha)
        counts = {"period_n": 0, **{k: 0 for k, *_ in _NON_PERIODIC}}
        for ax, side in zip(self.figure.axes[:2], ("up", "down")):
            mesh = a[f"{side}_mesh"]
            values = c[f"{side}_flight_fraction"]
            if mesh is None or mesh.get_array().shape != values.shape:
                if mesh is not None:  # a new grid (use_dataset): the mesh's cells change, not only their values
                    mesh.remove()
                a[f"{side}_mesh"] = mesh = ax.pcolormesh(r_edges, a_edges, values, cmap=self._cmap, norm=self._norm, zorder=1)
            mesh.set_array(values)
            a[f"{side}_bistable"].set_verts(_cell_runs(c["bistable"], r_edges, a_edges))
            a[f"{side}_boundary"].set_data(*d.boundary)
            kind, period = c[f"{side}_kind"], c[f"{side}_period"]
            rr, aa = np.meshgrid(d.r, d.alpha)
            with np.errstate(invalid="ignore"):
                mask = (kind == 0) & (period >= 2)
            a[f"{side}_period_n"].set_data(rr[mask], aa[mask])
            counts["period_n"] += int(mask.sum())
            for name, code, _, _ in _NON_PERIODIC:
                a[f"{side}_{name}"].set_data(rr[kind == code], aa[kind == code])
                counts[name] += int(np.count_nonzero(kind == code))
            ax.set_xlim(r_edges[0], r_edges[-1])
            ax.set_xticks(_log_ticks(r_edges[0], r_edges[-1]))
            ax.set_ylim(a_edges[0], a_edges[-1])
        # The legend lists only what is drawn (a label starting with "_" is left out).
        n_bistable = int(np.count_nonzero(c["bistable"]))
        self._bistable_handle.set_label(f"bistable: up and down sweeps differ ({_cells(n_bistable)})" if n_bistable else "_bistable")
        self._keys["period_n"].set_label(f"period n ≥ 2 ({_cells(counts['period_n'])})" if counts["period_n"] else "_period_n")
        for name, *_ in _NON_PERIODIC:
            self._keys[name].set_label(f"{name} ({_cells(counts[name])})" if counts[name] else f"_{name}")
        source = "computed" if d.computed else self.dataset_source
        self.title.set_text(f"nonlinear separation atlas ({d.alpha.size} x {d.r.size} cells, {source}): "
                            + _params_text(eps=d.eps, xi=d.xi, y0=d.y0))


def atlas_figure(eps: float | None = None, xi: float | None = None, y0: float | None = None, *, dataset=None, alpha_values=None,
                 r_values=None, workers: int | None = None, figure: Figure | None = None, figsize=(10.0, 5.2)) -> AtlasFigure:
    """The nonlinear separation atlas (:func:`qcsep.atlas`) over the linear separation boundary (Figs. 4-6).

    Two maps in the (r, alpha) plane, swept up and swept down: the flight fraction of each
    cell's steady state as colour, the linear boundary (eq. 5, the wheel separates below it
    in the linear model) as a black line, the cells where the two sweeps differ (bistable)
    hatched, and the cells whose steady state is periodic with period n >= 2, quasi-periodic,
    chaotic or unconverged marked. The linear map is wrong where there is colour above the line
    (the wheel hops where the linear model says contact) and in the hatched band (the answer
    depends on the car's history, which a linear model cannot have).

    Parameters
    ----------
    eps, xi, y0 : float, optional
        Mass ratio, damping ratio, road amplitude. Default the dataset's first (eps, xi) and its
        y0, or (8, 0.08, 1) without a dataset.
    dataset : xarray.Dataset, optional
        A :func:`qcsep.atlas` result to draw from (e.g. a fine one computed once); ``update`` to
        an (eps, xi) it does not hold computes an atlas on its grid. Without it, an atlas is
        computed on ``alpha_values`` x ``r_values``.
    alpha_values, r_values : array_like, optional
        The grid when no dataset is given; default :data:`ATLAS_ALPHA` (10 values 1-10) and
        :data:`ATLAS_R` (20 values 0.25-6, geometric). Coarse: each cell costs two steady states.
    workers : int, optional
        Local processes for the atlas (:func:`qcsep.atlas`; default one per core).
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    AtlasFigure
        ``update(eps=, xi=, y0=)``, ``use_dataset(ds)``, ``counts()``, ``bistable_cells()``.

    Examples
    --------
    >>> import numpy as np
    >>> fig = atlas_figure(8, 0.08, alpha_values=[3.0], r_values=np.arange(0.3, 0.64, 0.04), workers=1)
    >>> [round(r, 2) for _, r in fig.bistable_cells()]
    [0.38, 0.42, 0.46, 0.5, 0.54, 0.58]
    """
    return AtlasFigure(eps, xi, y0, dataset=dataset, alpha_values=alpha_values, r_values=r_values, workers=workers, figure=figure, figsize=figsize)
