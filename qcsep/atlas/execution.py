"""How the atlas's blocks are computed: a kept local process pool (workers that die with their caller) or a Dask
cluster, and how much memory the machine can still give.

Used by :mod:`qcsep.atlas` only; it knows nothing of the model, it runs the function it is given on each block.
"""

from __future__ import annotations

import atexit
import concurrent.futures
import concurrent.futures.process
import math
import multiprocessing
import os
from collections.abc import Iterator

import numpy as np

from qcsep._progress import progress_bar
from qcsep._validate import check_instance, check_integer
from qcsep.atlas.store import DIMS

_POOL: concurrent.futures.ProcessPoolExecutor | None = None
_POOL_WORKERS = 0


def shutdown_pool() -> None:
    global _POOL
    if _POOL is not None:
        _POOL.shutdown(wait=True, cancel_futures=True)
        _POOL = None


# Before the interpreter tears modules down (a pool collected later prints a traceback on 3.11).
atexit.register(shutdown_pool)


def local_pool(workers: int) -> concurrent.futures.ProcessPoolExecutor:
    """The module's process pool, started on first use and kept (its start-up imports numpy and qcsep)."""
    global _POOL, _POOL_WORKERS
    # A pool whose worker died (killed, out of memory) cannot take tasks any more: replace it.
    if _POOL is None or _POOL_WORKERS != workers or getattr(_POOL, "_broken", False):
        shutdown_pool()
        # forkserver (spawn elsewhere): no fork of a process that runs threads (Jupyter, zarr's event loop).
        methods = multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
        _POOL = concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=die_with_parent, initargs=(os.getpid(),))
        _POOL_WORKERS = workers
    return _POOL


def die_with_parent(caller_pid: int) -> None:
    """Pool worker initializer: end this worker as soon as the process that started the pool is gone.

    Without it a killed caller (SIGKILL, out of memory) left its workers computing blocks for
    nobody. ``PR_SET_PDEATHSIG`` cannot do it: a worker's parent is the forkserver, which every
    worker keeps alive (each holds the pipe whose end tells the forkserver that its clients are
    gone). So a thread of the worker waits on the caller itself: on a pidfd (Linux >= 5.3), which
    becomes readable when the caller exits, else by asking every half second whether it still
    exists. The computation releases the GIL in the compiled kernels and every few milliseconds
    in Python, so the thread's exit is prompt. With the workers gone the forkserver and the
    resource tracker see their pipes close and exit too.
    """
    import threading

    def watch() -> None:
        try:
            pidfd = os.pidfd_open(caller_pid)
        except (AttributeError, OSError):  # not Linux, an old kernel, or the caller already gone
            pidfd = None
        if pidfd is not None:
            import select

            select.select([pidfd], [], [])
        else:
            import time

            while True:
                try:
                    os.kill(caller_pid, 0)
                except ProcessLookupError:
                    break
                except PermissionError:  # the number now belongs to another user's process
                    break
                time.sleep(0.5)
        os._exit(1)  # the whole worker, at once: its block has no taker

    threading.Thread(target=watch, name="qcsep-atlas-watch-caller", daemon=True).start()


def stop_workers_now() -> None:
    """After Ctrl-C: end the pool's workers at once (their blocks are not written; a resumed run recomputes them).

    ``shutdown`` alone would wait for every running block to finish.
    """
    global _POOL
    pool, _POOL = _POOL, None
    if pool is None:
        return
    terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
    if terminate is not None:
        terminate()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def run_blocks(compute, grid, tasks, client, workers: int | None, progress: bool) -> Iterator[tuple[tuple, dict]]:
    """Yield (task, ``compute(*grid.payload(task))``) in completion order, locally or on a Dask cluster."""
    if not tasks:
        return
    # The atlas's progress is a bool (a long computation: True shows the bar at once).
    bar = progress_bar(total=sum(a1 - a0 for _, _, a0, a1 in tasks) * grid.r.size, unit="cell", desc="atlas", progress=bool(progress))
    try:
        if client is not None:
            from distributed import as_completed

            futures = client.map(compute, *zip(*(grid.payload(t) for t in tasks)), pure=False)
            index = {f.key: t for f, t in zip(futures, tasks)}
            for future, result in as_completed(futures, with_results=True):
                task = index[future.key]
                bar.update((task[3] - task[2]) * grid.r.size)
                yield task, result
            return
        workers = (os.cpu_count() or 1) if workers is None else workers
        if workers == 1 or len(tasks) == 1:
            for task in tasks:
                result = compute(*grid.payload(task))
                bar.update((task[3] - task[2]) * grid.r.size)
                yield task, result
            return
        pool = local_pool(workers)
        futures = {pool.submit(compute, *grid.payload(t)): t for t in tasks}
        try:
            for future in concurrent.futures.as_completed(futures):
                # Dropped once taken: a finished future holds its block, and the caller keeps only
                # what it needs (atlas_to_zarr writes each block and lets it go).
                task = futures.pop(future)
                try:
                    result = future.result()
                except concurrent.futures.process.BrokenProcessPool:
                    shutdown_pool()  # a worker died (killed, out of memory): the next call starts a new pool
                    raise
                del future
                bar.update((task[3] - task[2]) * grid.r.size)
                yield task, result
        except (KeyboardInterrupt, GeneratorExit):
            # Ctrl-C here, or the caller stopped taking blocks (Ctrl-C or an error while writing
            # one): the running blocks have no taker, and waiting for them would hold up the exit.
            stop_workers_now()
            raise
        finally:
            for future in futures:
                future.cancel()
    finally:
        bar.close()


def gigabytes(n: float) -> str:
    return f"{n / 1e9:.3g} GB"


def available_memory_bytes() -> float | None:
    """Memory this process can still allocate, as far as the system says (None where it does not).

    The least of: the system's available memory (Linux ``MemAvailable``), the cgroup's limit less
    its use (a container), and the process's own address-space and data limits (``ulimit -v`` /
    ``-d``) less what it uses.
    """
    limits = []
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    limits.append(int(line.split()[1]) * 1024)
    except OSError:
        try:
            limits.append(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
        except (ValueError, OSError, AttributeError):
            pass
    try:
        with open("/sys/fs/cgroup/memory.max") as cap, open("/sys/fs/cgroup/memory.current") as used:
            text = cap.read().strip()
            if text != "max":
                limits.append(int(text) - int(used.read()))
    except (OSError, ValueError):
        pass
    try:
        import resource

        status = {}
        with open("/proc/self/status") as lines:
            for line in lines:
                key, _, value = line.partition(":")
                if key in ("VmSize", "VmData"):
                    status[key] = int(value.split()[0]) * 1024
        for limit, key in ((resource.RLIMIT_AS, "VmSize"), (resource.RLIMIT_DATA, "VmData")):
            soft = resource.getrlimit(limit)[0]
            if soft != resource.RLIM_INFINITY and key in status:
                limits.append(soft - status[key])
    except (ImportError, OSError, ValueError):
        pass
    return float(max(0, min(limits))) if limits else None


def check_execution(client, workers, progress):
    """``workers`` checked (or None); ``client`` a dask.distributed.Client or None; ``progress`` a bool."""
    if client is not None:
        from distributed import Client

        check_instance("client", client, Client, "a dask.distributed.Client, or None for local processes")
    if workers is not None:
        workers = check_integer("workers", workers, 1)
    check_instance("progress", progress, bool)
    return workers


def _bytes_per_cell(grid) -> int:
    return sum(np.dtype(dtype).itemsize for dtype, _, _ in grid.variables.values())


def check_memory(grid, workers: int | None, client, whole: bool, work_bytes_per_cell: int) -> None:
    """Refuse, before anything is allocated, an atlas whose memory would not fit (say how much, and what to do).

    ``whole``: :func:`qcsep.atlas` keeps every variable of the grid in memory; :func:`qcsep.atlas_to_zarr`
    only the blocks being computed (one per local worker, ``work_bytes_per_cell`` per cell of a block)
    and the ``row_complete`` flags.
    """
    available = available_memory_bytes()
    if available is None:
        return
    per_cell = _bytes_per_cell(grid)
    block_cells = min(grid.chunk, grid.alpha.size) * grid.r.size
    n_tasks = grid.shape[0] * grid.shape[1] * math.ceil(grid.alpha.size / grid.chunk)
    # Each local worker computes one block (its memory counts against the same machine; a
    # cluster's workers have their own), and the caller receives each one and writes or copies it.
    local = 0 if client is not None else min(n_tasks, (os.cpu_count() or 1) if workers is None else workers)
    in_flight = max(1, local)
    blocks = (local + 1) * block_cells * work_bytes_per_cell
    flags = math.prod(grid.shape[:3]) + 200 * n_tasks  # row_complete and the list of tasks
    cells = math.prod(grid.shape)
    need = blocks + flags + (cells * per_cell if whole else 0)
    if need <= available:
        return
    size = " x ".join(f"{n} {d}" for d, n in zip(DIMS, grid.shape))
    if whole and blocks + flags <= available:
        raise ValueError(
            f"an atlas of {size} = {cells} cells needs about {gigabytes(need)} of memory and {gigabytes(available)} "
            "are available; compute it into a store block by block with qcsep.atlas_to_zarr(store, ...) (or "
            "python -m qcsep atlas ... --out store.zarr), which keeps only the blocks being computed in memory, "
            "and open it with xarray.open_zarr; a Dask cluster (client=) spreads the blocks over more machines"
        )
    raise ValueError(
        f"a block of {min(grid.chunk, grid.alpha.size)} alpha x {grid.r.size} r values needs about "
        f"{gigabytes(block_cells * work_bytes_per_cell)} while it is computed ({in_flight} at once, "
        f"about {gigabytes(need)} in all) and {gigabytes(available)} are available; every block holds whole r-rows, "
        "so use fewer r values, a smaller chunk or fewer workers (or a Dask cluster, client=, whose workers have the memory)"
    )
