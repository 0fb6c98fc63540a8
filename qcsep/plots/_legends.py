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
from dataclasses import dataclass, field

import numpy as np
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.transforms import Bbox

# The places tried, after the figure's own loc: corners first, then edges, the centre last.
_LOCS = ("upper left", "upper right", "lower right", "lower left", "upper center", "lower center", "center right", "center left", "center")
# Then the legend's lower-left corner on a _GRID x _GRID grid of points of the axes (where it fits).
_GRID = 7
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
    sizes: dict = field(default_factory=dict)  # (entry texts, dpi) -> legend size
    placed: bool = False  # placed since the last arrange_legend(place=None)
    spot: tuple = ()  # where it is: see _spots
    pinned: bool = False  # made with a bbox_to_anchor (e.g. beside the axes): never moved
    optional: list = field(default_factory=list)  # handles whose entries go when the whole legend fits nowhere clear
    compact: bool = False  # placed without the optional entries
    texts: tuple = ()  # the entry texts shown (None: hidden)


# Legend -> its _Entries; weak, so a discarded figure's legend goes.
_ENTRIES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def make_legend(ax, handles: list, *, loc: str = "upper left", optional=(), **kwargs) -> Legend:
    """The legend of ``ax`` with one entry per handle (replacing any legend it had); ``loc`` is the preferred place.

    With a ``bbox_to_anchor`` (a legend beside the axes) it stays where it is put. ``optional``:
    handles whose entries may go when the whole legend fits nowhere clear of the data.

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
    _ENTRIES[legend] = _Entries(list(handles), rows, loc, spot=(loc, None), pinned="bbox_to_anchor" in kwargs, optional=list(optional))
    return legend


def reset_legend(ax) -> None:
    """Forget where the legend of ``ax`` was placed (e.g. before the final layout): the next placement starts afresh."""
    legend = ax.get_legend()
    if legend is not None and legend in _ENTRIES and not _ENTRIES[legend].pinned:
        state = _ENTRIES[legend]
        state.spot, state.compact, state.placed = (state.preferred, None), False, False
        legend.set_loc(state.preferred)
        legend.set_bbox_to_anchor(None)


def arrange_legend(ax, renderer=None, curves: np.ndarray | None = None, ignore=(), place: bool | None = True) -> Bbox | None:
    """Update the legend of ``ax`` made by :func:`make_legend` (texts, shown entries, place); its window box.

    ``curves``: display points of the drawn curves (:func:`curve_points`), if already
    computed; ``ignore``: texts about to be placed, which the legend need not avoid;
    ``place=None``: place it only if no call placed it since the last such call (a figure
    that placed its labels around the legend in its draw step keeps that arrangement).
    Where the whole legend fits nowhere clear, it drops its ``optional`` entries (e.g. the
    zone swatches a neighbouring figure explains) if that fits better.
    A legend made otherwise is left as it is. Returns None when ``ax`` has no visible legend.
    """
    fig = ax.figure
    renderer = renderer if renderer is not None else fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else fig._get_renderer()
    legend = ax.get_legend()
    if legend is None or legend not in _ENTRIES:  # none, or made otherwise: left where it is
        return legend.get_window_extent(renderer) if legend is not None and legend.get_visible() else None
    state = _ENTRIES[legend]
    if place is None:
        place, state.placed = not state.placed, False
    else:
        state.placed = state.placed or place
    if not _sync_entries(legend, state, state.compact and not place):
        return None
    if state.pinned:
        return legend.get_window_extent(renderer)
    axes_box = ax.get_window_extent(renderer)
    if not place:
        return _box_at(legend, state.spot, _size(legend, state, renderer), axes_box, renderer)
    curves = curve_points(ax) if curves is None else curves
    markers = _marker_points(ax)
    ignore = {id(t) for t in ignore}
    obstacles = [_text_box(t, renderer) for t in ax.texts if t.get_visible() and t.get_text().strip() and id(t) not in ignore]

    count_curves = _PointCounter(curves, axes_box)

    def badness(box):
        outside = box.x0 < axes_box.x0 - 1 or box.x1 > axes_box.x1 + 1 or box.y0 < axes_box.y0 - 1 or box.y1 > axes_box.y1 + 1
        return (
            count_curves(box)
            + _MARKER_WEIGHT * _count_inside(markers, box)
            + _TEXT_WEIGHT * sum(box.overlaps(t) for t in obstacles)
            + 10 * _TEXT_WEIGHT * outside
        )

    def search(compact: bool, spots=None):
        if not _sync_entries(legend, state, compact):
            return None
        size, best = _size(legend, state, renderer), None
        for spot in _spots(state, size, axes_box) if spots is None else spots:
            box = _box_at(legend, spot, size, axes_box, renderer)
            score = badness(box)
            if best is None or score < best[0]:
                best = (score, spot, box, compact)
            if score == 0:
                break
        return best

    # Cheapest first, so a slider step usually tries one or two places: the whole legend at its
    # own or its current place, the compact one where it is, then a search of every place.
    def better(a, b):
        return a if b is None or a[0] <= b[0] else b

    best = search(False, [(state.preferred, None), state.spot])
    if best[0] > 0 and state.compact and state.optional:
        best = better(best, search(True, [state.spot]))
    if best[0] > 0:
        best = better(best, search(False))
    if best[0] > 0 and state.optional:
        best = better(best, search(True))
    state.compact = best[3]
    _sync_entries(legend, state, state.compact)
    if best[1] != state.spot:
        state.spot = loc, point = best[1]
        legend.set_loc(loc)
        legend.set_bbox_to_anchor(None if point is None else point, transform=None if point is None else ax.transAxes)
    return best[2]


def _sync_entries(legend, state, compact: bool) -> bool:
    """Entry texts and rows from the handles (without the optional ones if ``compact``); whether any is shown."""
    texts = []
    for handle, row, text in zip(state.handles, state.rows, legend.get_texts()):
        listed = lists(handle) and not (compact and any(handle is h for h in state.optional))
        row.set_visible(listed)
        text.set_text(handle.get_label() if listed else "")
        texts.append(text.get_text() if listed else None)
    state.texts = tuple(texts)
    # A column of a multi-column legend with every entry hidden is hidden too: matplotlib cannot
    # pack a column without a visible entry.
    for column in legend._legend_handle_box.get_children():
        column.set_visible(any(row.get_visible() for row in column.get_children()))
    legend.set_visible(any(t is not None for t in texts))
    return legend.get_visible()


def _size(legend, state, renderer) -> Bbox:
    # The legend's size changes only with its texts (its layout costs ~3 ms: not on every step);
    # the last few sizes are kept (a legend may switch between its whole and compact forms).
    key = (state.texts, renderer.dpi)
    if key not in state.sizes:
        if len(state.sizes) >= 4:
            state.sizes.pop(next(iter(state.sizes)))
        state.sizes[key] = legend.get_window_extent(renderer).frozen()
    return state.sizes[key]


class _PointCounter:
    """How many of ``points`` lie in a box: a summed-area table over the axes at 2-pixel cells (tens of boxes per update).

    Whether a box is clear is exact: points only in the cells along its edge are counted one by one.
    """

    _CELL = 2.0

    def __init__(self, points: np.ndarray, axes_box: Bbox):
        self.points, self.x0, self.y0 = points, axes_box.x0, axes_box.y0
        nx, ny = max(1, int(np.ceil(axes_box.width / self._CELL))), max(1, int(np.ceil(axes_box.height / self._CELL)))
        counts = np.zeros((ny + 1, nx + 1))
        if points.size:
            ix = np.floor((points[:, 0] - self.x0) / self._CELL).astype(int)
            iy = np.floor((points[:, 1] - self.y0) / self._CELL).astype(int)
            keep = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
            np.add.at(counts, (iy[keep] + 1, ix[keep] + 1), 1)
        self.table = counts.cumsum(0).cumsum(1)
        self.nx, self.ny = nx, ny

    def __call__(self, box: Bbox) -> int:
        def cells(lower, upper):  # the sum over the cells with index ranges [i0, i1) x [j0, j1)
            i0, i1 = (int(np.clip(f((v - self.x0) / self._CELL), 0, self.nx)) for f, v in ((lower, box.x0), (upper, box.x1)))
            j0, j1 = (int(np.clip(f((v - self.y0) / self._CELL), 0, self.ny)) for f, v in ((lower, box.y0), (upper, box.y1)))
            t = self.table
            return int(round(t[j1, i1] - t[j0, i1] - t[j1, i0] + t[j0, i0])) if i1 > i0 and j1 > j0 else 0

        if cells(np.ceil, np.floor) > 0:  # cells wholly inside hold points: not clear (the count ranks boxes)
            return cells(np.floor, np.ceil)
        if cells(np.floor, np.ceil) == 0:  # no point in any cell the box touches: clear
            return 0
        return _count_inside(self.points, box)  # points only near the edge: count them exactly


def _box_at(legend, spot, size: Bbox, axes_box: Bbox, renderer) -> Bbox:
    # A spot: (loc, None) at the axes' edges, or ("lower left", (fx, fy)) at a point of the axes.
    loc, point = spot
    parent = axes_box if point is None else Bbox.from_bounds(*legend.axes.transAxes.transform(point), 0, 0)
    x0, y0 = legend._get_anchored_bbox(Legend.codes[loc], size, parent, renderer)
    return Bbox.from_bounds(x0, y0, size.width, size.height)


def _spots(state, size: Bbox, axes_box: Bbox):
    """The places tried, in order: the figure's own loc, the current place, corners and edges, then a grid over the axes."""
    seen = set()
    named = [(state.preferred, None), state.spot, *((loc, None) for loc in _LOCS)]
    fx = max(0.0, 1.0 - size.width / axes_box.width)
    fy = max(0.0, 1.0 - size.height / axes_box.height)
    grid = [("lower left", (i * fx / (_GRID - 1), j * fy / (_GRID - 1))) for j in range(_GRID - 1, -1, -1) for i in range(_GRID)]
    for spot in [*named, *grid]:
        if spot not in seen:
            seen.add(spot)
            yield spot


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


def place_corner_text(ax, text, renderer=None, curves: np.ndarray | None = None, shorter: str | None = None) -> None:
    """Put a text positioned in axes units (e.g. a box of values) where it covers the fewest curve points and markers.

    Tried in order: the corner it was built in, the other corners, then points of a grid over the
    axes; with ``shorter`` (the same content, more compact), that too where the text fits
    nowhere clear. Figures call this before the legend and the point labels are placed, which
    then avoid it.
    """
    if not text.get_visible() or not text.get_text().strip():
        return
    fig = ax.figure
    renderer = renderer if renderer is not None else fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else fig._get_renderer()
    curves = curve_points(ax) if curves is None else curves
    markers = _marker_points(ax)
    (hx, hy), ha, va = _CORNER_HOMES.setdefault(text, (text.get_position(), text.get_ha(), text.get_va()))
    flip_ha, flip_va = {"left": "right", "right": "left"}, {"bottom": "top", "top": "bottom"}
    spots = [
        ((1 - hx if fx else hx, 1 - hy if fy else hy), flip_ha.get(ha, ha) if fx else ha, flip_va.get(va, va) if fy else va)
        for fx, fy in ((False, False), (False, True), (True, False), (True, True))
    ]
    margin = 0.015
    spots += [
        ((margin + i * (1 - 2 * margin) / (_GRID - 1), margin + j * (1 - 2 * margin) / (_GRID - 1)), "left", "bottom")
        for j in range(_GRID)
        for i in range(_GRID - 1)
    ]
    axes_box = ax.get_window_extent(renderer)

    def search():
        best = None
        for position, h, v in spots:
            text.set_position(position)
            text.set_ha(h)
            text.set_va(v)
            box = _text_box(text, renderer)
            outside = not (axes_box.x0 <= box.x0 and box.x1 <= axes_box.x1 and axes_box.y0 <= box.y0 and box.y1 <= axes_box.y1)
            score = _count_inside(curves, box) + _MARKER_WEIGHT * _count_inside(markers, box) + 10 * _TEXT_WEIGHT * outside
            if best is None or score < best[0]:
                best = (score, text.get_text(), position, h, v)
            if score == 0:
                break
        return best

    best = search()
    if best[0] > 0 and shorter is not None:
        text.set_text(shorter)
        best = min(best, search(), key=lambda b: b[0])
    _, content, position, h, v = best
    text.set_text(content)
    text.set_position(position)
    text.set_ha(h)
    text.set_va(v)


# Text -> its position, ha, va as built (its home corner).
_CORNER_HOMES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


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
    """The window box of a text with its rounded box (pad up to 0.4 em; the patch itself moves only when drawn)."""
    box = text.get_window_extent(renderer)
    if text.get_bbox_patch() is None:
        return box
    return box.padded(0.4 * text.get_fontsize() * renderer.points_to_pixels(1.0))
