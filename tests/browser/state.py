"""The state a notebook ends in, headless and in a browser (a browser Run All must end where nbval does).

:func:`headless_state` runs a notebook with nbclient (as nbval) and prints :data:`STATE_CODE`: every
panel's slider values and readout, every figure's scalar parameters; :func:`kernel_state` asks the
kernel of the notebook open in JupyterLab the same; :func:`assert_page_shows` checks the page prints
the panel's values and readout.
"""

from __future__ import annotations

import html
import json
import re

import nbformat
from nbclient import NotebookClient

import interact
import lab


def _notebooks_with_state() -> list[str]:
    """Every notebook that keeps a slider panel or a figure in a name (``x = widgets.*_panel(`` /
    ``x = plots.*_figure(``), i.e. has state a browser run could change: a new one (12, ...) is covered
    without editing this list. (01 only displays a static figure.)"""
    made = re.compile(r"^\s*\w+\s*=\s*(?:widgets\.\w+_panel|plots\.\w+_figure)\(", re.M)
    return [path.name for path in sorted(lab.NOTEBOOKS.glob("*.ipynb"))
            if any(made.search(cell.source) for cell in nbformat.read(path, as_version=4).cells if cell.cell_type == "code")]


STATE_NOTEBOOKS = _notebooks_with_state()
# The kernel's state, printed: every panel's slider values and readout, every figure's scalar parameters.
STATE_CODE = """
import json as _j, math as _m
from qcsep.plots import LiveFigure as _F
from qcsep.widgets import SliderPanel as _P
def _plain(_v):
    if isinstance(_v, float):
        return "nan" if _m.isnan(_v) else repr(_v)
    return _v if isinstance(_v, (int, str, bool, type(None))) else None
_state = {}
for _n, _v in sorted(globals().items()):
    if _n.startswith("_"):
        continue
    if isinstance(_v, _P):
        _state[_n] = {"values": _v.values(), "readout": _v.readout.value}
    elif isinstance(_v, _F):
        _state[_n] = {"params": {_k: _plain(_x) for _k, _x in _v.params.items() if _plain(_x) is not None}}
print("QCSEP" + _j.dumps(_state))
"""
VALUES_CODE = "import json as _j; print('QCSEP' + _j.dumps(panel.values()))"


def _qcsep_json(text: str):
    return json.loads(text.split("QCSEP", 1)[1])


def headless_state(name: str) -> dict:
    """The state a headless run (nbclient, as nbval) ends in: :data:`STATE_CODE` appended to the notebook."""
    nb = nbformat.read(lab.NOTEBOOKS / name, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(STATE_CODE))
    NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(lab.NOTEBOOKS)}}).execute()
    return _qcsep_json("".join(o.get("text", "") for o in nb.cells[-1].outputs))


_KERNEL_EXEC_JS = """
async (code) => {
  const w = window.jupyterapp.shell.currentWidget;
  const future = w.sessionContext.session.kernel.requestExecute({code, store_history: false});
  let text = '';
  future.onIOPub = (msg) => { if (msg.header.msg_type === 'stream') text += msg.content.text; };
  await future.done;
  return text;
}
"""


def kernel_slider_values(page) -> dict[str, float]:
    return _qcsep_json(page.evaluate(_KERNEL_EXEC_JS, VALUES_CODE))


def _text(readout_html: str) -> str:
    """A readout's HTML as the page's text shows it, whitespace collapsed (tags separate words)."""
    return re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", readout_html))).strip()


def assert_page_shows(page, state: dict) -> None:
    """The page's sliders print the panel's values (to their printed precision) and its readout is the panel's."""
    assert state, "no panel or figure in the notebook's state"
    panel = state.get("panel")
    if panel is None:
        return
    on_page = interact.slider_names(page)
    for slider, value in panel["values"].items():
        if slider.replace("_", "-") not in on_page:
            continue  # a choice (the road panel's car, road class), shown in the readout checked below
        shown = interact.slider_value(page, slider.replace("_", "-"))
        assert abs(shown - value) <= 0.51 * 10 ** -_decimals(page, slider), (slider, shown, value)
    assert re.sub(r"\s+", " ", interact.readout_text(page)).strip() == _text(panel["readout"])


def _decimals(page, slider: str) -> int:
    text = page.locator(f".qcsep-slider-{slider.replace('_', '-')} .widget-readout").first.inner_text().strip()
    return len(text.split(".")[1]) if "." in text else 0


def kernel_state(page) -> dict:
    """:data:`STATE_CODE` run in the kernel of the notebook open in JupyterLab."""
    return _qcsep_json(page.evaluate(_KERNEL_EXEC_JS, STATE_CODE))
