"""Memory of one atlas block per cell: the number behind qcsep.atlas.WORK_BYTES_PER_CELL.

atlas() and atlas_to_zarr() refuse, before allocating anything, a grid whose memory would not fit;
for the blocks in flight they count WORK_BYTES_PER_CELL bytes per cell. Measured here with
tracemalloc (numpy reports its buffers to it) in one process: the peak of
``_compute_block`` followed by pickling its result (what a pool worker does), for two blocks of
the same 4 rows with 200 and 800 r values at (eps, xi) = (8, 0.3), after a warm-up block (kernels
loaded, caches filled). The difference of the two peaks over the difference of their cells is the
memory per cell; what does not grow with the cells (per-row state, caches) drops out.

Target (exit status 1 if missed): the measured bytes per cell <= WORK_BYTES_PER_CELL, and the
stored variables (62 bytes per cell) below it.

Run: ``make bench`` or ``.venv/bin/python bench/bench_atlas_memory.py``.
"""

from __future__ import annotations

import gc
import importlib
import pickle
import sys
import tracemalloc

import numpy as np

atlas_module = importlib.import_module("qcsep.atlas")
ALPHA = np.array([2.0, 2.5, 3.0, 3.5])
SIZES = (200, 800)


def peak_bytes(n_r: int) -> tuple[int, int]:
    r = np.linspace(0.3, 3.0, n_r)
    gc.collect()
    tracemalloc.start()
    try:
        block = atlas_module._compute_block(8.0, 0.3, ALPHA, r, 1.0)
        blob = pickle.dumps(block)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    stored = sum(v.nbytes for v in block.values())
    del blob
    return peak, stored


def main() -> int:
    atlas_module._compute_block(8.0, 0.3, ALPHA, np.linspace(0.3, 3.0, 50), 1.0)  # warm-up
    (peak_small, _), (peak_large, stored) = peak_bytes(SIZES[0]), peak_bytes(SIZES[1])
    cells = ALPHA.size * (SIZES[1] - SIZES[0])
    per_cell = (peak_large - peak_small) / cells
    stored_per_cell = stored / (ALPHA.size * SIZES[1])
    limit = atlas_module.WORK_BYTES_PER_CELL
    print(f"peaks {peak_small} B ({ALPHA.size} x {SIZES[0]}) and {peak_large} B ({ALPHA.size} x {SIZES[1]}): "
          f"{per_cell:.0f} bytes per cell, of which {stored_per_cell:.0f} stored; WORK_BYTES_PER_CELL = {limit}")
    ok = stored_per_cell < per_cell <= limit
    print("target met" if ok else "TARGET MISSED: raise WORK_BYTES_PER_CELL to what is measured")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
