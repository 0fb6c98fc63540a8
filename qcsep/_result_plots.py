"""The ``.plot()`` method of each result (Sweep, Response, SteadyState, RoadResponse): its figure, from its own data.

The results inherit these methods; the figures (:mod:`qcsep.plots.results`, matplotlib) are imported
by name at the first call, so the model modules neither import nor depend on the presentation layer.
"""

from __future__ import annotations

import importlib
from typing import Any


def _figures() -> Any:
    return importlib.import_module("qcsep.plots.results")


class PlotsSweep:
    """:meth:`plot` for :class:`qcsep.Sweep`."""

    def plot(self, **kwargs: Any) -> Any:
        """Draw this sweep: Fig. 2 (:class:`qcsep.plots.FrequencyResponseFigure`) with its max Xt, not swept again.

        Parameters
        ----------
        **kwargs
            Keywords of :func:`qcsep.plots.frequency_response_figure` (``r_max``, default the sweep's
            largest r; ``r``, ``y_max``, ``title``, ``figure``, ``figsize``, ...).

        Returns
        -------
        qcsep.plots.FrequencyResponseFigure
            Its solid curve is this sweep; an ``update`` of the car sweeps the new car.

        Examples
        --------
        >>> import qcsep
        >>> sweep = qcsep.frequency_sweep(qcsep.Suspension(6, 4, 0.4), [3.0, 5.0, 6.0])
        >>> fig = sweep.plot()
        >>> fig.sweep is sweep, fig.artists["nonlinear"].get_xdata().tolist()
        (True, [3.0, 5.0, 6.0])
        """
        return _figures().figure_of_sweep(self, **kwargs)


class PlotsResponse:
    """:meth:`plot` for :class:`qcsep.Response`."""

    def plot(self, **kwargs: Any) -> Any:
        """Draw this response: :class:`qcsep.plots.TimeResponseFigure` of its arrays (nothing simulated again).

        Parameters
        ----------
        **kwargs
            ``title``, ``figure``, ``figsize`` of :func:`qcsep.plots.time_response_figure`.

        Returns
        -------
        qcsep.plots.TimeResponseFigure

        Examples
        --------
        >>> import qcsep
        >>> resp = qcsep.simulate(qcsep.Suspension(6, 4, 0.4), r=6.0, periods=2)
        >>> bool((resp.plot().artists["xt"].get_ydata() == resp.xt).all())
        True
        """
        return _figures().figure_of_response(self, **kwargs)


class PlotsSteadyState:
    """:meth:`plot` for :class:`qcsep.SteadyState`."""

    def plot(self, periods: float | None = None, **kwargs: Any) -> Any:
        """Draw this steady state: :class:`qcsep.plots.TimeResponseFigure` of its orbit, from its ``state``.

        The orbit is not searched again (no :func:`qcsep.steady_state` call): ``periods`` forcing
        periods are simulated from the stored state, which lies on the orbit when ``converged``.

        Parameters
        ----------
        periods : float, optional
            Window in forcing periods, > 0; default 4, or the orbit's period multiple if longer.
        **kwargs
            ``samples_per_period``, ``title``, ``figure``, ``figsize`` of :func:`qcsep.plots.time_response_figure`.

        Returns
        -------
        qcsep.plots.TimeResponseFigure

        Examples
        --------
        >>> import qcsep
        >>> steady = qcsep.steady_state(qcsep.Suspension(6, 4, 0.4), 6.0)
        >>> fig = steady.plot()
        >>> fig.history.steady is steady, fig.min_tire_force()
        (True, 0.0)
        """
        return _figures().figure_of_steady_state(self, periods, **kwargs)


class PlotsRoadResponse:
    """:meth:`plot` for :class:`qcsep.RoadResponse`."""

    def plot(self, window_m: float = 60.0, **kwargs: Any) -> Any:
        """Draw this drive: :class:`qcsep.plots.RoadDriveFigure` of its arrays (nothing simulated again).

        Parameters
        ----------
        window_m : float, default 60
            Stretch drawn after the start-up transient, m, > 0 (at most the road's length).
        **kwargs
            ``figure``, ``figsize`` of :func:`qcsep.plots.road_drive_figure`.

        Returns
        -------
        qcsep.plots.RoadDriveFigure

        Examples
        --------
        >>> import qcsep
        >>> drive = qcsep.simulate_road(qcsep.preset("sedan"), qcsep.iso8608_profile("E", 200.0, seed=1), speed_kmh=80.0)
        >>> fig = drive.plot(window_m=40.0)
        >>> fig.data.response is drive, fig.data.road_class
        (True, None)
        """
        return _figures().figure_of_road_response(self, window_m=window_m, **kwargs)
