"""Collisions in a drawn figure: text vs legend, text vs text, text vs plotted curve data, legend vs curve data."""

import numpy as np
from matplotlib.lines import Line2D


def _texts(ax):
    out = []
    for t in ax.texts:
        if t.get_visible() and t.get_text().strip():
            out.append(t)
    return out


def _bbox(artist, renderer):
    patch = getattr(artist, "get_bbox_patch", lambda: None)()
    box = artist.get_window_extent(renderer)
    if patch is not None:
        box = box.union([box, patch.get_window_extent(renderer)])
    return box


def collisions(figure, *, curve_min_points=10, pad=0.5, legend_tolerance=0):
    """A list of strings describing every collision in ``figure`` (a matplotlib Figure).

    Collisions: a text's box overlaps the legend, another text, or a curve (a line of at least
    ``curve_min_points`` points) passes through it; or a curve's drawn points lie inside the
    legend's box (more than ``legend_tolerance`` of the densified points), so the legend hides data.
    """
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    found = []
    for ax in figure.axes:
        texts = _texts(ax)
        boxes = [_bbox(t, renderer).padded(-pad) for t in texts]
        legend = ax.get_legend()
        if legend is not None and legend.get_visible():
            lbox = legend.get_window_extent(renderer)
            for t, b in zip(texts, boxes):
                if b.overlaps(lbox):
                    found.append(f"text {t.get_text()!r} overlaps the legend")
            for title in (ax.title, ax._left_title, ax._right_title):
                if title.get_visible() and title.get_text().strip() and title.get_window_extent(renderer).padded(-pad).overlaps(lbox):
                    found.append(f"the legend overlaps the title {title.get_text()!r}")
        for i in range(len(texts)):
            for j in range(i + 1, len(texts)):
                if boxes[i].overlaps(boxes[j]):
                    found.append(f"texts {texts[i].get_text()!r} and {texts[j].get_text()!r} overlap")
        curves = [line for line in ax.get_lines() if isinstance(line, Line2D) and line.get_visible() and line.get_linestyle() not in ("None", "none", "")
                  and len(np.atleast_1d(line.get_xdata())) >= curve_min_points]
        axes_box = ax.get_window_extent(renderer)
        for line in curves:
            dense = _dense_points(line)
            if dense.size == 0:
                continue
            for t, b in zip(texts, boxes):
                if _inside(dense, b).any():
                    found.append(f"text {t.get_text()!r} lies on the curve {line.get_label()!r}")
            if legend is not None and legend.get_visible():
                # Curve data hidden under the legend: only the part inside the axes is drawn.
                drawn = dense[_inside(dense, axes_box)]
                hidden = drawn[_inside(drawn, lbox.padded(-pad))]
                if hidden.shape[0] > legend_tolerance:
                    found.append(f"the legend covers {hidden.shape[0]} points of the curve {line.get_label()!r}")
    return found


def _dense_points(line):
    """Display coordinates of a line's finite data, 5 points between data points (a segment through a box is seen)."""
    xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
    pts = line.get_transform().transform(xy[np.all(np.isfinite(xy), axis=1)])
    if len(pts) < 2:
        return pts
    seg = np.linspace(0, 1, 6)[:, None, None]
    return (pts[:-1][None] * (1 - seg) + pts[1:][None] * seg).reshape(-1, 2)


def _inside(points, box):
    return (points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)
