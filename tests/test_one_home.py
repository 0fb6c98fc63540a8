"""One home for each rule: the figure registry, the km/h constant, the progress-bar policy, the version.

Each test reads the rule's home and checks the other places against it from outside (the builder's
signature, the notebooks' sources, the package's source text, pyproject.toml).
"""

import inspect
import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import qcsep
from qcsep import plots
from qcsep.cli.registry import PAPER, REGISTRY, entry

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "qcsep"


def notebook_source(number: str) -> str:
    (path,) = (ROOT / "notebooks").glob(f"{number}_*.ipynb")
    return "\n".join("".join(cell["source"]) for cell in json.loads(path.read_text())["cells"])


@pytest.mark.parametrize("e", REGISTRY, ids=[e.name for e in REGISTRY])
def test_each_entry_names_a_public_builder_and_only_its_parameters(e):
    assert e.builder in plots.FIGURES.values(), e.build
    params = e.params() if callable(e.params) else e.params
    accepted = set(inspect.signature(e.builder).parameters)
    assert set(params) <= accepted, sorted(set(params) - accepted)
    assert e.description and e.notebook


@pytest.mark.parametrize("e", REGISTRY, ids=[e.name for e in REGISTRY])
def test_the_notebook_named_shows_that_figure(e):
    sources = [notebook_source(n.strip()) for n in e.notebook.split(",")]
    # The notebook builds it (directly or through its panel of the same family).
    family = e.build.removesuffix("_figure")
    assert any(e.build in s or family in s for s in sources), (e.name, e.notebook)


def test_the_paper_figures_are_figs_1_to_6_in_order():
    assert PAPER == tuple(plots.PAPER_FIGURES)
    assert [entry(n).builder for n in PAPER] == list(plots.PAPER_FIGURES.values())
    with pytest.raises(ValueError, match="unknown figure 'fig7'"):
        entry("fig7")


def test_the_figures_command_lists_the_registry_without_loading_matplotlib():
    probe = "import runpy, sys\nsys.argv = ['qcsep', 'figures', '--list']\ntry:\n    runpy.run_module('qcsep', run_name='__main__')\nexcept SystemExit:\n    pass\nprint('matplotlib' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, check=True)
    lines = done.stdout.splitlines()
    assert [line.split()[0] for line in lines[:-1]] == [e.name for e in REGISTRY]
    assert lines[-1] == "False"


def test_the_docs_list_the_figures_from_the_registry():
    assert "```{qcsep-figures}" in (ROOT / "docs" / "instructors.md").read_text()
    assert "qcsep_figures" in (ROOT / "docs" / "conf.py").read_text()


def _package_sources():
    return [(p, p.read_text()) for p in sorted(PACKAGE.rglob("*.py"))]


def test_one_km_per_h_constant():
    homes = [p.relative_to(ROOT).as_posix() for p, text in _package_sources() if re.search(r"^\s*_?\w*KMH\w*\s*=\s*3\.6\b", text, re.M)]
    assert homes == ["qcsep/dimensional.py"]
    assert qcsep.dimensional.KMH_PER_M_PER_S == 3.6
    # No bare 3.6 in arithmetic elsewhere (a speed conversion written out by hand).
    bare = [p.name for p, text in _package_sources() if p.name != "dimensional.py" and re.search(r"[*/]\s*3\.6\b|\b3\.6\s*[*/]", text)]
    assert bare == []


def test_one_progress_bar_policy():
    users = [p.relative_to(ROOT).as_posix() for p, text in _package_sources() if re.search(r"\btqdm\(", text)]
    assert users == ["qcsep/_progress.py"]
    from qcsep._progress import DELAY_S, progress_bar

    assert progress_bar(range(2), desc="t", progress=False).disable
    shown = progress_bar(range(2), desc="t", progress=True)
    assert not shown.disable and shown.delay == 0.0
    assert progress_bar(range(2), desc="t", progress=None).delay == DELAY_S == 2.0


def test_the_version_is_the_one_of_pyproject():
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert qcsep.__version__ == declared
    assert "__version__ =" not in (PACKAGE / "__init__.py").read_text()


def test_the_low_damping_demo_car_is_the_default_of_its_figures():
    from qcsep.paper import LOW_DAMPING

    car = (LOW_DAMPING["alpha"], LOW_DAMPING["eps"], LOW_DAMPING["xi"])
    assert car == (3.0, 8.0, 0.08)
    for build in (plots.hysteresis_figure, plots.bifurcation_figure):
        defaults = inspect.signature(build).parameters
        assert tuple(defaults[k].default for k in ("alpha", "eps", "xi")) == car, build.__name__
    assert {k: entry("atlas").params()[k] for k in ("eps", "xi")} == {"eps": 8.0, "xi": 0.08}


def test_one_default_figure_size():
    from qcsep.plots._style import FIGSIZE

    assert FIGSIZE == (7.5, 4.8)
    literal = [p.name for p, text in _package_sources() if p.parent.name in ("plots", "widgets") and "figsize=(7.5, 4.8)" in text]
    assert literal == []
    assert inspect.signature(plots.frequency_response_figure).parameters["figsize"].default is FIGSIZE
