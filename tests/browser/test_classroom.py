"""The classroom in a real browser: state after Run All, slider bursts, the explorer on a projector.

* The explorer served by Voila starts in the state a headless run (nbclient) ends in (the same check after
  Run All in JupyterLab is part of tests/browser/test_notebooks_in_lab.py, which runs every notebook there).
* 30 fast arrow presses: every figure shows the final value within 1.5 s of the last press (03 and 09).
* The explorer in Voila at 1280 x 720 and 1920 x 1080: every slider and all three figures inside the
  window (no scrolling), figures not overlapping; screenshots saved to test-artifacts/.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

import interact
import lab
from state import assert_page_shows, headless_state, kernel_slider_values

pytestmark = pytest.mark.browser

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"


@pytest.mark.slow
def test_explorer_app_in_voila_starts_in_the_headless_state(voila_server, page):
    """`make app`: the explorer as Voila serves it shows the headless run's sliders and readout (Voila has no
    Lab API to ask the kernel; the readout is the kernel's own text, computed from its slider values)."""
    expected = headless_state("09_explorer.ipynb")
    lab.open_in_voila(page, voila_server, "09_explorer.ipynb")
    interact.assert_figures_rendered(page)
    time.sleep(2.0)
    lab.assert_no_errors(page)
    assert_page_shows(page, expected)


@pytest.mark.slow
@pytest.mark.parametrize("name, slider, key, text", [("03_stiffness_ratio.ipynb", "xi", "ArrowLeft", "ξ = {:.2f}"),
                                                     ("09_explorer.ipynb", "r", "ArrowRight", "at r = {:.2f}")])
def test_thirty_presses_settle_within_1_5_s_in_lab(name, slider, key, text, lab_session, lab_page):
    lab.open_notebook(lab_page, lab_session, name)
    lab.run_all_and_wait(lab_page, name)
    interact.assert_figures_rendered(lab_page)
    settle = min(interact.burst_settle(lab_page, slider, key, expected_text=text) for _ in range(2))  # the better of two bursts: the machine is shared
    assert settle <= 1.5, f"{name}: the figures settled {settle:.2f} s after the last press"


@pytest.mark.slow
def test_thirty_presses_settle_within_1_5_s_in_voila(voila_server, page):
    lab.open_in_voila(page, voila_server, "09_explorer.ipynb")
    interact.assert_figures_rendered(page)
    settle = min(interact.burst_settle(page, "r", "ArrowRight", expected_text="at r = {:.2f}") for _ in range(2))
    assert settle <= 1.5, f"explorer in Voila: the figures settled {settle:.2f} s after the last press"


_BOXES_JS = """() => {
  const box = e => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; };
  return {figures: [...document.querySelectorAll('.qcsep-explorer-figures > *')].map(box),
          sliders: [...document.querySelectorAll('.qcsep-slider')].map(box),
          width: window.innerWidth, height: window.innerHeight};
}"""


@pytest.mark.slow
@pytest.mark.parametrize("width, height", [(1280, 720), (1920, 1080)])
def test_explorer_fits_a_projector_in_voila(width, height, voila_server, browser):
    context = browser.new_context(viewport={"width": width, "height": height})
    try:
        page = context.new_page()
        lab.open_in_voila(page, voila_server, "09_explorer.ipynb")
        interact.assert_figures_rendered(page)
        page.wait_for_timeout(1000)
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / f"explorer_{width}x{height}.png"))
        boxes = page.evaluate(_BOXES_JS)
        assert len(boxes["figures"]) == 3 and len(boxes["sliders"]) == 5
        for kind in ("figures", "sliders"):
            for x0, y0, x1, y1 in boxes[kind]:
                assert 0 <= x0 and x1 <= width + 0.5 and 0 <= y0 and y1 <= height + 0.5, (kind, (x0, y0, x1, y1), width, height)
        f = boxes["figures"]
        for i in range(3):
            for j in range(i + 1, 3):
                a, b = f[i], f[j]
                assert a[2] <= b[0] + 1 or b[2] <= a[0] + 1 or a[3] <= b[1] + 1 or b[3] <= a[1] + 1, ("figures overlap", a, b)
    finally:
        context.close()


@pytest.mark.slow
def test_alternating_presses_on_two_sliders_end_on_the_last_car_in_lab(lab_session, lab_page):
    """Arrow presses on alpha and eps in alternation in the explorer: the readout, the kernel and the page end
    on the same car (the flaky 09 run: a change handled on ipykernel's subshell thread during a redraw on the
    main thread was overwritten by that older redraw)."""
    name = "09_explorer.ipynb"
    lab.open_notebook(lab_page, lab_session, name)
    lab.run_all_and_wait(lab_page, name)
    interact.assert_figures_rendered(lab_page)
    for round_, key in enumerate(["ArrowRight", "ArrowRight", "ArrowLeft"]):
        interact.press_alternately(lab_page, ["alpha", "eps"], presses=6, key=key)
        alpha, eps = interact.slider_value(lab_page, "alpha"), interact.slider_value(lab_page, "eps")
        (s,) = interact.eq5_separation_points(alpha, eps, 0.4)
        lab.poll(lambda: f"S: r = {s:.5f}" in interact.readout_text(lab_page), 20,
                 f"round {round_}: the readout to show S = {s:.5f} of (alpha, eps) = ({alpha}, {eps}); it shows "
                 + interact.readout_text(lab_page)[:160])
        kernel = kernel_slider_values(lab_page)
        assert (kernel["alpha"], kernel["eps"]) == (alpha, eps)
    assert (alpha, eps) == (6.03, 4.3)  # 3 presses each right, right, left: every press arrived
    lab.assert_no_errors(lab_page, name)


@pytest.mark.slow
def test_a_value_typed_into_the_slider_readout_moves_kernel_and_figures_in_lab(lab_session, lab_page):
    """The coarse jump of a slider: click the number next to a slider, type a value, Enter."""
    name = "09_explorer.ipynb"
    lab.open_notebook(lab_page, lab_session, name)
    lab.run_all_and_wait(lab_page, name)
    interact.assert_figures_rendered(lab_page)
    for value in (2.5, 9.25):
        pictures = interact.figure_snapshots(lab_page)
        interact.type_slider_value(lab_page, "alpha", value)
        lab.poll(lambda: interact.slider_value(lab_page, "alpha") == value, 10, f"the alpha slider to print {value}")
        points = interact.eq5_separation_points(value, 4.0, 0.4)
        expected = "separation points S: r = " + ", ".join(f"{p:.5f}" for p in points)
        lab.poll(lambda: expected in interact.readout_text(lab_page), 30,
                 f"the readout to show {expected!r} after typing alpha = {value}")
        assert kernel_slider_values(lab_page)["alpha"] == value
        # Fig. 2, the map (P moved) and the time response all redraw (a canvas may arrive after the readout).
        lab.poll(lambda: all(a != b for a, b in zip(pictures, interact.figure_snapshots(lab_page))), 30,
                 f"all three figures to change after typing alpha = {value}")
    lab.assert_no_errors(lab_page, name)


_PLAYER_JS = """() => {
  const box = e => { const r = e.getBoundingClientRect(); return {left: r.left, top: r.top, bottom: r.bottom}; };
  const buttons = ['play', 'stop', 'repeat'].map(n => document.querySelector(`.qcsep-${n}-button`));
  const frame = document.querySelector('.qcsep-slider-frame');
  const column = frame.closest('.widget-vbox');
  const canvas = column.querySelector('.jupyter-matplotlib-canvas-div > canvas:first-child, .qcsep-figure img');
  return {titles: buttons.map(b => b && b.getAttribute('title')), controls: box(frame), car: box(canvas)};
}"""


@pytest.mark.slow
def test_notebook_07_play_controls_sit_on_the_car_with_tooltips(lab_session, browser):
    """The Play controls once sat ~600 px above the moving car and their buttons had no tooltips."""
    context = browser.new_context(viewport={"width": 1280, "height": 720})
    try:
        page = context.new_page()
        name = "07_time_response.ipynb"
        lab.open_notebook(page, lab_session, name)
        lab.run_all_and_wait(page, name)
        interact.assert_figures_rendered(page)
        page.locator(".qcsep-play-button").first.scroll_into_view_if_needed()
        info = page.evaluate(_PLAYER_JS)
        assert all(info["titles"]) and len(set(info["titles"])) == 3, info["titles"]
        gap = info["car"]["top"] - info["controls"]["bottom"]
        assert 0 <= gap < 40, f"the Play controls end {gap:.0f} px above the animation"
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "notebook07_player_1280x720.png"))
        frame = lambda: int(interact.slider_value(page, "frame"))  # noqa: E731
        page.locator(".qcsep-play-button").first.click()
        interact.wait_for_change(frame, 0, 10, "the frame to advance after pressing play")
        page.locator(".qcsep-play-button").first.click()  # pause
        time.sleep(0.5)
        paused = frame()
        time.sleep(1.0)
        assert frame() == paused
        page.locator(".qcsep-stop-button").first.click()
        lab.poll(lambda: frame() == 0, 10, "stop to go back to frame 0")
        lab.assert_no_errors(page, name)
    finally:
        context.close()
