"""The frequency-response axes (the explorer's Fig. 2, the companions of the paper panels) follow the data.

Reference heights come from the printed eq. (5) on the figure's own r grid (tests/reference.py), not from
the figure's code; the hysteresis is checked as behaviour: a small step keeps the axis, a large one moves it.
"""

import numpy as np
import pytest
from reference import eq5_printed

import qcsep
from qcsep import plots, widgets


def _printed_peak(fig, alpha, eps, xi, y0=1.0):
    with np.errstate(divide="ignore", invalid="ignore"):
        values = y0 * np.sqrt(eq5_printed(fig.r_grid, alpha, eps, xi))
    return float(np.nanmax(values[np.isfinite(values)]))


def _top(fig):
    return fig.ax.get_ylim()[1]


@pytest.fixture(scope="module")
def explorer():
    return widgets.explorer_panel()


@pytest.mark.slow
def test_explorer_fig2_holds_a_car_that_used_to_run_off_the_top(explorer):
    fig = explorer.frequency_response
    explorer.set(eps=3.0, xi=0.35)
    peak = _printed_peak(fig, fig.params["alpha"], 3.0, 0.35)
    assert peak > 2.65  # above the old fixed top (~2.6): the curve ran off the axes
    assert _top(fig) >= 1.1 * peak
    # The switching model's max Xt and the current-r marker are inside too.
    assert _top(fig) > np.nanmax(np.asarray(fig.sweep.max_xt)[np.asarray(fig.sweep.kind) == "periodic"])
    assert _top(fig) > fig.artists["design_point"].get_ydata()[0]
    # The class question's xi = 0.2 (its peak 3.6 at eps = 4).
    explorer.set(eps=4.0, xi=0.2)
    assert _top(fig) >= 1.1 * _printed_peak(fig, fig.params["alpha"], 4.0, 0.2) > 3.9


def test_axis_has_hysteresis_small_steps_keep_it_big_drops_shrink_it():
    fig = plots.frequency_response_figure(qcsep.Suspension(6, 4, 0.2), r=6.0, nonlinear=False)
    top = _top(fig)
    assert top >= 1.1 * _printed_peak(fig, 6, 4, 0.2)
    fig.update(xi=0.22)  # peak a little lower: the axis stays
    assert _top(fig) == top
    fig.update(xi=1.5)  # heavily damped, the peak far below half the axis: it shrinks, still holding the data
    peak = _printed_peak(fig, 6, 4, 1.5)
    shrunk = _top(fig)
    assert 1.1 * peak <= shrunk < top
    fig.update(xi=1.45)
    assert _top(fig) == shrunk


@pytest.mark.slow
def test_undamped_companion_keeps_a_readable_finite_axis():
    panel = widgets.separation_boundary_panel()
    response = panel.figures[1]
    panel.set(xi=0.0)
    top = _top(response)
    assert np.isfinite(top) and top == 6.0  # the resonances are infinite; the axis stops at 6
    # Everything finite between the resonances that is below 6 is drawn inside, and the threshold y = 1 is low in it.
    assert 1.0 / top <= 0.2
    panel.set(xi=0.4)
    assert _top(response) >= 1.1 * _printed_peak(response, response.params["alpha"], response.params["eps"], 0.4)


def test_a_fixed_y_max_stays_fixed():
    fig = plots.frequency_response_figure(qcsep.Suspension(6, 4, 0.4), y_max=2.0, nonlinear=False)
    fig.update(xi=0.1)
    assert _top(fig) == 2.0
