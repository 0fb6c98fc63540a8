"""Results that draw themselves: Sweep.plot(), Response.plot(), SteadyState.plot(), RoadResponse.plot().

Each returns the LiveFigure the notebooks use, built from the result's own arrays: the model
function that made the result is patched to raise before ``.plot()``, and the drawn line data
must be the result's arrays.
"""

import numpy as np
import pytest

import qcsep
from qcsep import plots, road
from qcsep.switching import responses as nonlinear
from qcsep.switching import time_history
from qcsep.plots import road as road_plots

CAR = qcsep.Suspension(6.0, 4.0, 0.4)  # the paper's Fig. 2 car; S at r = 4.39574


def _raise(*args, **kwargs):
    raise AssertionError("the model was called again")


@pytest.fixture
def no_model(monkeypatch):
    """Every model function a figure of this file could call raises."""
    for module, name in (
        (nonlinear, "frequency_sweep"),
        (nonlinear, "steady_state"),
        (time_history, "steady_state"),
        (time_history, "simulate"),
        (road, "simulate_road"),
        (road, "lift_off_rate"),
        (road, "dynamic_load_coefficient"),
        (road, "lift_off_probability"),
        (road, "iso8608_profile"),
    ):
        monkeypatch.setattr(module, name, _raise)


def test_sweep_plot_draws_the_sweep_without_sweeping_again(monkeypatch):
    sweep = qcsep.frequency_sweep(CAR, [3.0, 4.0, 5.0, 6.0, 7.0])
    monkeypatch.setattr(nonlinear, "frequency_sweep", _raise)
    fig = sweep.plot(r=5.0)
    assert isinstance(fig, plots.FrequencyResponseFigure)
    assert fig.sweep is sweep
    line = fig.artists["nonlinear"]
    np.testing.assert_array_equal(line.get_xdata(), [3.0, 4.0, 5.0, 6.0, 7.0])
    np.testing.assert_array_equal(line.get_ydata(), np.where(sweep.kind == "periodic", sweep.max_xt, np.nan))
    assert fig.ax.get_xlim()[1] == 7.0  # r_max: the sweep's largest r
    # Moving the design point keeps the car, hence the sweep.
    assert fig.update(r=6.0).sweep is sweep


def test_sweep_plot_of_a_new_car_sweeps_it():
    sweep = qcsep.frequency_sweep(CAR, [3.0, 6.0])
    fig = sweep.plot()
    fig.update(alpha=5.0)
    assert fig.sweep is not sweep and fig.sweep.car == qcsep.Suspension(5.0, 4.0, 0.4)


def test_sweep_plot_refuses_what_it_cannot_honour():
    sweep = qcsep.frequency_sweep(CAR, [3.0, 6.0])
    with pytest.raises(TypeError, match="nonlinear_points"):
        sweep.plot(nonlinear_points=5)
    with pytest.raises(TypeError, match="unexpected keyword"):
        sweep.plot(colour="red")
    bare = nonlinear.Sweep(**{**sweep.__dict__, "car": None})
    with pytest.raises(ValueError, match="frequency_sweep"):
        bare.plot()


def test_response_plot_draws_the_response(no_model):
    resp = nonlinear.simulate(CAR, 6.0, periods=3, initial="rest")
    fig = resp.plot()
    assert isinstance(fig, plots.TimeResponseFigure)
    a = fig.artists
    for key, values in (("xt", resp.xt), ("xu", resp.xu), ("xs", resp.xs), ("road", resp.y), ("tire_force", resp.tire_force)):
        np.testing.assert_array_equal(a[key].get_xdata(), resp.t)
        np.testing.assert_array_equal(a[key].get_ydata(), values)
    lift_offs = [ev.time for ev in resp.events if ev.kind == "lift-off"]
    np.testing.assert_array_equal(a["lift_off"].get_xdata(), lift_offs)
    assert "as simulated" in fig.summary()
    assert fig.min_tire_force() == resp.tire_force.min()


def test_steady_state_plot_draws_its_orbit(monkeypatch):
    steady = qcsep.steady_state(CAR, 6.0)
    for module in (nonlinear, time_history):
        monkeypatch.setattr(module, "steady_state", _raise)
    fig = steady.plot(periods=2)
    assert fig.history.steady is steady
    resp = fig.history.response
    # It starts on the stored state, and the period-1 orbit closes on itself after one period.
    np.testing.assert_array_equal([resp.xs[0], resp.xu[0], resp.vs[0], resp.vu[0]], steady.state)
    period = 2.0 * np.pi / 6.0
    i = int(np.argmin(np.abs(resp.t - period)))
    assert abs(resp.t[i] - period) < 1e-12
    assert abs(resp.xt[i] - resp.xt[0]) < 1e-8
    np.testing.assert_array_equal(fig.artists["xt"].get_ydata(), resp.xt)
    assert fig.min_tire_force() == steady.min_tire_force
    assert "steady orbit of period 1 T" in fig.summary()


def test_steady_state_plot_checks_periods():
    steady = qcsep.steady_state(CAR, 3.0)
    with pytest.raises(ValueError, match="periods"):
        steady.plot(periods=0)


@pytest.fixture(scope="module")
def drive():
    return qcsep.simulate_road(qcsep.preset("sedan"), qcsep.iso8608_profile("E", 200.0, seed=1), speed_kmh=80.0)


def test_road_response_plot_draws_the_drive(drive, no_model):
    fig = drive.plot(window_m=40.0)
    assert isinstance(fig, road_plots.RoadDriveFigure)
    assert fig.data.response is drive
    car = drive.car
    x0 = drive.x_m[0] + drive.transient_s * drive.speed_kmh / 3.6  # the window starts after the transient
    inside = (drive.x_m >= x0) & (drive.x_m <= x0 + 40.0)
    force = fig.artists["force"]
    np.testing.assert_array_equal(force.get_xdata(), drive.x_m[inside])
    np.testing.assert_allclose(force.get_ydata(), drive.tire_force_n[inside] / ((car.ms + car.mu) * car.g), rtol=1e-15)
    np.testing.assert_allclose(fig.artists["wheel"].get_ydata(), 1e3 * drive.wheel_m[inside], rtol=1e-15)
    assert f"{drive.flight_fraction:.4f}" in fig.summary()
    assert "Gaussian" not in fig.summary()  # no ISO class: no linear estimate


def test_road_response_plot_then_a_class_simulates_one(drive):
    fig = drive.plot(window_m=40.0)
    fig.update(road_class="D", seed=0)
    assert fig.data.response is not drive and fig.data.road_class == "D"
    with pytest.raises(ValueError, match="window_m"):
        drive.plot(window_m=-1.0)
