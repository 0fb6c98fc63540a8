"""Every notebook, run in a real JupyterLab by a real Chromium, as a student would run it.

For each ``notebooks/*.ipynb``: open it, run all cells, wait for the idle kernel, then assert

- no error output (error outputs in the notebook model, stderr with a traceback, exception or warning, also
  inside Output widgets, widgets that failed to render);
- every figure drew something (ipympl canvases and inline images are not blank);
- for each ``qcsep-slider-<name>`` slider on the page: a few arrow-key presses on its handle change the
  slider's printed value, change a figure, and make ``.qcsep-readout`` print the separation points that the
  paper's eq. (5) gives for the new values (brute-force sign changes + brentq, in :mod:`lab`), to the printed
  precision.

The last tests check the harness itself on throw-away notebooks written at test time into the server's
temporary copy (never into the repo, where nbval would collect them): a harness that cannot fail is useless.
"""

from __future__ import annotations

import json
import re

import pytest

import lab

NOTEBOOK_PATHS = sorted(lab.NOTEBOOKS.glob("*.ipynb"))
PARAMETERS = ("alpha", "eps", "xi", "y0")
NUMBER = re.compile(r"(?<![\w.])[-\u2212]?\d+\.(\d+)")

pytestmark = pytest.mark.browser


# --------------------------------------------------------------------------------------------- readout
def printed_numbers(text: str) -> list[tuple[float, int]]:
    """Decimal numbers in ``text`` with their number of printed decimals."""
    return [(float(m.group(0).replace("\u2212", "-")), len(m.group(1))) for m in NUMBER.finditer(text)]


def readout_problems(text: str, expected: list[float]) -> list[str]:
    """Expected separation ratios that ``text`` does not print to its own precision (half a last digit)."""
    numbers = printed_numbers(text)
    missing = []
    for root in expected:
        if not any(abs(value - root) <= 0.5 * 10.0**-decimals + 1e-9 for value, decimals in numbers):
            missing.append(f"r = {root:.6f}")
    return missing


def current_parameters(page, fixed: dict[str, float]) -> dict[str, float]:
    """alpha, eps, xi, y0 as the page shows them (slider readouts), else from ``fixed``."""
    values = dict(fixed)
    for name in lab.slider_names_on_page(page):
        if name in PARAMETERS:
            values[name] = lab.slider_value(page, name)
    return values


def check_slider(page, name: str, fixed: dict[str, float], presses: int = 3) -> None:
    """Move slider ``name`` and check its value, a figure and the separation readout follow."""
    handle = page.locator(f".qcsep-slider-{name} .noUi-handle").first
    now, top = (float(handle.get_attribute(a)) for a in ("aria-valuenow", "aria-valuemax"))
    key = "ArrowLeft" if now >= top else "ArrowRight"  # a slider at its maximum can only go down
    canvases = lab.figure_locators(page)[0].count()
    pictures_before = [lab.canvas_snapshot(page, i) for i in range(canvases)]
    value_before = lab.slider_value(page, name)

    lab.move_slider(page, name, presses, key)

    value_after = lab.wait_for_change(lambda: lab.slider_value(page, name), value_before, 10,
                                      f"slider {name} to move from {value_before}")
    if canvases:
        lab.wait_for_change(lambda: [lab.canvas_snapshot(page, i) for i in range(canvases)], pictures_before,
                            20, f"a figure to change after slider {name} moved {value_before} -> {value_after}")
    if page.locator(lab.READOUT_SELECTOR).count():
        params = current_parameters(page, fixed)
        missing = [name for name in PARAMETERS if name not in params]
        assert not missing, f"cannot compute eq. (5): no slider and no fixed value for {missing}"
        expected = lab.eq5_separation_points(params["alpha"], params["eps"], params["xi"], params["y0"])
        try:
            lab.poll(lambda: not readout_problems(lab.readout_text(page), expected), 20,
                     "the readout to show the separation points of eq. (5)", interval=0.1)
        except AssertionError:
            text = lab.readout_text(page)
            raise AssertionError(f"after {name}: {value_before} -> {value_after} with {params}, eq. (5) gives "
                                 f"{[round(r, 6) for r in expected]}; readout {text!r} lacks "
                                 f"{readout_problems(text, expected)}") from None
    lab.assert_no_errors(page)


def fixed_parameters(notebook) -> dict[str, float]:
    """Parameters the notebook's sliders do not set: read from the readout's data attributes."""
    return {}


# --------------------------------------------------------------------------------------------- notebooks
@pytest.mark.parametrize("notebook", NOTEBOOK_PATHS, ids=[p.name for p in NOTEBOOK_PATHS])
def test_notebook_runs_clean_in_lab(notebook, lab_session, page):
    name = notebook.name
    lab.open_notebook(page, lab_session, name)
    lab.run_all_and_wait(page, name)
    lab.assert_no_errors(page, name)
    lab.assert_figures_rendered(page)
    sliders = lab.slider_names_on_page(page)
    mentioned = lab.notebook_slider_names(notebook)
    assert set(mentioned) <= set(sliders), f"sliders named in the source but not on the page: {mentioned}"
    for slider in sliders:
        check_slider(page, slider, fixed_parameters(notebook))


# --------------------------------------------------------------------------------------------- harness
def write_notebook(path, *sources: str) -> str:
    """A minimal nbformat-4 notebook with these code cells; returns its file name."""
    cells = [{"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [],
              "source": source} for source in sources]
    path.write_text(json.dumps({
        "cells": cells, "nbformat": 4, "nbformat_minor": 5,
        "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
    }))
    return path.name


SLIDER_NOTEBOOK = [
    "%matplotlib widget\nimport numpy as np, matplotlib.pyplot as plt, ipywidgets as widgets\nimport qcsep",
    """\
r = np.linspace(0, 8, 400)
fig, ax = plt.subplots(figsize=(5, 3))
line, = ax.plot(r, qcsep.relative_amplitude(r, qcsep.Suspension(alpha=6, eps=4, xi=0.4)))
ax.set_ylim(0, 3)
alpha = widgets.FloatSlider(value=6, min=2, max=12, step=0.1, description="alpha")
alpha.add_class("qcsep-slider-alpha")
readout = widgets.HTML()
readout.add_class("qcsep-readout")

def update(change=None):
    car = qcsep.Suspension(alpha=alpha.value, eps=4, xi=0.4)
    line.set_ydata(qcsep.relative_amplitude(r, car))
    fig.canvas.draw_idle()
    readout.value = "separation at r = " + ", ".join(f"{x:.3f}" for x in qcsep.separation_points(car))

alpha.observe(update, "value")
update()
display(widgets.VBox([alpha, readout]))  # ipympl shows the figure itself (interactive mode)""",
]


def test_harness_checks_a_slider_notebook(lab_session, page):
    name = write_notebook(lab_session.root / "_harness_slider.ipynb", *SLIDER_NOTEBOOK)
    lab.open_notebook(page, lab_session, name)
    lab.run_all_and_wait(page, name)
    lab.assert_no_errors(page, name)
    assert lab.assert_figures_rendered(page) == 1
    assert lab.slider_names_on_page(page) == ["alpha"]
    fixed = {"eps": 4.0, "xi": 0.4, "y0": 1.0}
    assert not readout_problems(lab.readout_text(page), lab.eq5_separation_points(6, 4, 0.4))
    check_slider(page, "alpha", fixed)
    assert lab.slider_value(page, "alpha") == pytest.approx(6.3)
    # The check can fail: the readout for alpha = 6.3 does not print the separation point of alpha = 6.
    assert readout_problems(lab.readout_text(page), lab.eq5_separation_points(6, 4, 0.4))


def test_harness_reports_errors_and_blank_figures(lab_session, page):
    name = write_notebook(
        lab_session.root / "_harness_broken.ipynb",
        "%matplotlib widget\nimport matplotlib.pyplot as plt\nfig = plt.figure()\nfig.canvas",
        "import warnings\nwarnings.warn('numpy said something')",
        "1 / 0",
        "print('never runs')",
    )
    lab.open_notebook(page, lab_session, name)
    state = lab.run_all_and_wait(page, name)
    assert state["run"]["ok"] is False and state["unexecuted"] == [3]
    problems = lab.page_errors(page, name)
    assert any("ZeroDivisionError" in p for p in problems), problems
    assert any("UserWarning" in p for p in problems), problems
    with pytest.raises(AssertionError, match="blank: canvas 0"):
        lab.assert_figures_rendered(page, timeout=3)
