"""The layers of docs/architecture.md, read from the source with ast (nothing is imported).

widgets -> plots -> model -> _validate: model modules import no presentation code, plots no
ipywidgets, no import circles among qcsep's modules, no module over the size limit.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "qcsep"

#: "No file over ~600 lines" (architecture.md): the limit, in lines.
MAX_LINES = 600
#: Modules known to be over the limit, with who removes them from this list. Each entry must
#: still be over the limit (test below), so the list only shrinks.
OVERSIZE: dict[str, str] = {}

PRESENTATION = ("matplotlib", "ipywidgets", "ipympl", "IPython", "qcsep.plots", "qcsep.widgets")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
# Model layer: the package and every top-level module but the command line (suspension, symbolic, linear,
# nonlinear, dimensional, paper, _validate, and whatever joins them: road, atlas, ...).
MODEL = sorted(m for m, path in MODULES.items() if path.parent == PACKAGE and m != "qcsep.__main__")
PLOTS = sorted(m for m in MODULES if m == "qcsep.plots" or m.startswith("qcsep.plots."))


def imports(module: str) -> set[str]:
    """Every module that ``module`` imports, anywhere in it (also inside functions)."""
    tree = ast.parse(MODULES[module].read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{module}: relative import"
            for alias in node.names:
                # "from qcsep.plots import _raster" imports the module qcsep.plots._raster
                sub = f"{node.module}.{alias.name}"
                out.add(sub if sub in MODULES else node.module)
    return out


def is_under(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def test_the_layers_exist():
    assert {"qcsep.suspension", "qcsep.linear", "qcsep.nonlinear", "qcsep.dimensional", "qcsep.paper", "qcsep._validate"} <= set(MODEL)
    assert {"qcsep.plots", "qcsep.plots._base", "qcsep.plots._raster", "qcsep.widgets", "qcsep.widgets.panel"} <= set(MODULES)


@pytest.mark.parametrize("module", MODEL)
def test_model_modules_import_no_presentation_code(module):
    bad = sorted(name for name in imports(module) if any(is_under(name, p) for p in PRESENTATION))
    assert bad == [], f"{module} imports {bad}"


@pytest.mark.parametrize("module", PLOTS)
def test_plots_import_no_widgets(module):
    bad = sorted(name for name in imports(module) if any(is_under(name, p) for p in ("ipywidgets", "ipympl", "IPython", "qcsep.widgets")))
    assert bad == [], f"{module} imports {bad}"


def test_no_import_circles():
    graph = {m: {n for n in imports(m) if n in MODULES and n != m} for m in MODULES}
    circles = []

    def visit(node, path):
        for nxt in sorted(graph[node]):
            if nxt in path:
                circles.append(path[path.index(nxt):] + [nxt])
            elif nxt not in done:
                visit(nxt, path + [nxt])
        done.add(node)

    done: set[str] = set()
    for m in sorted(graph):
        if m not in done:
            visit(m, [m])
    assert circles == [], " ; ".join(" -> ".join(c) for c in circles)


def test_the_old_circle_suspension_dimensional_is_gone():
    assert "qcsep.dimensional" not in imports("qcsep.suspension")


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_over_the_size_limit(module):
    lines = len(MODULES[module].read_text().splitlines())
    short = module.removeprefix("qcsep.")
    if short in OVERSIZE:
        assert lines > MAX_LINES, f"{module} has {lines} lines: drop it from OVERSIZE"
        pytest.xfail(f"{module}: {lines} lines, {OVERSIZE[short]}")
    assert lines <= MAX_LINES, f"{module} has {lines} lines (limit {MAX_LINES})"
