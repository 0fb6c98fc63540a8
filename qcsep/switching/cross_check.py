"""The switching model beside the linear one: steady states just below and just above every separation speed.

Where eq. (5) says the wheel starts (or stops) leaving the road, the exact switching model should
agree: in contact on one side, in flight on the other.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from qcsep._validate import check_instance, check_real
from qcsep.dimensional import QuarterCar, frequency_ratio, preset  # noqa: F401  (preset: the examples use it)
from qcsep.linear import is_separated, separation_speeds
from qcsep.switching.responses import steady_state

__all__ = ["CrossCheck", "cross_check"]


class CrossCheck(NamedTuple):
    """The switching model's steady state just below or just above a separation speed."""

    speed_kmh: float
    r: float
    side: str  # "below" or "above" the separation speed
    linear_separated: bool
    flight_fraction: float
    max_xt: float

    def __str__(self) -> str:
        state = f"in the air {100 * self.flight_fraction:.2f} % of the time" if self.flight_fraction > 0 else "always in contact"
        return f"{self.speed_kmh:7.2f} km/h (r = {self.r:.4f}), just {self.side:5s}: max Xt = {self.max_xt:.4f}, {state}"


def cross_check(car: QuarterCar, wavelength_m: float, *, amplitude_mm: float, relative_margin: float = 0.01) -> list[CrossCheck]:
    """The switching model just below and just above every separation speed of ``car`` on this road.

    Each steady state starts from the linear (in-contact) one, so below a speed where the
    linear wheel starts to separate it stays in contact (flight fraction 0), and just
    above it the wheel flies (flight fraction > 0); at a speed where separation ends it
    is the other way round.

    Parameters
    ----------
    car : qcsep.QuarterCar
        The car (SI units).
    wavelength_m, amplitude_mm : float
        The road: wavelength in m, amplitude in mm.
    relative_margin : float, default 0.01
        "Just below/above" is this fraction of the speed away (capped at a quarter of
        the distance to the neighbouring separation speed), in (0, 1).

    Returns
    -------
    list of CrossCheck
        Two per separation speed, in speed order.

    Examples
    --------
    >>> [c.flight_fraction > 0 for c in cross_check(preset("sedan"), 1.0, amplitude_mm=20.0)]
    [False, True, True, False]
    """
    check_instance("car", car, QuarterCar)
    relative_margin = check_real("relative_margin", relative_margin, lower=0.0, upper=1.0, inclusive=False)
    suspension = car.nondimensional(amplitude_mm=amplitude_mm)
    speeds = separation_speeds(car, wavelength_m, amplitude_mm=amplitude_mm)
    out = []
    for i, v in enumerate(speeds):
        gaps = np.diff(np.r_[0.0, speeds, np.inf])[i : i + 2]
        dv = min(relative_margin * v, 0.25 * float(gaps.min()))
        for side, speed in (("below", v - dv), ("above", v + dv)):
            r = float(frequency_ratio(speed, wavelength_m, scales=car.scales))
            st = steady_state(suspension, r)
            sep = bool(is_separated(r, suspension.alpha, eps=suspension.eps, xi=suspension.xi, y0=suspension.y0))
            out.append(CrossCheck(float(speed), r, side, sep, float(st.flight_fraction), float(st.max_xt)))
    return out
