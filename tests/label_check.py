"""Text collisions in a drawn figure: text vs legend, text vs text, text vs plotted curve data."""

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


def collisions(figure, *, curve_min_points=10, pad=0.5):
    """A list of strings describing every collision in ``figure`` (a matplotlib Figure)."""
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
        for i in range(len(texts)):
            for j in range(i + 1, len(texts)):
                if boxes[i].overlaps(boxes[j]):
                    found.append(f"texts {texts[i].get_text()!r} and {texts[j].get_text()!r} overlap")
        curves = [l for l in ax.get_lines() if isinstance(l, Line2D) and l.get_visible() and l.get_linestyle() not in ("None", "none", "")
                  and len(np.atleast_1d(l.get_xdata())) >= curve_min_points]
        for line in curves:
            xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
            xy = xy[np.all(np.isfinite(xy), axis=1)]
            if xy.size == 0:
                continue
            # densify so a segment through a box is seen
            pts = line.get_transform().transform(xy)
            seg = np.linspace(0, 1, 6)[:, None, None]
            dense = (pts[:-1][None] * (1 - seg) + pts[1:][None] * seg).reshape(-1, 2) if len(pts) > 1 else pts
            for t, b in zip(texts, boxes):
                inside = (dense[:, 0] > b.x0) & (dense[:, 0] < b.x1) & (dense[:, 1] > b.y0) & (dense[:, 1] < b.y1)
                if inside.any():
                    found.append(f"text {t.get_text()!r} lies on the curve {line.get_label()!r}")
    return found
