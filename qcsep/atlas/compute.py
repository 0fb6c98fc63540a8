"""The nonlinear separation atlas: steady states of the switching car over (eps, xi, alpha, r).

The paper's separation boundary (eq. 5, Figs. 4-6) is the *linear* limit: where the in-contact
solution first needs the tire to pull. :func:`atlas` maps what the switching car (eqs. 1-3,
:mod:`qcsep.switching.responses`) really does on a grid of designs and frequency ratios: for every
(eps, xi, alpha) a sweep up and a sweep down in r, each steady state continued from the
previous r (:func:`qcsep.frequency_sweep`), so coexisting responses show up as a ``bistable``
band where the two sweeps land on different orbits.

How it runs
-----------
One task is a block of whole r-rows (a few alpha values at one (eps, xi)): the continuation
along r stays inside a task, so the numbers do not depend on where a task runs.

* ``client=None`` (default): no server. The tasks go to a pool of local processes, one per
  core (``workers=`` sets how many; ``workers=1`` computes in this process). The pool is
  started on first use and kept for later calls. Threads would not help: much of the work
  is still Python (the scalar path of the cells the row engine hands over). As with every
  process pool, a *script* that calls :func:`atlas` must do so under ``if __name__ == "__main__":``.
* ``client=dask.distributed.Client(...)``: the same tasks go to the cluster's workers with
  ``client.map``; the results are identical to the local ones (same tasks, same code).
* Memory is estimated before anything is allocated: :func:`atlas` keeps the whole grid (62
  bytes per cell), :func:`atlas_to_zarr` only the blocks being computed (about
  ``WORK_BYTES_PER_CELL`` per cell of a block, one block per local worker). What will not fit
  is refused with how much it needs and how to run it instead; an axis holds at most
  ``MAX_AXIS_VALUES`` values.
* A local worker ends as soon as its caller does (killed, out of memory): no block is computed
  for nobody.

Running on a cluster
--------------------
Any Dask deployment works; qcsep (with its ``atlas`` extra) must be installed on the workers.
On an HPC system with a batch scheduler, `dask-jobqueue <https://jobqueue.dask.org>`_ starts
the workers as batch jobs::

    from dask_jobqueue import SLURMCluster        # or PBSCluster, SGECluster, ...
    from dask.distributed import Client
    import numpy as np, qcsep

    cluster = SLURMCluster(cores=32, processes=32, memory="64GB", walltime="04:00:00")
    cluster.scale(jobs=10)                        # 320 worker processes
    client = Client(cluster)
    qcsep.atlas_to_zarr("atlas.zarr", alpha=np.linspace(1, 10, 200), r=np.linspace(0.1, 10, 400),
                        eps=np.linspace(2, 20, 50), xi=np.linspace(0.01, 0.4, 20), client=client)

or, with a scheduler already running (``dask scheduler`` on one host, ``dask worker
tcp://host:8786 --nworkers auto --nthreads 1`` on the others: one single-threaded process per
core, as the work is Python-bound)::

    python -m qcsep atlas --alpha 1:10:200 --r 0.1:10:400 --eps 2:20:50 --xi 0.01:0.4:20 \\
        --out atlas.zarr --scheduler tcp://host:8786

:func:`atlas_to_zarr` writes each block to the store from the client as soon as it arrives
(the workers need no shared file system) and marks its rows in ``row_complete`` only after the
block's data are written, so a killed run loses at most the blocks in flight; calling it again
with the same grid resumes (finished blocks are skipped). A worker that dies mid-run has its
tasks retried by Dask.

This module needs the optional dependencies ``pip install "qcsep[atlas]"`` (xarray, dask,
zarr); ``import qcsep`` works without them.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from qcsep.atlas import store as _atlas_store
from qcsep.atlas.execution import check_execution, check_memory, run_blocks
from qcsep._validate import NONLINEAR_R_MAX, check_instance, check_integer, check_parameter, check_parameter_array, check_real_array
from qcsep.switching.attractors import attractors as find_attractors
from qcsep.dimensional import QuarterCar, frequency_ratio
from qcsep.linear import is_separated, relative_amplitude
from qcsep.suspension import Suspension

if TYPE_CHECKING:  # pragma: no cover
    import xarray

__all__ = ["atlas", "atlas_to_zarr", "BISTABLE_RTOL", "DIMS", "KINDS"]

#: Dimensions of every atlas, in this order (scalar inputs become length-1 dimensions).
DIMS = _atlas_store.DIMS
#: Up and down steady states are different orbits (``bistable``) when their max Xt differ by more than this,
#: relative to max(1, |max Xt|): far above the sweeps' tolerance (1e-10).
BISTABLE_RTOL = 1e-6
#: Largest default number of alpha values (r-rows) per task; smaller alpha axes make about 4 tasks per (eps, xi),
#: so small atlases use every core while a task still batches rows (advanced together: cheaper per steady state).
#: It depends on the grid only, never on the machine, so a cluster and a laptop compute the same blocks.
DEFAULT_CHUNK = 16
#: The ``up_kind`` / ``down_kind`` codes: ``KINDS[code]`` is the :attr:`qcsep.Sweep.kind` of the
#: cell (int8; -1 only in a store's blocks not yet written).
KINDS = ("periodic", "quasi-periodic", "chaotic", "unconverged")
_KIND_CODE = {kind: code for code, kind in enumerate(KINDS)}
#: Most values of one axis. Each r value is a steady state per row and sweep (1-30 ms), so a
#: million is already hours per row; the limit keeps a typo (``0.1:10:1000000000``) from
#: allocating gigabytes for the axis alone.
MAX_AXIS_VALUES = 1_000_000
#: Peak memory per cell of a block while it is computed and pickled for its caller, in bytes,
#: the stored variables included: the r paths of both sweeps, the row engine's results, the
#: block and its pickle. Measured with tracemalloc: 223 bytes per cell more from a block of 4 x 800
#: than from one of 4 x 200 at (eps, xi) = (8, 0.3); rounded up.
WORK_BYTES_PER_CELL = 250
_KIND_ATTRS = {"flag_values": list(range(len(KINDS))), "flag_meanings": " ".join(k.replace("-", "_") for k in KINDS)}

_EXTRA_HINT = 'qcsep.atlas needs the optional dependencies xarray, dask[distributed] and zarr: pip install "qcsep[atlas]"'

_VARIABLES = {
    # name: (dtype, fill, long name)
    "linear_max_xt": ("f8", math.nan, "y0 |Xt/Y0| of the in-contact linear model (eq. 5)"),
    "linear_separated": ("bool", False, "the linear model needs the tire to pull: y0 |Xt/Y0| > 1 (is_separated)"),
    "up_max_xt": ("f8", math.nan, "max Xt of the steady state, sweep in increasing r"),
    "up_flight_fraction": ("f8", math.nan, "share of the period in flight, sweep in increasing r"),
    "up_period_multiple": ("f8", math.nan, "period in forcing periods (NaN: none found), sweep in increasing r"),
    "up_converged": ("bool", False, "a periodic attracting orbit was found, sweep in increasing r"),
    "up_kind": ("i1", -1, "kind of the steady state (code into KINDS), sweep in increasing r"),
    "down_max_xt": ("f8", math.nan, "max Xt of the steady state, sweep in decreasing r"),
    "down_flight_fraction": ("f8", math.nan, "share of the period in flight, sweep in decreasing r"),
    "down_period_multiple": ("f8", math.nan, "period in forcing periods (NaN: none found), sweep in decreasing r"),
    "down_converged": ("bool", False, "a periodic attracting orbit was found, sweep in decreasing r"),
    "down_kind": ("i1", -1, "kind of the steady state (code into KINDS), sweep in decreasing r"),
    "bistable": ("bool", False, "both sweeps converged to different orbits (max Xt differ by > BISTABLE_RTOL)"),
}
#: Only with ``attractors=True``.
_ATTRACTOR_VARIABLES = {"n_attractors": ("i2", -1, "number of coexisting attractors (len(qcsep.attractors(car, r))); 0 at xi = 0")}
_UNITS = {"linear_max_xt": "static tire deflections", "up_max_xt": "static tire deflections", "down_max_xt": "static tire deflections"}


def _require():
    """Import xarray, check that dask and zarr are installed (their users import them: ~0.7 s), or name the extra."""
    import importlib.util

    try:
        if missing := [name for name in ("dask", "zarr") if importlib.util.find_spec(name) is None]:
            raise ImportError(f"No module named {missing[0]!r}")
        import xarray
    except ImportError as exc:
        raise ImportError(f"{_EXTRA_HINT} ({exc})") from exc
    import qcsep.atlas.accessor  # noqa: F401  (registers ds.qcsep on every Dataset)

    return xarray


# --------------------------------------------------------------------------- the row engine


def _sweep_rows(eps: float, xi: float, alpha: np.ndarray, r: np.ndarray, y0: float, parts: dict | None = None) -> dict[str, np.ndarray]:
    """Up and down sweeps of every row (one alpha, all r); arrays of shape (alpha.size, r.size), r ascending.

    The one seam of the nonlinear work: the batched row engine (:func:`qcsep.switching.lanes.sweep_lanes`)
    advances all 2 alpha.size sweeps (each row up and down) together, one r at a time, with the
    results of ``frequency_sweep(..., "up")`` and ``(..., "down")`` on each row.
    """
    from qcsep.switching.lanes import sweep_lanes

    r = np.sort(np.asarray(r, dtype=float))
    lanes = np.concatenate([alpha, alpha]).astype(float)
    paths = np.concatenate([np.broadcast_to(r, (alpha.size, r.size)), np.broadcast_to(r[::-1], (alpha.size, r.size))])
    res = sweep_lanes(eps, xi, lanes, paths, y0, parts=parts)
    out = {}
    for direction, rows, order in (("up", slice(0, alpha.size), slice(None)), ("down", slice(alpha.size, None), slice(None, None, -1))):
        out[f"{direction}_max_xt"] = res["max_xt"][rows, order].copy()
        out[f"{direction}_flight_fraction"] = res["flight_fraction"][rows, order].copy()
        out[f"{direction}_period_multiple"] = res["period"][rows, order].copy()
        out[f"{direction}_converged"] = res["converged"][rows, order].copy()
        kinds = res["kind"][rows, order]
        out[f"{direction}_kind"] = np.vectorize(_KIND_CODE.__getitem__, otypes=[np.int8])(kinds).reshape(kinds.shape)
    return out


def _count_attractors(eps: float, xi: float, alpha: np.ndarray, r: np.ndarray, y0: float, parts: dict | None = None) -> np.ndarray:
    """len(qcsep.attractors(car, r)) of every cell (default starts and seed); 0 at xi = 0, where nothing attracts."""
    counts = np.zeros((alpha.size, r.size), dtype=np.int16)
    if xi == 0:
        return counts
    for i, a in enumerate(alpha):
        car = Suspension(float(a), eps, xi, y0, **(parts or {}))
        counts[i] = [len(find_attractors(car, float(ri))) for ri in r]
    return counts


def _compute_block(
    eps: float, xi: float, alpha: np.ndarray, r: np.ndarray, y0: float, attractors: bool = False, parts: tuple = ()
) -> dict[str, np.ndarray]:
    """Every atlas variable on one block of rows, shape (alpha.size, r.size). Runs on a worker.

    ``parts``: the suspension parts of every car, as (name, value) pairs; the linear variables stay the
    paper's in-contact model (eq. 5), which the parts do not change below separation except for tyre damping.
    """
    out = _sweep_rows(eps, xi, alpha, r, y0, dict(parts))
    if attractors:
        out["n_attractors"] = _count_attractors(eps, xi, alpha, r, y0, dict(parts))
    out["linear_max_xt"] = np.stack([y0 * relative_amplitude(Suspension(float(a), eps, xi, y0), r) for a in alpha])
    out["linear_separated"] = is_separated(r[None, :], alpha[:, None], eps=eps, xi=xi, y0=y0)
    up, down = out["up_max_xt"], out["down_max_xt"]
    with np.errstate(invalid="ignore"):  # NaN or inf of an unconverged state: compared as not bistable
        differ = np.abs(up - down) > BISTABLE_RTOL * np.maximum(1.0, np.maximum(np.abs(up), np.abs(down)))
    out["bistable"] = out["up_converged"] & out["down_converged"] & differ
    return out


# --------------------------------------------------------------------------- the grid and its tasks

#: The suspension parts an atlas's cars can have (keywords of :class:`qcsep.Suspension`).
PART_NAMES = ("tyre_damping", "bump_stop_gap", "bump_stop_stiffness", "rebound_ratio")


@dataclass(frozen=True)
class _Grid:
    alpha: np.ndarray
    r: np.ndarray
    eps: np.ndarray
    xi: np.ndarray
    y0: float
    chunk: int
    attractors: bool = False
    parts: tuple = ()  # (name, value) pairs of the cars' suspension parts (none: the paper's car)

    @property
    def shape(self) -> tuple[int, int, int, int]:
        return (self.eps.size, self.xi.size, self.alpha.size, self.r.size)

    def tasks(self) -> list[tuple[int, int, int, int]]:
        """(eps index, xi index, first alpha index, end alpha index) of every block."""
        return [
            (ie, ix, a0, min(a0 + self.chunk, self.alpha.size))
            for ie in range(self.eps.size)
            for ix in range(self.xi.size)
            for a0 in range(0, self.alpha.size, self.chunk)
        ]

    def payload(self, task) -> tuple:
        ie, ix, a0, a1 = task
        return (float(self.eps[ie]), float(self.xi[ix]), self.alpha[a0:a1], self.r, self.y0, self.attractors, self.parts)

    @property
    def variables(self) -> dict[str, tuple]:
        return {**_VARIABLES, **(_ATTRACTOR_VARIABLES if self.attractors else {})}


def check_axis(name: str, values) -> np.ndarray:
    """One axis of the grid (``alpha``, ``r``, ``eps``, ``xi`` or ``speed_kmh``) as a checked 1-d float array (also the command line's check)."""
    try:
        size = np.size(values)
    except (ValueError, TypeError):  # ragged: check_real_array says what is wrong
        size = 0
    if size > MAX_AXIS_VALUES:  # before any copy of it is made
        raise ValueError(f"{name} must have at most MAX_AXIS_VALUES = {MAX_AXIS_VALUES} values; got {size}")
    if name == "r":  # the nonlinear model's range (the linear one has no upper bound)
        arr = check_real_array("r", values, lower=0.0, upper=NONLINEAR_R_MAX)
    elif name == "speed_kmh":  # a car's speeds (atlas(car, speed_kmh=...)), turned into r afterwards
        arr = check_real_array(name, values, lower=0.0, inclusive=False, unit="km/h")
    else:
        arr = check_parameter_array(name, values)
    if arr.ndim > 1:
        raise ValueError(f"{name} must be a scalar or a 1-d array; got shape {arr.shape}")
    arr = arr.reshape(-1)
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if name == "r" and arr[0] == 0.0:
        raise ValueError("r must be a finite real number > 0 for a nonlinear steady state; got 0.0")
    steps = np.diff(arr)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        kind = "duplicate" if steps[i] == 0 else "decreasing"
        raise ValueError(f"{name} must be strictly increasing; got {kind} values {arr[i]!r}, {arr[i + 1]!r} at index {i}")
    return arr


def _grid(alpha, r, eps, xi, y0, chunk, attractors=False, parts=None) -> _Grid:
    grid_alpha = check_axis("alpha", alpha)
    if parts is None:
        parts = {}
    if not isinstance(parts, dict):
        raise TypeError(f"parts must be a dict of Suspension part parameters (e.g. dict(tyre_damping=0.02)); got {type(parts).__name__}")
    unknown = sorted(set(parts) - set(PART_NAMES))
    if unknown:
        raise ValueError(f"parts has unknown name(s) {unknown}; allowed: {', '.join(PART_NAMES)}")
    checked = Suspension(1.0, 1.0, 0.0, **parts).parts  # the Suspension's range checks, its messages
    if chunk is None:
        chunk = min(DEFAULT_CHUNK, math.ceil(grid_alpha.size / 4))
    return _Grid(
        alpha=grid_alpha,
        r=check_axis("r", r),
        eps=check_axis("eps", eps),
        xi=check_axis("xi", xi),
        y0=check_parameter("y0", y0),
        chunk=check_integer("chunk", chunk, 1),
        attractors=check_instance("attractors", attractors, bool),
        parts=tuple(sorted(checked.items())),
    )


def _empty_dataset(grid: _Grid, xarray, data: dict) -> xarray.Dataset:
    # The package is imported before any of its modules; reading it here keeps qcsep -> atlas one way.
    version = sys.modules["qcsep"].__version__
    coords = {"eps": grid.eps, "xi": grid.xi, "alpha": grid.alpha, "r": grid.r}
    variables = grid.variables

    def attrs(name):
        return {
            "long_name": variables[name][2],
            **({"units": _UNITS[name]} if name in _UNITS else {}),
            **(_KIND_ATTRS if name.endswith("_kind") else {}),
        }

    ds = xarray.Dataset(
        {name: (DIMS, values, attrs(name)) for name, values in data.items()},
        coords=coords,
        attrs={
            "title": _atlas_store.TITLE,
            "y0": grid.y0,
            "qcsep_version": version,
            "alpha_chunk": grid.chunk,
            "bistable_rtol": BISTABLE_RTOL,
            "kinds": ", ".join(f"{code} = {kind}" for code, kind in enumerate(KINDS)),
            "attractors": int(grid.attractors),
            "parts": ", ".join(f"{name}={value!r}" for name, value in grid.parts),
        },
    )
    for name, text in (("eps", "mass ratio"), ("xi", "damping ratio"), ("alpha", "stiffness ratio"), ("r", "frequency ratio")):
        ds[name].attrs["long_name"] = text
    return ds


def _car_axes(car: QuarterCar, given: dict, speed_kmh, wavelength_m, amplitude_mm) -> tuple[Suspension, np.ndarray, np.ndarray, float]:
    """The car's (alpha, eps, xi, y0), its speeds and their r over a road of one wavelength, and that wavelength."""
    extra = sorted(name for name, value in given.items() if value is not None)
    if extra:
        raise TypeError(f"atlas(car, ...) takes the car's own alpha, eps, xi and y0 and the speeds for r; do not pass {extra}")
    if speed_kmh is None or wavelength_m is None:
        raise TypeError("atlas(car, ...) needs speed_kmh= (a strictly increasing array, km/h) and wavelength_m= (the road's wavelength, m)")
    speeds = check_axis("speed_kmh", speed_kmh)
    suspension = car.nondimensional(amplitude_mm)
    return suspension, speeds, frequency_ratio(speeds, wavelength_m, scales=car.scales), float(wavelength_m)


def atlas(
    alpha,
    r=None,
    *,
    eps=None,
    xi=None,
    y0=None,
    speed_kmh=None,
    wavelength_m: float | None = None,
    amplitude_mm: float | None = None,
    client=None,
    chunk: int | None = None,
    workers: int | None = None,
    progress: bool = True,
    attractors: bool = False,
    parts: dict | None = None,
) -> xarray.Dataset:
    """Nonlinear and linear steady states on the grid eps x xi x alpha x r, or of one real car over road speeds.

    For every (eps, xi, alpha), two frequency sweeps of the switching model along ``r``, each
    steady state continued from the previous r: ``up_*`` in increasing r, equal to
    ``frequency_sweep(car, r, "up")``, and ``down_*`` in decreasing r (stored in increasing r),
    equal to ``frequency_sweep(car, r, "down")``. Where they differ the car is bistable: which
    response it shows depends on its history (hysteresis).

    A designer's call takes a :class:`qcsep.QuarterCar` (SI units) instead: ``atlas(car,
    speed_kmh=..., wavelength_m=..., amplitude_mm=...)`` converts the car to its (alpha, eps, xi)
    and the road amplitude to y0 (:meth:`qcsep.QuarterCar.nondimensional`) and each speed to its
    r = 2 pi v / (wavelength omega_s) (:func:`qcsep.frequency_ratio`); the Dataset is the same, with
    a ``speed_kmh`` coordinate along ``r``.

    Parameters
    ----------
    alpha, r, eps, xi : float or array_like
        Stiffness ratio (> 0), frequency ratio (> 0), mass ratio (> 0), damping ratio (>= 0);
        each a scalar or a strictly increasing 1-d array. Or ``alpha`` a :class:`qcsep.QuarterCar`
        and none of the others.
    y0 : float, default 1.0
        Road amplitude in static tire deflections (> 0); not with a car (``amplitude_mm`` instead).
    speed_kmh : float or array_like
        With a car only: speeds in km/h, > 0, strictly increasing.
    wavelength_m : float
        With a car only: the road's wavelength in m, > 0 (a sinusoidal road y0 cos(2 pi x / wavelength)).
    amplitude_mm : float, optional
        With a car only: the road amplitude in mm (half its peak-to-peak height), > 0; default one
        static tire deflection (Y0 = 1, the paper's choice).
    client : dask.distributed.Client or None
        Run the tasks on this Dask cluster; None runs them in local processes.
    chunk : int, optional
        Alpha values (r-rows) per task, default ``min(DEFAULT_CHUNK, ceil(alpha.size / 4))``.
    workers : int, optional
        Local processes when ``client`` is None (default: one per core; 1 = this process).
    progress : bool, default True
        Show a progress bar (tqdm), counting cells.
    attractors : bool, default False
        Also count the coexisting attractors of every cell (``n_attractors``) with
        :func:`qcsep.attractors` (24 seeded starts each). Costly: 0.1-0.4 s per cell where
        the wheel stays on the road or hops on one orbit, about 1.5 s where it hops at
        higher r (measured at (3, 8, 0.08) on this 2-core machine), against 1-30 ms per
        steady state of the sweeps; that is 100-1000x the rest of the atlas.
    parts : dict, optional
        Suspension parts of every car of the grid, keywords of :class:`qcsep.Suspension`
        (``tyre_damping``, ``bump_stop_gap``, ``bump_stop_stiffness``, ``rebound_ratio``); the sweeps
        take them exactly, the linear variables stay the paper's eq. (5). A :class:`qcsep.QuarterCar`
        brings its own. Stored in the ``parts`` attribute ("" for the paper's car).

    Returns
    -------
    xarray.Dataset
        Dimensions ``("eps", "xi", "alpha", "r")`` with the inputs as coordinates; attrs
        ``y0`` and ``qcsep_version``. Variables (all of that shape): ``linear_max_xt`` (y0
        |Xt/Y0|, eq. 5), ``linear_separated`` (:func:`qcsep.is_separated`); ``up_max_xt``,
        ``up_flight_fraction``, ``up_period_multiple`` (forcing periods, NaN where none was found),
        ``up_converged``, ``up_kind`` (int8 code of :attr:`qcsep.Sweep.kind`: ``KINDS[code]``,
        0 periodic, 1 quasi-periodic, 2 chaotic, 3 unconverged; also in the attrs
        ``flag_values`` / ``flag_meanings`` of the variable and ``kinds`` of the dataset); the
        same with ``down_``; ``bistable`` (both converged, max Xt differ by more than
        ``BISTABLE_RTOL``); with ``attractors=True`` also ``n_attractors`` (int16,
        ``len(qcsep.attractors(car, r))``, 0 at xi = 0 where nothing attracts).

    Raises
    ------
    ImportError
        Without the optional dependencies (``pip install "qcsep[atlas]"``).
    ValueError
        For a bad argument (the message names it), or a grid whose memory would not fit: the
        message says how much it needs and to use :func:`atlas_to_zarr` (block by block) or a
        cluster instead.

    Notes
    -----
    The steady states are those of :func:`qcsep.frequency_sweep` and share its limits:
    its ``converged``, ``period`` and ``kind`` labels are what the sweep reports. A sweep sees at
    most two of the responses of a cell (one per direction); ``n_attractors`` counts those the
    motion from 24 spread starts settles on.

    Examples
    --------
    >>> ds = atlas(alpha=3, r=[0.3, 0.45, 0.5, 0.55, 0.6, 0.7], eps=8, xi=0.08, progress=False)
    >>> dict(ds.sizes)
    {'eps': 1, 'xi': 1, 'alpha': 1, 'r': 6}
    >>> # Swept up the wheel stays on the road, swept down it hops. A sweep follows the motion from
    >>> # the previous r, so a step too coarse (0.7 -> 0.45 at once) can leave the hopping branch.
    >>> at = ds.sel(r=0.45).squeeze()
    >>> round(float(at.up_max_xt), 3), round(float(at.down_max_xt), 3), bool(at.bistable)
    (0.33, 12.122, True)
    >>> from qcsep import preset  # a sedan over a 10 m wave of 10 mm: r = 2 pi v / (10 m * 8 rad/s)
    >>> road = atlas(preset("sedan"), speed_kmh=[36, 72, 144], wavelength_m=10.0, amplitude_mm=10.0, progress=False)
    >>> road.r.values.round(4).tolist(), road.speed_kmh.values.tolist(), road.up_flight_fraction.values.ravel().round(2).tolist()
    ([0.7854, 1.5708, 3.1416], [36.0, 72.0, 144.0], [0.0, 0.0, 0.0])
    """
    xarray = _require()
    speeds = None
    if isinstance(alpha, QuarterCar):
        car, given = alpha, dict(r=r, eps=eps, xi=xi, y0=y0)
        susp, speeds, r, wavelength = _car_axes(car, given, speed_kmh, wavelength_m, amplitude_mm)
        alpha, eps, xi, y0 = susp.alpha, susp.eps, susp.xi, susp.y0
        if parts is not None:
            raise TypeError("atlas(car, ...) takes the car's own parts (QuarterCar(..., ct_n_s_per_m=...)); do not pass parts")
        parts = susp.parts
    else:
        road = dict(speed_kmh=speed_kmh, wavelength_m=wavelength_m, amplitude_mm=amplitude_mm)
        extra = sorted(name for name, value in road.items() if value is not None)
        if extra:
            raise TypeError(f"{extra} go with a QuarterCar as the first argument (atlas(car, speed_kmh=..., ...)); here r, eps, xi, y0 set the grid")
        missing = [name for name, value in (("r", r), ("eps", eps), ("xi", xi)) if value is None]
        if missing:
            raise TypeError(f"atlas() needs {missing} (or a QuarterCar as the first argument and speed_kmh=, wavelength_m=)")
        y0 = 1.0 if y0 is None else y0
    grid = _grid(alpha, r, eps, xi, y0, chunk, attractors, parts)
    workers = check_execution(client, workers, progress)
    check_memory(grid, workers, client, True, WORK_BYTES_PER_CELL)
    data = {name: np.full(grid.shape, fill, dtype=dtype) for name, (dtype, fill, _) in grid.variables.items()}
    for (ie, ix, a0, a1), block in run_blocks(_compute_block, grid, grid.tasks(), client, workers, progress):
        for name, values in block.items():
            data[name][ie, ix, a0:a1] = values
    ds = _empty_dataset(grid, xarray, data)
    if speeds is not None:  # the designer's axis beside r, and the road it was converted with
        ds = ds.assign_coords(speed_kmh=("r", speeds, {"long_name": "driving speed", "units": "km/h"}))
        ds.attrs.update(car=str(car), wavelength_m=wavelength, amplitude_mm=float(grid.y0 * car.scales.delta_mm))
    return ds


# --------------------------------------------------------------------------- storage


def atlas_to_zarr(
    store,
    alpha,
    *,
    r,
    eps,
    xi,
    y0=1.0,
    client=None,
    chunk: int | None = None,
    workers: int | None = None,
    progress: bool = True,
    attractors: bool = False,
    parts: dict | None = None,
) -> xarray.Dataset:
    """Compute :func:`atlas` block by block into a zarr store; resume a partly written one.

    Each block's variables are written as soon as it is computed, then its rows are marked in
    the extra variable ``row_complete`` (dims eps, xi, alpha). Called again on a store of the
    same grid, only the blocks not yet complete are computed. A store of a different grid is
    refused rather than overwritten.

    Parameters
    ----------
    store : str or os.PathLike or zarr store
        Where to write (a directory ``*.zarr`` for a path), in zarr format 2 with consolidated
        metadata.
    alpha, r, eps, xi, y0, client, chunk, workers, progress, attractors, parts
        As in :func:`atlas`; ``chunk`` is also the zarr chunk along alpha. On resume it
        defaults to the store's; ``attractors`` must be the store's.

    Returns
    -------
    xarray.Dataset
        The store, opened lazily (:func:`xarray.open_zarr`).

    Raises
    ------
    ValueError
        For a bad argument (the message names it); a ``store`` path that is empty, the current
        folder or one above it, a file, a symlink to nothing, or a folder holding anything but
        a qcsep atlas (nothing there is touched: a new store is built under a temporary name
        and renamed into place); a damaged store (the message says so and how to start over);
        a block whose memory would not fit.

    Examples
    --------
    >>> import tempfile, xarray
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     ds = atlas_to_zarr(tmp + "/a.zarr", alpha=[2, 3], r=[0.3, 0.45], eps=8, xi=0.08, progress=False)
    ...     dict(ds.sizes), bool(ds.row_complete.all())
    ({'eps': 1, 'xi': 1, 'alpha': 2, 'r': 2}, True)
    """
    xarray = _require()
    import dask.array

    store = _atlas_store.check_store(store)
    existing = _atlas_store.open_existing(xarray, store, _VARIABLES)
    if chunk is None and existing is not None:
        chunk = int(existing.attrs.get("alpha_chunk", DEFAULT_CHUNK))
    grid = _grid(alpha, r, eps, xi, y0, chunk, attractors, parts)
    workers = check_execution(client, workers, progress)
    check_memory(grid, workers, client, False, WORK_BYTES_PER_CELL)
    if existing is None:
        chunks = (1, 1, grid.chunk, grid.r.size)
        template = _empty_dataset(
            grid, xarray, {name: dask.array.full(grid.shape, fill, dtype=dtype, chunks=chunks) for name, (dtype, fill, _) in grid.variables.items()}
        )
        template["row_complete"] = (
            DIMS[:3],
            dask.array.zeros(grid.shape[:3], dtype=bool, chunks=chunks[:3]),
            {"long_name": "the row's variables are written (a resumed run skips complete blocks)"},
        )
        _atlas_store.create_store(store, template)
        done = np.zeros(grid.shape[:3], dtype=bool)
    else:
        _atlas_store.check_same_grid(existing, grid, store)
        done = _atlas_store.read_store(store, "row_complete", lambda: existing["row_complete"].values)
        if done.shape != grid.shape[:3] or done.dtype != bool:
            raise _atlas_store.damaged(store, f"row_complete has shape {done.shape} and dtype {done.dtype}, not {grid.shape[:3]} bool")
    todo = [t for t in grid.tasks() if not done[t[0], t[1], t[2] : t[3]].all()]
    for (ie, ix, a0, a1), block in run_blocks(_compute_block, grid, todo, client, workers, progress):
        region = {"eps": slice(ie, ie + 1), "xi": slice(ix, ix + 1), "alpha": slice(a0, a1), "r": slice(None)}
        part = xarray.Dataset({name: (DIMS, values[None, None]) for name, values in block.items()})
        part.to_zarr(store, region=region)
        # Marked only after the data are in the store: a crash in between recomputes the block.
        flag = xarray.Dataset({"row_complete": (DIMS[:3], np.ones((1, 1, a1 - a0), dtype=bool))})
        flag.to_zarr(store, region={k: region[k] for k in DIMS[:3]})
    return xarray.open_zarr(store)
