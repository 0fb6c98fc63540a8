"""Tests of the road figures (qcsep.plots.road) and the road panel (qcsep.widgets.road).

Constructing and updating works, unknown parameters are refused, every parameter is documented,
and what is drawn is what the model computes (checked against qcsep.road's functions directly).
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import qcsep
from qcsep import plots
from qcsep.plots.road import LiftOffSpeedFigure, RoadDriveFigure, lift_off_speed_figure, road_drive_figure

BUILDERS = [
    (lift_off_speed_figure, dict(classes="DE", speeds_kmh=[40.0, 100.0], length_m=200.0)),
    (road_drive_figure, dict(road_class="E", speed_kmh=80.0, length_m=200.0, window_m=40.0)),
]


@pytest.mark.parametrize("build, small", BUILDERS, ids=lambda b: getattr(b, "__name__", ""))
def test_every_parameter_is_documented_and_unknown_ones_are_refused(build, small):
    doc = inspect.getdoc(build)
    for name in inspect.signature(build).parameters:
        assert f"{name} :" in doc, f"{build.__name__}: parameter {name} is not documented"
    with pytest.raises(TypeError):
        build(**small, colour="red")
    fig = build(**small)
    with pytest.raises(ValueError, match="unknown parameter"):
        fig.update(colour="red")


def test_figures_are_registered_and_exported():
    assert plots.FIGURES[LiftOffSpeedFigure] is lift_off_speed_figure
    assert plots.FIGURES[RoadDriveFigure] is road_drive_figure
    assert plots.lift_off_speed_figure is lift_off_speed_figure


def test_lift_off_speed_figure_draws_the_model_and_updates():
    speeds = [40.0, 100.0, 140.0]
    fig = lift_off_speed_figure("sedan", classes="DE", speeds_kmh=speeds, length_m=300.0, seed=3)
    car = qcsep.preset("sedan")
    for c in "DE":
        x, y = fig.artists[f"gaussian_{c}"].get_data()
        np.testing.assert_allclose(y, np.maximum(qcsep.lift_off_probability(car, c, speed_kmh=x), 1e-6), rtol=1e-12)
        mc = qcsep.lift_off_monte_carlo(car, c, speed_kmh=speeds, length_m=300.0, seed=3, progress=False)
        _, exact = fig.artists[f"exact_{c}"].get_data()
        np.testing.assert_array_equal(np.nan_to_num(exact), mc.exact_fraction)
    assert fig.ax.get_xlabel() == "driving speed $v$ (km/h)" and "off the road" in fig.ax.get_ylabel()
    truck = qcsep.preset("truck_axle")
    fig.update(car=truck)
    x, y = fig.artists["gaussian_E"].get_data()
    np.testing.assert_allclose(y, np.maximum(qcsep.lift_off_probability(truck, "E", speed_kmh=x), 1e-6), rtol=1e-12)
    assert "class D" in fig.summary()
    with pytest.raises(ValueError, match="road_class"):
        lift_off_speed_figure(classes="DZ", speeds_kmh=speeds, length_m=100.0)
    with pytest.raises(ValueError, match="unknown preset"):
        fig.update(car="bus")


def test_road_drive_figure_shades_every_flight_of_the_window():
    fig = road_drive_figure("sedan", "F", 60.0, length_m=300.0, seed=1, window_m=50.0)
    data = fig.data
    x0, x1 = data.window
    assert x1 - x0 == pytest.approx(50.0)
    response = data.response
    # Flights from the switch events themselves, cut to the window.
    expected = []
    since = None
    for ev in response.events:
        if ev.kind == "lift-off":
            since = ev.x_m
        elif since is not None:
            if ev.x_m >= x0 and since <= x1:
                expected.append((max(since, x0), min(ev.x_m, x1)))
            since = None
    assert len(expected) > 5
    shaded = fig.artists["flights_force"].get_paths()
    assert len(shaded) == len(expected)
    for path, (a, b) in zip(shaded, expected):
        assert path.vertices[:, 0].min() == pytest.approx(a) and path.vertices[:, 0].max() == pytest.approx(b)
    xs, force = fig.artists["force"].get_data()
    assert xs.min() >= x0 - 1e-9 and xs.max() <= x1 + 1e-9 and force.min() >= 0.0
    assert data.dlc == pytest.approx(float(qcsep.dynamic_load_coefficient(qcsep.preset("sedan"), "F", speed_kmh=60.0)), rel=1e-12)
    fig.update(road_class="B", speed_kmh=60.0)
    assert fig.data.response.lift_offs == 0 and len(fig.artists["flights_force"].get_paths()) == 0
    assert "Gaussian" in fig.summary() and "class B" in fig.summary()
    with pytest.raises(ValueError, match="window_m"):
        road_drive_figure(length_m=100.0, window_m=200.0)


def test_road_panel_shows_the_three_answers_and_follows_its_controls():
    from qcsep.widgets import road_panel

    panel = road_panel("sedan", "D", 100.0, length_m=300.0)
    first = panel.answers()
    assert first["dlc"] == pytest.approx(float(qcsep.dynamic_load_coefficient(qcsep.preset("sedan"), "D", speed_kmh=100.0)))
    assert "DLC =" in panel.readout.value and "Gaussian" in panel.readout.value and "exact" in panel.readout.value
    updates = panel.updates
    panel.choose(preset="truck_axle", road_class="E", speed_kmh=70.0)
    assert panel.updates == updates + 1
    assert panel.figure.params["road_class"] == "E" and panel.figure.params["speed_kmh"] == 70.0
    assert panel.answers()["dlc"] == pytest.approx(float(qcsep.dynamic_load_coefficient(qcsep.preset("truck_axle"), "E", speed_kmh=70.0)))
    panel.road_class.value = "B"  # as a click would
    assert panel.figure.params["road_class"] == "B" and panel.updates == updates + 2
    with pytest.raises(ValueError):
        panel.set(speed_kmh=10.0)  # below the slider's range
