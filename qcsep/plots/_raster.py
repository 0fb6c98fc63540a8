"""The Agg raster cache of static texts: ``install(figure)`` / ``uninstall(figure)``.

Slider updates redraw the whole figure on Agg (ipympl does), and most of that time is glyph
rendering of texts that do not change: tick labels, axis labels, legends. :func:`install`
wraps the x and y axis of every axes, every legend and every text of a figure in a :class:`_RasterCache`,
which composites a bitmap rendered once while the artist's signature is unchanged. Vector
output (SVG, PDF) is never cached.

The one switch: set ``qcsep.plots._raster.ENABLED = False`` before building a figure to draw
every artist directly (for comparing pixels, or to rule the cache out when debugging a drawing).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from matplotlib.backends.backend_agg import RendererAgg
from matplotlib.figure import Figure

#: Whether :func:`install` caches anything; False draws every artist directly.
ENABLED = True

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


def _legend_signature(legend) -> Callable[[], tuple]:
    # A legend's entries (their handle artists) are made once by the figure's _legend; a slider
    # step only changes entry texts and which entries are shown, and it is placed by its loc
    # against the axes box. "best" depends on the data drawn, so it is never served from the cache.
    rows = [row for column in legend._legend_handle_box.get_children() for row in column.get_children()]

    def signature():
        if legend._loc in (0, "best"):
            return (object(),)
        return (tuple(legend.axes.get_position().bounds), legend._loc, tuple(legend.get_bbox_to_anchor().bounds),
                tuple(t.get_text() for t in legend.get_texts()), tuple(row.get_visible() for row in rows), legend.get_title().get_text())

    return signature


def _wrapped(artist) -> bool:
    return isinstance(getattr(artist.draw, "__self__", None), _RasterCache)


def install(figure: Figure) -> None:
    """Raster-cache tick and axis labels, and every legend and text once it stops changing (see :class:`_RasterCache`).

    Idempotent: artists already cached are left alone. Does nothing when :data:`ENABLED` is False.
    """
    if not ENABLED:
        return
    for artist, signature, lazy in _cacheable(figure):
        if not _wrapped(artist):
            _RasterCache(artist, signature(artist), lazy=lazy)


def uninstall(figure: Figure) -> None:
    """Draw every artist of ``figure`` directly again (undoes :func:`install`)."""
    for artist, _, _ in _cacheable(figure):
        if _wrapped(artist):
            del artist.draw  # the class's draw shows through again


def _cacheable(figure: Figure):
    for ax in figure.axes:
        for axis in (ax.xaxis, ax.yaxis):
            yield axis, _axis_signature, False
        texts = [ax.title, ax._left_title, ax._right_title, *ax.texts]
        legend = ax.get_legend()
        if legend is not None:
            yield legend, _legend_signature, True
            texts += legend.get_texts() + [legend.get_title()]
        for text in texts:
            yield text, _text_signature, True
    for text in [*figure.texts, figure._suptitle] if figure._suptitle is not None else figure.texts:
        yield text, _text_signature, True
