"""What real suspension parts change: how tyre damping moves the separation boundary of Figs. 4-6."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from qcsep.linear import tyre_damping
from qcsep._validate import check_integer, check_parameter, check_real, check_real_array
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots._style import ALPHA_LABEL, FIGSIZE, R_LABEL, SEPARATION_FILL, _cividis, _params_text, _XI_LINE_STYLES

#: eta_t = ct omega_s / kt of typical passenger-car tyres (ct 100-500 N s/m, kt about 200 kN/m, body at 1-1.5 Hz),
#: and a strongly damped one for contrast (see :func:`qcsep.linear.tyre_damping.typical_tyre_damping`).
TYPICAL_TYRE_DAMPING = (0.0, 0.005, 0.01, 0.02, 0.05)


@dataclass(frozen=True)
class TyreDampingBoundaryData:
    eps: float
    xi: float
    y0: float
    boundaries: list  # alpha_b(r) on the r grid, one per tyre damping (NaN where no alpha separates)
    paper: np.ndarray  # alpha_b(r) of the paper's car (no tyre damper), the shaded reference


class TyreDampingBoundaryFigure(LiveFigure):
    """The separation boundary alpha_b(r) for several tyre dampings, the paper's car (no tyre damper) shaded.

    ``update(eps=, xi=, y0=)``; the parameters are those of :func:`tyre_damping_boundary_figure`.
    """

    name = "tyre_damping_boundary"

    def __init__(
        self,
        eps=4.0,
        xi=0.4,
        y0=1.0,
        tyre_damping_values=TYPICAL_TYRE_DAMPING,
        *,
        r_max=12.0,
        alpha_max=12.0,
        n_points=601,
        figure=None,
        figsize=FIGSIZE,
    ):
        values = check_real_array("tyre_damping_values", tyre_damping_values, lower=0.0, upper=tyre_damping.TYRE_DAMPING_MAX).ravel()
        if not 1 <= len(values) <= len(_XI_LINE_STYLES):
            raise ValueError(f"tyre_damping_values must hold 1 to {len(_XI_LINE_STYLES)} values in [0, 1]; got {len(values)}")
        self.tyre_damping_values = tuple(float(v) for v in values)
        self.r_max = check_real("r_max", r_max, lower=0.0, upper=tyre_damping.R_MAX, inclusive=False)
        self.alpha_max = check_real("alpha_max", alpha_max, lower=0.0, inclusive=False)
        self.r_grid = np.linspace(0.0, self.r_max, check_integer("n_points", n_points, 2))
        super().__init__(dict(eps=eps, xi=xi, y0=y0), figure=figure, figsize=figsize)

    def _checked(self, params):
        return {k: check_parameter(k, v) for k, v in params.items()}

    def _compute(self, params) -> TyreDampingBoundaryData:
        eps, xi, y0 = params["eps"], params["xi"], params["y0"]

        def boundary(eta: float) -> np.ndarray:
            return tyre_damping.separation_boundary_with_tyre_damping(self.r_grid, eps=eps, xi=xi, tyre_damping=eta, y0=y0)

        return TyreDampingBoundaryData(eps, xi, y0, [boundary(eta) for eta in self.tyre_damping_values], boundary(0.0))

    def shift(self) -> float:
        """The largest |alpha_b(eta_t) - alpha_b(paper)| over the r grid, for the largest tyre damping drawn."""
        paper = self.data.paper
        last = self.data.boundaries[int(np.argmax(self.tyre_damping_values))]
        both = np.isfinite(paper) & np.isfinite(last) & (paper <= self.alpha_max)
        return float(np.max(np.abs(last[both] - paper[both]))) if both.any() else float("nan")

    def summary(self) -> str:
        return f"largest shift of alpha_b at eta_t = {max(self.tyre_damping_values):g}: {self.shift():.3f}"

    def _build(self) -> None:
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlim(0.0, self.r_max)
        ax.set_ylim(0.0, self.alpha_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(ALPHA_LABEL)
        ax.grid(True, color="0.9")
        # The paper's separation zone (below its boundary) as the reference the curves move against.
        a["zone"] = ax.fill_between([], [], color=SEPARATION_FILL, lw=0, zorder=0, label="separation zone without a tyre damper")
        colors = _cividis(len(self.tyre_damping_values))
        a["curves"] = [
            ax.plot([], [], color=c, ls=ls, lw=1.6, zorder=2, label="paper's car (no tyre damper)" if eta == 0 else f"$\\eta_t$ = {eta:g}")[0]
            for c, ls, eta in zip(colors, _XI_LINE_STYLES, self.tyre_damping_values)
        ]
        self._legend([*a["curves"], a["zone"]], loc="upper left", fontsize=8.5)

    def _draw(self, d: TyreDampingBoundaryData) -> None:
        for line, alpha_b in zip(self.artists["curves"], d.boundaries):
            line.set_data(self.r_grid, np.minimum(alpha_b, 10 * self.alpha_max))
        top = np.where(np.isfinite(d.paper), np.minimum(d.paper, 10 * self.alpha_max), 0.0)
        verts = np.concatenate([np.column_stack([self.r_grid, top]), [[self.r_max, 0.0], [0.0, 0.0]]])
        self.artists["zone"].set_verts([verts])
        self.ax.set_title("tyre damping moves the separation boundary: " + _params_text(eps=d.eps, xi=d.xi, y0=d.y0), fontsize=9.5)


def tyre_damping_boundary_figure(
    eps: float = 4.0,
    xi: float = 0.4,
    y0: float = 1.0,
    tyre_damping_values: Sequence[float] = TYPICAL_TYRE_DAMPING,
    *,
    r_max: float = 12.0,
    alpha_max: float = 12.0,
    n_points: int = 601,
    figure: Figure | None = None,
    figsize=FIGSIZE,
) -> TyreDampingBoundaryFigure:
    """The separation boundary of Figs. 4-6 with tyre dampers of typical size (closed form, linear model).

    Parameters
    ----------
    eps, xi, y0 : float
        Mass ratio, damping ratio and road amplitude of the car.
    tyre_damping_values : sequence of float
        The tyre dampings eta_t = ct omega_s / kt drawn (1 to 8, each in [0, 1]); 0 is the paper's car.
    r_max : float, default 12
        Right end of the r axis, in (0, 1e6].
    alpha_max : float, default 12
        Top of the alpha axis, > 0.
    n_points : int, default 601
        Points of the r grid, >= 2.
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into (ipympl's in a notebook).
    figsize : (float, float), default (7.5, 4.8)
        Size in inches when no figure is given.

    Returns
    -------
    TyreDampingBoundaryFigure

    Examples
    --------
    >>> fig = tyre_damping_boundary_figure(eps=4, xi=0.4)
    >>> fig.summary()
    'largest shift of alpha_b at eta_t = 0.05: 1.516'
    """
    return TyreDampingBoundaryFigure(
        eps, xi, y0, tyre_damping_values, r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize
    )
