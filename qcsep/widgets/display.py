"""Where a panel's figures are shown: the backend choice (ipympl or inline), one redraw path, one error display."""

from __future__ import annotations

import base64
import io
import os
import traceback
from contextlib import contextmanager
from collections.abc import Callable, Iterator, Sequence

import ipywidgets as W
import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qcsep import plots
from qcsep.plots import FIGSIZE


def fit_width_css(scope: str) -> str:
    """A ``<style>`` that scales the figures inside the CSS class ``scope`` down to their output area's width.

    An ipympl canvas (or inline PNG) keeps its aspect ratio and is never drawn above its own size; the
    ipympl toolbar is hidden, since its zoom and pan would read mouse positions of the unscaled canvas.
    Text scales with the figure: a figure meant for this must be drawn with text that stays readable
    at the narrowest width it is shown at.

    Parameters
    ----------
    scope : str
        The CSS class of the widget whose figures scale.

    Returns
    -------
    str

    Examples
    --------
    >>> "max-width: 100%" in fit_width_css("qcsep-map-panel")
    True
    """
    s = f".{scope}"
    return (
        f"<style>{s} .jupyter-matplotlib-figure, {s} .jupyter-matplotlib-canvas-container, "
        f"{s} .jupyter-matplotlib-canvas-div {{ width: auto !important; height: auto !important; max-width: 100%; }}\n"
        f"{s} .jupyter-matplotlib-canvas-div {{ display: inline-block !important; position: relative !important; }}\n"
        f"{s} .jupyter-matplotlib-canvas-div canvas:first-child, {s} .qcsep-figure img {{ position: relative !important; "
        "display: block; width: auto !important; height: auto !important; max-width: 100% !important; }\n"
        f"{s} .jupyter-matplotlib-canvas-div canvas + canvas {{ position: absolute !important; left: 0 !important; "
        "top: 0 !important; width: 100% !important; height: 100% !important; }\n"
        f"{s} .jupyter-matplotlib-toolbar {{ display: none !important; }}</style>"
    )


def _ipython():
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return None
    return get_ipython()


def widget_backend_active() -> bool:
    """Whether matplotlib's current backend is ipympl (``%matplotlib widget``).

    Examples
    --------
    >>> widget_backend_active()  # doctests run with Agg
    False
    """
    backend = matplotlib.get_backend().lower()
    return "ipympl" in backend or backend in ("widget", "ipympl")


def use_widget_backend() -> str:
    """Switch an IPython kernel to ``%matplotlib widget`` (ipympl), falling back to inline.

    Call it in a notebook's first cell. Outside IPython it changes nothing.

    Returns
    -------
    str
        ``"widget"``, ``"inline"``, or the unchanged backend name outside IPython.

    Examples
    --------
    >>> use_widget_backend() == matplotlib.get_backend()  # not in IPython: unchanged
    True
    """
    ip = _ipython()
    if ip is None:
        return matplotlib.get_backend()
    try:
        import ipympl  # noqa: F401  (the magic fails late and obscurely without it)

        ip.run_line_magic("matplotlib", "widget")
        return "widget"
    except Exception:  # no ipympl, or no widget support in this front end
        ip.run_line_magic("matplotlib", "inline")
        return "inline"


def new_figure(figsize: tuple[float, float] = FIGSIZE, *, dpi: float = 100.0) -> Figure:
    """An empty figure for a panel: an ipympl canvas widget if that backend is active, else Agg.

    Parameters
    ----------
    figsize : (float, float)
        Inches.
    dpi : float, default 100
        Pixels per inch. A figure that CSS scales to its output area (:func:`fit_width_css`) is drawn with
        more pixels than it usually shows, so it can grow on a large screen without being blurred.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> type(new_figure().canvas).__name__
    'FigureCanvasAgg'
    """
    if widget_backend_active():
        import matplotlib.pyplot as plt

        with plt.ioff():  # shown only through the panel, never auto-displayed
            fig = plt.figure(figsize=figsize, dpi=dpi)
        canvas = fig.canvas
        canvas.header_visible = False
        canvas.footer_visible = False
        canvas.toolbar_position = "right"
        canvas.resizable = False
        return fig
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _canvas_is_widget(fig: Figure) -> bool:
    return isinstance(fig.canvas, W.DOMWidget)


def redraw(fig: plots.LiveFigure, view: W.Widget, *, now: bool = False) -> None:
    """Show the figure's current state: ``draw_idle`` on an ipympl canvas, else a fresh PNG in the ``Output`` view.

    ``now``: render an ipympl canvas here and send its picture to the browser at once. ``draw_idle`` only
    asks the browser to request a picture, which the kernel answers after the whole callback returned;
    a panel that draws several figures in one callback shows each as soon as it is drawn with ``now``.
    """
    canvas = fig.figure.canvas
    if view is canvas:
        # Pushed only once the browser's view said it is ready for pictures (ipympl stops syncing the
        # data URL then): a picture pushed before that leaves the view with a broken image and a 0 x 0 canvas.
        if now and not getattr(canvas, "syncing_data_url", True):
            canvas.draw()  # ipympl renders and sends the picture (FigureCanvasWebAggCore.draw)
        else:
            canvas.draw_idle()
    else:
        png = base64.b64encode(fig._repr_png_()).decode("ascii")
        view.outputs = ({"output_type": "display_data", "data": {"image/png": png, "text/plain": f"<{fig.name}>"}, "metadata": {}},)


#: Set to 1 in the environment (the documentation build does) and a panel's display also carries a PNG of its
#: figures, which a static page shows where it cannot run the widgets; like ipympl's own PNG of a canvas.
STATIC_SNAPSHOT_VARIABLE = "QCSEP_STATIC_SNAPSHOTS"


def with_static_snapshot(bundle: dict, figures: Sequence[plots.LiveFigure]) -> dict:
    """``bundle`` (a widget's display data) plus ``image/png``: the figures stacked, when the environment asks.

    Parameters
    ----------
    bundle : dict
        The mime bundle of the panel's widget (``widget._repr_mimebundle_()``).
    figures : sequence of LiveFigure
        The figures to show, top to bottom, in their current state.

    Returns
    -------
    dict
        ``bundle`` unchanged unless ``QCSEP_STATIC_SNAPSHOTS=1``; then a copy with the PNG added.

    Examples
    --------
    >>> from qcsep.plots import frequency_response_figure
    >>> from qcsep import Suspension
    >>> fig = frequency_response_figure(Suspension(6, 4, 0.4), nonlinear=False)
    >>> sorted(with_static_snapshot({"text/plain": "VBox()"}, [fig]))  # not asked for: unchanged
    ['text/plain']
    """
    if os.environ.get(STATIC_SNAPSHOT_VARIABLE) != "1" or not figures:
        return bundle
    import matplotlib.image as mpimg
    import numpy as np

    pictures = [mpimg.imread(io.BytesIO(fig._repr_png_()), format="png")[..., :3] for fig in figures]
    width = max(picture.shape[1] for picture in pictures)
    padded = [np.pad(p, ((0, 0), (0, width - p.shape[1]), (0, 0)), constant_values=1.0) for p in pictures]
    buffer = io.BytesIO()
    mpimg.imsave(buffer, np.clip(np.vstack(padded), 0.0, 1.0), format="png")
    return {**bundle, "image/png": base64.b64encode(buffer.getvalue()).decode("ascii")}


def view_for(fig: plots.LiveFigure) -> W.Widget:
    """The widget that shows ``fig``: its ipympl canvas, or an ``Output`` for PNGs (CSS class ``qcsep-figure``)."""
    view = fig.figure.canvas if _canvas_is_widget(fig.figure) else W.Output()
    view.add_class("qcsep-figure")
    return view


@contextmanager
def report_errors(errors: W.Output, what: str, *, on_error: Callable[[Exception], None] | None = None, brief: bool = False) -> Iterator[None]:
    """Show an exception raised in the block in ``errors``, then re-raise it: callbacks never swallow errors.

    Parameters
    ----------
    errors : ipywidgets.Output
        The panel's error area (CSS class ``qcsep-errors``); cleared first.
    what : str
        What failed, e.g. ``"The figure could not be updated"``.
    on_error : callable, optional
        Called with the exception before it is re-raised (a panel records it).
    brief : bool, default False
        Only the message (a rejected value), not the traceback (a failure inside qcsep).

    Examples
    --------
    >>> out = W.Output()
    >>> try:
    ...     with report_errors(out, "Slider value rejected", brief=True):
    ...         raise ValueError("alpha = 0.5 is outside the slider range [1, 10]")
    ... except ValueError:
    ...     pass
    >>> print(out.outputs[0]["text"], end="")
    Slider value rejected: alpha = 0.5 is outside the slider range [1, 10]
    """
    try:
        yield
    except Exception as exc:
        errors.outputs = ()
        if brief:
            errors.append_stderr(f"{what}: {exc}\n")
        else:
            errors.append_stderr(f"{what}:\n" + "".join(traceback.format_exception(exc)))
        if on_error is not None:
            on_error(exc)
        raise
