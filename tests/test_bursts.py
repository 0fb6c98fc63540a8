"""Slider bursts coalesce in an event loop (as in a kernel): one redraw, of the latest values.

The panel coalesces only in a Jupyter kernel; here the kernel's loop is stood in for by a fresh asyncio
loop in its own thread (so no loop another test left behind can interfere).
"""

import asyncio
import threading

import pytest

import numpy as np
from reference import separation_points_brute_force

from qcsep import widgets
from qcsep.widgets import panel as panel_module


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


def test_without_a_kernel_a_change_redraws_at_once(monkeypatch):
    # The panel's real check: pytest is no Jupyter kernel, so the redraw is immediate (whatever
    # asyncio state other tests left behind in this process).
    monkeypatch.setattr(panel_module, "_kernel_loop", REAL_KERNEL_LOOP)
    panel = widgets.frequency_response_panel(nonlinear=False)
    count = panel.updates
    panel.sliders["xi"].value = 0.3
    assert panel.updates == count + 1 and not panel.pending
