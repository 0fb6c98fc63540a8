"""qcsep.atlas: the nonlinear separation atlas equals row-by-row sweeps, runs alike everywhere, stores and resumes."""

from __future__ import annotations

import importlib
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import qcsep
from reference import eq5_printed

xr = pytest.importorskip("xarray")
atlas_module = importlib.import_module("qcsep.atlas.compute")  # qcsep.atlas itself is the function
atlas_execution = importlib.import_module("qcsep.atlas.execution")
cli = importlib.import_module("qcsep.cli.atlas")

ROOT = Path(__file__).resolve().parents[1]
GRID = dict(alpha=[2.5, 3.5], r=np.linspace(0.3, 3.0, 10), eps=[4.0, 8.0], xi=[0.08, 0.3])
SMALL = dict(alpha=[2.0, 2.5, 3.0], r=[0.3, 0.45, 0.8, 1.5], eps=8.0, xi=[0.08, 0.2])


@pytest.fixture(scope="module")
def grid_atlas():
    return qcsep.atlas(**GRID, chunk=1, workers=1, progress=False)


def test_dims_coords_and_attrs(grid_atlas):
    ds = grid_atlas
    assert ds.sizes == {"eps": 2, "xi": 2, "alpha": 2, "r": 10}
    assert all(ds[name].dims == ("eps", "xi", "alpha", "r") for name in ds.data_vars)
    for name, values in GRID.items():
        np.testing.assert_array_equal(ds[name].values, values)
    assert ds.attrs["y0"] == 1.0 and ds.attrs["qcsep_version"] == qcsep.__version__
    expected = {"linear_max_xt", "linear_separated", "bistable"} | {
        f"{d}_{v}" for d in ("up", "down") for v in ("max_xt", "flight_fraction", "period_multiple", "converged", "kind")
    }
    assert set(ds.data_vars) == expected


def test_scalars_become_length_one_dimensions():
    ds = qcsep.atlas(3.0, [0.5, 1.0], eps=8.0, xi=0.2, progress=False)
    assert ds.sizes == {"eps": 1, "xi": 1, "alpha": 1, "r": 2}


def test_every_row_equals_its_frequency_sweeps(grid_atlas):
    ds, r = grid_atlas, GRID["r"]
    for eps in GRID["eps"]:
        for xi in GRID["xi"]:
            for alpha in GRID["alpha"]:
                cell = ds.sel(eps=eps, xi=xi, alpha=alpha)
                car = qcsep.Suspension(alpha, eps, xi)
                for direction, order in (("up", slice(None)), ("down", slice(None, None, -1))):
                    sweep = qcsep.frequency_sweep(car, r, direction=direction, progress=False)
                    np.testing.assert_allclose(cell[f"{direction}_max_xt"], sweep.max_xt[order], rtol=1e-9, atol=1e-12)
                    np.testing.assert_allclose(cell[f"{direction}_flight_fraction"], sweep.flight_fraction[order], atol=1e-9)
                    np.testing.assert_array_equal(cell[f"{direction}_period_multiple"], sweep.period_multiple[order])
                    np.testing.assert_array_equal(cell[f"{direction}_converged"], sweep.converged[order])
                    # The kind is stored as a code; the coding is written out here, not read from the module.
                    names = {0: "periodic", 1: "quasi-periodic", 2: "chaotic", 3: "unconverged"}
                    assert [names[int(c)] for c in cell[f"{direction}_kind"].values] == sweep.kind[order].tolist()


def test_kind_codes_are_documented_in_the_store(grid_atlas):
    ds = grid_atlas
    assert ds.up_kind.dtype == np.int8 and ds.down_kind.dtype == np.int8
    assert ds.up_kind.attrs["flag_values"] == [0, 1, 2, 3]
    assert ds.up_kind.attrs["flag_meanings"] == "periodic quasi_periodic chaotic unconverged"
    assert ds.attrs["kinds"] == "0 = periodic, 1 = quasi-periodic, 2 = chaotic, 3 = unconverged"
    assert "n_attractors" not in ds and ds.attrs["attractors"] == 0


def test_low_damping_kinds_reach_the_atlas():
    # (8, 0.02), alpha = 7: the sweeps meet chaotic motion between r = 0.2 and 8 (frequency_sweep
    # labels it; the atlas must not turn it into "periodic").
    r = np.linspace(0.2, 8, 20)
    ds = qcsep.atlas(7.0, r, eps=8.0, xi=0.02, workers=1, progress=False)
    codes = np.r_[ds.up_kind.values.ravel(), ds.down_kind.values.ravel()]
    assert (codes == 2).any() and (codes == 0).any()
    assert np.array_equal(codes != 0, ~np.r_[ds.up_converged.values.ravel(), ds.down_converged.values.ravel()])


ATTRACTOR_GRID = dict(alpha=[2.0, 3.0], r=[0.45, 2.0], eps=8.0, xi=[0.0, 0.08])


@pytest.fixture(scope="module")
def attractor_atlas():
    return qcsep.atlas(**ATTRACTOR_GRID, attractors=True, workers=1, progress=False)


def test_n_attractors_counts_qcsep_attractors(attractor_atlas):
    ds = attractor_atlas
    assert ds.n_attractors.dtype == np.int16 and ds.attrs["attractors"] == 1
    for alpha in ATTRACTOR_GRID["alpha"]:
        for r in ATTRACTOR_GRID["r"]:
            direct = len(qcsep.attractors(qcsep.Suspension(alpha, 8.0, 0.08), r))
            assert int(ds.n_attractors.sel(eps=8.0, xi=0.08, alpha=alpha, r=r)) == direct
    # (3, 8, 0.08) at r = 0.45: contact and hopping coexist (qcsep.attractors' own example).
    assert int(ds.n_attractors.sel(eps=8.0, xi=0.08, alpha=3.0, r=0.45)) >= 2
    # Undamped: nothing attracts (qcsep.attractors refuses xi = 0).
    assert (ds.n_attractors.sel(xi=0.0) == 0).all()
    # The other variables do not change with attractors=True.
    plain = qcsep.atlas(**ATTRACTOR_GRID, workers=1, progress=False)
    xr.testing.assert_identical(ds.drop_vars("n_attractors").drop_attrs(deep=False), plain.drop_attrs(deep=False))


def test_attractor_atlas_round_trips_through_zarr(attractor_atlas, tmp_path):
    attractor_atlas.to_zarr(tmp_path / "n.zarr", zarr_format=2)
    xr.testing.assert_identical(xr.open_zarr(tmp_path / "n.zarr").load(), attractor_atlas)
    stored = qcsep.atlas_to_zarr(tmp_path / "m.zarr", **ATTRACTOR_GRID, attractors=True, workers=1, progress=False)
    xr.testing.assert_identical(stored.drop_vars("row_complete").load(), attractor_atlas)
    with pytest.raises(ValueError, match="n_attractors"):
        qcsep.atlas_to_zarr(tmp_path / "m.zarr", **ATTRACTOR_GRID, workers=1, progress=False)


def test_cli_attractors_flag(tmp_path):
    out = tmp_path / "cli.zarr"
    assert (
        cli.main(["--alpha", "3", "--r", "0.45", "--eps", "8", "--xi", "0.08", "--out", str(out), "--workers", "1", "--no-progress", "--attractors"])
        == 0
    )
    stored = xr.open_zarr(out)
    assert int(stored.n_attractors.values.item()) == len(qcsep.attractors(qcsep.Suspension(3.0, 8.0, 0.08), 0.45))


def test_linear_variables_follow_the_printed_eq5(grid_atlas):
    ds = grid_atlas
    r = ds.r.values
    for eps in GRID["eps"]:
        for xi in GRID["xi"]:
            for alpha in GRID["alpha"]:
                cell = ds.sel(eps=eps, xi=xi, alpha=alpha)
                printed = np.sqrt(eq5_printed(r, alpha, eps, xi))  # eq. 5 prints |Xt/Y0|^2
                np.testing.assert_allclose(cell.linear_max_xt, printed, rtol=1e-12)
                np.testing.assert_array_equal(cell.linear_separated, qcsep.is_separated(r, alpha, eps=eps, xi=xi))
                np.testing.assert_array_equal(cell.linear_separated, printed > 1.0)
    assert ds.linear_separated.any() and not ds.linear_separated.all()  # the grid straddles the boundary


def test_contact_cells_are_the_linear_response(grid_atlas):
    # Where the wheel never leaves the road the switching model is the linear one (eq. 5).
    ds = grid_atlas
    contact = (ds.up_flight_fraction == 0) & ds.up_converged
    assert int(contact.sum()) >= 10
    np.testing.assert_allclose(ds.up_max_xt.values[contact.values], ds.linear_max_xt.values[contact.values], rtol=1e-8)


def test_bistable_band_of_the_hopping_wheel():
    # (alpha, eps, xi) = (3, 8, 0.08): swept down, the wheel keeps hopping to r ~ 0.356, below the
    # linear separation point 0.586, while swept up it stays on the road.
    r = np.round(np.arange(0.30, 0.625, 0.01), 10)
    ds = qcsep.atlas(3.0, r, eps=8.0, xi=0.08, progress=False)
    band = ds.bistable.values.ravel()
    assert band[(r > 0.40) & (r < 0.57)].all()
    assert not band[r < 0.35].any()
    hop = ds.down_flight_fraction.values.ravel()
    assert (hop[(r > 0.40) & (r < 0.57)] > 0.3).all() and (ds.up_flight_fraction.values.ravel()[r < 0.57] == 0).all()


@pytest.mark.parametrize(
    "eps, xi, alpha, r",
    [
        (8.0, 0.08, [3.0, 4.0], np.linspace(0.3, 0.8, 12)),  # the bistable band: the sweeps jump branches
        (8.0, 0.02, [7.0], np.linspace(0.2, 8.0, 20)),  # low damping: chaotic cells, period-n, long transients
    ],
)
def test_rows_that_leave_the_fast_path_equal_frequency_sweep(monkeypatch, eps, xi, alpha, r):
    # The row engine takes a cell on its compiled path only when settle's first try gives a
    # period-1 orbit; every other cell goes to the scalar path (qcsep.switching.lanes._steady). Both kinds
    # occur on these rows (counted), and every cell equals frequency_sweep.
    rows = importlib.import_module("qcsep.switching.lanes")
    calls = []
    steady = rows._steady
    monkeypatch.setattr(rows, "_steady", lambda *a, **k: calls.append(a[0].r) or steady(*a, **k))
    out = atlas_module._sweep_rows(eps, xi, np.asarray(alpha), r, 1.0)
    cells = 2 * len(alpha) * r.size
    assert 0 < len(calls) < cells  # both paths were taken
    for i, a in enumerate(alpha):
        car = qcsep.Suspension(a, eps, xi)
        for direction, order in (("up", slice(None)), ("down", slice(None, None, -1))):
            sweep = qcsep.frequency_sweep(car, r, direction=direction, progress=False)
            # The engine's compiled shooting and the scalar one round differently (last bits):
            # equal to 1e-9, and the same periods, kinds and convergence.
            np.testing.assert_allclose(out[f"{direction}_max_xt"][i], sweep.max_xt[order], rtol=0, atol=1e-9)
            np.testing.assert_allclose(out[f"{direction}_flight_fraction"][i], sweep.flight_fraction[order], rtol=0, atol=1e-9)
            np.testing.assert_array_equal(out[f"{direction}_period_multiple"][i], sweep.period_multiple[order])
            np.testing.assert_array_equal(out[f"{direction}_converged"][i], sweep.converged[order])
            names = ["periodic", "quasi-periodic", "chaotic", "unconverged"]
            assert [names[c] for c in out[f"{direction}_kind"][i]] == sweep.kind[order].tolist()


@pytest.mark.slow
def test_local_processes_give_the_same_numbers(grid_atlas):
    pooled = qcsep.atlas(**GRID, chunk=1, workers=2, progress=False)
    xr.testing.assert_identical(pooled, grid_atlas)


@pytest.mark.slow
def test_a_dask_cluster_gives_the_same_numbers(grid_atlas, tmp_path):
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            remote = qcsep.atlas(**GRID, chunk=1, client=client, progress=False)
            assert len(client.scheduler_info()["workers"]) == 2
        # The command line's --scheduler reaches the same cluster.
        out = tmp_path / "cluster.zarr"
        assert (
            cli.main(
                [
                    "--alpha",
                    "2:3:3",
                    "--r",
                    "0.3,0.45,0.8,1.5",
                    "--eps",
                    "8",
                    "--xi",
                    "0.08,0.2",
                    "--out",
                    str(out),
                    "--scheduler",
                    cluster.scheduler_address,
                    "--no-progress",
                ]
            )
            == 0
        )
    xr.testing.assert_identical(remote, grid_atlas)
    stored = xr.open_zarr(out).drop_vars("row_complete").load()
    xr.testing.assert_identical(stored, qcsep.atlas(**SMALL, workers=1, progress=False))


def test_the_blocks_do_not_change_the_numbers(grid_atlas):
    # One task per row or several rows per task: the same atlas (a batched engine must keep this).
    chunked = qcsep.atlas(**GRID, chunk=2, workers=1, progress=False)
    assert chunked.attrs.pop("alpha_chunk") == 2
    chunked.attrs["alpha_chunk"] = grid_atlas.attrs["alpha_chunk"]
    xr.testing.assert_identical(chunked, grid_atlas)


def test_zarr_round_trip_is_exact(tmp_path):
    ds = qcsep.atlas(**SMALL, workers=1, progress=False)
    ds.to_zarr(tmp_path / "a.zarr", zarr_format=2)
    xr.testing.assert_identical(xr.open_zarr(tmp_path / "a.zarr").load(), ds)


def test_atlas_to_zarr_equals_atlas(tmp_path):
    ds = qcsep.atlas(**SMALL, chunk=2, workers=1, progress=False)
    stored = qcsep.atlas_to_zarr(tmp_path / "b.zarr", **SMALL, chunk=2, workers=1, progress=False)
    assert bool(stored.row_complete.all())
    xr.testing.assert_identical(stored.drop_vars("row_complete").load(), ds)


def test_cli_writes_a_store_that_open_zarr_reads(tmp_path, capsys):
    # Through the package's own entry point (python -m qcsep atlas ...), not only the atlas module.
    from qcsep.cli.figures import main as qcsep_main

    out = tmp_path / "cli.zarr"
    assert (
        qcsep_main(
            [
                "atlas",
                "--alpha",
                "2:3:3",
                "--r",
                "0.3,0.45,0.8,1.5",
                "--eps",
                "8",
                "--xi",
                "0.08,0.2",
                "--out",
                str(out),
                "--workers",
                "1",
                "--no-progress",
            ]
        )
        == 0
    )
    assert "6 of 6 rows complete" in capsys.readouterr().out
    ds = xr.open_zarr(out)
    xr.testing.assert_identical(ds.drop_vars("row_complete").load(), qcsep.atlas(**SMALL, workers=1, progress=False))


def test_cli_rejects_a_malformed_range(tmp_path):
    with pytest.raises(SystemExit):
        cli.main(["--alpha", "1:2", "--r", "1", "--eps", "4", "--xi", "0.1", "--out", str(tmp_path / "x.zarr")])


def test_resume_computes_only_the_missing_blocks(tmp_path, monkeypatch):
    real = atlas_module._sweep_rows
    calls = []

    def interrupted(eps, xi, alpha, r, y0, parts=None):
        if len(calls) == 3:
            raise KeyboardInterrupt("killed after 3 blocks")
        calls.append((xi, tuple(alpha)))
        return real(eps, xi, alpha, r, y0, parts)

    store = tmp_path / "resume.zarr"
    monkeypatch.setattr(atlas_module, "_sweep_rows", interrupted)
    with pytest.raises(KeyboardInterrupt):
        qcsep.atlas_to_zarr(store, **SMALL, chunk=1, workers=1, progress=False)
    done = xr.open_zarr(store).row_complete.values
    assert int(done.sum()) == 3  # the three finished blocks, nothing of the interrupted one
    first = list(calls)

    calls.clear()
    monkeypatch.setattr(atlas_module, "_sweep_rows", lambda *a: (calls.append((a[1], tuple(a[2]))), real(*a))[1])
    stored = qcsep.atlas_to_zarr(store, **SMALL, workers=1, progress=False)  # chunk read from the store
    assert len(calls) == 6 - 3 and not set(calls) & set(first)
    xr.testing.assert_identical(stored.drop_vars("row_complete").load(), qcsep.atlas(**SMALL, chunk=1, workers=1, progress=False))

    calls.clear()
    qcsep.atlas_to_zarr(store, **SMALL, workers=1, progress=False)
    assert calls == []  # complete: nothing recomputed


def test_resume_refuses_a_store_of_another_grid(tmp_path):
    store = tmp_path / "other.zarr"
    qcsep.atlas_to_zarr(store, alpha=3.0, r=[0.5, 1.0], eps=8.0, xi=0.2, progress=False)
    with pytest.raises(ValueError, match="other r values"):
        qcsep.atlas_to_zarr(store, alpha=3.0, r=[0.5, 1.1], eps=8.0, xi=0.2, progress=False)
    with pytest.raises(ValueError, match="chunk"):
        qcsep.atlas_to_zarr(store, alpha=3.0, r=[0.5, 1.0], eps=8.0, xi=0.2, chunk=2, progress=False)
    qcsep.atlas(3.0, [0.5], eps=8.0, xi=0.2, progress=False).to_zarr(tmp_path / "plain.zarr", zarr_format=2)
    with pytest.raises(ValueError, match="other than a partly written"):
        qcsep.atlas_to_zarr(tmp_path / "plain.zarr", alpha=3.0, r=[0.5], eps=8.0, xi=0.2, progress=False)
    # A folder with other files is never overwritten.
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "keep.txt").write_text("mine")
    with pytest.raises(ValueError, match="is not a zarr store"):
        qcsep.atlas_to_zarr(tmp_path / "notes", alpha=3.0, r=[0.5], eps=8.0, xi=0.2, progress=False)
    assert (tmp_path / "notes" / "keep.txt").read_text() == "mine"


@pytest.mark.parametrize(
    "change, name",
    [
        (dict(alpha=[3.0, 2.0]), "alpha"),
        (dict(alpha=[2.0, 2.0]), "alpha"),
        (dict(r=[1.0, 0.5, 2.0]), "r"),
        (dict(r=[0.5, 0.5]), "r"),
        (dict(r=[]), "r"),
        (dict(alpha=[]), "alpha"),
        (dict(r=[0.5, np.nan]), "r"),
        (dict(eps=np.inf), "eps"),
        (dict(xi=-0.1), "xi"),
        (dict(r=[0.0, 1.0]), "r"),
        (dict(alpha=[[1.0, 2.0]]), "alpha"),
        (dict(y0=0.0), "y0"),
        (dict(chunk=0), "chunk"),
        (dict(workers=0), "workers"),
    ],
)
def test_bad_input_names_the_argument(change, name):
    kwargs = dict(alpha=[2.0, 3.0], r=[0.5, 1.0], eps=8.0, xi=0.2, progress=False) | change
    with pytest.raises(ValueError, match=rf"^{name} "):
        qcsep.atlas(**kwargs)


def test_a_wrong_client_is_a_type_error():
    with pytest.raises(TypeError, match="client"):
        qcsep.atlas(3.0, 1.0, eps=8.0, xi=0.2, client="tcp://localhost:8786", progress=False)
    with pytest.raises(TypeError, match="attractors"):
        qcsep.atlas(3.0, 1.0, eps=8.0, xi=0.2, attractors="yes", progress=False)


def test_xi_zero_is_accepted():
    ds = qcsep.atlas(3.0, [0.5, 2.0], eps=8.0, xi=0.0, progress=False)
    np.testing.assert_allclose(ds.linear_max_xt.values.ravel(), np.sqrt(eq5_printed(np.array([0.5, 2.0]), 3.0, 8.0, 0.0)), rtol=1e-12)


def test_core_imports_without_the_atlas_extra():
    # Block xarray, dask and zarr: qcsep imports, and qcsep.atlas says which extra to install.
    code = textwrap.dedent(
        """
        import sys
        for name in ("xarray", "dask", "zarr", "distributed"):
            sys.modules[name] = None
        import qcsep
        car = qcsep.Suspension(6, 4, 0.4)
        assert qcsep.separation_points(car).size == 1
        try:
            qcsep.atlas(3.0, [0.5, 1.0], eps=8.0, xi=0.2)
        except ImportError as exc:
            print(exc)
        else:
            raise SystemExit("no ImportError")
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert 'pip install "qcsep[atlas]"' in done.stdout


@pytest.mark.slow
def test_a_killed_local_worker_leaves_only_finished_blocks_marked(tmp_path):
    # Kill one process of the local pool mid-run: the run stops (BrokenProcessPool), every row
    # marked complete holds its final numbers, and the next call (a new pool) finishes the store.
    import concurrent.futures.process
    import os
    import signal
    import threading
    import time

    import zarr

    grid = dict(alpha=np.linspace(2.0, 4.0, 6), r=np.linspace(0.3, 3.0, 40), eps=8.0, xi=0.08)
    reference = qcsep.atlas(**grid, chunk=1, workers=1, progress=False)
    store = tmp_path / "killed.zarr"
    killed = []

    def kill_one_worker():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            pool = atlas_execution._POOL
            procs = list(getattr(pool, "_processes", None) or {})
            try:  # zarr directly: the store may still be half created
                complete = int(zarr.open_group(store, mode="r")["row_complete"][:].sum())
            except Exception:
                complete = 0
            if procs and complete >= 2:  # some blocks are written
                os.kill(procs[0], signal.SIGKILL)  # a process this test's pool started
                killed.append(procs[0])
                return
            time.sleep(0.02)

    atlas_execution.shutdown_pool()
    killer = threading.Thread(target=kill_one_worker)
    killer.start()
    try:
        qcsep.atlas_to_zarr(store, **grid, chunk=1, workers=2, progress=False)
        broke = False
    except concurrent.futures.process.BrokenProcessPool:
        broke = True
    killer.join()
    assert killed
    partial = xr.open_zarr(store).load()
    done = partial.row_complete.values[0, 0]
    assert broke or done.all()
    assert done.sum() >= 2
    for i in np.flatnonzero(done):
        xr.testing.assert_identical(partial.drop_vars("row_complete").isel(alpha=[i]), reference.isel(alpha=[i]))
    finished = qcsep.atlas_to_zarr(store, **grid, chunk=1, workers=2, progress=False)
    xr.testing.assert_identical(finished.drop_vars("row_complete").load(), reference)


def test_an_atlas_of_cars_with_parts_is_their_frequency_sweeps_and_keeps_them_in_its_attrs(tmp_path):
    parts = dict(tyre_damping=0.05, rebound_ratio=2.5)
    r = np.linspace(3.0, 7.0, 5)
    ds = qcsep.atlas([4.0, 6.0], r, eps=4.0, xi=0.4, parts=parts, workers=1, progress=False)
    assert ds.attrs["parts"] == "rebound_ratio=2.5, tyre_damping=0.05"
    for i, alpha in enumerate((4.0, 6.0)):
        car = qcsep.Suspension(alpha, 4.0, 0.4, **parts)
        for direction in ("up", "down"):
            sweep = qcsep.frequency_sweep(car, r, direction=direction, progress=False)
            order = slice(None) if direction == "up" else slice(None, None, -1)
            assert np.array_equal(ds[f"{direction}_max_xt"].values[0, 0, i], sweep.max_xt[order])
    paper = qcsep.atlas([6.0], r, eps=4.0, xi=0.4, workers=1, progress=False)
    assert paper.attrs["parts"] == "" and not np.array_equal(paper.up_flight_fraction.values, ds.up_flight_fraction.values[:, :, 1:])
    with pytest.raises(ValueError, match="parts has unknown name"):
        qcsep.atlas([4.0], [3.0], eps=4.0, xi=0.4, parts=dict(damping=1.0), progress=False)
    with pytest.raises(ValueError, match=r"rebound_ratio must be a finite real number in \(0, 100\]"):
        qcsep.atlas([4.0], [3.0], eps=4.0, xi=0.4, parts=dict(rebound_ratio=-1.0), progress=False)
    store = tmp_path / "a.zarr"
    qcsep.atlas_to_zarr(store, [4.0], r=[3.0, 4.0], eps=4.0, xi=0.4, parts=parts, progress=False)
    with pytest.raises(ValueError, match="parts"):  # resuming with other parts would mix two cars in one store
        qcsep.atlas_to_zarr(store, [4.0], r=[3.0, 4.0], eps=4.0, xi=0.4, progress=False)
