"""Every notebook, run in a real JupyterLab by a real Chromium, as a student would run it.

For each ``notebooks/*.ipynb``: open it, run all cells, wait for the idle kernel, then assert

- a notebook that keeps a panel or figure in a name ends in exactly the state a headless run (nbclient, as
  nbval) ends in: the kernel's slider values, readouts and figure parameters, and the page shows them
  (:mod:`state`);
- no error output (error outputs in the notebook model, stderr with a traceback, exception or warning, also
  inside Output widgets, widgets that failed to render);
- every figure drew something (ipympl canvases and inline images are not blank);
- the ``.qcsep-readout`` of each panel agrees with the paper's eq. (5) for the car its sliders show
  (separation points by brute-force sign changes + brentq, in :mod:`interact`; |Xt| and its verdict at a ratio;
  flight in the switching model exactly where eq. (5) says separated), to the printed precision;
- for each ``qcsep-slider-<name>`` slider: two arrow-key presses on its handle change the slider's printed
  value, change a figure, change the readout, and the readout still agrees with eq. (5).

``test_explorer_app_in_voila`` does the same for the explorer dashboard served as a Voila app (``make app``).
The last tests check the harness itself on throw-away notebooks written at test time into the server's
temporary copy (never into the repo, where nbval would collect them): a harness that cannot fail is useless.
"""

from __future__ import annotations

import math
import re
import time

import pytest

import interact
import lab
import state

NOTEBOOK_PATHS = sorted(lab.NOTEBOOKS.glob("*.ipynb"))
PARAMETERS = ("alpha", "eps", "xi", "y0")
# Sliders that change the picture but not the car, so the readout need not change (the animation frame).
NOT_CAR_SLIDERS = {"frame"}
NUM = r"[-\u2212]?\d+(?:\.\d+)?"
# A list of separation ratios: "S: r = 0.55108, 1.07009" / "xi_c = 0.27639; r = ..." / "...: r = none",
# after ": " or "; " and ending its clause (not "at r = 3.000:", not "r = 0.9076, |Xt| ...").
R_LIST = re.compile(rf"[:;] r = ((?:{NUM})(?:, {NUM})*|none)(?=;|\n|$)")
# The amplitude at one ratio, with the verdict after it: "at r = 3.000: |Xt| = 1.1560, separated",
# "P(r = 3, alpha = 2): |Xt| = 1.15598, in contact", "r = 0.9076, |Xt| = 1.1338 -> wheel leaves the road".
XT_AT_R = re.compile(rf"\br = ({NUM})[^|;\n]*?\|Xt\| = ({NUM})([^;\n]*)")
# The switching model at one ratio: "r = 6.000: flight fraction 0.3845".
FLIGHT_AT_R = re.compile(rf"\br = ({NUM}): flight fraction ({NUM})")
# Separation intervals: "Separates for r in [4.39574, ∞)" / "[0.55108, 1.07009) ∪ [2.39817, ∞)".
INTERVAL = re.compile(rf"[\[(]({NUM}), ({NUM}|∞)[\])]")
# A readout without car sliders may print the nondimensional car: "α = 6.0000, ε = 9.0000, ξ = 0.1500, Y₀ = 1.1009".
PRINTED_CAR = re.compile(rf"α = ({NUM}), ε = ({NUM}), ξ = ({NUM}), Y₀ = ({NUM})")

pytestmark = pytest.mark.browser


# --------------------------------------------------------------------------------------------- readout
def _number(text: str) -> tuple[float, float]:
    """A printed number and half its last digit (the rounding it was printed with)."""
    decimals = len(text.partition(".")[2])
    return float(text.replace("\u2212", "-")), 0.5 * 10.0**-decimals + 1e-9


def printed_lists(text: str) -> list[list[tuple[float, float]]]:
    return [[] if m.group(1) == "none" else [_number(x) for x in m.group(1).split(", ")]
            for m in R_LIST.finditer(text)]


def _corners(params: dict[str, float], tols: dict[str, float]) -> list[dict[str, float]]:
    """The car at every corner of its rounding box (one car when nothing was rounded)."""
    cars = [dict(params)]
    for name, tol in tols.items():
        if tol:
            cars = [{**car, name: car[name] + sign * tol} for car in cars for sign in (-1, 1)]
    return cars


def _amplitude_range(r: float, r_tol: float, params, tols) -> tuple[float, float]:
    """min and max of y0 |Xt/Y0| (printed eq. 5) over the rounding of r and of the car's printed values."""
    values = [car["y0"] * math.sqrt(interact.eq5_amplitude_squared(car["r"], car["alpha"], car["eps"], car["xi"]))
              for car in _corners({**params, "r": r}, {**tols, "r": r_tol})]
    return min(values), max(values)


def _points_range(alpha_key: str, params, tols) -> tuple[list[float], list[float]] | None:
    """Per-point min and max of the eq. (5) separation points over the rounding box (None: count changes)."""
    lists = [interact.eq5_separation_points(car[alpha_key], car["eps"], car["xi"], car["y0"])
             for car in _corners(params, tols)]
    if len({len(points) for points in lists}) != 1:
        return None
    return [min(column) for column in zip(*lists)], [max(column) for column in zip(*lists)]


def _same_list(printed: list[tuple[float, float]], low: list[float], high: list[float]) -> bool:
    return len(printed) == len(low) and all(lo - tol <= v <= hi + tol for (v, tol), lo, hi in zip(printed, low, high))


def readout_problems(text: str, params: dict[str, float], tols: dict[str, float] | None = None) -> list[str]:
    """What the readout gets wrong, against eq. (5) for the car ``params`` (alpha, eps, xi, y0[, alpha_ref]).

    ``tols`` are the car's own rounding (half a last digit when the car was read from printed text; slider
    values are exact); every reference value below is taken over that rounding box and over the rounding
    of the printed ratio r (none when it is the value of an r slider, ``params["r"]``).

    - Separation lists "r = ...": every printed one is the complete eq. (5) list of the car or of the
      reference car (each point to the printed precision, "none" when there is none), and when any list
      is printed the car's own (and the reference car's) is among them.
    - "r = R ... |Xt| = X": X = y0 |Xt/Y0|(R) to the printed precision, and a verdict after it
      ("separated"/"leaves the road"/"> 1" or "in contact"/"< 1") says whether X > 1.
    - "r = R: flight fraction F" (switching model): F > 0 exactly when eq. (5) says separated at R (below
      separation the steady state is the linear one; above it the linear one would pull on the road).
    - Interval ends "[a, b)" other than 0 and ∞ are separation points of the car.
    """
    tols = tols or {}
    problems = []
    alpha_keys = ["alpha"] + (["alpha_ref"] if "alpha_ref" in params else [])
    ranges = {key: _points_range(key, params, tols) for key in alpha_keys}
    nominal = {key: interact.eq5_separation_points(params[key], params["eps"], params["xi"], params["y0"])
               for key in alpha_keys}
    shown = {key: f"{key} = {params[key]}: r = {[round(e, 6) for e in nominal[key]] or 'none'}" for key in alpha_keys}
    lists = printed_lists(text)

    def matches(printed, key):
        return ranges[key] is None or _same_list(printed, *ranges[key])  # None: too close to a tangency

    for printed in lists:
        if not any(matches(printed, key) for key in alpha_keys):
            problems.append(f"printed r = {[v for v, _ in printed] or 'none'} is not the eq. (5) list of "
                            + " or ".join(shown.values()))
    if lists:
        for key in alpha_keys:
            if not any(matches(printed, key) for printed in lists):
                problems.append(f"no printed list for {shown[key]}")
    def ratio(printed: str) -> tuple[float, float]:
        r, r_tol = _number(printed)
        if "r" in params and abs(r - params["r"]) <= r_tol:  # the r slider's exact value, printed rounded
            return params["r"], tols.get("r", 0.0)
        return r, r_tol

    for m in XT_AT_R.finditer(text):
        (r, r_tol), (xt, tol) = ratio(m.group(1)), _number(m.group(2))
        low, high = _amplitude_range(r, r_tol, params, tols)
        if not low - tol <= xt <= high + tol:
            problems.append(f"{m.group(0)!r}: eq. (5) gives |Xt| = {low:.6f}" + (f"..{high:.6f}" if high > low else ""))
        verdict = m.group(3)
        says_separated = any(w in verdict for w in ("separated", "leaves the road", "> 1"))
        says_contact = any(w in verdict for w in ("in contact", "< 1"))
        if says_separated == says_contact or low <= 1 <= high:
            continue  # no (readable) verdict, or one that the rounding of the inputs cannot decide
        if says_separated != (low > 1):
            problems.append(f"{m.group(0)!r}: eq. (5) gives |Xt| = {low:.6f}, so the verdict is wrong")
    for m in FLIGHT_AT_R.finditer(text):
        (r, r_tol), (fraction, _) = ratio(m.group(1)), _number(m.group(2))
        low, high = _amplitude_range(r, r_tol, params, tols)
        if (high < 1 - 1e-3 or low > 1 + 1e-3) and (fraction > 0) != (low > 1):
            problems.append(f"{m.group(0)!r}: eq. (5) gives |Xt| = {low:.6f} at r = {r}")
    points = nominal["alpha"]
    for m in INTERVAL.finditer(text):
        for end in m.groups():
            if end in ("∞", "0"):
                continue
            value, tol = _number(end)
            if ranges["alpha"] is not None and not any(lo - tol <= value <= hi + tol for lo, hi in zip(*ranges["alpha"])):
                problems.append(f"interval {m.group(0)!r}: {end} is not a separation point {points}")
    return problems


def current_parameters(scope, fixed: dict[str, float]) -> tuple[dict[str, float], dict[str, float]] | None:
    """The car for eq. (5) and its rounding: alpha, eps, xi, y0 (alpha_ref, r) from the sliders in
    ``scope`` (exact: each slider prints its value at its step), else from ``fixed``, else as the readout
    prints it (a dimensional panel, rounded); None when there is no car to check."""
    values, tols = dict(fixed), {}
    for name in interact.slider_names(scope):
        key = name.replace("-", "_")
        if key in PARAMETERS or key in ("alpha_ref", "r"):
            values[key] = interact.slider_value(scope, name)
    if not any(name in values for name in PARAMETERS):
        printed = PRINTED_CAR.search(interact.readout_text(scope))
        if printed:
            for name, text in zip(PARAMETERS, printed.groups()):
                values[name], tols[name] = _number(text)
    if not values:
        return None
    missing = [name for name in PARAMETERS if name not in values]
    assert not missing, f"cannot compute eq. (5): no slider, fixed or printed value for {missing}"
    return values, tols


def check_readout(scope, fixed: dict[str, float], after: str, timeout: float = 30.0) -> None:
    """Wait until the readout in ``scope`` agrees with eq. (5) for the car's current values."""
    def problems():
        car = current_parameters(scope, fixed)  # re-read: a dimensional readout prints the car
        return readout_problems(interact.readout_text(scope), *car) if car else []

    try:
        lab.poll(lambda: not problems(), timeout, "the readout to agree with eq. (5)", interval=0.1)
    except AssertionError:
        raise AssertionError(f"{after}, with {current_parameters(scope, fixed)}: readout "
                             f"{interact.readout_text(scope)!r}: " + "; ".join(problems())) from None


def check_slider(scope, name: str, fixed: dict[str, float], presses: int = 2, timeout: float = 60.0, car: bool = True) -> None:
    """Move slider ``name`` by arrow keys; its printed value, a figure and the readout must follow.

    ``car=False``: the panel maps many cars (``qcsep-map-panel``, the atlas of notebook 12), so its
    readout is not checked against eq. (5) for one car; it must still change.
    """
    handle = scope.locator(f".qcsep-slider-{name} .noUi-handle").first
    now, top = (float(handle.get_attribute(a)) for a in ("aria-valuenow", "aria-valuemax"))
    key = "ArrowLeft" if now >= top else "ArrowRight"  # a slider at its maximum can only go down
    pictures_before = interact.figure_snapshots(scope)
    readout_before = interact.readout_text(scope)
    value_before = interact.slider_value(scope, name)

    interact.move_slider(scope, name, presses, key)

    value_after = interact.wait_for_change(lambda: interact.slider_value(scope, name), value_before, 10,
                                      f"slider {name} to move from {value_before}")
    moved = f"slider {name} moved {value_before} -> {value_after}"
    if pictures_before:
        interact.wait_for_change(lambda: interact.figure_snapshots(scope), pictures_before, timeout,
                            f"a figure to change after {moved}")
    if readout_before and name not in NOT_CAR_SLIDERS:
        interact.wait_for_change(lambda: interact.readout_text(scope), readout_before, timeout,
                            f"the readout to change after {moved}")
    if readout_before and car:
        check_readout(scope, fixed, moved, timeout)
    lab.assert_no_errors(scope)


# --------------------------------------------------------------------------------------------- notebooks
@pytest.mark.parametrize("notebook", NOTEBOOK_PATHS, ids=[p.name for p in NOTEBOOK_PATHS])
def test_notebook_runs_clean_in_lab(notebook, lab_session, lab_page):
    name = notebook.name
    lab.open_notebook(lab_page, lab_session, name)
    expected = state.headless_state(name) if name in state.STATE_NOTEBOOKS else None
    lab.run_all_and_wait(lab_page, name)
    lab.assert_no_errors(lab_page, name)
    interact.assert_figures_rendered(lab_page)
    if expected is not None:
        # Run All in the browser ends in the state a headless run (nbval's) ends in: the
        # kernel's panels and figures, and what the page shows. Checked before any slider moves.
        time.sleep(2.0)  # late echoes from the browser would arrive now (a slider change once got lost that way)
        assert state.kernel_state(lab_page) == expected
        state.assert_page_shows(lab_page, expected)
    mentioned = lab.notebook_slider_names(notebook)
    on_page = interact.slider_names(lab_page)
    assert set(mentioned) <= set(on_page), f"sliders named in the source but not on the page: {mentioned}"
    for scope in interact.panels(lab_page) if on_page else []:
        car = "qcsep-map-panel" not in (scope.get_attribute("class") or "").split()
        if car and scope.locator(lab.READOUT_SELECTOR).count():
            check_readout(scope, {}, "after running all cells")
        for slider in interact.slider_names(scope):
            check_slider(scope, slider, {}, car=car)


# --------------------------------------------------------------------------------------------- harness
# Readouts as qcsep.widgets printed them in notebooks 05, 07, 09 and 10 (car: alpha, eps, xi, y0).
RECORDED_READOUTS = [
    ({"alpha": 2.0, "eps": 4.0, "xi": 0.2, "y0": 1.0},
     "α = 2.00 · ε = 4.0 · ξ = 0.20 · Y₀ = 1.00\nxi_c = 0.27639; r = 0.55108, 1.07009, 2.39817\n"
     "separation points S: r = 0.55108, 1.07009, 2.39817"),
    ({"alpha": 6.0, "eps": 4.0, "xi": 0.4, "y0": 1.0, "r": 6.0},
     "α = 6.00 · ε = 4.0 · ξ = 0.40 · Y₀ = 1.00 · r = 6.00\nr = 6.000: flight fraction 0.3845, lift-off at "
     "τ = 0.208, 1.255, 2.302, 3.349; steady orbit of period 1 T"),
    ({"alpha": 6.0, "eps": 4.0, "xi": 0.4, "y0": 1.0, "r": 6.0},
     "Separates for r in [4.39574, ∞); at r = 6.00 the wheel is in flight 38.45 % of the time\n"
     "separation points S: r = 4.39574\nat r = 6.00: |Xt| = 1.9990 (linear, eq. 5) > 1: the linear wheel would "
     "pull on the road\nswitching model, r = 6.000: flight fraction 0.3845, lift-off at τ = 0.208"),
    ({}, "mₛ = 4500 · y₀ = 30.0 · v = 52.0\nα = 6.0000, ε = 9.0000, ξ = 0.1500, Y₀ = 1.1009\n"
         "road λ = 10 m, amplitude 30 mm: separation speeds 49.2, 55.3, 286.6 km/h\n"
         "at 52 km/h: r = 0.9076, |Xt| = 1.1338 -> wheel leaves the road"),
    # Y0 printed with 3 significant digits: the check must allow for that rounding.
    ({}, "α = 2.0077, ε = 8.9841, ξ = 0.1500, Y₀ = 0.0822\nat 52 km/h: r = 0.9084, |Xt| = 0.0932 -> in contact"),
]


@pytest.mark.parametrize("params, text", RECORDED_READOUTS)
def test_readout_checker_accepts_right_and_rejects_wrong_readouts(params, text):
    params, tols = dict(params), {}
    if not params:  # the dimensional panel prints its nondimensional car, rounded
        for name, printed in zip(PARAMETERS, PRINTED_CAR.search(text).groups()):
            params[name], tols[name] = _number(printed)
    car = (params, tols)
    assert readout_problems(text, *car) == []
    # Change one printed digit of each checked number in turn: the checker must notice every one.
    checked = [m.span(g) for rx, groups in ((R_LIST, [1]), (XT_AT_R, [2]), (INTERVAL, [1]))
               for m in rx.finditer(text) for g in groups if m.group(g)[-1:].isdigit()]
    assert checked or "flight fraction" in text
    for _, end in checked:
        wrong = text[:end - 1] + str((int(text[end - 1]) + 3) % 10) + text[end:]
        assert readout_problems(wrong, *car), wrong
    # A verdict or a flight that contradicts eq. (5) is caught too.
    for right, wrong in (("> 1", "< 1"), ("leaves the road", "in contact"), ("fraction 0.3845", "fraction 0.0")):
        if right in text:
            assert readout_problems(text.replace(right, wrong), *car)


def test_harness_checks_a_slider_notebook(lab_session, lab_page):
    name = lab.write_notebook(lab_session.root / "_harness_slider.ipynb", *lab.DEMO_SLIDER_NOTEBOOK)
    lab.open_notebook(lab_page, lab_session, name)
    lab.run_all_and_wait(lab_page, name)
    lab.assert_no_errors(lab_page, name)
    assert interact.assert_figures_rendered(lab_page) == 1
    assert interact.slider_names_on_page(lab_page) == ["alpha"]
    fixed = {"eps": 4.0, "xi": 0.4, "y0": 1.0}
    check_readout(lab_page, fixed, "after running all cells")
    check_slider(lab_page, "alpha", fixed, presses=3)
    assert interact.slider_value(lab_page, "alpha") == pytest.approx(6.3)
    # The check can fail: the readout for alpha = 6.3 is not the one for alpha = 6.
    assert readout_problems(interact.readout_text(lab_page), {**fixed, "alpha": 6.0})
    assert not readout_problems(interact.readout_text(lab_page), {**fixed, "alpha": 6.3})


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
        interact.assert_figures_rendered(lab_page, timeout=3)


def test_harness_drives_voila(voila_server, page):
    """The Voila fixture serves a slider notebook as an app the same helpers can drive (for the explorer)."""
    name = lab.write_notebook(voila_server.root / "_harness_voila.ipynb", *lab.DEMO_SLIDER_NOTEBOOK)
    lab.open_in_voila(page, voila_server, name)
    lab.poll(lambda: interact.slider_names(page) == ["alpha"], 30, "the slider to render in Voila")
    assert interact.assert_figures_rendered(page) == 1
    assert page.locator(".jp-InputArea").count() == 0  # Voila shows outputs, never code
    lab.assert_no_errors(page)
    fixed = {"eps": 4.0, "xi": 0.4, "y0": 1.0}
    check_readout(page, fixed, "after loading")
    check_slider(page, "alpha", fixed, presses=2)
    assert interact.slider_value(page, "alpha") == pytest.approx(6.2)


# --------------------------------------------------------------------------------------------- app


def test_explorer_app_in_voila(voila_server, page):
    """What `make app` serves: the explorer dashboard as a Voila app, driven by the keyboard."""
    lab.open_in_voila(page, voila_server, "09_explorer.ipynb")
    expected = ["alpha", "eps", "r", "xi", "y0"]
    lab.poll(lambda: sorted(interact.slider_names(page)) == expected, 60, "the explorer's five sliders in Voila")
    assert interact.assert_figures_rendered(page) == 3  # frequency response, separation map, time response
    assert page.locator(".cm-editor, .jp-CodeMirrorEditor").count() == 0  # an app: outputs only, no code
    lab.assert_no_errors(page)
    check_readout(page, {}, "after loading the app")
    for slider in ("r", "alpha"):
        check_slider(page, slider, {})
