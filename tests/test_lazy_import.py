"""`import qcsep` is quick: the heavy libraries load when a function first needs them (PEP 562 lazy names).

Timing lives in bench/ (docs/benchmarks.md); here, in a fresh interpreter, which modules an import loads.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numba", "scipy", "scipy.linalg", "scipy.optimize", "scipy.spatial", "sympy", "matplotlib", "ipywidgets", "xarray", "dask", "zarr")


def _loaded_after(code: str) -> set[str]:
    probe = code + f"\nimport json, sys\nprint(json.dumps([m for m in {list(HEAVY)!r} if m in sys.modules]))"
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True, cwd=ROOT)
    return set(json.loads(done.stdout.splitlines()[-1]))


def test_import_qcsep_loads_no_heavy_library():
    assert _loaded_after("import qcsep") == set()


@pytest.mark.slow
def test_every_notebooks_first_cell_loads_only_what_a_figure_needs():
    # `from qcsep import widgets` opens every notebook. The switching kernels (numba), the matrix balancing
    # (scipy.linalg), the attractor classifier (scipy.spatial), the optimiser (scipy.optimize) and the sympy
    # derivation load when first used, not here: together they were about a second of every first cell.
    loaded = _loaded_after("from qcsep import widgets")
    assert {"matplotlib", "ipywidgets"} <= loaded
    assert not {"numba", "scipy.linalg", "scipy.optimize", "scipy.spatial", "sympy", "xarray", "dask", "zarr"} & loaded


@pytest.mark.slow
def test_a_linear_answer_does_not_load_the_switching_model_or_plotting():
    loaded = _loaded_after("import qcsep\nqcsep.separation_points(qcsep.Suspension(alpha=6, eps=4, xi=0.4))")
    # The closed forms run as committed numpy code (qcsep/linear/_numeric_forms.py); sympy derives them only in the tests.
    assert "sympy" not in loaded
    assert not {"numba", "matplotlib", "xarray", "dask", "zarr", "ipywidgets"} & loaded


def test_every_public_name_resolves_to_its_module():
    import qcsep

    for name in qcsep.__all__:
        value = getattr(qcsep, name)
        assert value is not None, name
        assert name in dir(qcsep), name
    assert qcsep.separation_points is __import__("qcsep.linear", fromlist=["x"]).separation_points
    from qcsep import Suspension, plots  # from-imports resolve through the same lazy look-up

    assert Suspension.__module__ == "qcsep.suspension" and plots.__name__ == "qcsep.plots"


def test_unknown_name_is_an_attribute_error():
    import qcsep

    with pytest.raises(AttributeError, match="no attribute 'separation_pionts'"):
        _ = qcsep.separation_pionts


@pytest.mark.slow
def test_functions_named_like_their_modules_keep_the_name_after_the_module_is_imported():
    # qcsep.atlas is a function in the package of the same name; importing that package (as qcsep.widgets
    # does) must not replace the function by the package. qcsep.attractors lives in qcsep.switching.attractors.
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            "import qcsep, qcsep.atlas, qcsep.switching.attractors, qcsep.widgets\n"
            "print(callable(qcsep.atlas), callable(qcsep.attractors), qcsep.atlas.__module__)",
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")},
    )
    assert done.stdout.split() == ["True", "True", "qcsep.atlas.compute"]
