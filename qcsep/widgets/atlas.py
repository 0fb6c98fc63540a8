"""The true separation map (notebook 12): sliders eps and xi on a coarse atlas, a button for a fine one.

Every slider move recomputes a coarse atlas (:data:`LIVE_ALPHA` x :data:`LIVE_R`, 55 cells, two
steady states each) in this process: 0.25-1.9 s of CPU at 9 of the benchmark's 10 positions on this 2-core
machine, 2.4 s at (eps, xi) = (20, 1), where the soft-tyre row (alpha 1) has hopping orbits with multipliers
near 1 that the sweeps follow for up to 2000 periods (bench/bench_atlas_panel.py, docs/benchmarks.md); so
the sliders send a value on release only. The button computes
:data:`FINE_ALPHA` x :data:`FINE_R` (760 cells, tens of seconds) block by block on local
processes, with a progress bar, and draws it when done; the next slider move goes back to the
coarse grid.
"""

from __future__ import annotations

import ipywidgets as W
import numpy as np

from qcsep import plots
from qcsep._validate import check_integer, check_real_array
from qcsep.atlas import atlas
from qcsep.widgets.display import fit_width_css, new_figure, redraw, report_errors
from qcsep.widgets.panel import SliderPanel

#: The live (coarse) grid: 5 stiffness ratios x 11 frequency ratios, r in steps of 0.08 where the
#: bistable band of the hopping wheel lies (0.3-0.62): a sweep down in coarser steps falls off
#: the hopping branch, and the band would not show.
LIVE_ALPHA = np.linspace(1.0, 9.0, 5)
LIVE_R = np.array([0.3, 0.38, 0.46, 0.54, 0.62, 0.75, 1.0, 1.6, 2.5, 4.0, 6.0])
#: The button's (fine) grid: 19 x 40 cells.
FINE_ALPHA = np.linspace(1.0, 10.0, 19)
FINE_R = np.round(np.geomspace(0.25, 6.0, 40), 4)
#: The damping range of the xi slider: below 0.02 a coarse atlas takes several seconds per move.
ATLAS_XI_RANGE = (0.02, 1.0)


def _grid_values(name: str, values, default: np.ndarray) -> np.ndarray:
    if values is None:
        return default
    out = np.atleast_1d(check_real_array(name, values, lower=0.0, inclusive=False)).ravel()
    if out.size == 0:
        raise ValueError(f"{name} must hold at least one value; got none")
    return out


class AtlasPanel(SliderPanel):
    """:class:`SliderPanel` of :func:`qcsep.plots.atlas_figure` with a fine-atlas button and its progress bar.

    Attributes
    ----------
    button : ipywidgets.Button
        Computes the fine atlas at the sliders' (eps, xi) (CSS class ``qcsep-fine-atlas``).
    progress : ipywidgets.IntProgress
        Rows of the fine atlas done (CSS class ``qcsep-atlas-progress``). The panel's widget has
        the CSS class ``qcsep-map-panel`` besides ``qcsep-panel``.
    fine : xarray.Dataset or None
        The fine atlas drawn now, None while the coarse one is.
    """

    def __init__(self, figure: plots.AtlasFigure, *, fine_alpha, fine_r, workers):
        self.fine = None
        self.fine_alpha, self.fine_r, self.workers = fine_alpha, fine_r, workers
        self.coarse_alpha, self.coarse_r = figure.alpha_values, figure.r_values
        self.button = W.Button(
            description="compute a fine atlas",
            icon="th",
            tooltip=f"{fine_alpha.size} x {fine_r.size} cells at the sliders' eps and xi (tens of seconds)",
            layout=W.Layout(width="16em"),
        )
        self.button.add_class("qcsep-fine-atlas")
        self.progress = W.IntProgress(
            value=0, min=0, max=int(fine_alpha.size), description="fine atlas", style={"description_width": "6em"}, layout=W.Layout(width="24em")
        )
        self.progress.add_class("qcsep-atlas-progress")
        super().__init__([figure], ["eps", "xi"], ranges={"xi": ATLAS_XI_RANGE}, continuous_update=False)
        self.add_controls(W.HBox([self.button, self.progress]))
        # A map over alpha and r, not one car: browser tests check its sliders and figure, not eq. (5) in the readout.
        self.widget.add_class("qcsep-map-panel")
        # The atlas is 1000 px wide; Lab's output area at 1280 x 720 is ~850 px and does not scroll, so the
        # figure scales to the area's width (the right map, the legend and the colour bar stay in view).
        self.widget.children = (W.HTML(fit_width_css("qcsep-map-panel")), *self.widget.children)
        self.button.on_click(lambda _: self.compute_fine())

    @property
    def figure(self) -> plots.AtlasFigure:
        return self.figures[0]

    def refresh(self) -> None:
        """Redraw at the sliders' values; a fine atlas of other values gives way to the coarse grid."""
        values = self.values()
        if self.fine is not None and (float(self.fine.eps[0]), float(self.fine.xi[0])) != (values["eps"], values["xi"]):
            self.fine = None
            with report_errors(self.errors, "The figure could not be updated", on_error=self._failed):
                self.figure.use_dataset(None, alpha_values=self.coarse_alpha, r_values=self.coarse_r)
        super().refresh()

    def compute_fine(self) -> None:
        """Compute the fine atlas at the sliders' (eps, xi), a few rows at a time with the progress bar, then draw it."""
        import xarray

        values = self.values()
        self.button.disabled = True
        self.progress.value, self.progress.bar_style = 0, "info"
        try:
            with report_errors(self.errors, "The fine atlas could not be computed", on_error=self._failed):
                workers = self.workers or 2
                pieces, start = [], 0
                # The first run also starts the worker processes (seconds): its piece is one row per worker, so
                # the bar moves as soon as they are up; then two rows per worker (one task per row, chunk=1,
                # keeps every worker busy).
                self.progress.description = "starting"
                for step in _pieces(self.fine_alpha.size, workers):
                    rows = self.fine_alpha[start : start + step]
                    pieces.append(atlas(rows, self.fine_r, eps=values["eps"], xi=values["xi"], chunk=1, workers=self.workers, progress=False))
                    start += step
                    self.progress.value, self.progress.description = start, "fine atlas"
                # Rows are independent (continuation runs along r), so the pieces are the one atlas.
                self.fine = xarray.concat(pieces, dim="alpha", combine_attrs="override")
                self.figure.use_dataset(self.fine, source="fine atlas")
                redraw(self.figure, self.views[0])
                self.readout.value = self._readout_html(values)
            self.progress.bar_style = "success"
            self.errors.outputs = ()
        except Exception:
            self.progress.bar_style = "danger"
            raise
        finally:
            self.button.disabled = False
        self.updates += 1


def _pieces(rows: int, workers: int) -> list[int]:
    """Rows per call of the fine atlas: one per worker first (the bar moves once the workers are up), then two."""
    first = min(rows, workers)
    rest = rows - first
    return [first] + [min(2 * workers, rest - k) for k in range(0, rest, 2 * workers)]


def atlas_panel(
    eps: float = 8.0,
    xi: float = 0.08,
    *,
    alpha_values=None,
    r_values=None,
    fine_alpha=None,
    fine_r=None,
    workers: int | None = None,
    figsize=(10.0, 5.2),
) -> AtlasPanel:
    """Notebook 12: the nonlinear separation atlas over the linear boundary, sliders eps and xi, a fine-atlas button.

    Parameters
    ----------
    eps, xi : float, default 8, 0.08
        Mass and damping ratio (xi in :data:`ATLAS_XI_RANGE`).
    alpha_values, r_values : array_like, optional
        The live grid, recomputed in this process at every slider move; default
        :data:`LIVE_ALPHA` x :data:`LIVE_R` (55 cells).
    fine_alpha, fine_r : array_like, optional
        The button's grid; default :data:`FINE_ALPHA` x :data:`FINE_R` (760 cells).
    workers : int, optional
        Local processes for the fine atlas (default one per core).
    figsize : (float, float)

    Returns
    -------
    AtlasPanel
        Sliders ``qcsep-slider-eps``, ``qcsep-slider-xi``; ``button``, ``progress``, ``fine``.

    Examples
    --------
    >>> panel = atlas_panel(alpha_values=[3.0], r_values=[0.5, 0.56, 0.62], fine_alpha=[3.0], fine_r=[0.5, 0.53, 0.56, 0.59, 0.62], workers=1)
    >>> panel.figure.bistable_cells()  # below r1 = 0.586 the wheel hops swept down, not swept up
    [(3.0, 0.5), (3.0, 0.56)]
    >>> panel.compute_fine()
    >>> panel.progress.value, len(panel.figure.bistable_cells())
    (1, 3)
    """
    fine_alpha, fine_r = _grid_values("fine_alpha", fine_alpha, FINE_ALPHA), _grid_values("fine_r", fine_r, FINE_R)
    workers = None if workers is None else check_integer("workers", workers, 1)
    fig = plots.atlas_figure(
        eps,
        xi,
        alpha_values=LIVE_ALPHA if alpha_values is None else alpha_values,
        r_values=LIVE_R if r_values is None else r_values,
        workers=1,
        figure=new_figure(figsize),
        figsize=figsize,
    )
    return AtlasPanel(fig, fine_alpha=fine_alpha, fine_r=fine_r, workers=workers)
