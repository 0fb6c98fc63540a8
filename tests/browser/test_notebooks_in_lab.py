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

import math
import re

import pytest

import lab

NOTEBOOK_PATHS = sorted(lab.NOTEBOOKS.glob("*.ipynb"))
PARAMETERS = ("alpha", "eps", "xi", "y0")
NUM = r"[-\u2212]?\d+(?:\.\d+)?"
# "r = 0.55108, 1.07009, 2.39817" or "r = none": a list of separation ratios in the readout.
R_LIST = re.compile(rf"\br = ((?:{NUM})(?:, {NUM})*|none)")
# "at r = 3.000: |Xt| = 1.1560" or "P(r = 3, alpha = 2): |Xt| = 1.15600": the amplitude at one ratio.
XT_AT_R = re.compile(rf"\br = ({NUM})[^|;\n]*?\|Xt\| = ({NUM})")

pytestmark = pytest.mark.browser


# --------------------------------------------------------------------------------------------- readout
def _number(text: str) -> tuple[float, float]:
    """A printed number and half its last digit (the rounding it was printed with)."""
    decimals = len(text.partition(".")[2])
    return float(text.replace("\u2212", "-")), 0.5 * 10.0**-decimals + 1e-9


def printed_lists(text: str) -> list[list[tuple[float, float]]]:
    return [[] if m.group(1) == "none" else [_number(x) for x in m.group(1).split(", ")]
            for m in R_LIST.finditer(text)]


def readout_problems(text: str, params: dict[str, float]) -> list[str]:
    """What the readout gets wrong, against eq. (5) for the sliders' values.

    - The separation ratios of the car (alpha, eps, xi, y0), and of the reference car (alpha_ref, ...) when
      there is one, must each appear as one complete printed list "r = ..." (every point, none missing,
      each to the printed precision; "r = none" when eq. (5) gives none).
    - Every printed "r = R ... |Xt| = X" must have X = y0 |Xt/Y0|(R) to the printed precision.
    """
    problems = []
    lists = printed_lists(text)
    cars = {"alpha": params["alpha"]}
    if "alpha_ref" in params:
        cars["alpha_ref"] = params["alpha_ref"]
    for label, alpha in cars.items():
        expected = lab.eq5_separation_points(alpha, params["eps"], params["xi"], params["y0"])
        if not any(len(printed) == len(expected) and all(abs(v - e) <= tol for (v, tol), e in zip(printed, expected))
                   for printed in lists):
            problems.append(f"{label} = {alpha}: no printed list r = {[round(e, 6) for e in expected] or 'none'}")
    for m in XT_AT_R.finditer(text):
        (r, _), (xt, tol) = _number(m.group(1)), _number(m.group(2))
        expected = params["y0"] * math.sqrt(lab.eq5_amplitude_squared(r, params["alpha"], params["eps"], params["xi"]))
        if abs(xt - expected) > tol:
            problems.append(f"{m.group(0)!r}: eq. (5) gives |Xt| = {expected:.6f}")
    return problems


def current_parameters(scope, fixed: dict[str, float]) -> dict[str, float]:
    """alpha, eps, xi, y0 (and alpha_ref) as the sliders in ``scope`` print them, else from ``fixed``."""
    values = dict(fixed)
    for name in lab.slider_names(scope):
        key = name.replace("-", "_")
        if key in PARAMETERS or key == "alpha_ref":
            values[key] = lab.slider_value(scope, name)
    missing = [name for name in PARAMETERS if name not in values]
    assert not missing, f"cannot compute eq. (5): no slider and no fixed value for {missing}"
    return values


def check_readout(scope, fixed: dict[str, float], after: str, timeout: float = 30.0) -> None:
    """Wait until the readout in ``scope`` agrees with eq. (5) for the sliders' current values."""
    params = current_parameters(scope, fixed)
    try:
        lab.poll(lambda: not readout_problems(lab.readout_text(scope), params), timeout,
                 "the readout to agree with eq. (5)", interval=0.1)
    except AssertionError:
        text = lab.readout_text(scope)
        raise AssertionError(f"{after}, with {params}: readout {text!r}: "
                             + "; ".join(readout_problems(text, params))) from None


def check_slider(scope, name: str, fixed: dict[str, float], presses: int = 3, timeout: float = 60.0) -> None:
    """Move slider ``name`` by arrow keys; its printed value, a figure and the readout must follow."""
    handle = scope.locator(f".qcsep-slider-{name} .noUi-handle").first
    now, top = (float(handle.get_attribute(a)) for a in ("aria-valuenow", "aria-valuemax"))
    key = "ArrowLeft" if now >= top else "ArrowRight"  # a slider at its maximum can only go down
    pictures_before = lab.figure_snapshots(scope)
    readout_before = lab.readout_text(scope)
    value_before = lab.slider_value(scope, name)

    lab.move_slider(scope, name, presses, key)

    value_after = lab.wait_for_change(lambda: lab.slider_value(scope, name), value_before, 10,
                                      f"slider {name} to move from {value_before}")
    moved = f"slider {name} moved {value_before} -> {value_after}"
    if pictures_before:
        lab.wait_for_change(lambda: lab.figure_snapshots(scope), pictures_before, timeout,
                            f"a figure to change after {moved}")
    if readout_before:
        lab.wait_for_change(lambda: lab.readout_text(scope), readout_before, timeout,
                            f"the readout to change after {moved}")
        check_readout(scope, fixed, moved, timeout)
    lab.assert_no_errors(scope)


# --------------------------------------------------------------------------------------------- notebooks
@pytest.mark.parametrize("notebook", NOTEBOOK_PATHS, ids=[p.name for p in NOTEBOOK_PATHS])
def test_notebook_runs_clean_in_lab(notebook, lab_session, lab_page):
    name = notebook.name
    lab.open_notebook(lab_page, lab_session, name)
    lab.run_all_and_wait(lab_page, name)
    lab.assert_no_errors(lab_page, name)
    lab.assert_figures_rendered(lab_page)
    mentioned = lab.notebook_slider_names(notebook)
    on_page = lab.slider_names(lab_page)
    assert set(mentioned) <= set(on_page), f"sliders named in the source but not on the page: {mentioned}"
    for scope in lab.panels(lab_page) if on_page else []:
        if scope.locator(lab.READOUT_SELECTOR).count():
            check_readout(scope, {}, "after running all cells")
        for slider in lab.slider_names(scope):
            check_slider(scope, slider, {})


# --------------------------------------------------------------------------------------------- harness
def test_harness_checks_a_slider_notebook(lab_session, lab_page):
    name = lab.write_notebook(lab_session.root / "_harness_slider.ipynb", *lab.DEMO_SLIDER_NOTEBOOK)
    lab.open_notebook(lab_page, lab_session, name)
    lab.run_all_and_wait(lab_page, name)
    lab.assert_no_errors(lab_page, name)
    assert lab.assert_figures_rendered(lab_page) == 1
    assert lab.slider_names_on_page(lab_page) == ["alpha"]
    fixed = {"eps": 4.0, "xi": 0.4, "y0": 1.0}
    check_readout(lab_page, fixed, "after running all cells")
    check_slider(lab_page, "alpha", fixed)
    assert lab.slider_value(lab_page, "alpha") == pytest.approx(6.3)
    # The check can fail: the readout for alpha = 6.3 is not the one for alpha = 6.
    assert readout_problems(lab.readout_text(lab_page), {**fixed, "alpha": 6.0})
    assert not readout_problems(lab.readout_text(lab_page), {**fixed, "alpha": 6.3})


def test_harness_reports_errors_and_blank_figures(lab_session, lab_page):
    name = lab.write_notebook(
        lab_session.root / "_harness_broken.ipynb",
        "%matplotlib widget\nimport matplotlib.pyplot as plt\nfig = plt.figure()\nfig.canvas",
        "import warnings\nwarnings.warn('numpy said something')",
        "1 / 0",
        "print('never runs')",
    )
    lab.open_notebook(lab_page, lab_session, name)
    state = lab.run_all_and_wait(lab_page, name)
    assert state["run"]["ok"] is False and state["unexecuted"] == [3]
    problems = lab.page_errors(lab_page, name)
    assert any("ZeroDivisionError" in p for p in problems), problems
    assert any("UserWarning" in p for p in problems), problems
    with pytest.raises(AssertionError, match="blank: canvas 0"):
        lab.assert_figures_rendered(lab_page, timeout=3)


def test_harness_drives_voila(voila_server, page):
    """The Voila fixture serves a slider notebook as an app the same helpers can drive (for the explorer)."""
    name = lab.write_notebook(voila_server.root / "_harness_voila.ipynb", *lab.DEMO_SLIDER_NOTEBOOK)
    lab.open_in_voila(page, voila_server, name)
    assert lab.assert_figures_rendered(page) == 1
    assert page.locator(".jp-InputArea").count() == 0  # Voila shows outputs, never code
    lab.assert_no_errors(page)
    fixed = {"eps": 4.0, "xi": 0.4, "y0": 1.0}
    check_readout(page, fixed, "after loading")
    check_slider(page, "alpha", fixed, presses=2)
    assert lab.slider_value(page, "alpha") == pytest.approx(6.2)
