"""One legend per axes, made once, then only relabelled, shown or hidden entry by entry, and placed clear of the data.

:func:`make_legend` builds the legend with an entry for every handle a figure may show;
:func:`arrange_legend` (run on every update) rewrites the entry texts from the handles' labels,
hides the entries of handles not drawn (:func:`lists`), and puts the legend at the place of its
axes where it hides the fewest curve points, markers and texts: the figure's own ``loc`` when
that is clear, else another corner or edge. A slider step therefore rebuilds no legend (the raster
cache of :mod:`qcsep.plots._raster` composites it while its texts and place stay the same), and
the legend moves only when the data would run under it.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.transforms import Bbox

# The places tried, after the figure's own loc: corners first, then edges, the centre last.
_LOCS = ("upper left", "upper right", "lower right", "lower left", "upper center", "lower center", "center right", "center left", "center")
# Penalties per covered item: a curve point (densified, ~1 px apart) < a marker < a text.
_MARKER_WEIGHT, _TEXT_WEIGHT = 25, 1000


def lists(handle) -> bool:
    """Whether a legend lists ``handle``: its label does not start with "_", and a line of an axes has data.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> line = ax.plot([], [], label="curve")[0]
    >>> lists(line), lists(line.set_data([0, 1], [0, 1]) or line)
    (False, True)
    """
    if handle.get_label().startswith("_"):
        return False
    return not (isinstance(handle, Line2D) and handle.axes is not None and len(handle.get_xdata()) == 0)


@dataclass
class _Entries:
    handles: list
    rows: list  # the legend's entry boxes (HPacker of handle and text), one per handle
    preferred: str  # the figure's own loc
    size_key: tuple = ()
    size: Bbox | None = None
    placed: bool = False  # placed since the last arrange_legend(place=None)


# Legend -> its _Entries; weak, so a discarded figure's legend goes.
_ENTRIES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def make_legend(ax, handles: list, *, loc: str = "upper left", **kwargs) -> Legend:
    """The legend of ``ax`` with one entry per handle (replacing any legend it had); ``loc`` is the preferred place.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> a, b = ax.plot([0, 1], [0, 1], label="a")[0], ax.plot([], [], label="b")[0]
    >>> legend = make_legend(ax, [a, b])
    >>> _ = arrange_legend(ax)
    >>> [t.get_text() for t in legend.get_texts()]
    ['a', '']
    """
    # A label starting with "_" would be dropped (with a warning) by Legend: a placeholder until shown.
    labels = [h.get_label() if lists(h) else " " for h in handles]
    legend = ax.legend(handles=list(handles), labels=labels, loc=loc, **kwargs)
    rows = [row for column in legend._legend_handle_box.get_children() for row in column.get_children()]
    if len(rows) != len(handles):  # pragma: no cover - every handle the figures pass has a legend handler
        raise RuntimeError(f"the legend has {len(rows)} entries for {len(handles)} handles")
    _ENTRIES[legend] = _Entries(list(handles), rows, loc)
    return legend


def arrange_legend(ax, renderer=None, curves: np.ndarray | None = None, ignore=(), place: bool | None = True) -> Bbox | None:
    """Update the legend of ``ax`` made by :func:`make_legend` (texts, shown entries, place); its window box.

    ``curves``: display points of the drawn curves (:func:`curve_points`), if already
    computed; ``ignore``: texts about to be placed, which the legend need not avoid;
    ``place=None``: place it only if no call placed it since the last such call (a figure
    that placed its labels around the legend in its draw step keeps that arrangement).
    A legend made otherwise is left as it is. Returns None when ``ax`` has no visible legend.
    """
    fig = ax.figure
    renderer = renderer if renderer is not None else fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else fig._get_renderer()
    legend = ax.get_legend()
    if legend is None or legend not in _ENTRIES:  # none, or made otherwise: left where it is
        return legend.get_window_extent(renderer) if legend is not None and legend.get_visible() else None
    state = _ENTRIES[legend]
    texts = []
    for handle, row, text in zip(state.handles, state.rows, legend.get_texts()):
        listed = lists(handle)
        row.set_visible(listed)
        text.set_text(handle.get_label() if listed else "")
        texts.append(text.get_text() if listed else None)
    legend.set_visible(any(t is not None for t in texts))
    if place is None:
        place, state.placed = not state.placed, False
    else:
        state.placed = state.placed or place
    if not legend.get_visible():
        return None
    # The legend's size changes only with its texts (its layout costs ~3 ms: not on every step).
    key = (tuple(texts), renderer.dpi)
    if key != state.size_key:
        state.size_key, state.size = key, legend.get_window_extent(renderer).frozen()
    size, parent = state.size, legend.get_bbox_to_anchor()

    def box_at(name):
        x0, y0 = legend._get_anchored_bbox(Legend.codes[name], size, parent, renderer)
        return Bbox.from_bounds(x0, y0, size.width, size.height)

    current = _code_name(legend._loc)
    if not place:
        return box_at(current)
    curves = curve_points(ax) if curves is None else curves
    markers = _marker_points(ax)
    ignore = {id(t) for t in ignore}
    obstacles = [_text_box(t, renderer) for t in ax.texts if t.get_visible() and t.get_text().strip() and id(t) not in ignore]

    def badness(box):
        return (_count_inside(curves, box) + _MARKER_WEIGHT * _count_inside(markers, box)
                + _TEXT_WEIGHT * sum(box.overlaps(t) for t in obstacles))

    order = [state.preferred, current, *_LOCS]
    best = None
    for name in [name for k, name in enumerate(order) if name not in order[:k]]:
        box = box_at(name)
        score = badness(box)
        if best is None or score < best[0]:
            best = (score, name, box)
        if score == 0:
            break
    if best[1] != current:
        legend.set_loc(best[1])
    return best[2]


def curve_points(ax, min_points: int = 10) -> np.ndarray:
    """Display coordinates of every drawn curve of ``ax`` (lines with at least ``min_points``), densified."""
    chunks = []
    for line in ax.get_lines():
        if not line.get_visible() or line.get_linestyle() in ("None", "none", "") or np.size(line.get_xdata()) < min_points:
            continue
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        pts = line.get_transform().transform(xy[np.all(np.isfinite(xy), axis=1)])
        if len(pts) > 1:
            t = np.linspace(0.0, 1.0, 6)[:, None, None]
            chunks.append((pts[:-1][None] * (1 - t) + pts[1:][None] * t).reshape(-1, 2))
    return np.concatenate(chunks) if chunks else np.empty((0, 2))


def _code_name(code) -> str:
    if isinstance(code, str):
        return code
    return next(name for name, value in Legend.codes.items() if value == code)


def _count_inside(points: np.ndarray, box: Bbox) -> int:
    if points.size == 0:
        return 0
    return int(np.count_nonzero((points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)))


def _marker_points(ax) -> np.ndarray:
    """Display coordinates of every visible marker of ``ax``."""
    chunks = []
    for line in ax.get_lines():
        if not line.get_visible() or line.get_marker() in (None, "None", "none", "", " ") or np.size(line.get_xdata()) == 0:
            continue
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        chunks.append(line.get_transform().transform(xy[np.all(np.isfinite(xy), axis=1)]))
    return np.concatenate(chunks) if chunks else np.empty((0, 2))


def _text_box(text, renderer) -> Bbox:
    box = text.get_window_extent(renderer)
    patch = text.get_bbox_patch()
    return box if patch is None else Bbox.union([box, patch.get_window_extent(renderer)])
