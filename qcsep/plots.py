"""The paper's figures (Figs. 1-6), each built once and then updated in place.

Every figure is built by one function (``model_figure``, ``frequency_response_figure``,
``stiffness_ratio_figure``, ``separation_boundary_figure``, ``two_branches_figure``,
``mass_ratio_series_figure``) that returns a :class:`LiveFigure`: the matplotlib
``Figure`` plus an ``update(**params)`` method that only changes the data of the existing
artists (``set_data``, ``set_verts``, ``set_position``, ``set_text``). The slider panels of
:mod:`qcsep.widgets` and the ``python -m qcsep figures`` command share this one drawing path.

Conventions on every figure:

* the frequency ratio r = omega / omega_s is a ratio of *angular* frequencies;
* displacements are in static tire deflections, so the wheel separates where the linear
  relative tire displacement |Xt| = Y0 |Xt/Y0| exceeds the line y = 1 (paper, section 2.2);
* contact and separation zones are shaded in Okabe-Ito blue and orange, the separation zone
  also hatched, so the two stay distinct in grey scale and for colour-blind readers.

Figures are plain :class:`matplotlib.figure.Figure` objects with an Agg canvas unless a
figure is passed in (the widgets pass an ipympl one), so nothing here touches pyplot state.

Examples
--------
>>> fig = frequency_response_figure(Suspension(alpha=6, eps=4, xi=0.4), nonlinear=False)
>>> fig.separation_points().round(5)
array([4.39574])
>>> fig.update(alpha=4).separation_points().round(5)
array([3.02689])
"""

from __future__ import annotations

import importlib.util
import io
from typing import Any, Callable, Iterable, NamedTuple, Sequence

import matplotlib.colors as mcolors
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon, Rectangle

from qcsep import linear
from qcsep._validate import check_integer, check_quantity, check_scalar
from qcsep.dimensional import QuarterCar, frequency_ratio, road_speed_kmh, separation_speeds
from qcsep.suspension import Suspension

__all__ = [
    "LiveFigure",
    "model_figure",
    "frequency_response_figure",
    "stiffness_ratio_figure",
    "separation_boundary_figure",
    "two_branches_figure",
    "mass_ratio_series_figure",
    "time_response_figure",
    "quarter_car_animation",
    "time_history",
    "TimeHistory",
    "PAPER_FIGURES",
    "paper_figures",
    "nonlinear_available",
    "OKABE_ITO",
    "CONTACT_COLOR",
    "SEPARATION_COLOR",
    "SEPARATION_HATCH",
    "R_LABEL",
    "XT_LABEL",
    "ALPHA_LABEL",
]

# Okabe & Ito (2008), the colour-blind safe qualitative palette.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
CONTACT_COLOR = OKABE_ITO["blue"]
SEPARATION_COLOR = OKABE_ITO["orange"]
SEPARATION_HATCH = "//"


def _tint(color: str, amount: float) -> tuple[float, float, float]:
    """``color`` mixed with white; opaque tints so overlapping zones never blend into a third colour."""
    rgb = np.array(mcolors.to_rgb(color))
    return tuple(1.0 - amount * (1.0 - rgb))


CONTACT_FILL = _tint(CONTACT_COLOR, 0.14)
SEPARATION_FILL = _tint(SEPARATION_COLOR, 0.28)
# Hatch lines take the edge colour: a mid orange, visible in grey scale yet quiet.
SEPARATION_EDGE = _tint(SEPARATION_COLOR, 0.75)

R_LABEL = r"frequency ratio $r = \omega/\omega_s$ (angular frequencies)"
XT_LABEL = "relative tire displacement\n" r"$|X_t| = Y_0\,|X_t/Y_0|$ (static tire deflections)"
ALPHA_LABEL = r"stiffness ratio $\alpha = \omega_u/\omega_s$"
CONTACT_LABEL = "contact zone (tire presses on the road)"
SEPARATION_LABEL = "separation zone SZ (linear model invalid)"
THRESHOLD_LABEL = r"$y = 1$: tire force reaches zero"

# Parameters of the paper's figures (design notes, section 5).
FIG2 = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
FIG3 = dict(alpha=4.0, alpha_ref=6.0, eps=4.0, xi=0.4, y0=1.0)
FIG4 = dict(eps=4.0, xi=0.4, y0=1.0, r=3.0, alpha=2.0)
FIG5 = dict(alpha=2.0, eps=4.0, xi=0.2, y0=1.0)
FIG6 = dict(xi=0.3, eps_values=(2.0, 4.0, 8.0, 12.0, 20.0))
PAPER_FIG5_POINTS = (0.6, 1.0, 2.6)  # as printed; eq. (5) gives 0.55108, 1.07009, 2.39817

# An undamped resonance gives |Xt| = inf; it is drawn as a value far above any axis.
_DRAW_CEILING = 1e6
_MAX_POINTS = linear.MAX_SEPARATION_POINTS
_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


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
    _cache_static_rasters(figure)


class _RasterCache:
    """Draw one artist on Agg from a cached bitmap while its ``signature()`` is unchanged.

    Slider updates redraw the whole figure on Agg (ipympl does), and most of that time is
    glyph rendering of texts that do not change: tick labels, axis labels, legends. This
    renders such an artist once into a transparent buffer of the canvas size, keeps the
    crop that holds its pixels, and composites that in its place in the drawing order
    (pixels agree with a direct draw to within 2/255). Any change of the signature, the
    canvas size or the dpi renders it afresh; other renderers (SVG, PDF) always draw it
    directly, so vector output is untouched.
    """

    def __init__(self, artist, signature: Callable[[], tuple], *, lazy: bool = False):
        self.artist, self.signature, self.lazy = artist, signature, lazy
        self._key, self._image, self._last = None, None, None
        self._draw = artist.draw
        artist.draw = self.draw  # the instance attribute shadows the class's draw

    def draw(self, renderer, *args, **kwargs):
        if type(renderer) is not RendererAgg or not self.artist.get_visible():
            return self._draw(renderer, *args, **kwargs)
        key = (renderer.width, renderer.height, renderer.dpi, self.signature())
        if key != self._key:
            # lazy: a text that changes on every slider step is drawn directly; it is
            # cached once it is drawn twice in a row unchanged.
            if self.lazy and key != self._last:
                self._last = key
                return self._draw(renderer, *args, **kwargs)
            self._image, self._key = self._render(renderer), key
        if self._image is not None:
            x, y, rgba = self._image
            gc = renderer.new_gc()
            renderer.draw_image(gc, x, y, rgba)
            gc.restore()

    def _render(self, renderer):
        off = RendererAgg(renderer.width, renderer.height, renderer.dpi)
        self._draw(off)
        buf = np.asarray(off.buffer_rgba())
        alpha = buf[..., 3]
        rows, cols = np.nonzero(alpha.any(axis=1))[0], np.nonzero(alpha.any(axis=0))[0]
        if rows.size == 0:
            return None
        r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
        # draw_image takes the rows bottom-up, at the crop's lower-left corner
        return int(c0), int(renderer.height - r1), buf[r0:r1, c0:c1][::-1].copy()


def _axis_signature(axis) -> Callable[[], tuple]:
    label = axis.label

    def signature():
        return (tuple(axis.axes.get_position().bounds), tuple(axis.axes.viewLim.bounds), tuple(axis.get_majorticklocs()),
                tuple(axis.get_minorticklocs()), id(axis.get_major_formatter()), id(axis.get_minor_formatter()),
                str(axis.get_tick_params()), label.get_text(), label.get_color(), label.get_fontsize(), label.get_visible())

    return signature


def _text_signature(text) -> Callable[[], tuple]:
    def signature():
        patch = text.get_bbox_patch()
        box = None if patch is None else (patch.get_facecolor(), patch.get_edgecolor(), patch.get_linewidth(), str(patch.get_boxstyle()))
        return (text.get_text(), tuple(text.get_transform().transform(text.get_unitless_position())), text.get_color(),
                text.get_alpha(), hash(text.get_fontproperties()), text.get_ha(), text.get_va(), text.get_rotation(),
                text.get_linespacing(), text.get_wrap(), box)

    return signature


def _wrapped(artist) -> bool:
    return isinstance(getattr(artist.draw, "__self__", None), _RasterCache)


def _cache_static_rasters(figure: Figure) -> None:
    """Raster-cache tick and axis labels, and every text once it stops changing (see :class:`_RasterCache`)."""
    for ax in figure.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if not _wrapped(axis):
                _RasterCache(axis, _axis_signature(axis))
        texts = [ax.title, ax._left_title, ax._right_title, *ax.texts]
        legend = ax.get_legend()
        if legend is not None:
            texts += legend.get_texts() + [legend.get_title()]
        for text in texts:
            if not _wrapped(text):
                _RasterCache(text, _text_signature(text), lazy=True)
    for text in [*figure.texts, figure._suptitle] if figure._suptitle is not None else figure.texts:
        if not _wrapped(text):
            _RasterCache(text, _text_signature(text), lazy=True)


def _fmt(x: float) -> str:
    return f"{x:.5f}"


def _params_text(**values: float) -> str:
    # Plain Unicode, not mathtext: texts that change on every slider step would be re-parsed each frame.
    symbols = {"alpha": "α", "alpha_ref": "α_ref", "eps": "ε", "xi": "ξ", "y0": "Y₀"}
    return ",  ".join(f"{symbols[k]} = {v:g}" for k, v in values.items())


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


def _interval_rectangles(intervals: Iterable[linear.ContactInterval], separated: bool) -> list[np.ndarray]:
    """Rectangles (x in data, y in axes units) over the r-intervals with the given state."""
    return [
        np.array([[iv.r_start, 0.0], [iv.r_end, 0.0], [iv.r_end, 1.0], [iv.r_start, 1.0]])
        for iv in intervals
        if iv.separated == separated
    ]


def _zone_legend_handles() -> list[Patch]:
    return [
        Patch(facecolor=CONTACT_FILL, edgecolor=CONTACT_COLOR, label=CONTACT_LABEL),
        Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label=SEPARATION_LABEL),
    ]


def _separation_collection(ax, transform=None) -> PolyCollection:
    coll = PolyCollection(
        [],
        facecolors=[SEPARATION_FILL],
        edgecolors=[SEPARATION_EDGE],
        hatch=SEPARATION_HATCH,
        linewidths=0.0,
        zorder=0.5,
        transform=ax.transData if transform is None else transform,
    )
    ax.add_collection(coll, autolim=False)
    return coll


def _contact_background(ax) -> Rectangle:
    # Contact is everything that is not separated: an opaque background under the separation fill.
    rect = Rectangle((0, 0), 1, 1, transform=ax.transAxes, facecolor=CONTACT_FILL, edgecolor="none", zorder=0.1)
    ax.add_patch(rect)
    return rect


def _text_pool(ax, n: int, **kwargs) -> list:
    return [ax.text(0, 0, "", visible=False, **kwargs) for _ in range(n)]


def _set_texts(pool: list, items: Sequence[tuple[float, float, str]]) -> None:
    for i, text in enumerate(pool):
        if i < len(items):
            x, y, label = items[i]
            text.set_position((x, y))
            text.set_text(label)
            text.set_visible(True)
        else:
            text.set_visible(False)
            text.set_text("")


# --------------------------------------------------------------------------------------
# Fig. 1: the model


def _spring(x: float, y_bottom: float, y_top: float, width: float = 0.18, coils: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """A zig-zag spring between two heights, with straight end pieces."""
    length = y_top - y_bottom
    lead = 0.15 * length
    ys = np.linspace(y_bottom + lead, y_top - lead, 2 * coils + 1)
    xs = x + width / 2 * np.resize([0.0, 1.0, 0.0, -1.0], ys.size)
    return np.r_[x, xs, x], np.r_[y_bottom, ys, y_top]


def _damper(x: float, y_bottom: float, y_top: float, width: float = 0.2) -> tuple[np.ndarray, np.ndarray]:
    """A dashpot: rod from the bottom into an open cylinder hanging from the top, as one path with NaN breaks."""
    mid = 0.5 * (y_bottom + y_top)
    h = 0.22 * (y_top - y_bottom)
    w = width / 2
    xs = [x, x, np.nan, x - 0.8 * w, x + 0.8 * w, np.nan, x - w, x - w, x + w, x + w, np.nan, x, x]
    ys = [y_bottom, mid - 0.3 * h, np.nan, mid - 0.3 * h, mid - 0.3 * h, np.nan, mid - h, mid + h, mid + h, mid - h, np.nan, mid + h, y_top]
    return np.array(xs), np.array(ys)


def _car_parts(ax, wheel_h: float, body_h: float) -> dict:
    """The artists of one quarter car (tire, wheel m_u, spring, damper, body m_s, labels), not yet placed."""
    kw = dict(color="0.1", lw=1.4)
    parts = {
        "tire": ax.plot([], [], **kw)[0],
        "contact_patch": ax.plot([], [], color=CONTACT_COLOR, lw=3, solid_capstyle="butt")[0],
        "spring": ax.plot([], [], **kw)[0],
        "damper": ax.plot([], [], **kw)[0],
        "wheel": Rectangle((-0.45, 0), 0.9, wheel_h, facecolor="0.75", edgecolor="0.1", lw=1.4),
        "body": Rectangle((-0.75, 0), 1.5, body_h, facecolor="0.92", edgecolor="0.1", lw=1.4),
    }
    ax.add_patch(parts["wheel"])
    ax.add_patch(parts["body"])
    parts["wheel_label"] = ax.text(0, 0, r"$m_u$", ha="center", va="center", fontsize=11)
    parts["body_label"] = ax.text(0, 0, r"$m_s$", ha="center", va="center", fontsize=11)
    parts["kt_label"] = ax.text(0, 0, r"$k_t$", ha="left", va="center", fontsize=10)
    parts["ks_label"] = ax.text(0, 0, r"$k_s$", ha="right", va="center", fontsize=10)
    parts["cs_label"] = ax.text(0, 0, r"$c_s$", ha="left", va="center", fontsize=10)
    parts["xs_arrow"] = ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=1.1))
    parts["xu_arrow"] = ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=1.1))
    parts["xs_label"] = ax.text(0, 0, r"$X_s$", fontsize=10, va="center")
    parts["xu_label"] = ax.text(0, 0, r"$X_u$", fontsize=10, va="center")
    parts["gap_arrow"] = ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="<->", lw=1.0, color=SEPARATION_COLOR))
    parts["gap_label"] = ax.text(0, 0, "", fontsize=8.5, color=OKABE_ITO["vermillion"], va="center", ha="left")
    return parts


def _place_car(parts: dict, road_top: float, tire_bottom: float, wheel_bottom: float, body_bottom: float,
               wheel_h: float, body_h: float, *, in_contact: bool, show_gap: bool, gap_x: float = -0.3, gap_label_x: float = -1.28) -> None:
    """Move the artists of :func:`_car_parts`: the tire spans tire_bottom..wheel_bottom, the suspension wheel top..body."""
    wheel_top = wheel_bottom + wheel_h
    parts["tire"].set_data(*_spring(0.0, tire_bottom, wheel_bottom, width=0.22))
    if in_contact:
        parts["contact_patch"].set_data([-0.12, 0.12], [tire_bottom - 0.01, tire_bottom - 0.01])
    else:
        parts["contact_patch"].set_data([], [])
    parts["spring"].set_data(*_spring(-0.35, wheel_top, body_bottom))
    parts["damper"].set_data(*_damper(0.35, wheel_top, body_bottom))
    parts["wheel"].set_y(wheel_bottom)
    parts["body"].set_y(body_bottom)
    parts["wheel_label"].set_position((0.0, wheel_bottom + wheel_h / 2))
    parts["body_label"].set_position((0.0, body_bottom + body_h / 2))
    parts["kt_label"].set_position((0.18, 0.5 * (tire_bottom + wheel_bottom)))
    parts["ks_label"].set_position((-0.5, 0.5 * (wheel_top + body_bottom)))
    parts["cs_label"].set_position((0.5, 0.5 * (wheel_top + body_bottom)))
    for key, y in (("xs", body_bottom + body_h / 2), ("xu", wheel_bottom + wheel_h / 2)):
        x0 = 0.9 if key == "xs" else 0.6
        parts[f"{key}_arrow"].xy = (x0, y + 0.35)
        parts[f"{key}_arrow"].set_position((x0, y - 0.05))
        parts[f"{key}_label"].set_position((x0 + 0.06, y + 0.15))
    gap = show_gap and tire_bottom > road_top
    parts["gap_arrow"].xy = (gap_x, road_top)
    parts["gap_arrow"].set_position((gap_x, tire_bottom))
    parts["gap_arrow"].set_visible(gap)
    parts["gap_label"].set_position((gap_label_x, 0.5 * (road_top + tire_bottom) + 0.085))
    parts["gap_label"].set_text("gap: tire spring\nat free length" if gap else "")


class ModelFigure(LiveFigure):
    """Fig. 1: the quarter car in contact (eqs. 1, 2) and in free flight (eqs. 1, 3)."""

    number = 1
    name = "fig1_model"

    # Drawing heights of the contact panel (arbitrary drawing units).
    _ROAD, _TIRE_LEN, _WHEEL_H, _SUSP_LEN, _BODY_H = 0.0, 0.9, 0.45, 1.2, 0.6

    def __init__(self, gap: float = 0.35, figure: Figure | None = None, figsize=(8.0, 5.0)):
        super().__init__(_new_figure(figure, figsize), {"gap": gap})
        axes = self.figure.subplots(1, 2, sharey=True)
        self._panels = {}
        for ax, state in zip(axes, ("contact", "flight")):
            ax.set_xlim(-1.3, 1.4)
            ax.set_ylim(-0.5, 4.0)
            ax.set_aspect("equal")
            ax.axis("off")
            self._panels[state] = self._draw_panel(ax, state)
        axes[0].set_title("in contact: eqs. (1) and (2)\n" r"$X_t = X_u - Y \leq 1$, tire force $\alpha^2(1 - X_t) \geq 0$", fontsize=10)
        axes[1].set_title("free flight: eqs. (1) and (3)\n" r"$X_t > 1$, tire force $= 0$ (the wheel has left the road)", fontsize=10)
        self.figure.suptitle("Fig. 1  quarter-car model with in-contact and free-flight states", fontsize=12)
        self.update(gap=gap)
        _freeze_layout(self.figure)

    def _draw_panel(self, ax, state: str) -> dict:
        x = np.linspace(-1.2, 1.2, 200)
        road_y = 0.06 * np.sin(2 * np.pi * x / 1.2)
        ax.plot(x, road_y, color="0.25", lw=1.5)
        ax.fill_between(x, road_y, -0.35, facecolor="0.88", edgecolor="0.55", hatch="////", lw=0)
        ax.text(0.0, -0.42, r"road $Y = Y_0\cos r\tau$", fontsize=9, va="top", ha="center")
        return _car_parts(ax, self._WHEEL_H, self._BODY_H)

    def _checked(self, params):
        gap = check_scalar("r", params["gap"])  # same rule as r: finite and >= 0
        return {"gap": gap}

    def _refresh(self, params):
        for state, parts in self._panels.items():
            lift = params["gap"] if state == "flight" else 0.0
            tire_bottom = self._ROAD + 0.03 + lift
            wheel_bottom = tire_bottom + self._TIRE_LEN
            body_bottom = wheel_bottom + self._WHEEL_H + self._SUSP_LEN
            _place_car(parts, self._ROAD + 0.03, tire_bottom, wheel_bottom, body_bottom, self._WHEEL_H, self._BODY_H,
                       in_contact=state == "contact", show_gap=state == "flight")


def model_figure(gap: float = 0.35, *, figure: Figure | None = None, figsize=(8.0, 5.0)) -> ModelFigure:
    """Fig. 1: the quarter car drawn in contact and in free flight.

    Parameters
    ----------
    gap : float, default 0.35
        Clearance between tire and road in the free-flight panel (drawing units, >= 0);
        ``update(gap=...)`` lifts the wheel assembly.
    figure : matplotlib.figure.Figure, optional
        Draw into this (empty) figure, e.g. an ipympl one; default a new Agg figure.
    figsize : (float, float)
        Size in inches of a new figure.

    Returns
    -------
    ModelFigure

    Examples
    --------
    >>> fig = model_figure()
    >>> [ax.get_title().splitlines()[0] for ax in fig.figure.axes]
    ['in contact: eqs. (1) and (2)', 'free flight: eqs. (1) and (3)']
    >>> fig.update(gap=0.5).params
    {'gap': 0.5}
    """
    return ModelFigure(gap, figure=figure, figsize=figsize)


# --------------------------------------------------------------------------------------
# Figs. 2 and 3: frequency responses


class FrequencyResponseFigure(LiveFigure):
    """Fig. 2: linear |Xt| (eq. 5, dotted), nonlinear max Xt (solid), the line y = 1, S and SZ.

    Parameters ``alpha, eps, xi, y0`` define the car; ``r`` (or None) marks a design
    frequency ratio with a vertical line, as the companion of the boundary figures.
    """

    number = 2
    name = "fig2_frequency_response"

    def __init__(
        self,
        suspension: Suspension,
        *,
        r_max: float = 10.0,
        n_points: int = 801,
        nonlinear: bool | str = "auto",
        nonlinear_points: int = 61,
        nonlinear_max_periods: int = 2000,
        r: float | None = None,
        y_max: float | None = None,
        figure: Figure | None = None,
        figsize=(7.5, 4.8),
        title: bool | str = True,
    ):
        self.r_max = check_scalar("r", r_max)
        if self.r_max == 0:
            raise ValueError("r_max must be > 0; got 0.0")
        if nonlinear == "auto":
            nonlinear = nonlinear_available()
        if nonlinear and not nonlinear_available():
            raise ValueError("nonlinear=True needs qcsep.nonlinear, which is not installed")
        self.nonlinear = bool(nonlinear)
        self.r_grid = np.linspace(0.0, self.r_max, int(n_points))
        # The switching simulation needs r > 0 (a finite forcing period).
        self.r_nonlinear = np.linspace(self.r_max / nonlinear_points, self.r_max, int(nonlinear_points))
        self.sweep = None
        self.nonlinear_max_periods = int(nonlinear_max_periods)
        params = dict(alpha=suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0, r=r)
        super().__init__(_new_figure(figure, figsize), params)
        self._title = "Fig. 2  relative frequency response" if title is True else (title or "")
        ax = self.figure.add_subplot()
        ax.set_xlim(0.0, self.r_max)
        if y_max is None:
            peak = float(np.nanmax(suspension.y0 * linear.relative_amplitude(self.r_grid, suspension)))
            y_max = float(np.clip(1.25 * peak, 1.6, 6.0))
        ax.set_ylim(0.0, y_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(XT_LABEL)
        ax.grid(True, color="white", lw=0.8, alpha=0.9, zorder=0.2)
        ax.set_axisbelow(True)
        a = self.artists
        a["contact_zone"] = _contact_background(ax)
        a["separation_zone"] = _separation_collection(ax, transform=ax.get_xaxis_transform())
        a["zone_labels"] = _text_pool(
            ax, _MAX_POINTS, transform=ax.get_xaxis_transform(), ha="center", va="top", fontsize=12,
            fontweight="bold", color=OKABE_ITO["vermillion"], zorder=4,
        )
        a["threshold"] = ax.axhline(1.0, color="0.35", ls="--", lw=1.0, zorder=2, label=THRESHOLD_LABEL)
        self._add_curves(ax)
        a["design_line"] = ax.axvline(np.nan, color=OKABE_ITO["bluish_green"], lw=1.2, zorder=2.5)
        a["design_point"] = ax.plot([], [], "o", color=OKABE_ITO["bluish_green"], ms=6, zorder=5)[0]
        self._legend([*self._curve_handles(), a["threshold"], *_zone_legend_handles()])
        self.update()
        _freeze_layout(self.figure)

    # The curves of one car; Fig. 3 overrides these for two.
    def _add_curves(self, ax) -> None:
        a = self.artists
        a["linear"] = ax.plot([], [], ls=":", lw=2.0, color="k", zorder=3, label="linear, in contact: eq. (5)")[0]
        if self.nonlinear:
            a["nonlinear"] = ax.plot(
                [], [], ls="-", lw=1.6, color="k", marker=".", ms=3, zorder=3.2,
                label=r"nonlinear (switching): $\max X_t$ in steady state",
            )[0]
            a["nonlinear_unsettled"] = ax.plot(
                [], [], ls="none", marker="x", ms=6, mew=1.5, color=OKABE_ITO["reddish_purple"], zorder=3.3,
                label="nonlinear: no periodic steady state found",
            )[0]
        a["separation_points"] = ax.plot([], [], "o", mfc="white", mec="k", mew=1.5, ms=7, zorder=6, label="_S")[0]
        a["point_labels"] = _text_pool(ax, _MAX_POINTS, fontsize=10, ha="left", va="bottom", zorder=6)
        a["points_box"] = ax.text(0.985, 0.03, "", transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5, family="monospace", zorder=7,
                                  bbox=dict(boxstyle="round,pad=0.4", fc="white", ec="0.5", alpha=0.95))

    def _curve_handles(self) -> list:
        names = ["linear", "nonlinear", "nonlinear_unsettled"] if self.nonlinear else ["linear"]
        return [self.artists[n] for n in names]

    def _checked(self, params):
        car = _checked_car(params)
        r = params.get("r")
        return {**params, "alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0,
                "r": None if r is None else check_scalar("r", r)}

    def suspension(self) -> Suspension:
        """The car currently drawn."""
        return _checked_car(self.params)

    def separation_points(self) -> np.ndarray:
        """The separation points currently marked (from :func:`qcsep.linear.separation_points`)."""
        return np.asarray(self.artists["separation_points"].get_xdata(), dtype=float)

    def _amplitude(self, car: Suspension) -> np.ndarray:
        xt = car.y0 * linear.relative_amplitude(self.r_grid, car)
        return np.minimum(xt, _DRAW_CEILING)

    def _refresh(self, params):
        car = _checked_car(params)
        a = self.artists
        a["linear"].set_data(self.r_grid, self._amplitude(car))
        points = linear.separation_points(car)
        points = points[points <= self.r_max]
        a["separation_points"].set_data(points, np.ones_like(points))
        for text in a["point_labels"]:
            text.set_va("bottom")
        if points.size == 1:
            _set_texts(a["point_labels"], [(points[0] + 0.01 * self.r_max, 1.04, f"S  r = {_fmt(points[0])}")])
            a["points_box"].set_text("")
        else:
            # Several points can be close together: short names at the markers, values in a box.
            names = ["S" + f"{k + 1}".translate(_SUBSCRIPTS) for k in range(points.size)]
            _set_texts(a["point_labels"], [(p, 1.05 if k % 2 == 0 else 0.95, n) for k, (p, n) in enumerate(zip(points, names))])
            for k, text in enumerate(a["point_labels"]):
                text.set_va("bottom" if k % 2 == 0 else "top")
            a["points_box"].set_text("\n".join(f"{n}: r = {_fmt(p)}" for n, p in zip(names, points)))
        if self.nonlinear:
            self._refresh_nonlinear(car)
        self._refresh_zones(car)
        self._refresh_design(car, params.get("r"))
        if self._title:
            self.ax.set_title(self._title + ": " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0), fontsize=10)

    def _refresh_nonlinear(self, car: Suspension) -> None:
        from qcsep import nonlinear  # only when the switching simulation is installed

        # Moving only the design ratio r leaves the car, hence the sweep (seconds at low damping), unchanged.
        if self.sweep is not None and getattr(self, "_sweep_car", None) == car:
            return
        sweep = nonlinear.frequency_sweep(car, self.r_nonlinear, direction="up", max_periods=self.nonlinear_max_periods, progress=False)
        self.sweep, self._sweep_car = sweep, car
        r, max_xt = np.asarray(sweep.r), np.minimum(np.asarray(sweep.max_xt), _DRAW_CEILING)
        self.artists["nonlinear"].set_data(r, max_xt)
        # Where no periodic orbit was found, max Xt is that of a transient: marked, not hidden.
        unsettled = ~np.asarray(sweep.converged, dtype=bool)
        self.artists["nonlinear_unsettled"].set_data(r[unsettled], max_xt[unsettled])

    def _refresh_zones(self, car: Suspension) -> None:
        intervals = linear.contact_intervals(car, self.r_max)
        rects = _interval_rectangles(intervals, separated=True)
        self.artists["separation_zone"].set_verts(rects)
        labels = [(0.5 * (iv.r_start + iv.r_end), 0.97, "SZ") for iv in intervals if iv.separated and iv.r_end - iv.r_start > 0.03 * self.r_max]
        _set_texts(self.artists["zone_labels"], labels)

    def _refresh_design(self, car: Suspension, r: float | None) -> None:
        line, point = self.artists["design_line"], self.artists["design_point"]
        if r is None:
            line.set_xdata([np.nan, np.nan])
            point.set_data([], [])
        else:
            line.set_xdata([r, r])
            point.set_data([r], [min(float(car.y0 * linear.relative_amplitude(r, car)), _DRAW_CEILING)])

    def summary(self) -> str:
        car = self.suspension()
        points = linear.separation_points(car)
        text = "separation points S: r = " + (", ".join(_fmt(p) for p in points) if points.size else "none")
        if self.params.get("r") is not None:
            r = self.params["r"]
            xt = float(car.y0 * linear.relative_amplitude(r, car))
            verdict = "separated" if bool(linear.is_separated(r, car.alpha, car.eps, car.xi, car.y0)) else "in contact"
            text += f"; at r = {r:.3f}: |Xt| = {xt:.4f}, {verdict}"
        return text


def frequency_response_figure(
    suspension: Suspension | None = None,
    *,
    r_max: float = 10.0,
    nonlinear: bool | str = "auto",
    r: float | None = None,
    figure: Figure | None = None,
    figsize=(7.5, 4.8),
    **options,
) -> FrequencyResponseFigure:
    """Fig. 2: the relative frequency response of one car, linear and nonlinear.

    Draws the linear |Xt| = Y0 |Xt/Y0| of eq. (5) dotted, the nonlinear steady-state
    max Xt of the switching model solid (when :mod:`qcsep.nonlinear` is installed), the
    line y = 1, every separation point S and the separation zone SZ.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car, (alpha, eps, xi) = (6, 4, 0.4).
    r_max : float, default 10
        Right end of the frequency-ratio axis.
    nonlinear : bool or "auto", default "auto"
        Draw the switching model's max Xt; "auto" draws it iff :mod:`qcsep.nonlinear` exists.
    r : float, optional
        A design frequency ratio to mark (vertical line and its |Xt|).
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into (the widgets pass an ipympl one).
    figsize : (float, float)
        Size in inches of a new figure.
    **options
        ``n_points``, ``nonlinear_points`` (61), ``nonlinear_max_periods`` (2000, the
        sweep's limit per frequency ratio), ``y_max``, ``title`` (False for none, or a
        replacement for "Fig. 2  relative frequency response").

    Returns
    -------
    FrequencyResponseFigure
        ``update(alpha=, eps=, xi=, y0=, r=)``.

    Examples
    --------
    >>> fig = frequency_response_figure(nonlinear=False)
    >>> print(fig.summary())
    separation points S: r = 4.39574
    >>> fig.update(alpha=2, xi=0.2).separation_points().size
    3
    """
    car = Suspension(**FIG2) if suspension is None else suspension
    return FrequencyResponseFigure(car, r_max=r_max, nonlinear=nonlinear, r=r, figure=figure, figsize=figsize, **options)


class StiffnessRatioFigure(FrequencyResponseFigure):
    """Fig. 3: two stiffness ratios at the same eps, xi: S1 on the reference car, S2 on the softer one.

    ``alpha`` is the car whose separation zone is shaded (S2), ``alpha_ref`` the reference (S1).
    """

    number = 3
    name = "fig3_stiffness_ratio"

    def __init__(self, alpha: float, alpha_ref: float, eps: float, xi: float, y0: float = 1.0, **kwargs):
        self._alpha_ref = check_scalar("alpha", alpha_ref)
        kwargs.setdefault("r_max", 10.0)
        car = Suspension(alpha, eps, xi, y0)
        if kwargs.get("y_max") is None:
            grid = np.linspace(0.0, kwargs["r_max"], 801)
            peak = max(float(np.nanmax(y0 * linear.relative_amplitude(grid, c))) for c in (car, car.replace(alpha=self._alpha_ref)))
            kwargs["y_max"] = float(np.clip(1.2 * peak, 1.6, 6.0))
        super().__init__(car, nonlinear=False, **kwargs)

    def _checked(self, params):
        params = super()._checked({**params, "alpha_ref": params.get("alpha_ref", self._alpha_ref)})
        params["alpha_ref"] = _checked_car(params, "alpha_ref").alpha
        return params

    def _add_curves(self, ax) -> None:
        a = self.artists
        self.params.setdefault("alpha_ref", self._alpha_ref)
        a["linear_ref"] = ax.plot([], [], ls="-", lw=1.8, color="k", zorder=3, label="reference")[0]
        a["linear"] = ax.plot([], [], ls="--", lw=2.0, color=OKABE_ITO["vermillion"], zorder=3.1, label="softer")[0]
        a["separation_points_ref"] = ax.plot([], [], "s", mfc="white", mec="k", mew=1.5, ms=7, zorder=6)[0]
        a["separation_points"] = ax.plot([], [], "o", mfc="white", mec=OKABE_ITO["vermillion"], mew=1.6, ms=7, zorder=6)[0]
        a["point_labels"] = _text_pool(ax, 2 * _MAX_POINTS, fontsize=10, ha="left", va="bottom", zorder=6)
        a["points_box"] = ax.text(0, 0, "", visible=False)

    def _curve_handles(self) -> list:
        return [self.artists["linear_ref"], self.artists["linear"]]

    def separation_points_ref(self) -> np.ndarray:
        """The separation points marked on the reference curve (S1)."""
        return np.asarray(self.artists["separation_points_ref"].get_xdata(), dtype=float)

    def _refresh(self, params):
        car = _checked_car(params)
        ref = _checked_car(params, "alpha_ref")
        a = self.artists
        labels = []
        for key, c, name in (("_ref", ref, "S1"), ("", car, "S2")):
            a["linear" + key].set_data(self.r_grid, self._amplitude(c))
            a["linear" + key].set_label(f"linear, eq. (5): α = {c.alpha:g}" + (" (reference)" if key else ""))
            points = linear.separation_points(c)
            points = points[points <= self.r_max]
            a["separation_points" + key].set_data(points, np.ones_like(points))
            suffixes = [""] if points.size == 1 else list("abcd")
            dy = 1.04 if key else 0.90
            va_name = name.translate(_SUBSCRIPTS)
            labels += [(p + 0.08, dy, f"{va_name}{sfx}  r = {_fmt(p)}") for p, sfx in zip(points, suffixes)]
        _set_texts(a["point_labels"], labels)
        for text, (_, y, _) in zip(a["point_labels"], labels):
            text.set_va("bottom" if y > 1 else "top")
        self._refresh_zones(car)
        self._refresh_design(car, params.get("r"))
        if self._title:
            self.ax.set_title(
                "Fig. 3  two stiffness ratios, zones of the softer car: "
                + _params_text(alpha=car.alpha, alpha_ref=ref.alpha, eps=car.eps, xi=car.xi, y0=car.y0),
                fontsize=10,
            )

    def summary(self) -> str:
        s1 = linear.separation_points(_checked_car(self.params, "alpha_ref"))
        s2 = linear.separation_points(_checked_car(self.params))
        join = lambda p: ", ".join(_fmt(x) for x in p) or "none"  # noqa: E731
        return f"S1 (alpha_ref = {self.params['alpha_ref']:g}): r = {join(s1)}; S2 (alpha = {self.params['alpha']:g}): r = {join(s2)}"


def stiffness_ratio_figure(
    alpha: float = 4.0,
    alpha_ref: float = 6.0,
    eps: float = 4.0,
    xi: float = 0.4,
    y0: float = 1.0,
    *,
    figure: Figure | None = None,
    figsize=(7.5, 4.8),
    **options,
) -> StiffnessRatioFigure:
    """Fig. 3: lowering the stiffness ratio moves the separation point to lower r.

    Parameters
    ----------
    alpha : float, default 4
        The softer car (dashed curve, S2, its zones shaded).
    alpha_ref : float, default 6
        The reference car (solid curve, S1).
    eps, xi, y0 : float
        Mass ratio, damping ratio, road amplitude of both cars.
    figure, figsize, **options
        As for :func:`frequency_response_figure`.

    Returns
    -------
    StiffnessRatioFigure
        ``update(alpha=, alpha_ref=, eps=, xi=, y0=, r=)``.

    Examples
    --------
    >>> fig = stiffness_ratio_figure()
    >>> fig.separation_points_ref().round(5), fig.separation_points().round(5)
    (array([4.39574]), array([3.02689]))
    """
    return StiffnessRatioFigure(alpha, alpha_ref, eps, xi, y0, figure=figure, figsize=figsize, **options)


# --------------------------------------------------------------------------------------
# Figs. 4-6: the (r, alpha) plane


def _bands_with_edges(r: np.ndarray, eps_values, xi: float, y0: float, iterations: int = 26):
    """The separation band of several mass ratios on a grid, with the exact ends of every run inserted.

    Where a run of the boundary begins or ends (the gap between the branches of Fig. 5),
    a uniform grid would stop the curve short of alpha = 0; bisection finds the ends, for
    all mass ratios at once (26 halvings of a grid step of ~0.01 leave ~1e-10 in r).

    Returns a list of (r, low, high), one per mass ratio.
    """
    eps_values = np.atleast_1d(np.asarray(eps_values, dtype=float))
    low, high = linear.separation_band(r[None, :], eps_values[:, None], xi, y0)
    exists = ~np.isnan(high)
    rows, cols = np.nonzero(exists[:, :-1] != exists[:, 1:])
    lo, hi = r[cols].copy(), r[cols + 1].copy()
    lo_exists = exists[rows, cols]
    eps_edge = eps_values[rows]
    if rows.size:
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            same = (~np.isnan(linear.separation_band(mid, eps_edge, xi, y0)[1])) == lo_exists
            lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
        r_edge = np.where(lo_exists, lo, hi)  # the point on the existing side of each edge
        e_low, e_high = linear.separation_band(r_edge, eps_edge, xi, y0)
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


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index pairs of the True runs of a boolean array."""
    padded = np.r_[False, mask, False].astype(int)
    changes = np.diff(padded)
    return list(zip(np.nonzero(changes == 1)[0], np.nonzero(changes == -1)[0]))


def _band_polygons(r: np.ndarray, low: np.ndarray, high: np.ndarray, top: float) -> list[np.ndarray]:
    high = np.minimum(high, top)
    polys = []
    for start, stop in _runs(~np.isnan(high)):
        x, y1, y2 = r[start:stop], low[start:stop], high[start:stop]
        polys.append(np.column_stack([np.r_[x, x[::-1]], np.r_[y1, y2[::-1]]]))
    return polys


def _boundary_line(r: np.ndarray, low: np.ndarray, high: np.ndarray, top: float) -> tuple[np.ndarray, np.ndarray]:
    """The upper edge, and (for y0 < 1) the lower edge, as one NaN-separated line."""
    high = np.where(np.isinf(high), 10 * top, high)
    if np.all(np.nan_to_num(low) == 0):
        return r, high
    low = np.where(low > 0, low, np.nan)
    return np.r_[r, np.nan, r], np.r_[high, np.nan, low]


class _BoundaryPlane(LiveFigure):
    """Shared drawing of the (r, alpha) plane: zones, boundary, axes."""

    def __init__(self, params, *, r_max, alpha_max, n_points, figure, figsize):
        self.r_max = check_scalar("r", r_max)
        self.alpha_max = check_scalar("alpha", alpha_max)
        self.r_grid = np.linspace(0.0, self.r_max, int(n_points))
        super().__init__(_new_figure(figure, figsize), params)
        ax = self.figure.add_subplot()
        ax.set_xlim(0.0, self.r_max)
        ax.set_ylim(0.0, self.alpha_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(ALPHA_LABEL)
        ax.grid(True, color="white", lw=0.8, alpha=0.9)
        ax.set_axisbelow(True)
        self.artists["contact_zone"] = _contact_background(ax)
        self.artists["separation_zone"] = _separation_collection(ax)

    def _checked(self, params):
        out = dict(params)
        for key in ("eps", "xi", "y0", "alpha", "r"):
            if key in out:
                out[key] = check_scalar(key, out[key])
        return out

    def _zones(self, eps, xi, y0, band=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r, low, high = _band_with_edges(self.r_grid, eps, xi, y0) if band is None else band
        self.artists["separation_zone"].set_verts(_band_polygons(r, low, high, self.alpha_max * 1.05))
        return r, low, high


class SeparationBoundaryFigure(_BoundaryPlane):
    """Fig. 4: the separation boundary in the (r, alpha) plane and a design point P."""

    number = 4
    name = "fig4_separation_boundary"

    def __init__(self, eps=4.0, xi=0.4, y0=1.0, r=3.0, alpha=2.0, *, r_max=8.0, alpha_max=10.0, n_points=601, figure=None, figsize=(7.5, 4.8), paper_note=True):
        super().__init__(dict(eps=eps, xi=xi, y0=y0, r=r, alpha=alpha), r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize)
        ax, a = self.ax, self.artists
        a["boundary"] = ax.plot([], [], "k-", lw=2.0, zorder=3, label=r"separation boundary $\alpha_b(r)$ (eq. 5 with $|X_t| = 1$)")[0]
        a["design_point"] = ax.plot([], [], "D", ms=8, mfc=OKABE_ITO["bluish_green"], mec="k", zorder=6, label="design point P")[0]
        a["design_label"] = ax.text(0, 0, "", fontsize=9, zorder=7, va="bottom",
                                    bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.5", alpha=0.95))
        self._paper_note = paper_note
        self._legend([a["boundary"], a["design_point"], *_zone_legend_handles()])
        self.update()
        _freeze_layout(self.figure)

    def verdict(self) -> tuple[float, bool]:
        """(|Xt| at P, whether P is separated), from eq. (5)."""
        p = self.params
        car = Suspension(p["alpha"], p["eps"], p["xi"], p["y0"])
        xt = float(car.y0 * linear.relative_amplitude(p["r"], car))
        return xt, bool(linear.is_separated(p["r"], car.alpha, car.eps, car.xi, car.y0))

    def _refresh(self, params):
        r, low, high = self._zones(params["eps"], params["xi"], params["y0"])
        self.artists["boundary"].set_data(*_boundary_line(r, low, high, self.alpha_max))
        pr, pa = params["r"], params["alpha"]
        self.artists["design_point"].set_data([pr], [pa])
        car = Suspension(pa, params["eps"], params["xi"], params["y0"])
        xt = float(car.y0 * linear.relative_amplitude(pr, car))
        separated = bool(linear.is_separated(pr, pa, params["eps"], params["xi"], params["y0"]))
        text = f"P(r = {pr:g}, α = {pa:g}): |Xt| = {xt:.3f}\n→ {'SEPARATED' if separated else 'in contact'} (eq. 5)"
        if self._paper_note and (pr, pa, params["eps"]) == (3.0, 2.0, 4.0) and params["y0"] == 1.0:
            text += "\nthe paper's text calls P in contact"
        label = self.artists["design_label"]
        label.set_text(text)
        # Keep the box inside the axes: to the left of P when P is near the right edge.
        right = pr > 0.6 * self.r_max
        label.set_ha("right" if right else "left")
        label.set_position((pr + (-0.15 if right else 0.15), min(pa + 0.25, 0.82 * self.alpha_max)))
        self.ax.set_title("Fig. 4  separation boundary: " + _params_text(eps=params["eps"], xi=params["xi"], y0=params["y0"]), fontsize=10)

    def summary(self) -> str:
        xt, separated = self.verdict()
        p = self.params
        return f"P(r = {p['r']:g}, alpha = {p['alpha']:g}): |Xt| = {xt:.5f}, {'separated' if separated else 'in contact'}"


def separation_boundary_figure(eps: float = 4.0, xi: float = 0.4, y0: float = 1.0, r: float = 3.0, alpha: float = 2.0, *, figure: Figure | None = None, figsize=(7.5, 4.8), **options) -> SeparationBoundaryFigure:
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
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``r_max`` (8), ``alpha_max`` (10), ``n_points``, ``paper_note``.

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
    return SeparationBoundaryFigure(eps, xi, y0, r, alpha, figure=figure, figsize=figsize, **options)


class TwoBranchesFigure(_BoundaryPlane):
    """Fig. 5: below xi_c the boundary has two branches; a line at alpha cuts them at r1, r2, r3."""

    number = 5
    name = "fig5_two_branches"

    def __init__(self, alpha=2.0, eps=4.0, xi=0.2, y0=1.0, *, r_max=4.0, alpha_max=6.0, n_points=801, figure=None, figsize=(7.5, 4.8), paper_points=PAPER_FIG5_POINTS):
        super().__init__(dict(alpha=alpha, eps=eps, xi=xi, y0=y0), r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize)
        ax, a = self.ax, self.artists
        self._paper_points = tuple(paper_points)
        a["boundary_low"] = ax.plot([], [], "k-", lw=2.0, zorder=3, label='"parabolic" branch (low r)')[0]
        a["boundary_high"] = ax.plot([], [], "k-.", lw=2.0, zorder=3, label='"exponential" branch (high r)')[0]
        a["design_line"] = ax.axhline(alpha, color=OKABE_ITO["bluish_green"], lw=1.5, zorder=2.5, label=r"line at the car's $\alpha$")
        a["intersections"] = ax.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=6, label="separation points (eq. 5)")[0]
        a["paper_points"] = ax.plot([], [], "x", ms=8, mew=2.0, color=OKABE_ITO["reddish_purple"], zorder=6.5, label="the paper's r₁, r₂, r₃ (0.6, 1.0, 2.6)")[0]
        a["point_labels"] = _text_pool(ax, _MAX_POINTS, fontsize=8.5, ha="center", va="top", zorder=7,
                                       bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85))
        a["intervals_text"] = ax.text(0.985, 0.03, "", transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5, family="monospace", zorder=7,
                                      bbox=dict(boxstyle="round,pad=0.4", fc="white", ec="0.5", alpha=0.95))
        self._legend([a["boundary_low"], a["boundary_high"], a["design_line"], a["intersections"], a["paper_points"], *_zone_legend_handles()], fontsize=8)
        self.update()
        _freeze_layout(self.figure)

    def suspension(self) -> Suspension:
        """The car whose horizontal line is drawn."""
        return _checked_car(self.params)

    def intersections(self) -> np.ndarray:
        """The r of the marked intersection points."""
        return np.asarray(self.artists["intersections"].get_xdata(), dtype=float)

    def _refresh(self, params):
        car = _checked_car(params)
        r, low, high = self._zones(car.eps, car.xi, car.y0)
        runs = _runs(~np.isnan(high))
        a = self.artists
        # With two runs the first is the low-frequency ("parabolic") branch; one run is one curve.
        if len(runs) >= 2:
            (s0, e0), rest = runs[0], runs[1:]
            a["boundary_low"].set_data(*_boundary_line(r[s0:e0], low[s0:e0], high[s0:e0], self.alpha_max))
            keep = np.zeros(r.size, bool)
            for s, e in rest:
                keep[s:e] = True
            a["boundary_high"].set_data(*_boundary_line(r, np.where(keep, low, np.nan), np.where(keep, high, np.nan), self.alpha_max))
        else:
            a["boundary_low"].set_data(*_boundary_line(r, low, high, self.alpha_max))
            a["boundary_high"].set_data([], [])
        a["design_line"].set_ydata([car.alpha, car.alpha])
        points = linear.separation_points(car)
        points = points[points <= self.r_max]
        a["intersections"].set_data(points, np.full_like(points, car.alpha))
        # Staggered below the line, so neighbouring labels (r1 and r2 are close) do not collide.
        drop = 0.045 * self.alpha_max
        _set_texts(a["point_labels"], [(p, car.alpha - drop * (1 + 2.2 * (k % 2)), "r" + f"{k + 1}".translate(_SUBSCRIPTS) + f" = {_fmt(p)}") for k, p in enumerate(points)])
        is_paper = (car.alpha, car.eps, car.xi, car.y0) == (FIG5["alpha"], FIG5["eps"], FIG5["xi"], FIG5["y0"])
        paper = np.array(self._paper_points if is_paper else [])
        a["paper_points"].set_data(paper, np.full_like(paper, car.alpha))
        a["intervals_text"].set_text(self._intervals_text(car))
        xi_c = float(linear.critical_damping(car.eps))
        branches = "two branches" if car.xi < xi_c else "one boundary"
        self.ax.set_title(f"Fig. 5  {branches} (ξc = {xi_c:.5f}): " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0), fontsize=10)

    def _intervals_text(self, car: Suspension) -> str:
        lines = [f"α = {car.alpha:g}: r from 0 to {self.r_max:g}"]
        for iv in linear.contact_intervals(car, self.r_max):
            state = "separated " if iv.separated else "in contact"
            lines.append(f"{state} {iv.r_start:8.5f} < r < {iv.r_end:8.5f}")
        return "\n".join(lines)

    def summary(self) -> str:
        car = self.suspension()
        points = linear.separation_points(car)
        xi_c = float(linear.critical_damping(car.eps))
        return f"xi_c = {xi_c:.5f}; r = " + (", ".join(_fmt(p) for p in points) or "none")


def two_branches_figure(alpha: float = 2.0, eps: float = 4.0, xi: float = 0.2, y0: float = 1.0, *, figure: Figure | None = None, figsize=(7.5, 4.8), **options) -> TwoBranchesFigure:
    """Fig. 5: the two branches of the boundary below xi_c, cut by a line at alpha.

    Marks the separation points of the car (alpha, eps, xi, y0) on the line, prints its
    contact intervals, and for the paper's car (2, 4, 0.2, 1) also the paper's printed
    r1, r2, r3 = 0.6, 1.0, 2.6 (eq. 5 gives 0.55108, 1.07009, 2.39817).

    Parameters
    ----------
    alpha, eps, xi, y0 : float
        The car (paper: 2, 4, 0.2, 1).
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``r_max`` (4), ``alpha_max`` (6), ``n_points``, ``paper_points``.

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
    return TwoBranchesFigure(alpha, eps, xi, y0, figure=figure, figsize=figsize, **options)


class MassRatioSeriesFigure(_BoundaryPlane):
    """Fig. 6: boundaries for a series of mass ratios at one xi; the highlighted one's zones shaded."""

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

    def __init__(self, xi=0.3, eps_values=FIG6["eps_values"], eps=None, y0=1.0, alpha=None, *, r_max=7.0, alpha_max=10.0, n_points=701, figure=None, figsize=(7.5, 4.8)):
        eps_values = tuple(check_scalar("eps", e) for e in eps_values)
        if not 1 <= len(eps_values) <= len(self._STYLES):
            raise ValueError(f"eps_values must hold 1 to {len(self._STYLES)} mass ratios; got {len(eps_values)}")
        self.eps_values = eps_values
        eps = eps_values[len(eps_values) // 2] if eps is None else eps
        params = dict(xi=xi, eps=eps, y0=y0, alpha=alpha if alpha is not None else np.nan)
        super().__init__(params, r_max=r_max, alpha_max=alpha_max, n_points=n_points, figure=figure, figsize=figsize)
        ax, a = self.ax, self.artists
        a["boundaries"] = [ax.plot([], [], color=c, ls=ls, lw=1.7, zorder=3)[0] for (c, ls), _ in zip(self._STYLES, eps_values)]
        a["highlight"] = ax.plot([], [], color="k", lw=3.2, alpha=0.35, zorder=2.8, solid_capstyle="round")[0]
        a["design_line"] = ax.axhline(np.nan, color=OKABE_ITO["bluish_green"], lw=1.3, zorder=2.5, label=r"line at the car's $\alpha$")
        a["intersections"] = ax.plot([], [], "o", ms=6, mfc="white", mec="k", mew=1.4, zorder=6)[0]
        self._refresh(self._checked(self.params))
        handles = [*a["boundaries"], a["highlight"], *_zone_legend_handles()]
        if alpha is not None:
            handles.insert(len(a["boundaries"]) + 1, a["design_line"])
        self._legend(handles, fontsize=7.5)
        _freeze_layout(self.figure)

    def _checked(self, params):
        out = dict(params)
        for key in ("eps", "xi", "y0"):
            out[key] = check_scalar(key, out[key])
        alpha = out["alpha"]
        out["alpha"] = np.nan if alpha is None or (isinstance(alpha, float) and np.isnan(alpha)) else check_scalar("alpha", alpha)
        return out

    def _refresh(self, params):
        xi, y0, a = params["xi"], params["y0"], self.artists
        # One batched computation for the series and the shaded mass ratio.
        bands = _bands_with_edges(self.r_grid, [*self.eps_values, params["eps"]], xi, y0)
        for line, eps, (r, low, high) in zip(a["boundaries"], self.eps_values, bands):
            line.set_data(*_boundary_line(r, low, high, self.alpha_max))
            xi_c = float(linear.critical_damping(eps))
            kind = "two branches, ξ < ξc" if xi < xi_c else "one curve, ξ ≥ ξc"
            line.set_label(f"ε = {eps:g}: {kind} = {xi_c:.3f}")
        r, low, high = self._zones(params["eps"], xi, y0, band=bands[-1])
        a["highlight"].set_data(*_boundary_line(r, low, high, self.alpha_max))
        a["highlight"].set_label(f"zones shaded for ε = {params['eps']:g}")
        alpha = params["alpha"]
        if np.isnan(alpha):
            a["design_line"].set_ydata([np.nan, np.nan])
            a["intersections"].set_data([], [])
        else:
            a["design_line"].set_ydata([alpha, alpha])
            points = linear.separation_points(Suspension(alpha, params["eps"], xi, y0))
            points = points[points <= self.r_max]
            a["intersections"].set_data(points, np.full_like(points, alpha))
        self.ax.set_title("Fig. 6  series of separation boundaries: " + _params_text(xi=xi, y0=y0), fontsize=10)

    def summary(self) -> str:
        xi = self.params["xi"]
        parts = [f"eps = {e:g}: " + ("two branches" if xi < float(linear.critical_damping(e)) else "one curve") for e in self.eps_values]
        text = f"xi = {xi:g}; " + "; ".join(parts)
        if not np.isnan(self.params["alpha"]):
            points = self.artists["intersections"].get_xdata()
            text += f"; alpha = {self.params['alpha']:g}, eps = {self.params['eps']:g}: r = " + (", ".join(_fmt(p) for p in points) or "none")
        return text


def mass_ratio_series_figure(
    xi: float = 0.3,
    eps_values: Sequence[float] = FIG6["eps_values"],
    eps: float | None = None,
    y0: float = 1.0,
    alpha: float | None = None,
    *,
    figure: Figure | None = None,
    figsize=(7.5, 4.8),
    **options,
) -> MassRatioSeriesFigure:
    """Fig. 6: separation boundaries for a series of mass ratios at one damping ratio.

    A boundary splits into two branches where xi < xi_c(eps), i.e. for xi = 0.3 where
    eps > 5.25. The zones of one mass ratio ``eps`` are shaded; ``alpha`` (optional) draws
    a car's horizontal line and its separation points on that boundary.

    Parameters
    ----------
    xi : float, default 0.3
    eps_values : sequence of float, default (2, 4, 8, 12, 20)
        The series (1 to 7 values).
    eps : float, optional
        The mass ratio whose zones are shaded; default the middle of the series.
    y0 : float, default 1
    alpha : float, optional
        A car's stiffness ratio to draw as a horizontal line.
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``r_max`` (7), ``alpha_max`` (10), ``n_points``.

    Returns
    -------
    MassRatioSeriesFigure
        ``update(xi=, eps=, y0=, alpha=)``.

    Examples
    --------
    >>> print(mass_ratio_series_figure().summary())
    xi = 0.3; eps = 2: one curve; eps = 4: one curve; eps = 8: two branches; eps = 12: two branches; eps = 20: two branches
    """
    return MassRatioSeriesFigure(xi, eps_values, eps, y0, alpha, figure=figure, figsize=figsize, **options)


# --------------------------------------------------------------------------------------
# All figures of the paper, for the figure command.

PAPER_FIGURES: dict[str, Callable[..., LiveFigure]] = {
    ModelFigure.name: model_figure,
    FrequencyResponseFigure.name: frequency_response_figure,
    StiffnessRatioFigure.name: stiffness_ratio_figure,
    SeparationBoundaryFigure.name: separation_boundary_figure,
    TwoBranchesFigure.name: two_branches_figure,
    MassRatioSeriesFigure.name: mass_ratio_series_figure,
}


def paper_figures(figsize: tuple[float, float] = (7.5, 4.8)) -> dict[str, LiveFigure]:
    """Build every figure of the paper with its parameters (design notes, section 5).

    Parameters
    ----------
    figsize : (float, float)
        Size in inches of each figure (Fig. 1 keeps its own aspect, scaled to this width).

    Returns
    -------
    dict of str to LiveFigure
        Keyed by file-name stem, in figure order.

    Examples
    --------
    >>> list(paper_figures())  # doctest: +NORMALIZE_WHITESPACE
    ['fig1_model', 'fig2_frequency_response', 'fig3_stiffness_ratio', 'fig4_separation_boundary',
     'fig5_two_branches', 'fig6_mass_ratio_series']
    """
    width = figsize[0]
    out = {}
    for name, build in PAPER_FIGURES.items():
        size = (width, width * 5.0 / 8.0) if build is model_figure else figsize
        out[name] = build(figsize=size)
    return out


# --------------------------------------------------------------------------------------
# Time responses of the switching model (qcsep.nonlinear): histories and an animation

TAU_LABEL = r"nondimensional time $\tau = \omega_s t$"
DISPLACEMENT_LABEL = "displacement\n(static tire deflections δ)"
TIRE_FORCE_LABEL = "tire force α² max(0, 1 − Xt)\n(nondimensional; static load = α²)"
FLIGHT_LABEL = "in flight (tire off the road, force 0)"
TIME_INITIAL = ("steady", "rest", "linear")
_INITIAL_TEXT = {
    "steady": "steady state of the switching model",
    "rest": "from rest (static equilibrium at τ = 0)",
    "linear": "from the linear steady state at τ = 0",
}


class TimeHistory:
    """One computed time response and where it came from (shared by the figure and the animation).

    Attributes
    ----------
    response : qcsep.nonlinear.Response
    initial : str
        What was asked for: ``"steady"``, ``"rest"`` or ``"linear"``.
    start : str
        What was simulated; differs from ``initial`` only at an undamped resonance, where no
        linear steady state exists and the car starts from rest (``note`` says so).
    steady : qcsep.nonlinear.SteadyState or None
        The steady state of the switching model at this r (from the linear steady state for
        ``"steady"`` and ``"linear"``, from rest for ``"rest"``): period multiple, convergence.
    note : str
        "" or why the history is not what was asked for.
    """

    def __init__(self, response, initial: str, start: str, steady, note: str):
        self.response = response
        self.initial = initial
        self.start = start
        self.steady = steady
        self.note = note

    def flight_intervals(self) -> list[tuple[float, float]]:
        """(start, end) of every flight in the window, from the response's switch events."""
        resp = self.response
        t0, t1 = float(resp.t[0]), float(resp.t[-1])
        intervals, since = [], (t0 if not bool(resp.contact[0]) else None)
        for ev in resp.events:
            if ev.kind == "lift-off":
                since = ev.time
            elif since is not None:
                intervals.append((since, ev.time))
                since = None
        if since is not None:
            intervals.append((since, t1))
        return intervals


def _check_initial(initial) -> str:
    if not isinstance(initial, str) or initial not in TIME_INITIAL:
        raise ValueError(f"initial must be one of {TIME_INITIAL}; got {initial!r}")
    return initial


def _check_r_positive(r) -> float:
    r = check_scalar("r", r)
    if r == 0:
        raise ValueError("r must be a finite real number > 0 for a time response (a forcing period 2π/r); got 0.0")
    return r


def time_history(suspension: Suspension, r: float, *, periods: float = 4, initial: str = "steady", samples_per_period: int = 128) -> TimeHistory:
    """The time response that :func:`time_response_figure` and :func:`quarter_car_animation` draw.

    Parameters
    ----------
    suspension : Suspension
    r : float
        Frequency ratio, > 0.
    periods : float, default 4
        Window length in forcing periods T = 2π/r.
    initial : {"steady", "rest", "linear"}
        ``"steady"``: the steady (periodic, if found) response of the switching model, from
        :func:`qcsep.nonlinear.steady_state` started on the linear steady state; the window
        begins at τ = 0 on that orbit. ``"rest"``: from static equilibrium at τ = 0, the
        start-up transient included. ``"linear"``: from the linear (always-in-contact)
        steady state at τ = 0, i.e. ``simulate(initial="steady")``.
    samples_per_period : int, default 128

    Returns
    -------
    TimeHistory

    Examples
    --------
    >>> h = time_history(Suspension(6, 4, 0.4), 6.0)
    >>> h.steady.period_multiple, round(float(h.response.flight_fraction), 4)
    (1, 0.3845)
    >>> h.flight_intervals()[0][0] == h.response.events[0].time
    True
    """
    from qcsep import nonlinear  # the switching simulation

    if not isinstance(suspension, Suspension):
        raise ValueError(f"suspension must be a qcsep.Suspension; got {type(suspension).__name__}")
    r = _check_r_positive(r)
    periods = check_scalar("periods", periods)
    initial = _check_initial(initial)
    spp = check_integer("samples_per_period", samples_per_period, 8)
    start, note = initial, ""
    try:
        steady = nonlinear.steady_state(suspension, r, initial="rest" if initial == "rest" else "steady")
    except ValueError as exc:
        if "resonance" not in str(exc):
            raise
        # xi = 0 exactly at a resonance of the in-contact car: no linear steady state exists.
        start, note = "rest", "no linear steady state at this undamped resonance: shown from rest"
        steady = nonlinear.steady_state(suspension, r, initial="rest")
    if start == "steady":
        if not steady.converged:
            note = f"no periodic steady state found in {steady.periods_integrated} periods: the window starts where the search ended"
        state = steady.state
    else:
        state = "rest" if start == "rest" else "steady"
    response = nonlinear.simulate(suspension, r, periods=periods, initial=state, samples_per_period=spp)
    return TimeHistory(response, initial, start, steady, note)


def _flight_rects(intervals: list[tuple[float, float]]) -> list[np.ndarray]:
    return [np.array([[a, 0.0], [b, 0.0], [b, 1.0], [a, 1.0]]) for a, b in intervals]


def _time_params_text(p: dict) -> str:
    return _params_text(alpha=p["alpha"], eps=p["eps"], xi=p["xi"], y0=p["y0"]) + f",  r = {p['r']:g}"


def _first_separation(car: Suspension) -> float | None:
    points = linear.separation_points(car)
    return float(points[0]) if points.size else None


class TimeResponseFigure(LiveFigure):
    """Time histories of the switching model: Xs, Xu, Y, Xt (top), tire force (bottom), flights shaded.

    ``update(alpha=, eps=, xi=, y0=, r=)`` re-simulates; :attr:`history` holds the result.
    """

    number = 0  # not a figure of the paper (its section 4 mentions time responses)
    name = "time_response"

    _STYLE = {
        "road": dict(color="0.45", lw=1.3, ls="-", label="road Y = Y₀ cos rτ"),
        "xu": dict(color=OKABE_ITO["vermillion"], lw=1.5, ls="-", label="wheel Xu (unsprung mass)"),
        "xs": dict(color=OKABE_ITO["blue"], lw=1.5, ls="-.", label="body Xs (sprung mass)"),
        "xt": dict(color="k", lw=2.0, ls="--", label="relative tire displacement Xt = Xu − Y"),
    }

    def __init__(self, suspension: Suspension, r: float, *, periods: float = 4, initial: str = "steady",
                 samples_per_period: int = 128, figure: Figure | None = None, figsize=(9.5, 5.6), title: bool | str = True):
        self.periods = check_scalar("periods", periods)
        self.initial = _check_initial(initial)
        self.samples_per_period = check_integer("samples_per_period", samples_per_period, 8)
        self.history: TimeHistory | None = None
        params = dict(alpha=suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0, r=r)
        super().__init__(_new_figure(figure, figsize), params)
        self._title = "time response of the switching quarter car" if title is True else (title or "")
        # A wider margin: the legend and the box outside the axes must fit at any dpi (glyph widths vary with hinting).
        self.figure.get_layout_engine().set(w_pad=0.2)
        top, bottom = self.figure.subplots(2, 1, sharex=True, gridspec_kw=dict(height_ratios=[2.0, 1.2]))
        self.ax_force = bottom
        a = self.artists
        for ax in (top, bottom):
            ax.grid(True, color="0.85", lw=0.6)
            ax.set_axisbelow(True)
        a["flight_zone"] = _separation_collection(top, transform=top.get_xaxis_transform())
        a["flight_zone_force"] = _separation_collection(bottom, transform=bottom.get_xaxis_transform())
        a["threshold"] = top.axhline(1.0, color="0.35", ls=":", lw=1.2, zorder=2, label="Xt = 1: tire force reaches zero")
        for key in ("road", "xu", "xs", "xt"):
            a[key] = top.plot([], [], zorder=3, **self._STYLE[key])[0]
        a["lift_off"] = top.plot([], [], ls="none", marker="^", ms=8, mfc=OKABE_ITO["vermillion"], mec="k", zorder=6, label="lift-off (Xt rises through 1)")[0]
        a["touch_down"] = top.plot([], [], ls="none", marker="v", ms=8, mfc="white", mec="k", mew=1.4, zorder=6, label="touch-down (Xt falls through 1)")[0]
        a["tire_force"] = bottom.plot([], [], color="k", lw=1.6, zorder=3, label="tire force α² max(0, 1 − Xt)")[0]
        a["zero_force"] = bottom.axhline(0.0, color="0.2", lw=1.0, zorder=2)
        a["static_load"] = bottom.axhline(np.nan, color=OKABE_ITO["bluish_green"], ls="--", lw=1.2, zorder=2, label="static load α² (the car's weight)")
        a["lift_off_force"] = bottom.plot([], [], ls="none", marker="^", ms=7, mfc=OKABE_ITO["vermillion"], mec="k", zorder=6)[0]
        a["touch_down_force"] = bottom.plot([], [], ls="none", marker="v", ms=7, mfc="white", mec="k", mew=1.4, zorder=6)[0]
        a["summary"] = bottom.text(1.02, 1.0, "\n" * 5 + " " * 34, transform=bottom.transAxes, ha="left", va="top", fontsize=8.5,
                                   family="monospace", bbox=dict(boxstyle="round,pad=0.4", fc="white", ec="0.5"))
        top.set_ylabel(DISPLACEMENT_LABEL)
        bottom.set_ylabel(TIRE_FORCE_LABEL, fontsize=9)
        bottom.set_xlabel(TAU_LABEL)
        flight_patch = Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label=FLIGHT_LABEL)
        self._legend([a["road"], a["xu"], a["xs"], a["xt"], a["threshold"], a["tire_force"], a["static_load"], flight_patch,
                      a["lift_off"], a["touch_down"]], loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        car = _checked_car(params)
        return {"alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0, "r": _check_r_positive(params["r"])}

    def suspension(self) -> Suspension:
        """The car currently drawn."""
        return _checked_car(self.params)

    def flight_intervals(self) -> list[tuple[float, float]]:
        """The (start, end) times of the shaded flight intervals."""
        return [(float(p.vertices[:, 0].min()), float(p.vertices[:, 0].max())) for p in self.artists["flight_zone"].get_paths()]

    def _refresh(self, params):
        car = _checked_car(params)
        # Compute everything first: a failing simulation leaves the artists as they were.
        hist = time_history(car, params["r"], periods=self.periods, initial=self.initial, samples_per_period=self.samples_per_period)
        resp, a = hist.response, self.artists
        t = resp.t
        a["road"].set_data(t, resp.y)
        a["xu"].set_data(t, resp.xu)
        a["xs"].set_data(t, resp.xs)
        a["xt"].set_data(t, resp.xt)
        a["tire_force"].set_data(t, resp.tire_force)
        rects = _flight_rects(hist.flight_intervals())
        a["flight_zone"].set_verts(rects)
        a["flight_zone_force"].set_verts(rects)
        ups = np.array([ev.time for ev in resp.events if ev.kind == "lift-off"])
        downs = np.array([ev.time for ev in resp.events if ev.kind == "touch-down"])
        # At a switch Xt = 1 and the force is 0, by definition of the events.
        a["lift_off"].set_data(ups, np.ones_like(ups))
        a["touch_down"].set_data(downs, np.ones_like(downs))
        a["lift_off_force"].set_data(ups, np.zeros_like(ups))
        a["touch_down_force"].set_data(downs, np.zeros_like(downs))
        a2 = car.alpha**2
        a["static_load"].set_ydata([a2, a2])
        top, bottom = self.ax, self.ax_force
        top.set_xlim(float(t[0]), float(t[-1]))
        lo = float(min(resp.xs.min(), resp.xu.min(), resp.y.min(), resp.xt.min(), 0.0))
        hi = float(max(resp.xs.max(), resp.xu.max(), resp.y.max(), resp.xt.max(), 1.0))
        pad = 0.08 * (hi - lo)
        top.set_ylim(lo - pad, hi + pad)
        fmax = float(max(resp.tire_force.max(), a2))
        bottom.set_ylim(-0.06 * fmax, 1.12 * fmax)
        self.history = hist
        a["summary"].set_text(self._summary_box(hist, car))
        if self._title:
            start = _INITIAL_TEXT[hist.start]
            top.set_title(f"{self._title}, {start}\n{_time_params_text(params)}", fontsize=10)

    def min_tire_force(self) -> float:
        """Smallest tire force of the window: exact on a steady orbit (its extremes are solved for), else the sampled minimum."""
        hist = self.history
        if hist.start == "steady" and hist.steady.converged:
            return float(hist.steady.min_tire_force)
        return float(hist.response.tire_force.min())

    def _summary_box(self, hist: TimeHistory, car: Suspension) -> str:
        resp = hist.response
        s = _first_separation(car)
        ups = [ev.time for ev in resp.events if ev.kind == "lift-off"]
        fmin = self.min_tire_force()
        lines = [
            f"r = {resp.r:.3f}; first S at r = {s:.3f}" if s is not None else f"r = {resp.r:.3f}; no separation point",
            f"flight fraction   {resp.flight_fraction:.4f}",
            f"min tire force    {fmin:.3f}",
            f"  = {fmin / car.alpha**2:.3f} x static load",
            "first lift-off    " + (f"τ = {ups[0]:.4f}" if ups else "none"),
        ]
        steady = hist.steady
        if hist.start == "steady":
            lines.append(f"period {steady.period_multiple} x T (T = 2π/r)" if steady.converged else "no periodic steady state")
        else:
            ff = steady.flight_fraction
            lines.append(f"steady state later: flight {ff:.4f}" if steady.converged else "steady state later: none found")
        return "\n".join(lines)

    def summary(self) -> str:
        hist = self.history
        resp = hist.response
        r = self.params["r"]
        ups = [ev.time for ev in resp.events if ev.kind == "lift-off"]
        if not resp.events and bool(resp.contact.all()):
            fmin = self.min_tire_force()
            text = f"r = {r:.3f}: in contact (min tire force {fmin:.4f} = {fmin / self.params['alpha'] ** 2:.3f} × static load)"
        else:
            shown = ", ".join(f"{u:.3f}" for u in ups[:4]) + (", ..." if len(ups) > 4 else "")
            text = f"r = {r:.3f}: flight fraction {resp.flight_fraction:.4f}, lift-off at τ = {shown or 'none (starts in flight)'}"
        if hist.start == "steady" and hist.steady.converged:
            text += f"; steady orbit of period {hist.steady.period_multiple} T"
        elif hist.start != "steady":
            text += f"; {_INITIAL_TEXT[hist.start]}"
        if hist.note:
            text += f" ({hist.note})"
        return text


def time_response_figure(suspension: Suspension | None = None, *, r: float = 6.0, periods: float = 4, initial: str = "steady",
                         samples_per_period: int = 128, figure: Figure | None = None, figsize=(9.5, 5.6), **options) -> TimeResponseFigure:
    """Time histories of the switching quarter car over a few forcing periods (:func:`qcsep.nonlinear.simulate`).

    Top: body Xs, wheel Xu, road Y and the relative tire displacement Xt = Xu − Y with the
    line Xt = 1; bottom: the tire force α² max(0, 1 − Xt) with 0 and the static load α².
    Flight intervals (between a lift-off and the next touch-down) are shaded orange and
    hatched in both panels, lift-offs (▲) and touch-downs (▽) marked; a box gives the flight
    fraction, the minimum tire force and the period multiple of the steady state.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car, (alpha, eps, xi) = (6, 4, 0.4).
    r : float, default 6
        Frequency ratio ω/ω_s (angular), > 0.
    periods : float, default 4
        Window in forcing periods T = 2π/r.
    initial : {"steady", "rest", "linear"}, default "steady"
        See :func:`time_history`: the switching model's steady state, the start-up from
        rest, or the start from the linear steady state.
    samples_per_period : int, default 128
    figure : matplotlib.figure.Figure, optional
        An empty figure to draw into (the widgets pass an ipympl one).
    figsize : (float, float)
    **options
        ``title`` (False for none, or a replacement).

    Returns
    -------
    TimeResponseFigure
        ``update(alpha=, eps=, xi=, y0=, r=)``.

    Examples
    --------
    >>> fig = time_response_figure(r=4.0)  # below S = 4.39574: the linear response, in contact
    >>> fig.flight_intervals()
    []
    >>> print(fig.update(r=6.0).summary())  # doctest: +ELLIPSIS
    r = 6.000: flight fraction 0.3845, lift-off at τ = 0.208, 1.255, 2.302, 3.349; steady orbit of period 1 T
    """
    car = Suspension(**FIG2) if suspension is None else suspension
    return TimeResponseFigure(car, r, periods=periods, initial=initial, samples_per_period=samples_per_period,
                              figure=figure, figsize=figsize, **options)


class QuarterCarAnimation(LiveFigure):
    """The quarter car of Fig. 1 moving through a time response: ``update(frame=k)`` shows one instant.

    Displacements are drawn to one scale (``scale`` drawing units per static tire
    deflection δ, shown by a scale bar); sizes of masses and springs are not to scale. The
    wheel leaves the road exactly when Xt > 1: the tire spring is then at its free length
    and the gap is (Xt − 1) δ.
    """

    number = 0
    name = "quarter_car_animation"

    _ROAD, _TIRE_LEN, _WHEEL_H, _SUSP_LEN, _BODY_H = ModelFigure._ROAD, ModelFigure._TIRE_LEN, ModelFigure._WHEEL_H, ModelFigure._SUSP_LEN, ModelFigure._BODY_H
    _XLIM = (-1.35, 1.45)
    _WAVELENGTH = 4.0  # drawing units per road wavelength (longer than the view, so the wave reads as a gentle road)

    def __init__(self, suspension: Suspension, r: float, *, periods: float = 4, initial: str = "steady", frames_per_period: int = 36,
                 scale: float | None = None, figure: Figure | None = None, figsize=(4.2, 5.6)):
        self.periods = check_scalar("periods", periods)
        self.initial = _check_initial(initial)
        self.frames_per_period = check_integer("frames_per_period", frames_per_period, 2)
        self._fixed_scale = None if scale is None else check_scalar("y0", scale)  # > 0, like y0
        self.n_frames = int(round(self.periods * self.frames_per_period)) + 1
        self.history: TimeHistory | None = None
        self._car_key = None
        params = dict(alpha=suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0, r=r, frame=0)
        super().__init__(_new_figure(figure, figsize), params)
        ax = self.figure.add_subplot()
        ax.set_xlim(*self._XLIM)
        ax.set_aspect("equal")  # one scale for x and y, so the drawing is not distorted
        ax.axis("off")
        a = self.artists
        a["road_fill"] = Polygon(np.zeros((3, 2)), closed=True, facecolor="0.88", edgecolor="0.55", hatch="////", lw=0)
        ax.add_patch(a["road_fill"])
        a["road"] = ax.plot([], [], color="0.25", lw=1.5)[0]
        a["road_rest"] = ax.axhline(self._ROAD, color="0.6", lw=0.7, ls=":", zorder=0.5)
        a["car"] = _car_parts(ax, self._WHEEL_H, self._BODY_H)
        a["scale_bar"] = ax.plot([], [], color="k", lw=2.0, solid_capstyle="butt")[0]
        a["scale_label"] = ax.text(0, 0, "", fontsize=8, va="center", ha="left")
        a["clock"] = ax.text(0.0, 1.01, "", transform=ax.transAxes, fontsize=9, va="bottom", ha="left", family="monospace")
        a["note"] = ax.text(0.0, -0.01, "displacements to scale (bar = 1 δ);\nsizes of masses and springs not to scale",
                            transform=ax.transAxes, fontsize=7.5, va="top", ha="left", color="0.3")
        self.update()
        _freeze_layout(self.figure)

    # -- parameters
    def _checked(self, params):
        car = _checked_car(params)
        frame = params["frame"]
        if isinstance(frame, bool) or not isinstance(frame, (int, np.integer)) or not 0 <= frame < self.n_frames:
            raise ValueError(f"frame must be an integer in [0, {self.n_frames - 1}]; got {frame!r}")
        return {"alpha": car.alpha, "eps": car.eps, "xi": car.xi, "y0": car.y0, "r": _check_r_positive(params["r"]), "frame": int(frame)}

    def time_of(self, frame: int) -> float:
        """Nondimensional time τ of a frame (frames are uniform, ``frames_per_period`` per forcing period)."""
        return float(self.history.response.t[0]) + frame * (2 * np.pi / self.params["r"]) / self.frames_per_period

    def state_at(self, frame: int) -> dict[str, float]:
        """Xs, Xu, Y, Xt and the tire force at a frame.

        Between the response's samples, Xs and Xu are cubic Hermite interpolants of the
        displacements and velocities (error ~1e-8 δ; switch instants are samples, so no
        interval straddles a kink); the road is exact.
        """
        resp = self.history.response
        tau = min(self.time_of(frame), float(resp.t[-1]))
        xs, xu = (float(spline(tau)) for spline in self._splines)
        y = resp.suspension.y0 * float(np.cos(resp.r * tau))
        xt = xu - y
        return {"tau": tau, "xs": xs, "xu": xu, "y": y, "xt": xt, "tire_force": resp.suspension.alpha**2 * max(0.0, 1.0 - xt)}

    # -- drawing
    def _choose_scale(self, resp) -> float:
        if self._fixed_scale is not None:
            return self._fixed_scale
        # As large as possible up to 0.3 units per δ, while the tire keeps >= 0.25 units
        # and the suspension >= 0.35 units of length at the extremes of this response.
        limits = [0.3]
        if resp.xt.min() < 0:
            limits.append((self._TIRE_LEN - 0.25) / -resp.xt.min())
        spread = np.abs(resp.xs - resp.xu).max()
        if spread > 0:
            limits.append((self._SUSP_LEN - 0.35) / spread)
        return float(min(limits))

    def _refresh(self, params):
        key = tuple(params[k] for k in ("alpha", "eps", "xi", "y0", "r"))
        if key != self._car_key:
            car = _checked_car(params)
            hist = time_history(car, params["r"], periods=self.periods, initial=self.initial)
            self.history, self._car_key = hist, key
            resp = hist.response
            from scipy.interpolate import CubicHermiteSpline

            self._splines = [CubicHermiteSpline(resp.t, resp.xs, resp.vs), CubicHermiteSpline(resp.t, resp.xu, resp.vu)]
            self.scale = self._choose_scale(hist.response)
            self._set_limits(hist.response)
        self._draw_frame(params)

    def _set_limits(self, resp) -> None:
        s = self.scale
        low = self._ROAD + s * float(resp.y.min()) - 0.45
        high = self._ROAD + 0.03 + self._TIRE_LEN + self._WHEEL_H + self._SUSP_LEN + self._BODY_H + s * max(float(resp.xs.max()), 0.0) + 0.25
        self.ax.set_ylim(low, high)
        self._road_bottom = low + 0.05

    def _draw_frame(self, params) -> None:
        st = self.state_at(params["frame"])
        s, a, parts = self.scale, self.artists, self.artists["car"]
        r, y0 = params["r"], params["y0"]
        # The road profile passes under the wheel: the point x ahead of it arrives after x / speed.
        speed = self._WAVELENGTH * r / (2 * np.pi)
        x = np.linspace(*self._XLIM, 160)
        road_y = self._ROAD + s * y0 * np.cos(r * (st["tau"] + x / speed))
        a["road"].set_data(x, road_y)
        a["road_fill"].set_xy(np.column_stack([np.r_[x, x[::-1]], np.r_[road_y, np.full_like(x, self._road_bottom)]]))
        road_top = self._ROAD + s * st["y"] + 0.03  # the tire's contact point (0.03: the road line's width, as in Fig. 1)
        wheel_bottom = self._ROAD + 0.03 + self._TIRE_LEN + s * st["xu"]
        in_contact = st["xt"] <= 1.0
        # In contact the tire spring is compressed by (1 - Xt) δ; in flight it has its free length TIRE_LEN + δ.
        tire_bottom = road_top if in_contact else wheel_bottom - self._TIRE_LEN - s
        body_bottom = self._ROAD + 0.03 + self._TIRE_LEN + self._WHEEL_H + self._SUSP_LEN + s * st["xs"]
        _place_car(parts, road_top, tire_bottom, wheel_bottom, body_bottom, self._WHEEL_H, self._BODY_H,
                   in_contact=in_contact, show_gap=not in_contact, gap_x=0.0, gap_label_x=0.12)
        if not in_contact:
            parts["gap_label"].set_text(f"gap {st['xt'] - 1:.2f} δ")
        x_bar, y_bar = self._XLIM[0] + 0.05, self._road_bottom + 0.12
        a["scale_bar"].set_data([x_bar, x_bar], [y_bar, y_bar + s])
        a["scale_label"].set_position((x_bar + 0.06, y_bar + s / 2))
        a["scale_label"].set_text("1 δ")
        state = f"IN FLIGHT, gap {st['xt'] - 1:.3f} δ" if not in_contact else f"in contact, force {st['tire_force'] / params['alpha'] ** 2:.2f} × static"
        a["clock"].set_text(f"τ = {st['tau']:7.3f}  ({st['tau'] * r / (2 * np.pi):5.2f} T)\nr = {r:g}: {state}")

    def to_animation(self, interval: float = 60, frames: Sequence[int] | None = None):
        """A :class:`matplotlib.animation.FuncAnimation` over the frames (for ``to_jshtml`` or saving).

        Not cheap: ``to_jshtml()`` of the default 145 frames takes seconds and ~5 MB of PNGs;
        in a notebook the ipywidgets player of :func:`qcsep.widgets.quarter_car_player` is lighter.
        """
        from matplotlib.animation import FuncAnimation

        frames = range(self.n_frames) if frames is None else frames
        return FuncAnimation(self.figure, lambda k: self.update(frame=int(k)) and [], frames=frames, interval=interval, blit=False)



def quarter_car_animation(suspension: Suspension | None = None, r: float = 6.0, *, periods: float = 4, initial: str = "steady",
                          frames_per_period: int = 36, scale: float | None = None, figure: Figure | None = None, figsize=(4.2, 5.6)) -> QuarterCarAnimation:
    """The quarter car (drawn as in Fig. 1) moving through the time response of :func:`time_history`.

    ``update(frame=k)`` moves body, wheel and road to frame k (τ = k T / frames_per_period
    from the window's start); ``update(alpha=, eps=, xi=, y0=, r=)`` re-simulates. All
    displacements share one scale, shown by a bar of one static tire deflection δ; the
    wheel is drawn off the road exactly when Xt > 1, with the gap (Xt − 1) δ.

    Parameters
    ----------
    suspension : Suspension, optional
        Default the paper's Fig. 2 car.
    r : float, default 6
    periods : float, default 4
    initial : {"steady", "rest", "linear"}, default "steady"
    frames_per_period : int, default 36
    scale : float, optional
        Drawing units per δ; default the largest up to 0.3 that keeps springs visible.
    figure, figsize
        As for :func:`time_response_figure`.

    Returns
    -------
    QuarterCarAnimation
        ``n_frames``, ``update(frame=, alpha=, eps=, xi=, y0=, r=)``, ``to_animation()``.

    Examples
    --------
    >>> anim = quarter_car_animation(r=6.0, periods=1)
    >>> anim.n_frames
    37
    >>> flying = [k for k in range(anim.n_frames) if anim.state_at(k)["xt"] > 1]
    >>> anim.update(frame=flying[0]).artists["car"]["gap_arrow"].get_visible()
    True
    """
    car = Suspension(**FIG2) if suspension is None else suspension
    return QuarterCarAnimation(car, r, periods=periods, initial=initial, frames_per_period=frames_per_period, scale=scale, figure=figure, figsize=figsize)


# --------------------------------------------------------------------------------------
# A real car on a washboard road (notebook 10): the answer in km/h and the car on the map.

#: The real-car figure's parameters, their units and what they are.
REAL_CAR_UNITS = {
    "ms": ("kg", "sprung mass (the body's share on this wheel)"),
    "mu": ("kg", "unsprung mass (wheel, tire, brake, part of the suspension)"),
    "ks": ("N/mm", "suspension stiffness at the wheel (wheel rate)"),
    "kt": ("N/mm", "tire vertical stiffness"),
    "cs": ("N s/m", "suspension damping at the wheel"),
    "amplitude": ("mm", "road amplitude y0 (half the peak-to-peak height)"),
    "wavelength": ("m", "road wavelength lambda"),
    "speed": ("km/h", "driving speed"),
}
SPEED_LABEL = "driving speed $v$ (km/h)"


class SpeedInterval(NamedTuple):
    """A range of driving speeds with one contact state (``v_end`` may be ``inf``)."""

    v_start: float
    v_end: float
    separated: bool

    def __str__(self) -> str:
        state = "wheel leaves the road" if self.separated else "in contact"
        if np.isinf(self.v_end):
            return f"above {self.v_start:7.1f} km/h          : {state}"
        return f"{self.v_start:7.1f} to {self.v_end:7.1f} km/h: {state}"


class RealCarFigure(LiveFigure):
    """A dimensional car on a sinusoidal road: |Xt| against speed, and the car on the (r, alpha) map."""

    number = 0
    name = "real_car"

    def __init__(self, ms, mu, ks, kt, cs, amplitude, wavelength, speed, *, speed_max=250.0, n_points=801, figure=None, figsize=(7.5, 8.0)):
        self.speed_max = check_quantity("speed_max", speed_max, "km/h")
        self.n_points = int(n_points)
        params = dict(ms=ms, mu=mu, ks=ks, kt=kt, cs=cs, amplitude=amplitude, wavelength=wavelength, speed=speed)
        super().__init__(_new_figure(figure, figsize), params)
        fig = self.figure
        ax_v, ax_m = fig.subplots(2, 1, height_ratios=[1.0, 1.15])
        a = self.artists
        # Top: the linear |Xt| over speed, with the contact state of every speed interval.
        ax_v.set_xlim(0.0, self.speed_max)
        ax_v.set_xlabel(SPEED_LABEL)
        ax_v.set_ylabel("relative tire displacement $|X_t|$\n(static tire deflections)")
        a["speed_contact"] = _contact_background(ax_v)
        a["speed_separation"] = _separation_collection(ax_v, transform=ax_v.get_xaxis_transform())
        a["threshold"] = ax_v.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=THRESHOLD_LABEL)
        a["response"] = ax_v.plot([], [], color=CONTACT_COLOR, lw=2.0, zorder=3, label=r"linear $|X_t| = Y_0 |X_t/Y_0|$ (eq. 5)")[0]
        a["speed_marker"] = ax_v.axvline(speed, color=OKABE_ITO["bluish_green"], lw=1.6, zorder=4, label="chosen speed")
        a["speed_points"] = ax_v.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=5, label="separation speeds")[0]
        a["speed_labels"] = _text_pool(ax_v, _MAX_POINTS, fontsize=8.5, ha="center", va="bottom", zorder=6,
                                       bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85))
        self._legend_handles = [a["response"], a["threshold"], a["speed_marker"], a["speed_points"], *_zone_legend_handles()]
        ax_v.legend(handles=self._legend_handles, loc="upper right", fontsize=7.5, framealpha=0.92)
        # Bottom: the separation map of this car's eps, xi and Y0, with the car's line and the car at its speed.
        ax_m.set_xlabel(R_LABEL)
        ax_m.set_ylabel(ALPHA_LABEL)
        a["map_contact"] = _contact_background(ax_m)
        a["map_separation"] = _separation_collection(ax_m)
        a["boundary"] = ax_m.plot([], [], "k-", lw=1.8, zorder=3, label="separation boundary (eq. 5, this road)")[0]
        a["car_line"] = ax_m.plot([], [], color=OKABE_ITO["bluish_green"], lw=1.4, zorder=3.5, label=r"this car's $\alpha$, 0 to %g km/h" % self.speed_max)[0]
        a["map_points"] = ax_m.plot([], [], "o", ms=6, mfc="white", mec="k", mew=1.4, zorder=5, label="separation points")[0]
        a["car"] = ax_m.plot([], [], "D", ms=8, mfc=OKABE_ITO["bluish_green"], mec="k", zorder=6, label="the car at the chosen speed")[0]
        ax_m.legend(handles=[a["boundary"], a["car_line"], a["map_points"], a["car"]], loc="upper left", fontsize=7.5, framealpha=0.92)
        # Top axis of the map in km/h; the conversion reads the current road and car at draw time.
        self._kmh_per_r = 1.0
        top = ax_m.secondary_xaxis("top", functions=(lambda r: r * self._kmh_per_r, lambda v: v / self._kmh_per_r))
        top.set_xlabel("driving speed (km/h) on this road", fontsize=9)
        self.update()
        _freeze_layout(self.figure)

    @property
    def ax_speed(self):
        """The axes of |Xt| against speed."""
        return self.figure.axes[0]

    @property
    def ax_map(self):
        """The axes of the (r, alpha) map."""
        return self.figure.axes[1]

    def _checked(self, params):
        out = {}
        for key, (unit, _) in REAL_CAR_UNITS.items():
            inclusive = key in ("cs", "speed")
            out[key] = check_quantity(key, params[key], unit, inclusive=inclusive)
        # Building the car checks that it is physical (a unit slip gives a clear message).
        QuarterCar(ms=out["ms"], mu=out["mu"], ks=1e3 * out["ks"], kt=1e3 * out["kt"], cs=out["cs"])
        return out

    def quarter_car(self):
        """The current :class:`qcsep.QuarterCar` (SI units)."""
        p = self.params
        return QuarterCar(ms=p["ms"], mu=p["mu"], ks=1e3 * p["ks"], kt=1e3 * p["kt"], cs=p["cs"])

    def suspension(self) -> Suspension:
        """The nondimensional car on this road (its y0 = amplitude / static tire deflection)."""
        return self.quarter_car().nondimensional(amplitude_mm=self.params["amplitude"])

    def separation_speeds(self) -> np.ndarray:
        """Speeds (km/h) where the wheel starts or stops separating (:func:`qcsep.separation_speeds`)."""
        p = self.params
        return separation_speeds(self.quarter_car(), p["wavelength"], p["amplitude"])

    def speed_intervals(self) -> list[SpeedInterval]:
        """0 km/h to infinity split at the separation speeds, each with its contact state (eq. 5)."""
        car, p = self.suspension(), self.params
        edges = np.r_[0.0, self.separation_speeds()]
        # Beyond the last separation speed the state no longer changes: test at twice that speed.
        probe = np.r_[0.5 * (edges[:-1] + edges[1:]), 2.0 * edges[-1] + 1.0]
        r = frequency_ratio(probe, p["wavelength"], self.quarter_car().scales)
        states = linear.is_separated(r, car.alpha, car.eps, car.xi, car.y0)
        ends = np.r_[edges[1:], np.inf]
        return [SpeedInterval(float(a), float(b), bool(s)) for a, b, s in zip(edges, ends, states)]

    def verdict(self) -> tuple[float, float, bool]:
        """(r, |Xt|, separated) of the car at the chosen speed, from eq. (5)."""
        car, p = self.suspension(), self.params
        return self._verdict(car, float(frequency_ratio(p["speed"], p["wavelength"], self.quarter_car().scales)))

    @staticmethod
    def _verdict(car: Suspension, r: float) -> tuple[float, float, bool]:
        xt = float(car.y0 * linear.relative_amplitude(r, car))
        return r, xt, bool(linear.is_separated(r, car.alpha, car.eps, car.xi, car.y0))

    def _refresh(self, params):
        qc = QuarterCar(ms=params["ms"], mu=params["mu"], ks=1e3 * params["ks"], kt=1e3 * params["kt"], cs=params["cs"])
        car, scales = qc.nondimensional(amplitude_mm=params["amplitude"]), qc.scales
        lam, a = params["wavelength"], self.artists
        self._kmh_per_r = float(road_speed_kmh(1.0, lam, scales))
        r_max = float(frequency_ratio(self.speed_max, lam, scales))
        speeds = separation_speeds(qc, lam, params["amplitude"])
        shown = speeds[speeds <= self.speed_max]
        # Top: |Xt| over speed.
        v = np.linspace(0.0, self.speed_max, self.n_points)
        xt = car.y0 * linear.relative_amplitude(v / self._kmh_per_r, car)
        xt = np.minimum(xt, _DRAW_CEILING)
        a["response"].set_data(v, xt)
        ax_v = self.ax_speed
        finite_top = float(np.max(xt[np.isfinite(xt)])) if np.isfinite(xt).any() else 2.0
        ax_v.set_ylim(0.0, max(1.6, min(1.15 * finite_top, 6.0)))
        edges = np.r_[0.0, shown, self.speed_max]
        mids = 0.5 * (edges[:-1] + edges[1:])
        sep = linear.is_separated(mids / self._kmh_per_r, car.alpha, car.eps, car.xi, car.y0)
        a["speed_separation"].set_verts([np.array([[lo, 0.0], [hi, 0.0], [hi, 1.0], [lo, 1.0]]) for lo, hi, s in zip(edges[:-1], edges[1:], sep) if s])
        a["speed_marker"].set_xdata([params["speed"], params["speed"]])
        a["speed_points"].set_data(shown, np.ones_like(shown))
        # Alternately above and below the line, so labels of close speeds do not collide.
        y_top = ax_v.get_ylim()[1]
        _set_texts(a["speed_labels"], [(s, 1.0 + (0.04 if k % 2 == 0 else -0.11) * y_top, f"{s:.1f}") for k, s in enumerate(shown)])
        r_car, _, separated = self._verdict(car, float(frequency_ratio(params["speed"], lam, scales)))
        ax_v.set_title(
            f"road λ = {lam:g} m, amplitude {params['amplitude']:g} mm (Y₀ = {car.y0:.3f}): at {params['speed']:g} km/h "
            + ("the wheel LEAVES the road" if separated else "the wheel stays on the road"),
            fontsize=9.5,
        )
        # Bottom: the map for this eps, xi and Y0.
        alpha_max = max(10.0, 1.35 * car.alpha)
        ax_m = self.ax_map
        ax_m.set_xlim(0.0, r_max)
        ax_m.set_ylim(0.0, alpha_max)
        r_grid = np.linspace(0.0, r_max, self.n_points)
        r, low, high = _band_with_edges(r_grid, car.eps, car.xi, car.y0)
        a["map_separation"].set_verts(_band_polygons(r, low, high, alpha_max * 1.05))
        a["boundary"].set_data(*_boundary_line(r, low, high, alpha_max))
        a["car_line"].set_data([0.0, r_max], [car.alpha, car.alpha])
        points = linear.separation_points(car)
        points = points[points <= r_max]
        a["map_points"].set_data(points, np.full_like(points, car.alpha))
        a["car"].set_data([r_car], [car.alpha])
        ax_m.set_title(
            "separation map: " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)
            + f";  ωs = {scales.omega_s:.3f} rad/s, δ = {scales.delta_mm:.2f} mm",
            fontsize=9.5,
        )

    def summary(self) -> str:
        p = self.params
        speeds = self.separation_speeds()
        head = f"road λ = {p['wavelength']:g} m, amplitude {p['amplitude']:g} mm: "
        if speeds.size == 0:
            head += "the wheel never leaves the road (linear model, eq. 5)"
        else:
            head += "separation speeds " + ", ".join(f"{s:.1f}" for s in speeds) + " km/h"
        lines = [head, *(str(iv) for iv in self.speed_intervals())]
        r, xt, separated = self.verdict()
        lines.append(f"at {p['speed']:g} km/h: r = {r:.4f}, |Xt| = {xt:.4f} -> " + ("wheel leaves the road" if separated else "in contact"))
        return "\n".join(lines)



def real_car_figure(
    ms: float = 400.0,
    mu: float = 50.0,
    ks: float = 25.6,
    kt: float = 200.0,
    cs: float = 1920.0,
    amplitude: float = 20.0,
    wavelength: float = 1.0,
    speed: float = 60.0,
    *,
    figure: Figure | None = None,
    figsize=(7.5, 8.0),
    **options,
) -> RealCarFigure:
    """A real car on a sinusoidal (washboard) road: at what speeds does the wheel lose contact?

    Top: the linear relative tire displacement |Xt| = Y0 |Xt/Y0| (eq. 5) against driving
    speed, the line y = 1, the separation speeds and the shaded speed intervals in which the
    wheel leaves the road. Bottom: the separation map in the (r, alpha) plane for the car's
    eps, xi and the road's Y0, the car's horizontal line from 0 to ``speed_max`` and the car
    at the chosen speed; the top axis of the map is in km/h. The speed of frequency ratio r
    is v = r omega_s lambda / (2 pi).

    Parameters
    ----------
    ms, mu : float
        Sprung and unsprung mass, kg (default: the "sedan" preset).
    ks, kt : float
        Suspension and tire stiffness, **N/mm** (as on a spec sheet; 25.6 N/mm = 25 600 N/m).
    cs : float
        Suspension damping, N s/m.
    amplitude : float
        Road amplitude y0 in mm (half the peak-to-peak height).
    wavelength : float
        Road wavelength lambda in m.
    speed : float
        The chosen driving speed, km/h.
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``speed_max`` (250 km/h, the plotted range), ``n_points``.

    Returns
    -------
    RealCarFigure
        ``update(ms=, mu=, ks=, kt=, cs=, amplitude=, wavelength=, speed=)``;
        ``separation_speeds()``, ``speed_intervals()``, ``verdict()``, ``summary()``.

    Examples
    --------
    >>> fig = real_car_figure()  # the sedan, lambda = 1 m, y0 = 20 mm
    >>> fig.separation_speeds().round(1)
    array([ 28.8, 116.5])
    >>> print(fig.summary())  # doctest: +NORMALIZE_WHITESPACE
    road λ = 1 m, amplitude 20 mm: separation speeds 28.8, 116.5 km/h
        0.0 to    28.8 km/h: in contact
       28.8 to   116.5 km/h: wheel leaves the road
    above   116.5 km/h          : in contact
    at 60 km/h: r = 13.0900, |Xt| = 1.3259 -> wheel leaves the road
    """
    return RealCarFigure(ms, mu, ks, kt, cs, amplitude, wavelength, speed, figure=figure, figsize=figsize, **options)


# --------------------------------------------------------------------------------------
# Physics insights (notebook 11)

_XI_LINE_STYLES = ("-", "--", "-.", ":", (0, (5, 1.5, 1, 1.5)), (0, (8, 2)), (0, (2, 1)), "-")


def _cividis(n: int) -> list:
    """n colours of the perceptually uniform, colour-blind safe 'cividis' map (dark = low)."""
    import matplotlib

    cmap = matplotlib.colormaps["cividis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, n)]


class DampingInvariantFigure(LiveFigure):
    """|Xt/Y0| for many damping ratios: every curve passes through the same points."""

    name = "damping_invariant_points"

    def __init__(self, alpha=9.0, eps=8.0, xi_values=(0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0), *, r_max=10.0, y_max=3.0, n_points=2001, figure=None, figsize=(7.5, 4.8)):
        self.xi_values = tuple(check_scalar("xi", x) for x in xi_values)
        if not 1 <= len(self.xi_values) <= len(_XI_LINE_STYLES):
            raise ValueError(f"xi_values must hold 1 to {len(_XI_LINE_STYLES)} damping ratios; got {len(self.xi_values)}")
        self.r_grid = np.linspace(0.0, check_scalar("r", r_max), int(n_points))
        super().__init__(_new_figure(figure, figsize), dict(alpha=alpha, eps=eps))
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlim(0.0, r_max)
        ax.set_ylim(0.0, y_max)
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel(r"amplitude ratio $|X_t/Y_0|$ (eq. 5)")
        ax.grid(True, color="0.9")
        ax.axhline(1.0, color="k", lw=0.8, ls=(0, (1, 2)), zorder=1, label=r"$|X_t/Y_0| = 1$ (separation at $Y_0 = 1$)")
        a["curves"] = [ax.plot([], [], color=c, ls=ls, lw=1.5, zorder=2, label=f"ξ = {x:g}")[0]
                       for c, ls, x in zip(_cividis(len(self.xi_values)), _XI_LINE_STYLES, self.xi_values)]
        a["points"] = ax.plot([], [], "o", ms=10, mfc="none", mec=OKABE_ITO["vermillion"], mew=2.2, zorder=5, label="damping-invariant points")[0]
        a["point_labels"] = _text_pool(ax, 4, fontsize=8.5, zorder=6, ha="left", va="bottom",
                                       bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.6", alpha=0.95))
        self._legend([*a["curves"], a["points"], ax.get_lines()[0]], loc="upper right", fontsize=7.5, ncols=2)
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        return {k: check_scalar(k, v) for k, v in params.items()}

    def invariant_points(self) -> tuple[np.ndarray, np.ndarray]:
        """(r, |Xt/Y0|) of the marked points."""
        line = self.artists["points"]
        return np.asarray(line.get_xdata(), dtype=float), np.asarray(line.get_ydata(), dtype=float)

    def _refresh(self, params):
        alpha, eps = params["alpha"], params["eps"]
        for line, xi in zip(self.artists["curves"], self.xi_values):
            y = linear.relative_amplitude(self.r_grid, Suspension(alpha, eps, xi))
            line.set_data(self.r_grid, np.minimum(y, _DRAW_CEILING))
        r_inv = linear.damping_invariant_points(alpha, eps)
        # The value there is the same for every xi; xi = 1 avoids any undamped resonance.
        y_inv = linear.relative_amplitude(r_inv, Suspension(alpha, eps, 1.0))
        self.artists["points"].set_data(r_inv, y_inv)
        _set_texts(self.artists["point_labels"], [(r + 0.12, y + 0.08, f"r = {r:.4f}\n|Xt/Y0| = {y:.4f}") for r, y in zip(r_inv, y_inv)])
        self.ax.set_title("every damping ratio gives a curve through the same points: " + _params_text(alpha=alpha, eps=eps), fontsize=9.5)

    def summary(self) -> str:
        r, y = self.invariant_points()
        return "damping-invariant points: " + ", ".join(f"r = {a:.4f} (|Xt/Y0| = {b:.4f})" for a, b in zip(r, y))


def damping_invariant_figure(alpha: float = 9.0, eps: float = 8.0, xi_values: Sequence[float] = (0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0), *, figure: Figure | None = None, figsize=(7.5, 4.8), **options) -> DampingInvariantFigure:
    """Eq. (5) for many damping ratios, with the damping-invariant points marked.

    Parameters
    ----------
    alpha, eps : float
        Stiffness and mass ratio.
    xi_values : sequence of float
        The damping ratios drawn (1 to 8).
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``r_max`` (10), ``y_max`` (3), ``n_points``.

    Returns
    -------
    DampingInvariantFigure
        ``update(alpha=, eps=)``; ``invariant_points()``.

    Examples
    --------
    >>> print(damping_invariant_figure().summary())
    damping-invariant points: r = 1.2426 (|Xt/Y0| = 0.2071), r = 7.2426 (|Xt/Y0| = 1.2071)
    """
    return DampingInvariantFigure(alpha, eps, xi_values, figure=figure, figsize=figsize, **options)


class HighFrequencyFigure(LiveFigure):
    """Why every car separates at high r when Y0 = 1: |Xt/Y0| -> 1 from above, alpha_b ~ sqrt(2) r."""

    name = "high_frequency_limit"

    def __init__(self, alpha=6.0, eps=4.0, xi=0.4, *, r_min=2.0, r_max=200.0, n_points=800, figure=None, figsize=(9.0, 4.2)):
        self.r_grid = np.geomspace(check_scalar("r", r_min), check_scalar("r", r_max), int(n_points))
        super().__init__(_new_figure(figure, figsize), dict(alpha=alpha, eps=eps, xi=xi))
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
        a["below_one"] = PolyCollection([], facecolors=[CONTACT_FILL], edgecolors=[CONTACT_COLOR], linewidths=0.8, zorder=0.5,
                                        transform=ax1.get_xaxis_transform(), label=r"$|X_t/Y_0| < 1$: in contact")
        ax1.add_collection(a["below_one"], autolim=False)
        self._legend_handles = [a["excess"], a["excess_asymptote"], a["below_one"]]
        ax1.legend(handles=self._legend_handles, loc="lower left", fontsize=7.5)
        ax2.set_ylabel(ALPHA_LABEL + "\n" + r"on the boundary, $\alpha_b(r)$ at $Y_0 = 1$")
        a["boundary"] = ax2.plot([], [], color="k", lw=2.0, label=r"separation boundary $\alpha_b(r)$")[0]
        a["boundary_asymptote"] = ax2.plot([], [], color=OKABE_ITO["vermillion"], ls="--", lw=1.4, label=r"$\sqrt{2}\, r$")[0]
        ax2.legend(loc="upper left", fontsize=7.5)
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        return {k: check_scalar(k, v) for k, v in params.items()}

    def _refresh(self, params):
        car = Suspension(params["alpha"], params["eps"], params["xi"])
        r, a = self.r_grid, self.artists
        excess = linear.relative_amplitude(r, car) - 1.0
        above = excess > 0
        a["excess"].set_data(r[above], excess[above])
        a["excess_asymptote"].set_data(r, car.alpha**2 / r**2)
        a["below_one"].set_verts([np.array([[r[s], 0.0], [r[e - 1], 0.0], [r[e - 1], 1.0], [r[s], 1.0]]) for s, e in _runs(~above)])
        ax1, ax2 = self.figure.axes[:2]
        ax1.set_xlim(r[0], r[-1])
        ax1.set_ylim(0.3 * car.alpha**2 / r[-1] ** 2, 3.0 * car.alpha**2 / r[0] ** 2)
        alpha_b = linear.separation_boundary(r, car.eps, car.xi)
        finite = np.isfinite(alpha_b)
        a["boundary"].set_data(r[finite], alpha_b[finite])
        a["boundary_asymptote"].set_data(r, np.sqrt(2.0) * r)
        ax2.set_xlim(r[0], r[-1])
        ax2.set_ylim(0.5 * r[0], 2.0 * np.sqrt(2.0) * r[-1])
        self.figure.suptitle("Y₀ = 1: at high r the tire force swings more than the static load, " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi), fontsize=9.5)


def high_frequency_figure(alpha: float = 6.0, eps: float = 4.0, xi: float = 0.4, *, figure: Figure | None = None, figsize=(9.0, 4.2), **options) -> HighFrequencyFigure:
    """The high-frequency limit: |Xt/Y0| - 1 ~ alpha^2 / r^2 > 0 and alpha_b(r) ~ sqrt(2) r.

    Left: the excess of eq. (5) over 1 on log axes with its asymptote alpha^2 / r^2 (from
    |Xt/Y0|^2 = 1 + 2 alpha^2 / r^2 + O(r^-4)). Right: the closed-form boundary at Y0 = 1
    with its asymptote sqrt(2) r.

    Parameters
    ----------
    alpha, eps, xi : float
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``r_min`` (2), ``r_max`` (200), ``n_points``.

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
    return HighFrequencyFigure(alpha, eps, xi, figure=figure, figsize=figsize, **options)


class CriticalDampingFigure(LiveFigure):
    """xi_c(eps): below it the separation boundary splits into two branches (Figs. 5 and 6)."""

    name = "critical_damping"

    def __init__(self, xi=0.3, eps_values=FIG6["eps_values"], *, eps_max=25.0, n_points=600, figure=None, figsize=(7.5, 4.6)):
        self.eps_values = tuple(check_scalar("eps", e) for e in eps_values)
        self.eps_grid = np.linspace(eps_max / n_points, eps_max, int(n_points))
        super().__init__(_new_figure(figure, figsize), dict(xi=xi))
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlim(0.0, eps_max)
        ax.set_ylim(0.0, 0.6)
        ax.set_xlabel(r"mass ratio $\varepsilon = m_s/m_u$")
        ax.set_ylabel(r"damping ratio $\xi$")
        ax.grid(True, color="0.92")
        xi_c = linear.critical_damping(self.eps_grid)
        a["one_zone"] = ax.fill_between(self.eps_grid, xi_c, 0.6, color=CONTACT_FILL, zorder=0.2, label="ξ ≥ ξc: one boundary curve (Fig. 4)")
        a["two_zone"] = ax.fill_between(self.eps_grid, 0.0, xi_c, facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, lw=0, zorder=0.2,
                                        label="ξ < ξc: two branches and a contact gap (Fig. 5)")
        a["curve"] = ax.plot(self.eps_grid, xi_c, "k-", lw=2.0, zorder=3, label=r"$\xi_c(\varepsilon) = (1 - 1/\sqrt{1+\varepsilon})/2$")[0]
        ax.axhline(0.5, color="k", lw=0.8, ls=(0, (1, 2)), zorder=1)
        ax.text(eps_max * 0.99, 0.505, "limit ½ as ε → ∞", ha="right", va="bottom", fontsize=8)
        a["xi_line"] = ax.axhline(xi, color=OKABE_ITO["bluish_green"], lw=1.5, zorder=2.5, label="ξ of Fig. 6")
        a["series"] = ax.plot([], [], "o", ms=7, mec="k", mfc="white", zorder=5, label="Fig. 6's mass ratios")[0]
        a["crossing"] = ax.plot([], [], "v", ms=9, color=OKABE_ITO["vermillion"], mec="k", zorder=6, label="ξc(ε) = ξ")[0]
        a["crossing_label"] = ax.text(0, 0, "", fontsize=8.5, zorder=7, ha="left", va="top",
                                      bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.6", alpha=0.95))
        self._legend([a["curve"], a["one_zone"], a["two_zone"], a["xi_line"], a["series"], a["crossing"]], loc="upper left", fontsize=7.5)
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        return {"xi": check_scalar("xi", params["xi"])}

    def crossing(self) -> float:
        """The mass ratio where xi_c(eps) = xi (NaN unless 0 < xi < 1/2: xi_c < 1/2 for every eps)."""
        return self._crossing(self.params["xi"])

    @staticmethod
    def _crossing(xi: float) -> float:
        # xi_c = (1 - 1/sqrt(1 + eps)) / 2 solved for eps.
        return float(1.0 / (1.0 - 2.0 * xi) ** 2 - 1.0) if 0.0 < xi < 0.5 else float("nan")

    def _refresh(self, params):
        xi, a = params["xi"], self.artists
        a["xi_line"].set_ydata([xi, xi])
        a["xi_line"].set_label(f"ξ = {xi:g}")
        eps = np.asarray(self.eps_values)
        a["series"].set_data(eps, np.full_like(eps, xi))
        e_star = self._crossing(xi)
        if np.isfinite(e_star):
            a["crossing"].set_data([e_star], [xi])
            a["crossing_label"].set_text(f"ε = {e_star:.4g}: two branches for ε > {e_star:.4g}")
            a["crossing_label"].set_position((min(e_star, 0.6 * self.eps_grid[-1]) + 0.4, xi - 0.02))
        else:
            a["crossing"].set_data([], [])
            a["crossing_label"].set_text("")
        self.ax.set_title("critical damping ξc(ε): where the separation boundary splits", fontsize=10)

    def summary(self) -> str:
        xi = self.params["xi"]
        parts = [f"eps = {e:g}: " + ("two branches" if xi < float(linear.critical_damping(e)) else "one curve") for e in self.eps_values]
        return f"xi = {xi:g}: xi_c(eps) = xi at eps = {self.crossing():.4f}; " + "; ".join(parts)


def critical_damping_figure(xi: float = 0.3, eps_values: Sequence[float] = FIG6["eps_values"], *, figure: Figure | None = None, figsize=(7.5, 4.6), **options) -> CriticalDampingFigure:
    """xi_c(eps) in the (eps, xi) plane, with Fig. 6's damping ratio and mass ratios on it.

    Parameters
    ----------
    xi : float, default 0.3
        The damping ratio of a horizontal line (Fig. 6's).
    eps_values : sequence of float
        Mass ratios marked on the line (Fig. 6's 2, 4, 8, 12, 20).
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``eps_max`` (25), ``n_points``.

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
    return CriticalDampingFigure(xi, eps_values, figure=figure, figsize=figsize, **options)


def _linear_xt(car: Suspension, r: float, t: np.ndarray) -> np.ndarray:
    """Xt(t) of the in-contact linear steady state under Y = y0 cos(r t)."""
    _, zu = linear.steady_state_amplitudes(r, car)
    return np.real((zu - car.y0) * np.exp(1j * r * t))


class TwoWaySpringFigure(LiveFigure):
    """The misconception of a two-way tire spring: the linear tire force goes negative, the real one stops at 0."""

    name = "two_way_spring"

    def __init__(self, alpha=6.0, eps=4.0, xi=0.4, r=6.0, *, periods=3, figure=None, figsize=(7.5, 6.0)):
        self.periods = int(periods)
        super().__init__(_new_figure(figure, figsize), dict(alpha=alpha, eps=eps, xi=xi, r=r))
        ax_f, ax_x = self.figure.subplots(2, 1, sharex=True)
        a = self.artists
        ax_f.set_ylabel("tire force / static wheel load\n" r"$F_t / (m_s + m_u) g = 1 - X_t$ in contact")
        ax_x.set_ylabel("relative tire displacement\n" r"$X_t = X_u - Y$ (static tire deflections)")
        ax_x.set_xlabel(r"time $t / T$ (forcing periods, $T = 2\pi / r$)")
        for ax in (ax_f, ax_x):
            ax.grid(True, color="0.92")
            a.setdefault("flight", []).append(_separation_collection(ax, transform=ax.get_xaxis_transform()))
        ax_f.axhline(0.0, color="k", lw=1.0, zorder=2)
        ax_f.axhline(1.0, color="0.5", lw=0.8, ls=(0, (1, 2)), zorder=1)
        a["force_linear"] = ax_f.plot([], [], color=OKABE_ITO["vermillion"], ls="--", lw=1.8, zorder=3, label="two-way spring (linear model): pulls the wheel down")[0]
        a["force_negative"] = PolyCollection([], facecolors=[_tint(OKABE_ITO["vermillion"], 0.35)], linewidths=0.0, zorder=2.5, label="the pull a real tire cannot give")
        ax_f.add_collection(a["force_negative"], autolim=False)
        a["force_true"] = ax_f.plot([], [], color=CONTACT_COLOR, lw=2.2, zorder=4, label="unilateral tire (simulate): never below 0")[0]
        flight_patch = Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label="tire in the air (simulated)")
        self._legend_handles = [a["force_linear"], a["force_negative"], a["force_true"], flight_patch]
        ax_f.legend(handles=self._legend_handles, loc="upper right", fontsize=7.5, framealpha=0.92)
        ax_x.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=THRESHOLD_LABEL)
        a["xt_linear"] = ax_x.plot([], [], color=OKABE_ITO["vermillion"], ls="--", lw=1.8, zorder=3, label="linear model")[0]
        a["xt_true"] = ax_x.plot([], [], color=CONTACT_COLOR, lw=2.2, zorder=4, label="switching model")[0]
        ax_x.legend(loc="upper right", fontsize=7.5, framealpha=0.92)
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        out = {k: check_scalar(k, v) for k, v in params.items()}
        if out["r"] == 0:
            raise ValueError("r must be a finite real number > 0 for a time response; got 0.0")
        return out

    def _refresh(self, params):
        from qcsep import nonlinear

        car = Suspension(params["alpha"], params["eps"], params["xi"])
        r, a = params["r"], self.artists
        steady = nonlinear.steady_state(car, r)
        resp = nonlinear.simulate(car, r, periods=self.periods, initial=steady.state, samples_per_period=256)
        self.response = resp
        period = 2.0 * np.pi / r
        t = resp.t / period
        lin_xt = _linear_xt(car, r, resp.t)
        lin_force = 1.0 - lin_xt
        a["force_linear"].set_data(t, lin_force)
        a["force_true"].set_data(t, resp.tire_force / car.alpha**2)
        ax_f, ax_x = self.figure.axes[:2]
        pulls = []
        for s, e in _runs(lin_force < 0):
            x, y = t[s:e], lin_force[s:e]
            pulls.append(np.column_stack([np.r_[x[0], x, x[-1]], np.r_[0.0, y, 0.0]]))
        a["force_negative"].set_verts(pulls)
        a["xt_linear"].set_data(t, lin_xt)
        a["xt_true"].set_data(t, resp.xt)
        # Flight intervals from the switch events (state at t = 0 from the contact flag).
        edges, in_flight, start = [], not bool(resp.contact[0]), 0.0
        for ev in resp.events:
            if in_flight:
                edges.append((start, ev.time / period))
            in_flight, start = ev.kind == "lift-off", ev.time / period
        if in_flight:
            edges.append((start, t[-1]))
        for coll in a["flight"]:
            coll.set_verts([np.array([[lo, 0.0], [hi, 0.0], [hi, 1.0], [lo, 1.0]]) for lo, hi in edges])
        self.flight_intervals = edges
        ax_f.set_xlim(0.0, self.periods)
        lo = min(float(lin_force.min()), 0.0)
        ax_f.set_ylim(lo - 0.1 * (2.0 - lo), max(2.0, float(lin_force.max()) * 1.05, float(resp.tire_force.max() / car.alpha**2) * 1.05))
        ax_x.set_ylim(min(float(lin_xt.min()), float(resp.xt.min())) * 1.1 - 0.1, max(float(lin_xt.max()), float(resp.xt.max()), 1.0) * 1.15 + 0.1)
        ax_f.set_title(f"steady state at r = {r:g}, " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)
                       + f": in the air {100 * resp.flight_fraction:.0f} % of the time", fontsize=9.5)

    def summary(self) -> str:
        _, lin = self.artists["force_linear"].get_data()
        return (f"linear tire force min {float(np.min(lin)):.4f} (a pull), unilateral min {float(self.response.tire_force.min()):.4f}; "
                f"flight fraction {self.response.flight_fraction:.4f}")


def two_way_spring_figure(alpha: float = 6.0, eps: float = 4.0, xi: float = 0.4, r: float = 6.0, *, figure: Figure | None = None, figsize=(7.5, 6.0), **options) -> TwoWaySpringFigure:
    """A linear (two-way) tire spring against the real, unilateral one, over a few steady periods.

    The linear model's tire force, relative to the static load, is 1 - Xt: beyond a
    separation point it dips below 0, i.e. the tire would *pull the wheel down* onto the
    road. The switching model (:func:`qcsep.simulate`, started on its steady orbit) has the
    force max(0, 1 - Xt): it stops at 0 and the wheel flies (shaded).

    Parameters
    ----------
    alpha, eps, xi : float
        The car (Y0 = 1).
    r : float
        Frequency ratio, > 0.
    figure, figsize
        As for :func:`frequency_response_figure`.
    **options
        ``periods`` (3): forcing periods shown.

    Returns
    -------
    TwoWaySpringFigure
        ``update(alpha=, eps=, xi=, r=)``; ``response`` is the simulated
        :class:`qcsep.Response`, ``flight_intervals`` the shaded (start, end) in periods.

    Examples
    --------
    >>> fig = two_way_spring_figure()
    >>> bool(fig.artists["force_linear"].get_ydata().min() < 0 <= fig.response.tire_force.min())
    True
    """
    return TwoWaySpringFigure(alpha, eps, xi, r, figure=figure, figsize=figsize, **options)


class HysteresisFigure(LiveFigure):
    """max Xt of an upward and a downward frequency sweep: where they differ, two responses coexist."""

    name = "hysteresis"

    def __init__(self, alpha=3.0, eps=8.0, xi=0.08, *, r_values=None, figure=None, figsize=(7.5, 4.8)):
        self.r_values = np.linspace(0.3, 1.1, 33) if r_values is None else np.sort(np.asarray(r_values, dtype=float))
        super().__init__(_new_figure(figure, figsize), dict(alpha=alpha, eps=eps, xi=xi))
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
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        return {k: check_scalar(k, v) for k, v in params.items()}

    def _refresh(self, params):
        from qcsep import nonlinear

        car = Suspension(params["alpha"], params["eps"], params["xi"])
        r, a = self.r_values, self.artists
        self.up = nonlinear.frequency_sweep(car, r, "up", progress=False)
        self.down = nonlinear.frequency_sweep(car, r, "down", progress=False)
        down_max = self.down.max_xt[::-1]
        a["up"].set_data(r, self.up.max_xt)
        a["down"].set_data(r, down_max)
        fine = np.linspace(r[0], r[-1], 800)
        a["linear"].set_data(fine, np.minimum(linear.relative_amplitude(fine, car), _DRAW_CEILING))
        pts = linear.separation_points(car)
        pts = pts[(pts >= r[0]) & (pts <= r[-1])]
        a["points"].set_data(pts, np.ones_like(pts))
        differ = self.differ()
        step = 0.5 * (r[1] - r[0]) if r.size > 1 else 0.01
        a["coexist"].set_verts([np.array([[r[s] - step, 0], [r[e - 1] + step, 0], [r[e - 1] + step, 1], [r[s] - step, 1]]) for s, e in _runs(differ)])
        top = float(np.nanmax(np.r_[self.up.max_xt, down_max]))
        self.ax.set_xlim(r[0], r[-1])
        self.ax.set_ylim(0.5 * min(float(np.nanmin(np.r_[self.up.max_xt, down_max])), 1.0), 2.0 * max(top, 1.0))
        self.ax.set_title("hysteresis: " + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0), fontsize=10)

    def differ(self, rtol: float = 1e-3) -> np.ndarray:
        """Where the up and the down sweep reach different steady states (by max Xt), on ``r_values``."""
        down_max = self.down.max_xt[::-1]
        return np.abs(self.up.max_xt - down_max) > rtol * np.maximum(1.0, np.abs(down_max))

    def summary(self) -> str:
        differ = self.differ()
        if not differ.any():
            return "up and down sweeps agree everywhere: no hysteresis on this grid"
        r = self.r_values[differ]
        return f"up and down sweeps differ for {r.min():.4f} <= r <= {r.max():.4f} ({np.count_nonzero(differ)} of {differ.size} points)"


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


class BifurcationFigure(LiveFigure):
    """Poincare samples of Xt against r: one dot per period-1 orbit, n dots for period n, a cloud otherwise."""

    name = "bifurcation"

    def __init__(self, alpha=3.0, eps=8.0, xi=0.08, *, r_values=None, transient=500, samples=32, figure=None, figsize=(7.5, 4.8)):
        self.r_values = np.linspace(3.4, 5.4, 41) if r_values is None else np.asarray(r_values, dtype=float)
        self.transient, self.samples = int(transient), int(samples)
        super().__init__(_new_figure(figure, figsize), dict(alpha=alpha, eps=eps, xi=xi))
        ax, a = self.figure.add_subplot(), self.artists
        ax.set_xlabel(R_LABEL)
        ax.set_ylabel("Poincaré samples of $X_t$ (static tire deflections)\n" r"once per forcing period, at $t = kT$")
        ax.grid(True, color="0.92")
        a["threshold"] = ax.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=r"$X_t = 1$ (a sample above it: the tire is in the air at $t = kT$)")
        a["sample_dots"] = ax.plot([], [], "o", ms=1.6, color=CONTACT_COLOR, alpha=0.7, zorder=3, label="Xt at t = kT after the transient")[0]
        a["points"] = ax.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.4, zorder=5, label="linear separation points (on y = 1)")[0]
        self._legend([a["sample_dots"], a["threshold"], a["points"]], loc="upper left", fontsize=7.5)
        self.update()
        _freeze_layout(self.figure)

    def _checked(self, params):
        return {k: check_scalar(k, v) for k, v in params.items()}

    def _refresh(self, params):
        from qcsep import nonlinear

        car = Suspension(params["alpha"], params["eps"], params["xi"])
        self.poincare = nonlinear.poincare_samples(car, self.r_values, transient=self.transient, samples=self.samples, progress=False)
        r = np.repeat(self.poincare.r, self.samples)
        x = self.poincare.xt.ravel()
        self.artists["sample_dots"].set_data(r, x)
        pts = linear.separation_points(car)
        pts = pts[(pts >= self.r_values.min()) & (pts <= self.r_values.max())]
        self.artists["points"].set_data(pts, np.ones_like(pts))
        self.ax.set_xlim(self.r_values.min(), self.r_values.max())
        lo, hi = float(x.min()), float(max(x.max(), 1.0))
        pad = 0.08 * (hi - lo)
        self.ax.set_ylim(lo - pad, hi + 3 * pad)
        self.ax.set_title(f"bifurcation diagram ({self.transient} periods of transient, {self.samples} samples): "
                          + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi), fontsize=9)

    def distinct_samples(self, tol: float = 1e-4) -> np.ndarray:
        """Number of distinct Poincare samples at each r (1: period 1, n: period n, many: not periodic).

        Samples closer than ``tol`` (relative to 1 + |Xt|) count as one: at low damping an orbit is
        approached slowly, and 1e-4 is far below what the diagram resolves.
        """
        out = []
        for row in self.poincare.xt:
            s = np.sort(row)
            out.append(1 + int(np.count_nonzero(np.diff(s) > tol * (1.0 + np.abs(s[1:])))))
        return np.array(out)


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


__all__ += [
    "SpeedInterval",
    "REAL_CAR_UNITS",
    "real_car_figure",
    "damping_invariant_figure",
    "high_frequency_figure",
    "critical_damping_figure",
    "two_way_spring_figure",
    "hysteresis_figure",
    "bifurcation_figure",
]
