"""A designer's path to the atlas: qcsep.atlas(car, speed_kmh=, wavelength_m=, amplitude_mm=) with a QuarterCar in SI units.

The expected Dataset is the nondimensional atlas of the same car converted by hand here, from the
paper's definitions (eps = ms/mu, alpha^2 = eps kt/ks, xi = cs / (2 sqrt(ks ms)), omega_s = sqrt(ks/ms),
delta = (ms + mu) g / kt, r = omega / omega_s with omega = 2 pi v / wavelength).
"""

import math

import numpy as np
import pytest

import qcsep

pytest.importorskip("xarray")

SPEEDS = [20.0, 50.0, 70.0, 90.0]  # km/h; over a 2 m wave, r from 2 to 10: the wheel-hop resonance of the sedan is near r = 7.9
WAVELENGTH_M, AMPLITUDE_MM = 2.0, 15.0


@pytest.fixture(scope="module")
def car():
    return qcsep.preset("sedan")


@pytest.fixture(scope="module")
def by_car(car):
    return qcsep.atlas(car, speed_kmh=SPEEDS, wavelength_m=WAVELENGTH_M, amplitude_mm=AMPLITUDE_MM, progress=False, workers=1)


def by_hand(car):
    eps = car.ms / car.mu
    alpha = math.sqrt(eps * car.kt / car.ks)
    xi = car.cs / (2.0 * math.sqrt(car.ks * car.ms))
    omega_s = math.sqrt(car.ks / car.ms)
    delta_mm = 1e3 * (car.ms + car.mu) * car.g / car.kt
    r = [2.0 * math.pi * (v / 3.6) / WAVELENGTH_M / omega_s for v in SPEEDS]
    return alpha, np.array(r), eps, xi, AMPLITUDE_MM / delta_mm


def test_the_car_atlas_is_the_atlas_of_the_car_converted_by_hand(car, by_car):
    alpha, r, eps, xi, y0 = by_hand(car)
    np.testing.assert_allclose(by_car.r.values, r, rtol=1e-14)
    for name, value in (("alpha", alpha), ("eps", eps), ("xi", xi)):
        np.testing.assert_allclose(by_car[name].values, [value], rtol=1e-14)
    assert by_car.attrs["y0"] == pytest.approx(y0, rel=1e-14)
    reference = qcsep.atlas(alpha, r, eps=eps, xi=xi, y0=y0, progress=False, workers=1)
    for name in reference.data_vars:
        np.testing.assert_allclose(by_car[name].values, reference[name].values, rtol=1e-9, atol=1e-12, err_msg=name)
    # Something happens on this road: the wheel leaves it near the wheel-hop resonance.
    assert bool((by_car.up_flight_fraction > 0).any())


def test_the_speeds_stand_beside_r(by_car):
    assert by_car.speed_kmh.dims == ("r",)
    np.testing.assert_array_equal(by_car.speed_kmh.values, SPEEDS)
    assert by_car.speed_kmh.attrs["units"] == "km/h"
    assert by_car.attrs["wavelength_m"] == WAVELENGTH_M and by_car.attrs["amplitude_mm"] == pytest.approx(AMPLITUDE_MM, rel=1e-14)
    # A speed picks its cell, and the atlas figure and accessor read the Dataset as any other.
    cell = by_car.swap_dims(r="speed_kmh").sel(speed_kmh=70.0)
    assert float(cell.r) == pytest.approx(by_hand(qcsep.preset("sedan"))[1][2], rel=1e-14)
    assert by_car.qcsep.boundary().dims == ("eps", "xi", "alpha")


def test_amplitude_defaults_to_one_static_deflection(car):
    ds = qcsep.atlas(car, speed_kmh=20.0, wavelength_m=WAVELENGTH_M, progress=False, workers=1)
    assert ds.attrs["y0"] == 1.0


def test_the_car_call_refuses_mixed_or_missing_arguments(car):
    with pytest.raises(TypeError, match="speed_kmh"):
        qcsep.atlas(car, wavelength_m=2.0)
    with pytest.raises(TypeError, match=r"\['eps', 'r'\]"):
        qcsep.atlas(car, 1.0, eps=2.0, speed_kmh=SPEEDS, wavelength_m=2.0)
    with pytest.raises(TypeError, match="QuarterCar"):
        qcsep.atlas(3.0, [0.5], eps=8.0, xi=0.1, speed_kmh=SPEEDS)
    with pytest.raises(TypeError, match="needs"):
        qcsep.atlas(3.0, [0.5])
    with pytest.raises(ValueError, match="speed_kmh must be strictly increasing"):
        qcsep.atlas(car, speed_kmh=[50.0, 20.0], wavelength_m=2.0)
    with pytest.raises(ValueError, match="speed_kmh"):
        qcsep.atlas(car, speed_kmh=[0.0, 20.0], wavelength_m=2.0)
    with pytest.raises(ValueError, match="wavelength_m"):
        qcsep.atlas(car, speed_kmh=SPEEDS, wavelength_m=-1.0)
    with pytest.raises(ValueError, match="amplitude_mm"):
        qcsep.atlas(car, speed_kmh=SPEEDS, wavelength_m=2.0, amplitude_mm=0.0)
