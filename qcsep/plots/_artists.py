"""Drawing helpers shared by the figures: zones, band polygons, text pools, the spring / damper / car drawing."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.patches import Rectangle
from matplotlib.transforms import ScaledTranslation

from qcsep import linear
from qcsep.plots._legends import _text_box, arrange_legend, curve_points
from qcsep.plots._style import CONTACT_COLOR, CONTACT_FILL, OKABE_ITO, SEPARATION_COLOR, SEPARATION_EDGE, SEPARATION_FILL, SEPARATION_HATCH

def _interval_rectangles(intervals: Iterable[linear.ContactInterval], separated: bool) -> list[np.ndarray]:
    """Rectangles (x in data, y in axes units) over the r-intervals with the given state."""
    return [
        np.array([[iv.r_start, 0.0], [iv.r_end, 0.0], [iv.r_end, 1.0], [iv.r_start, 1.0]])
        for iv in intervals
        if iv.separated == separated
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


def _flight_rects(intervals: list[tuple[float, float]]) -> list[np.ndarray]:
    return [np.array([[a, 0.0], [b, 0.0], [b, 1.0], [a, 1.0]]) for a, b in intervals]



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


# Where a label may go around its anchor point: (ha, va, dx, dy) with offsets in points, nearest first.
_LABEL_SPOTS = [(ha, va, sx * dx, sy * dy) for dx, dy in ((5, 5), (5, 16), (14, 30), (5, 46), (40, 5), (40, 46), (90, 20), (90, 80), (5, 90), (5, 130), (0, 24), (0, 60), (60, 5), (60, 60))
                for ha, va, sx, sy in (("left", "bottom", 1, 1), ("right", "bottom", -1, 1), ("left", "top", 1, -1), ("right", "top", -1, -1))]


def _place_labels(ax, texts: Sequence, anchors: Sequence[tuple[float, float]], short: Sequence[str] | None = None) -> None:
    """Move each visible text of ``texts`` next to its data anchor, to the first spot clear of the curves,
    the legend and the labels placed before it (the nearest spot if none is clear).

    Labels are placed when drawn, from the current axes limits: a figure calls this in ``_draw``.
    With ``short`` (one shorter text per label, e.g. only the name), a label that finds no clear
    spot is shortened and placed again.
    """
    fig = ax.figure
    renderer = fig.canvas.get_renderer() if hasattr(fig.canvas, "get_renderer") else fig._get_renderer()
    curves = curve_points(ax)
    # The legend first (entries and place for the current data), then the labels around it.
    legend_box = arrange_legend(ax, renderer, curves, ignore=texts)
    taken = [] if legend_box is None else [legend_box]
    # Texts that are not placed here (boxes of values, zone labels) stay where they are: avoid them.
    placing = {id(t) for t in texts}
    taken += [_text_box(t, renderer) for t in ax.texts if t.get_visible() and t.get_text().strip() and id(t) not in placing]
    axes_box = ax.get_window_extent(renderer)
    for k, (text, (x, y)) in enumerate(zip(texts, anchors)):
        if not text.get_visible():
            continue
        text.set_position((x, y))
        best = _best_spot(ax, text, renderer, curves, taken, axes_box)
        if best[0] > 0 and short is not None and short[k] != text.get_text():
            text.set_text(short[k])
            best = _best_spot(ax, text, renderer, curves, taken, axes_box)
        _, ha, va, transform, box = best
        text.set_ha(ha)
        text.set_va(va)
        text.set_transform(transform)
        taken.append(box)


def _best_spot(ax, text, renderer, curves, taken, axes_box):
    """The clearest spot for ``text`` around its anchor: (clash, ha, va, transform, window box)."""
    fig = ax.figure
    best = None
    for ha, va, dx, dy in _LABEL_SPOTS:
        text.set_ha(ha)
        text.set_va(va)
        # An offset in points from the data anchor: it stays next to its point when the layout changes.
        text.set_transform(ax.transData + ScaledTranslation(dx / 72.0, dy / 72.0, fig.dpi_scale_trans))
        box = text.get_window_extent(renderer)
        if text.get_bbox_patch() is not None:  # the rounded box around the text (pad up to 0.4 em)
            box = box.padded(0.4 * text.get_fontsize() * fig.dpi / 72.0)
        inside_axes = axes_box.x0 <= box.x0 and box.x1 <= axes_box.x1 and axes_box.y0 <= box.y0 and box.y1 <= axes_box.y1
        hits = np.count_nonzero((curves[:, 0] > box.x0) & (curves[:, 0] < box.x1) & (curves[:, 1] > box.y0) & (curves[:, 1] < box.y1))
        clash = hits + 1000 * sum(box.overlaps(other) for other in taken) + 10000 * (not inside_axes)
        if best is None or clash < best[0]:
            best = (clash, ha, va, text.get_transform(), box)
        if clash == 0:
            break
    return best
