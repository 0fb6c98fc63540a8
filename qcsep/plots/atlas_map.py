"""The nonlinear separation atlas as a figure: (alpha, r) maps of the true steady states swept up and down, with
the linear boundary, the kinds of orbit and the bistable band (the figure of notebook 12)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from qcsep._validate import check_instance, check_integer, check_parameter
from qcsep.paper import LOW_DAMPING as LOW
from qcsep.plots._artists import _boundary_line, _runs
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots.boundary import _band_with_edges
from qcsep.plots._style import ALPHA_LABEL, OKABE_ITO, R_LABEL, _params_text


from qcsep.plots.maps import _r_values


#: Default grid of :func:`atlas_figure` when no dataset is given (the figures command's): coarse,
#: a few seconds; r denser at low r, where the bistable band of the hopping wheel lies.
ATLAS_ALPHA = np.linspace(1.0, 10.0, 10)
ATLAS_R = np.round(np.geomspace(0.25, 6.0, 20), 4)
_NON_PERIODIC = (("quasi-periodic", 1, "^", OKABE_ITO["bluish_green"]), ("chaotic", 2, "X", OKABE_ITO["vermillion"]), ("unconverged", 3, "s", "0.55"))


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

    def __init__(self, eps=None, xi=None, y0=None, *, dataset=None, alpha_values=None, r_values=None, workers=None, figure=None, figsize=(10.0, 5.2)):
        self.dataset = None if dataset is None else self._checked_dataset(dataset)
        self.dataset_source = "read from a dataset"
        ds = self.dataset
        self.alpha_values = np.asarray(ds.alpha.values if ds is not None else _r_values(alpha_values, ATLAS_ALPHA), float)
        self.r_values = np.asarray(ds.r.values if ds is not None else _r_values(r_values, ATLAS_R), float)
        if ds is not None and (alpha_values is not None or r_values is not None):
            raise ValueError("alpha_values and r_values come from the dataset; give one or the other")
        self.workers = None if workers is None else check_integer("workers", workers, 1)
        self._cache: dict = {}
        defaults = (float(ds.eps[0]), float(ds.xi[0]), float(ds.attrs.get("y0", 1.0))) if ds is not None else (LOW["eps"], LOW["xi"], LOW["y0"])
        params = {k: d if v is None else v for k, v, d in zip(("eps", "xi", "y0"), (eps, xi, y0), defaults)}
        super().__init__(params, figure=figure, figsize=figsize)

    @staticmethod
    def _checked_dataset(ds):
        from qcsep.atlas.accessor import as_atlas  # xarray: a dataset was given, so it is loaded already

        ds = as_atlas(ds)  # a .sel/.isel slice gets back its length-1 dimensions
        missing = [
            v
            for v in ("up_flight_fraction", "down_flight_fraction", "bistable", "up_kind", "down_kind", "up_period_multiple", "down_period_multiple")
            if v not in getattr(ds, "data_vars", ())
        ]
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
                ds = atlas(
                    self.alpha_values, self.r_values, eps=params["eps"], xi=params["xi"], y0=params["y0"], workers=self.workers, progress=False
                )
                self._cache = {**dict(list(self._cache.items())[-7:]), cache_key: ds.isel(eps=0, xi=0)}
            cut = self._cache[cache_key]
        cells = {
            name: np.asarray(cut[name].values)
            for name in (
                "up_flight_fraction",
                "down_flight_fraction",
                "bistable",
                "up_kind",
                "down_kind",
                "up_period_multiple",
                "down_period_multiple",
                "linear_separated",
            )
        }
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
        out["period n >= 2"] = sum(int(np.count_nonzero((c[f"{d}_kind"] == 0) & (c[f"{d}_period_multiple"] >= 2))) for d in ("up", "down"))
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
        self._legend(
            handles, loc="lower center", bbox_to_anchor=(0.5, 0.01), bbox_transform=self.figure.transFigure, ncols=ncols, fontsize=8, framealpha=1.0
        )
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
            kind, period = c[f"{side}_kind"], c[f"{side}_period_multiple"]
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
        self.title.set_text(f"nonlinear separation atlas ({d.alpha.size} x {d.r.size} cells, {source}): " + _params_text(eps=d.eps, xi=d.xi, y0=d.y0))


def atlas_figure(
    eps: float | None = None,
    xi: float | None = None,
    y0: float | None = None,
    *,
    dataset=None,
    alpha_values=None,
    r_values=None,
    workers: int | None = None,
    figure: Figure | None = None,
    figsize=(10.0, 5.2),
) -> AtlasFigure:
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
        y0, or those of :data:`qcsep.paper.LOW_DAMPING`, (8, 0.08, 1), without a dataset.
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
