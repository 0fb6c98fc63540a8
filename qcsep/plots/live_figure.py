"""The :class:`LiveFigure` lifecycle shared by every figure, and the helpers that build a figure.

Every figure of :mod:`qcsep.plots` takes the same steps, written once here:

1. ``__init__`` checks every parameter (:meth:`LiveFigure._checked`), makes the figure
   (:func:`new_figure`), builds the axes and empty artists (``_build``), runs :meth:`update`
   once and freezes the layout (:func:`freeze_layout`, which also installs the raster cache).
   A subclass only stores its validated options before it calls ``LiveFigure.__init__``.
2. ``update(**changes)`` = ``data = self._compute(params)`` (calls the model and returns a small
   data object; touches no artist), then ``self._draw(data)`` (only ``set_data``, ``set_text``,
   ``set_verts`` and the like). A failing ``_compute`` leaves the figure as it was.
3. Queries (``separation_points()``, ``summary()``, ...) read :attr:`LiveFigure.data`, never
   the artists.
"""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import Any

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qcsep._files import write_atomically
from qcsep._validate import check_instance, check_real
from qcsep.plots import _raster
from qcsep.plots._legends import arrange_legend, make_legend, reset_legend
from qcsep.plots._style import FIGSIZE, CONTACT_LABEL, SEPARATION_LABEL
from qcsep.suspension import PART_DEFAULTS, Suspension


def check_figsize(figsize) -> tuple[float, float]:
    """``(width, height)`` in inches, each a finite real number > 0.

    Examples
    --------
    >>> check_figsize((7.5, 4.8))
    (7.5, 4.8)
    >>> check_figsize((0, 0))
    Traceback (most recent call last):
    ...
    ValueError: figsize width must be a finite real number > 0 (inches); got 0.0
    """
    if isinstance(figsize, (str, bytes)) or not hasattr(figsize, "__len__") or len(figsize) != 2:
        raise ValueError(f"figsize must be a pair (width, height) of inches; got {figsize!r}")
    return tuple(check_real(f"figsize {part}", value, lower=0.0, inclusive=False, unit="inches") for part, value in zip(("width", "height"), figsize))


def new_figure(figure: Figure | None, figsize: tuple[float, float]) -> Figure:
    """``figure`` (an empty one, e.g. ipympl's) or a new Agg figure of ``figsize``, with constrained layout.

    Examples
    --------
    >>> type(new_figure(None, (4, 3)).canvas).__name__
    'FigureCanvasAgg'
    """
    figsize = check_figsize(figsize)
    if figure is None:
        figure = Figure(figsize=figsize)
        FigureCanvasAgg(figure)
    else:
        check_instance("figure", figure, Figure, "pass an empty matplotlib Figure, or None for a new one")
    figure.set_layout_engine("constrained")
    return figure


def freeze_layout(figure: Figure) -> None:
    """Lay the figure out once (constrained layout), keep those axes positions, install the raster cache.

    Constrained layout on every draw costs more than everything an update computes; the
    positions are figure fractions, so they stay right at any dpi (savefig, HiDPI screens).
    """
    engine = figure.get_layout_engine()
    if engine is not None:
        engine.execute(figure)
        figure.set_layout_engine("none")
    _raster.install(figure)


class LiveFigure:
    """A figure whose artists are updated in place (the lifecycle of the module docstring).

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    params : dict
        The current parameter values; :meth:`update` accepts exactly these names.
    data : object
        What the last :meth:`update` computed (each figure's own small data class).
    artists : dict
        Named artists whose data :meth:`update` changes (tests and widgets read them).
    number : int
        The paper's figure number (0: not a figure of the paper).
    name : str
        A file-name stem, e.g. ``"fig2_frequency_response"``.
    """

    number: int = 0
    name: str = "figure"

    def __init__(self, params: dict[str, Any], *, figure: Figure | None = None, figsize=FIGSIZE):
        self.params: dict[str, Any] = self._checked(dict(params))
        self.figure = new_figure(figure, figsize)
        self.artists: dict[str, Any] = {}
        self.data: Any = None
        self._legend_axes: list = []  # the axes whose legend _legend made
        self._build()
        self.update()
        freeze_layout(self.figure)
        # Labels and legends are placed against the final layout (they avoid curves in display space).
        for ax in self._legend_axes:
            reset_legend(ax)
        self._draw(self.data)
        self._sync_legend()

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
        data = self._compute(params)
        self._draw(data)
        self.params, self.data = params, data
        self._sync_legend()
        return self

    def summary(self) -> str:
        """The key numbers of the current state as plain text (the widgets' readout)."""
        return ""

    def savefig(self, path, **kwargs) -> None:
        """Save with :meth:`matplotlib.figure.Figure.savefig` (no tight bounding box: the size stays figsize * dpi).

        A file name is written through a temporary file renamed into place
        (:func:`qcsep._files.write_atomically`): never half a file, and a symlink at the name is
        replaced, not written through. An open file object is written to directly.
        """
        if not isinstance(path, (str, os.PathLike)):
            self.figure.savefig(path, **kwargs)
            return
        path = Path(path)
        fmt = kwargs.pop("format", None) or path.suffix[1:].lower() or None
        if fmt is None:  # as matplotlib does: the default format, and its extension added to the name
            fmt = matplotlib.rcParams["savefig.format"]
            path = path.with_name(f"{path.name}.{fmt}")
        write_atomically(path, lambda handle: self.figure.savefig(handle, format=fmt, **kwargs))

    def _repr_png_(self) -> bytes:
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png")
        return buffer.getvalue()

    # --- the steps every figure implements
    def _checked(self, params: dict[str, Any]) -> dict[str, Any]:
        """All parameters validated (a ValueError names the bad one); default: unchanged."""
        return params

    def _build(self) -> None:  # pragma: no cover - abstract
        """Make the axes and every artist, with no data yet."""
        raise NotImplementedError

    def _compute(self, params: dict[str, Any]) -> Any:  # pragma: no cover - abstract
        """Call the model for ``params``; return the data to draw. Touches no artist."""
        raise NotImplementedError

    def _draw(self, data: Any) -> None:  # pragma: no cover - abstract
        """Put ``data`` into the artists (``set_data``, ``set_text``, ...)."""
        raise NotImplementedError

    # --- helpers
    def _legend(self, handles: list, ax=None, **kwargs) -> None:
        """Make the one legend of ``ax`` (default: the main axes), with an entry for every handle.

        Each update then only rewrites its texts, hides the entries of handles not drawn and moves
        it where it hides no data (:mod:`qcsep.plots._legends`); it is never rebuilt.
        """
        ax = self.ax if ax is None else ax
        # The zone swatches may go where the whole legend would hide data (the shading and "SZ" stay).
        zones = [h for h in handles if h.get_label() in (CONTACT_LABEL, SEPARATION_LABEL)]
        make_legend(ax, handles, optional=zones, **{"loc": "upper left", "fontsize": 8.5, "framealpha": 0.92, **kwargs})
        self._legend_axes = [a for a in self._legend_axes if a is not ax] + [ax]

    def _sync_legend(self) -> None:
        # Placed here unless _draw placed it already (figures with point labels place the legend first).
        for ax in self._legend_axes:
            arrange_legend(ax, place=None)


def checked_car(params: dict[str, Any], alpha_key: str = "alpha") -> Suspension:
    """The :class:`Suspension` of ``params`` (its constructor checks alpha, eps, xi, y0 and any part fields present).

    A bump stop that cannot act (no stiffness, or no gap) is left out, so that the car compares equal to the
    paper's car when no part acts: a slider panel keeps the gap slider's value while the stiffness is 0.

    Examples
    --------
    >>> checked_car(dict(alpha=6, eps=4, xi=0.4, bump_stop_gap=1.0, bump_stop_stiffness=0.0))
    Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    >>> checked_car(dict(alpha=6, eps=4, xi=0.4, tyre_damping=0.02)).parts
    {'tyre_damping': 0.02}
    """
    parts = {name: params[name] for name in PART_DEFAULTS if name in params}
    car = Suspension(params[alpha_key], params["eps"], params["xi"], params.get("y0", 1.0), **parts)
    if not car.has_bump_stop:
        car = car.replace(bump_stop_gap=PART_DEFAULTS["bump_stop_gap"], bump_stop_stiffness=PART_DEFAULTS["bump_stop_stiffness"])
    return car


def part_params(car: Suspension) -> dict[str, float]:
    """Every part field of ``car`` (defaults included): the parameters of a figure that draws the switching model with parts.

    Examples
    --------
    >>> part_params(Suspension(6, 4, 0.4, rebound_ratio=2))
    {'tyre_damping': 0.0, 'bump_stop_gap': inf, 'bump_stop_stiffness': 0.0, 'rebound_ratio': 2.0}
    """
    return {name: getattr(car, name) for name in PART_DEFAULTS}


def paper_car(car: Suspension) -> Suspension:
    """``car`` without its parts: the car of the paper's linear model (eq. 5), which the linear figures draw.

    Examples
    --------
    >>> paper_car(Suspension(6, 4, 0.4, tyre_damping=0.02))
    Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    """
    return Suspension(car.alpha, car.eps, car.xi, car.y0)
