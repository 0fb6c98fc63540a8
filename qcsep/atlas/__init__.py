"""The nonlinear separation atlas: steady states of the switching car over (eps, xi, alpha, r), on a local pool or Dask.

``xarray``, ``dask`` and ``zarr`` (the ``atlas`` extra) load when an atlas is computed or opened, not here.
A Dataset opened from a store in a fresh session needs ``import qcsep.atlas.accessor`` for ``ds.qcsep``.
"""

from qcsep.atlas.compute import BISTABLE_RTOL, DEFAULT_CHUNK, DIMS, KINDS, MAX_AXIS_VALUES, WORK_BYTES_PER_CELL, atlas, atlas_to_zarr

__all__ = ["atlas", "atlas_to_zarr", "BISTABLE_RTOL", "DEFAULT_CHUNK", "DIMS", "KINDS", "MAX_AXIS_VALUES", "WORK_BYTES_PER_CELL"]
