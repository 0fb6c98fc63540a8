"""Compile qcsep's numba kernels once, into qcsep/switching/__pycache__, so no user waits for it later.

The switching propagator is compiled by numba with ``cache=True``: the first call in a fresh
checkout compiles every kernel, later processes load the compiled code in a fraction of a second.
Measured on a 2-core machine: 110.6 s of CPU before the one switching engine's certificates, 170 s
with them, 260-380 s with the suspension parts and the step's helpers inlined into the propagator's
one loop (the machine's speed moves by a third between runs). ``make lab``, ``make test`` and Binder's ``postBuild``
run this script right after installing, so that wait happens at install time, not in the first
notebook cell a student runs (or inside a timed test).

Run: ``python tools/compile_kernels.py`` (prints the CPU time it took).
"""

import time

import numpy as np

import qcsep


def main() -> None:
    start = time.process_time()
    car = qcsep.Suspension(6.0, 4.0, 0.4)
    # Each public path through the compiled code once: a record, a steady state (Newton shooting
    # with monodromy), a sweep, Poincare samples and an attractor search (Lyapunov sums).
    qcsep.simulate(car, 6.0, periods=2)
    qcsep.steady_state(car, 6.0)
    qcsep.frequency_sweep(car, [5.0, 6.0], progress=False)
    qcsep.poincare_samples(car, [6.0], transient=2, samples=2, progress=False)
    qcsep.attractors(qcsep.Suspension(3.0, 8.0, 0.08), 1.0)
    try:  # the atlas's row engine; needs the optional atlas extra (xarray, dask, zarr)
        qcsep.atlas([3.0, 4.0], np.linspace(0.5, 6.0, 4), eps=4.0, xi=0.2, workers=1, progress=False)
    except ImportError:
        pass  # without the extra the core kernels are compiled all the same
    print(f"qcsep kernels compiled (or loaded from cache) in {time.process_time() - start:.1f} s CPU")


if __name__ == "__main__":
    main()
