"""The layers of docs/architecture.md, read from the source with ast (nothing is imported).

``cli -> widgets -> plots -> {atlas, road, design} -> switching -> paper -> linear -> {suspension,
dimensional} -> the shared helpers (_validate, _progress, _files, _result_plots)``: each package imports
only from its own layer or below, no package imports another's underscore modules or names, the
model imports no presentation code, there are no import circles, and no module is over the size limit.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "qcsep"

#: "No file over ~600 lines" (architecture.md): the limit, in lines.
MAX_LINES = 600

#: Each layer, bottom first, with the packages (or top-level modules) in it. A module may import
#: from its own layer and the layers below; "qcsep" itself (the lazy re-exports) sits on top.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("_validate", "_progress", "_files", "_result_plots"),
    ("suspension", "dimensional"),
    ("linear",),
    ("paper",),
    ("switching",),
    ("atlas", "road", "design"),
    ("plots",),
    ("widgets",),
    ("cli", "__main__"),
)
RANK = {group: rank for rank, groups in enumerate(LAYERS) for group in groups}
#: The packages by concept (docs/architecture.md); each holds a module per idea.
PACKAGES = ("linear", "switching", "road", "atlas", "design", "plots", "widgets", "cli")

PRESENTATION = ("matplotlib", "ipywidgets", "ipympl", "IPython", "qcsep.plots", "qcsep.widgets", "qcsep.cli")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def group(module: str) -> str | None:
    """The package (or top-level module) ``module`` belongs to; None for ``qcsep`` itself."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


MODEL = sorted(m for m in MODULES if group(m) is not None and RANK[group(m)] <= RANK["design"])
PLOTS = sorted(m for m in MODULES if group(m) == "plots")


def import_statements(module: str) -> list[tuple[str, list[str]]]:
    """Every import in ``module`` (also inside functions): (module imported, names taken from it)."""
    tree = ast.parse(MODULES[module].read_text())
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(alias.name, []) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{module}: relative import"
            for alias in node.names:
                # "from qcsep.plots import _raster" imports the module qcsep.plots._raster
                sub = f"{node.module}.{alias.name}"
                out.append((sub, []) if sub in MODULES else (node.module, [alias.name]))
    return out


def imports(module: str) -> set[str]:
    return {name for name, _ in import_statements(module)}


def is_under(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def test_the_layers_name_every_package_and_module():
    groups = {group(m) for m in MODULES} - {None}
    assert groups == set(RANK), f"not in LAYERS: {sorted(groups - set(RANK))}; gone: {sorted(set(RANK) - groups)}"
    for package in PACKAGES:
        assert (PACKAGE / package / "__init__.py").is_file(), package


def test_the_top_level_holds_only_the_car_its_units_the_paper_and_shared_helpers():
    top = sorted(p.stem for p in PACKAGE.glob("*.py"))
    assert top == sorted(["__init__", "__main__", "_validate", "_progress", "_files", "_result_plots", "suspension", "dimensional", "paper"])


@pytest.mark.parametrize("module", sorted(m for m in MODULES if group(m) is not None))
def test_each_module_imports_only_its_own_layer_and_below(module):
    rank = RANK[group(module)]
    upward = sorted(name for name in imports(module) if is_under(name, "qcsep") and name != "qcsep" and RANK[group(name)] > rank)
    assert upward == [], f"{module} (layer {rank}) imports from a higher layer: {upward}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_imports_another_packages_underscore_modules_or_names(module):
    own = group(module)
    bad = []
    for name, taken in import_statements(module):
        if not is_under(name, "qcsep") or name == "qcsep" or group(name) == own:
            continue
        inner = name.split(".")[2:]  # below the package: qcsep.switching._propagator -> ["_propagator"]
        bad += [name] if any(part.startswith("_") for part in inner) else []
        bad += [f"{name}.{t}" for t in taken if t.startswith("_")]
    assert bad == [], f"{module} imports {bad}"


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
                circles.append(path[path.index(nxt) :] + [nxt])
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
def test_every_module_says_what_it_holds_in_its_docstring(module):
    doc = ast.get_docstring(ast.parse(MODULES[module].read_text()))
    assert doc and doc.strip(), f"{module} has no docstring"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_over_the_size_limit(module):
    lines = len(MODULES[module].read_text().splitlines())
    assert lines <= MAX_LINES, f"{module} has {lines} lines (limit {MAX_LINES})"
