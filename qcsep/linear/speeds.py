"""The linear model's answers in km/h: the speeds at which a real car's wheel leaves a sinusoidal road and lands again.

A road of wavelength lambda driven at speed v excites the wheel at r = 2 pi v / (lambda omega_s)
(:func:`qcsep.dimensional.frequency_ratio`); the separation points of eq. (5) become speeds.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from qcsep._validate import check_instance
from qcsep.dimensional import QuarterCar, preset, road_speed_kmh  # noqa: F401  (preset: the examples use it)
from qcsep.linear.separation import all_contact_intervals, separation_points
from qcsep.suspension import Suspension

__all__ = ["separation_speeds", "SpeedInterval", "speed_intervals"]


def separation_speeds(car: QuarterCar, wavelength_m: float, *, amplitude_mm: float) -> np.ndarray:
    """Speeds at which the wheel starts or stops separating on a sinusoidal road.

    The linear model's separation points (:func:`qcsep.separation_points`, where
    Y0 |Xt/Y0| = 1 with Y0 = amplitude / delta) converted to speeds with
    v = r omega_s lambda / (2 pi). At 0 km/h the wheel is in contact; at each returned
    speed it starts separating, then stops, and so on alternately.

    Parameters
    ----------
    car : QuarterCar
        The dimensional car (for a :class:`Suspension` with :class:`Scales`, pass
        ``QuarterCar.from_nondimensional(suspension, scales)``).
    wavelength_m : float
        Road wavelength lambda in m, > 0.
    amplitude_mm : float
        Road amplitude y0 in mm (half the peak-to-peak height), > 0.

    Returns
    -------
    numpy.ndarray
        Ascending speeds in km/h (empty if the wheel never separates).

    Examples
    --------
    >>> car = preset("sedan")
    >>> separation_speeds(car, wavelength_m=2.0, amplitude_mm=22.0725).round(2)  # Y0 = 1
    array([55.29])
    >>> separation_speeds(car, wavelength_m=2.0, amplitude_mm=5.0)  # never leaves the road
    array([], dtype=float64)
    >>> separation_speeds(preset("truck_axle"), wavelength_m=10.0, amplitude_mm=30.0).round(1)
    array([ 49.2,  55.3, 286.6])
    """
    hint = "For a Suspension with Scales, pass QuarterCar.from_nondimensional(suspension, scales)." if isinstance(car, Suspension) else ""
    car = check_instance("car", car, QuarterCar, hint)
    r = separation_points(car.nondimensional(amplitude_mm=amplitude_mm))
    return road_speed_kmh(r, wavelength_m, scales=car.scales)


class SpeedInterval(NamedTuple):
    """A range of driving speeds with one contact state (``v_end`` may be ``inf``)."""

    v_start: float
    v_end: float
    separated: bool

    def __str__(self) -> str:
        state = "wheel leaves the road" if self.separated else "in contact"
        if np.isinf(self.v_end):
            return f"above {self.v_start:7.1f} km/h          : {state}"
        return f"{self.v_start:7.1f} to {self.v_end:7.1f} km/h: {state}"


def speed_intervals(car: QuarterCar, wavelength_m: float, *, amplitude_mm: float) -> list[SpeedInterval]:
    """0 km/h to infinity split at the separation speeds, each with its contact state (eq. 5).

    :func:`qcsep.linear.all_contact_intervals` of the car on this road, in km/h.

    Parameters
    ----------
    car : QuarterCar
        The car (SI units).
    wavelength_m : float
        Road wavelength, m, > 0.
    amplitude_mm : float
        Road amplitude, mm, > 0.

    Returns
    -------
    list of SpeedInterval
        Consecutive intervals from 0 km/h; the last one ends at ``inf``.

    Examples
    --------
    >>> for interval in speed_intervals(preset("sedan"), 1.0, amplitude_mm=20.0):
    ...     print(interval)
        0.0 to    28.8 km/h: in contact
       28.8 to   116.5 km/h: wheel leaves the road
    above   116.5 km/h          : in contact
    """
    check_instance("car", car, QuarterCar)
    intervals = all_contact_intervals(car.nondimensional(amplitude_mm=amplitude_mm))

    def kmh(r: float) -> float:
        return float(road_speed_kmh(r, wavelength_m, scales=car.scales)) if np.isfinite(r) else np.inf

    return [SpeedInterval(kmh(iv.r_start), kmh(iv.r_end), iv.separated) for iv in intervals]
