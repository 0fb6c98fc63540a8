"""Slider bursts coalesce in an event loop (as in a kernel): one redraw, of the latest values.

The panel coalesces only in a Jupyter kernel; here the kernel's loop is stood in for by a fresh asyncio
loop in its own thread (so no loop another test left behind can interfere).
"""

import asyncio
import threading
import time

import pytest

import numpy as np
from reference import separation_points_brute_force

from qcsep import widgets
from qcsep.widgets import panel as panel_module

# Integration checks (bursts of slider changes on threads, with real redraw times): `make test` runs them, the fast inner loop does not.
pytestmark = pytest.mark.slow


def _burst(panel, name, values, *, pause=0.0):
    async def run():
        before = panel.updates
        for value in values:  # one trait change per key press, as the browser's comm messages arrive
            panel.sliders[name].value = value
            if pause:
                await asyncio.sleep(pause)
        if not pause:  # with pauses a forced redraw may just have run
            assert panel.pending
        await asyncio.sleep(panel_module.MAX_WAIT_SECONDS + 0.2)
        return panel.updates - before

    result = {}

    def in_thread():
        try:
            result["value"] = asyncio.run(run())
        except BaseException as exc:  # re-raised in the test's thread
            result["error"] = exc

    thread = threading.Thread(target=in_thread)
    thread.start()
    thread.join(120)
    if "error" in result:
        raise result["error"]
    return result["value"]


#: The panel's own test for a kernel, kept before the stand-in below replaces it.
REAL_KERNEL_LOOP = panel_module._kernel_loop


@pytest.fixture(autouse=True)
def kernel_loop(monkeypatch):
    def running_loop():
        try:
            return asyncio.get_running_loop()
        except RuntimeError:
            return None

    monkeypatch.setattr(panel_module, "_kernel_loop", running_loop)


def test_thirty_presses_in_a_burst_draw_once_the_last_value():
    panel = widgets.frequency_response_panel(nonlinear=False)
    fig = panel.figures[0]
    values = np.round(0.4 - 0.01 * np.arange(1, 31), 2)  # 30 presses of the left arrow on xi
    redraws = _burst(panel, "xi", values)
    assert redraws == 1 and not panel.pending
    assert panel.coalesced == 29
    expected = separation_points_brute_force(6, 4, values[-1], r_max=10.0)[0]
    assert np.allclose(fig.separation_points(), expected, atol=1e-7)
    assert f"ξ = {values[-1]:.2f}" in panel.readout.value


def test_a_long_burst_still_redraws_every_max_wait():
    panel = widgets.frequency_response_panel(nonlinear=False)
    values = np.round(np.linspace(5.98, 5.0, 50), 2)
    redraws = _burst(panel, "alpha", values, pause=0.04)  # over 2 s of presses, 40 ms apart (inside the quiet time)
    assert 2 <= redraws < len(values)  # not one per press, but not frozen until the end either
    assert panel.figures[0].params["alpha"] == values[-1]


def test_nonlinear_explorer_burst_ends_on_the_last_value():
    panel = widgets.explorer_panel()
    values = np.round(np.linspace(6.0, 5.71, 30), 2)
    redraws = _burst(panel, "r", values)
    assert redraws == 1
    assert panel.time_response.params["r"] == values[-1] and panel.frequency_response.params["r"] == values[-1]
    assert f"at r = {values[-1]:.2f}" in panel.verdict()


def _on_loop_threads(*scripts):
    """Run each coroutine function on its own thread with its own asyncio loop, as ipykernel 7 handles a
    widget's comm messages on the main thread and on a subshell thread; re-raise the first error."""
    errors = []

    def in_thread(script):
        try:
            asyncio.run(script())
        except BaseException as exc:
            errors.append(exc)

    threads = [threading.Thread(target=in_thread, args=(script,)) for script in scripts]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(60)
    if errors:
        raise errors[0]


def _slow_for(fig, name, value, seconds):
    """Make ``fig.update`` slow for one car (a redraw still running when a newer change arrives)."""
    update = fig.update

    def slow_update(**params):
        if params.get(name) == value:
            time.sleep(seconds)
        return update(**params)

    fig.update = slow_update


def test_a_change_on_another_thread_during_a_redraw_is_drawn():
    # The CI failure of the explorer in Lab: eps 4.0 -> 4.1 -> 4.2 by two arrow presses; 4.1 arrived on the
    # main thread, 4.2 on the kernel's subshell thread while the 4.1 redraw ran. The 4.2 redraw finished
    # first, then the slower 4.1 one overwrote figure and readout: the panel stayed on 4.1 for good.
    panel = widgets.frequency_response_panel(nonlinear=False)
    fig = panel.figures[0]
    _slow_for(fig, "eps", 4.1, 0.6)

    async def main_thread():
        panel.sliders["eps"].value = 4.1
        await asyncio.sleep(panel_module.MAX_WAIT_SECONDS + 1.0)

    async def subshell_thread():
        await asyncio.sleep(panel_module.COALESCE_SECONDS + 0.2)  # the 4.1 redraw is under way
        panel.sliders["eps"].value = 4.2
        await asyncio.sleep(panel_module.MAX_WAIT_SECONDS + 1.0)

    _on_loop_threads(main_thread, subshell_thread)
    assert not panel.pending
    assert fig.params["eps"] == 4.2
    expected = separation_points_brute_force(6, 4.2, 0.4, r_max=10.0)[0]
    assert np.allclose(fig.separation_points(), expected, atol=1e-7)
    assert "ε = 4.2" in panel.readout.value and f"S: r = {expected[0]:.5f}" in panel.readout.value


def test_alternating_presses_on_two_sliders_on_two_threads_end_on_the_last_car():
    # Presses on alpha and eps in alternation, every other one handled on the other thread, while slow
    # redraws run: the figure and the readout must end on the car the sliders show.
    panel = widgets.frequency_response_panel(nonlinear=False)
    fig = panel.figures[0]
    update = fig.update

    def slow_update(**params):  # every car but the last one redraws slowly (as at low damping)
        time.sleep(0.6 if params["eps"] < 5.2 else 0.02)
        return update(**params)

    fig.update = slow_update
    presses = [("alpha", round(6.0 + 0.01 * k, 2)) if k % 2 else ("eps", round(4.0 + 0.1 * k, 1)) for k in range(1, 13)]

    def presser(parity):
        async def script():
            for k, (name, value) in enumerate(presses):
                if k % 2 == parity:
                    panel.sliders[name].value = value
                await asyncio.sleep(0.09)  # past the quiet time: redraws start while presses keep coming
            await asyncio.sleep(panel_module.MAX_WAIT_SECONDS + 1.5)

        return script

    _on_loop_threads(presser(0), presser(1))
    alpha, eps = panel.sliders["alpha"].value, panel.sliders["eps"].value
    assert (alpha, eps) == (6.11, 5.2)
    assert (fig.params["alpha"], fig.params["eps"]) == (alpha, eps) and not panel.pending
    expected = separation_points_brute_force(alpha, eps, 0.4, r_max=10.0)[0]
    assert f"S: r = {', '.join(f'{p:.5f}' for p in expected)}" in panel.readout.value


def test_a_hold_in_one_thread_does_not_drop_a_change_on_another():
    panel = widgets.frequency_response_panel(nonlinear=False)
    fig = panel.figures[0]

    async def holding_thread():
        with panel.hold(refresh_after=False):  # e.g. the real-car panel moving its preset dropdown
            await asyncio.sleep(0.5)

    async def browser_thread():
        await asyncio.sleep(0.1)
        panel.sliders["xi"].value = 0.3
        await asyncio.sleep(panel_module.MAX_WAIT_SECONDS + 0.5)

    _on_loop_threads(holding_thread, browser_thread)
    assert fig.params["xi"] == 0.3 and not panel.pending


def test_without_a_kernel_a_change_redraws_at_once(monkeypatch):
    # The panel's real check: pytest is no Jupyter kernel, so the redraw is immediate (whatever
    # asyncio state other tests left behind in this process).
    monkeypatch.setattr(panel_module, "_kernel_loop", REAL_KERNEL_LOOP)
    panel = widgets.frequency_response_panel(nonlinear=False)
    count = panel.updates
    panel.sliders["xi"].value = 0.3
    assert panel.updates == count + 1 and not panel.pending
