"""The :class:`LiveFigure` lifecycle shared by every figure, and the helpers that build a figure."""

from __future__ import annotations

import importlib.util
import io
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qcsep.plots import _raster
from qcsep.suspension import Suspension

def nonlinear_available() -> bool:
    """Whether :mod:`qcsep.nonlinear` (the switching simulation) is installed.

    Returns
    -------
    bool

    Examples
    --------
    >>> isinstance(nonlinear_available(), bool)
    True
    """
    return importlib.util.find_spec("qcsep.nonlinear") is not None


def _new_figure(figure: Figure | None, figsize: tuple[float, float]) -> Figure:
    if figure is None:
        figure = Figure(figsize=figsize)
        FigureCanvasAgg(figure)
    figure.set_layout_engine("constrained")
    return figure


def _freeze_layout(figure: Figure) -> None:
    """Lay the figure out once (constrained layout), then keep those axes positions.

    Constrained layout on every draw costs more than everything an update computes; the
    positions are figure fractions, so they stay right at any dpi (savefig, HiDPI screens).
    """
    engine = figure.get_layout_engine()
    if engine is not None:
        engine.execute(figure)
        figure.set_layout_engine("none")
    _raster.install(figure)


class LiveFigure:
    """A figure of the paper whose artists are updated in place.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    params : dict
        The current parameter values; :meth:`update` accepts exactly these names.
    artists : dict
        Named artists whose data :meth:`update` changes (tests and widgets read them).
    number : int
        The paper's figure number.
    name : str
        A file-name stem, e.g. ``"fig2_frequency_response"``.
    """

    number: int = 0
    name: str = "figure"

    def __init__(self, figure: Figure, params: dict[str, Any]):
        self.figure = figure
        self.params: dict[str, Any] = dict(params)
        self.artists: dict[str, Any] = {}

    @property
    def ax(self):
        """The main axes."""
        return self.figure.axes[0]

    def update(self, **changes: Any) -> LiveFigure:
        """Change parameters and the artists' data; the figure is not redrawn here.

        Parameters
        ----------
        **changes
            New values for some of :attr:`params`.

        Returns
        -------
        LiveFigure
            ``self``, so calls chain.

        Raises
        ------
        ValueError
            For an unknown parameter name or an invalid value; the artists are then unchanged.
        """
        unknown = sorted(set(changes) - set(self.params))
        if unknown:
            raise ValueError(f"unknown parameter(s) {unknown} for {self.name}; allowed: {sorted(self.params)}")
        params = self._checked({**self.params, **changes})
        self._refresh(params)
        self.params = params
        self._sync_legend()
        return self

    def _legend(self, handles: list, **kwargs) -> None:
        """Make the legend once; :meth:`update` later only rewrites its texts."""
        self._legend_handles = list(handles)
        kwargs = {"loc": "upper left", "fontsize": 8.5, "framealpha": 0.92, **kwargs}
        self.ax.legend(handles=self._legend_handles, **kwargs)

    def _sync_legend(self) -> None:
        legend = self.ax.get_legend()
        if legend is not None:
            for text, handle in zip(legend.get_texts(), self._legend_handles):
                text.set_text(handle.get_label())

    def summary(self) -> str:
        """The key numbers of the current state as plain text (the widgets' readout)."""
        return ""

    def savefig(self, path, **kwargs) -> None:
        """Save with :meth:`matplotlib.figure.Figure.savefig` (no tight bounding box: the size stays figsize * dpi)."""
        self.figure.savefig(path, **kwargs)

    def _repr_png_(self) -> bytes:
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png")
        return buffer.getvalue()

    # Subclasses: validate all parameters, then set the artists' data.
    def _checked(self, params: dict[str, Any]) -> dict[str, Any]:
        return params

    def _refresh(self, params: dict[str, Any]) -> None:  # pragma: no cover - abstract
        raise NotImplementedError


def _checked_car(params: dict[str, Any], alpha_key: str = "alpha") -> Suspension:
    return Suspension(params[alpha_key], params["eps"], params["xi"], params["y0"])
