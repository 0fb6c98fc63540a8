"""The ``ds.qcsep`` accessor of an atlas Dataset (xarray's accessor pattern): ``plot()`` and ``boundary()``.

Importing this module registers the accessor; :func:`qcsep.atlas` and :func:`qcsep.atlas_to_zarr`
import it, so any Dataset is ``ds.qcsep``-ready once an atlas was computed. A Dataset opened from a
store (``xarray.open_zarr``) in a fresh session needs ``import qcsep.atlas.accessor`` first.
Any ``.sel`` / ``.isel`` slice of an atlas works: a dimension selected away comes back as one of length 1.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np
import xarray

from qcsep.atlas.store import DIMS

__all__ = ["AtlasAccessor", "as_atlas", "BOUNDARY_SOURCES"]

#: What :meth:`AtlasAccessor.boundary` reads: the linear model or one of the two sweeps.
BOUNDARY_SOURCES = ("up", "down", "linear")


def as_atlas(ds: xarray.Dataset) -> xarray.Dataset:
    """``ds`` with all four atlas dimensions ``("eps", "xi", "alpha", "r")``, in that order.

    A ``.sel(eps=8)`` or ``.isel(alpha=0)`` turns a dimension into a scalar coordinate; it is made a
    dimension of length 1 again, so code written for a whole atlas reads any slice.

    Parameters
    ----------
    ds : xarray.Dataset
        A :func:`qcsep.atlas` result or a slice of one.

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    ValueError
        When ``ds`` lacks one of the coordinates eps, xi, alpha, r.

    Examples
    --------
    >>> import qcsep
    >>> ds = qcsep.atlas(alpha=[2.0, 3.0], r=[0.5, 1.0], eps=8, xi=0.08, progress=False, workers=1)
    >>> as_atlas(ds.sel(eps=8, xi=0.08).isel(alpha=0)).up_max_xt.shape
    (1, 1, 1, 2)
    """
    if not isinstance(ds, xarray.Dataset):
        raise TypeError(f"ds must be an xarray.Dataset of qcsep.atlas; got {type(ds).__name__}")
    missing = [name for name in DIMS if name not in ds.coords]
    if missing:
        raise ValueError(f"ds must be a qcsep.atlas Dataset (or a slice of one); it lacks the coordinates {missing}")
    for name in DIMS:
        if name not in ds.dims:
            ds = ds.expand_dims(name)
    return ds.transpose(*DIMS, ...)


@xarray.register_dataset_accessor("qcsep")
class AtlasAccessor:
    """``ds.qcsep``: the atlas figure and the separation boundary of an atlas Dataset (or any slice of one)."""

    def __init__(self, ds: xarray.Dataset):
        self._ds = ds

    def plot(self, eps: float | None = None, xi: float | None = None, **kwargs: Any):
        """The atlas figure (:func:`qcsep.plots.atlas_figure`) drawn from this Dataset.

        Parameters
        ----------
        eps, xi : float, optional
            The slice drawn; default the Dataset's first.
        **kwargs
            ``workers``, ``figure``, ``figsize`` of :func:`qcsep.plots.atlas_figure`.

        Returns
        -------
        qcsep.plots.AtlasFigure

        Examples
        --------
        >>> import qcsep
        >>> import numpy as np
        >>> ds = qcsep.atlas(alpha=3.0, r=np.arange(0.3, 0.64, 0.04), eps=8, xi=0.08, progress=False, workers=1)
        >>> [round(r, 2) for _, r in ds.qcsep.plot().bistable_cells()]  # as atlas_figure computes it
        [0.38, 0.42, 0.46, 0.5, 0.54, 0.58]
        """
        # The presentation layer (matplotlib) is loaded on first use, and by name: the model does not import it.
        return importlib.import_module("qcsep.plots.atlas_map").atlas_figure(eps, xi, dataset=self._ds, **kwargs)

    def boundary(self, source: str = "up") -> xarray.DataArray:
        """The separation boundary on the atlas grid: per (eps, xi, alpha), the lowest r where the wheel leaves the road.

        Parameters
        ----------
        source : {"up", "down", "linear"}, default "up"
            ``"up"`` / ``"down"``: the first r of the grid whose steady state of that sweep flies
            (``*_flight_fraction > 0``); ``"linear"``: the first r the linear model separates at
            (``linear_separated``, eq. 5: the grid's view of the paper's first separation point).

        Returns
        -------
        xarray.DataArray
            Dimensions ``("eps", "xi", "alpha")``, in units of r; NaN where the wheel never leaves
            the road on the grid.

        Examples
        --------
        >>> import qcsep
        >>> ds = qcsep.atlas(alpha=6.0, r=[3.0, 4.0, 4.5, 6.0], eps=4, xi=0.4, progress=False, workers=1)
        >>> float(ds.qcsep.boundary("linear").squeeze())  # the first separation point is r = 4.39574
        4.5
        """
        if not isinstance(source, str) or source not in BOUNDARY_SOURCES:
            raise ValueError(f"source must be one of {BOUNDARY_SOURCES}; got {source!r}")
        ds = as_atlas(self._ds)
        off = ds["linear_separated"] if source == "linear" else ds[f"{source}_flight_fraction"] > 0.0
        r = ds["r"].values
        first = off.argmax("r")  # the first True along r (0 where there is none: masked below)
        values = np.where(off.any("r").values, r[first.values], np.nan)
        out = xarray.DataArray(values, dims=DIMS[:3], coords={name: ds[name] for name in DIMS[:3]}, name=f"{source}_separation_r")
        out.attrs["long_name"] = f"lowest r of the grid at which the wheel leaves the road ({source})"
        return out
