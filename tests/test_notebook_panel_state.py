"""What a reader sees is what the cells say: a displayed panel or figure keeps the state of the cell that made it.

A later cell that moves a displayed panel (``panel.choose(...)``, ``panel.set(...)``, a slider's ``.value = ``)
makes Run All end with the panel showing values no cell next to it names (notebook 13 once ended on a
truck axle under a cell that builds a sedan). Checks that drive sliders live in tests/, on their own panels.
"""

import re
from pathlib import Path

import nbformat
import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
MADE = re.compile(r"^(\w+)\s*=\s*(?:widgets\.\w+_panel|plots\.\w+_figure)\(", re.M)


def _moves(name: str) -> re.Pattern:
    return re.compile(rf"\b{name}\s*\.\s*(?:set|choose|update|sliders\b[^\n]*\.value\s*=)\s*\(?|\b{name}(?:\.\w+)+\s*=(?!=)")


def _displayed_objects(cells):
    """(cell index, name) of every panel or figure a cell makes and shows (its last line is the bare name)."""
    for index, cell in enumerate(cells):
        last = cell.source.strip().splitlines()[-1].strip() if cell.source.strip() else ""
        for name in MADE.findall(cell.source):
            if last == name:
                yield index, name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_later_cell_moves_a_displayed_panel(path):
    cells = [c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
    for index, name in _displayed_objects(cells):
        later = [c.source for c in cells[index + 1:] if _moves(name).search(c.source)]
        assert not later, f"{path.name}: a later cell moves the displayed {name!r}: {later[0][:120]!r}"


def test_the_check_sees_a_moved_panel():
    cells = [nbformat.v4.new_code_cell('panel = widgets.road_panel("sedan", "D", 100.0)\npanel'),
             nbformat.v4.new_code_cell('panel.choose(preset="truck_axle", road_class="E", speed=70.0)')]
    assert list(_displayed_objects(cells)) == [(0, "panel")]
    assert _moves("panel").search(cells[1].source)
    assert _moves("panel").search("panel.sliders['xi'].value = 0.1")
    assert _moves("panel").search("panel.figure.params = {}")
    assert not _moves("panel").search("print(panel.answers())")
    assert not _moves("panel").search("truck = widgets.road_panel('truck_axle')\ntruck.choose(speed=70.0)")
