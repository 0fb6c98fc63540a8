"""From a real quarter car (kg, N/m, N s/m, km/h, mm) to the paper's nondimensional one and back.

The paper works in nondimensional variables:

* time tau = omega_s t with omega_s = sqrt(ks / ms), the body natural frequency (rad/s);
* mass ratio eps = ms / mu;
* stiffness ratio alpha = omega_u / omega_s with omega_u = sqrt(kt / mu), so alpha^2 = eps kt / ks;
* damping ratio xi = cs / (2 sqrt(ks ms));
* displacements in units of delta = (ms + mu) g / kt, the static tire deflection under the
  whole quarter car, so the road amplitude is Y0 = y0 / delta;
* frequency ratio r = omega / omega_s (angular frequencies).

A road of wavelength lambda driven over at speed v excites the wheel at
omega = 2 pi v / lambda, so r = 2 pi v / (lambda omega_s) and, back, v = r omega_s lambda / (2 pi).

Three scales (a mass, a time and a length: ms, 1 / omega_s and delta) turn the three ratios
back into the five springs, dampers and masses and gravity, so :class:`Scales` holds exactly
those three; gravity follows from them, g = alpha^2 omega_s^2 delta / (1 + eps).

Examples
--------
A compact car on a road of 2 m wavelength and 10 mm amplitude: the linear model says the wheel
leaves the road between about 74 and 119 km/h and is back in contact above that.

>>> import qcsep
>>> car = preset("compact")
>>> suspension, scales = car.nondimensional(amplitude_mm=10.0), car.scales
>>> round(suspension.alpha, 4), round(suspension.eps, 4), round(suspension.xi, 4), round(suspension.y0, 4)
(9.4017, 7.8571, 0.3099, 0.592)
>>> round(scales.frequency_hz, 3), round(scales.delta_mm, 4)  # Hz and mm
(1.214, 16.895)
>>> qcsep.separation_speeds(car, wavelength_m=2.0, amplitude_mm=10.0).round(1)  # km/h
array([ 74.4, 119.1])
>>> qcsep.separation_points(suspension).round(3)  # the same points as r = omega / omega_s
array([ 8.51 , 13.626])
"""

from __future__ import annotations

import dataclasses
import math
import types
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from qcsep._validate import (
    BUMP_STOP_STIFFNESS_MAX,
    PARAMETER_MAX,
    REBOUND_RATIO_MAX,
    TYRE_DAMPING_MAX,
    check_instance,
    check_parameter_array,
    check_real,
    check_real_array,
)
from qcsep.suspension import Suspension

__all__ = ["QuarterCar", "Scales", "PRESETS", "preset", "frequency_ratio", "road_speed_kmh"]

# Physical plausibility, to catch unit mistakes (N/mm or kN/m for N/m, tonnes or grams for kg)
# with a message instead of a meaningless answer; the ranges are generous on purpose.
# A tire deflects by roughly 5-40 mm under its static load (race slick to truck tire); more than
# 300 mm is beyond any tire's section height, less than 0.1 mm is a steel wheel, not a tire.
STATIC_TIRE_DEFLECTION_RANGE_MM = (0.1, 300.0)
# Body natural frequencies are about 1-1.5 Hz (passenger cars) to 2-5 Hz (race cars); 0.3 Hz would
# be a static suspension deflection g / omega_s^2 of 2.8 m, 20 Hz one of 0.6 mm.
BODY_FREQUENCY_RANGE_HZ = (0.3, 20.0)
# g in m/s^2 (the Moon's 1.62 is fine; 9810 is g in mm/s^2).
GRAVITY_MAX = 100.0

#: km/h in one m/s: the one conversion of speeds the package uses.
KMH_PER_M_PER_S = 3.6


@dataclass(frozen=True)
class Scales:
    """The units of the nondimensional model: a mass, a time and a length.

    Parameters
    ----------
    omega_s : float
        Body natural frequency sqrt(ks / ms) in rad/s, > 0: the unit of time is 1 / omega_s
        and the frequency ratio is r = omega / omega_s.
    delta : float
        Static tire deflection (ms + mu) g / kt in m, > 0: the unit of displacement.
    ms : float
        Sprung mass in kg, > 0: the unit of mass (needed only to go back to a
        :class:`QuarterCar`).

    Examples
    --------
    >>> scales = preset("sedan").scales
    >>> scales.omega_s, round(scales.frequency_hz, 4), round(scales.delta_mm, 4)
    (8.0, 1.2732, 22.0725)
    """

    omega_s: float
    delta: float
    ms: float

    def __post_init__(self) -> None:
        for name, unit in (("omega_s", "rad/s"), ("delta", "m"), ("ms", "kg")):
            object.__setattr__(self, name, check_real(name, getattr(self, name), lower=0.0, inclusive=False, unit=unit))

    @property
    def frequency_hz(self) -> float:
        """Body natural frequency omega_s / (2 pi) in Hz."""
        return self.omega_s / (2.0 * math.pi)

    @property
    def delta_mm(self) -> float:
        """Static tire deflection in mm (the nondimensional unit of displacement)."""
        return 1e3 * self.delta


@dataclass(frozen=True)
class QuarterCar:
    """A dimensional quarter car in SI units.

    Parameters
    ----------
    ms : float
        Sprung mass (the body's share on this wheel), kg, > 0.
    mu : float
        Unsprung mass (wheel, tire, brake, part of the suspension), kg, > 0.
    ks : float
        Suspension stiffness at the wheel (wheel rate), N/m, > 0.
    kt : float
        Tire vertical stiffness, N/m, > 0.
    cs : float
        Suspension damping at the wheel, N s/m, >= 0 (0 is an undamped car); the damping in bump
        (compression) when ``cs_rebound_n_s_per_m`` is given.
    g : float, default 9.81
        Gravitational acceleration, m/s^2, in (0, 100].
    ct_n_s_per_m : float, default 0.0
        Tyre damping coefficient, N s/m, >= 0 (passenger tyres: about 100-500). 0: no tyre damper.
    bump_stop_gap_m : float, default inf
        Suspension compression from static equilibrium at which the bump stop engages, m, in [0, inf].
        inf: no bump stop.
    k_bump_n_per_m : float, default 0.0
        Bump-stop stiffness at the wheel, N/m, >= 0 (added to ks beyond the gap). 0: no bump stop.
    cs_rebound_n_s_per_m : float, optional
        Damping in rebound (extension), N s/m, > 0; needs ``cs > 0``. By default the damper is
        symmetric (the same as ``cs``).

    The part parameters are keyword-only and map to the fields of the same idea of
    :class:`~qcsep.Suspension` (see :meth:`nondimensional`).

    Raises
    ------
    ValueError
        If a parameter is not a finite real number in its range, or the car is not
        physical, which usually means a unit mistake: the static tire deflection
        (ms + mu) g / kt must lie in ``STATIC_TIRE_DEFLECTION_RANGE_MM`` (0.1-300 mm) and
        the body natural frequency sqrt(ks / ms) / (2 pi) in ``BODY_FREQUENCY_RANGE_HZ``
        (0.3-20 Hz). The message names the parameter, the range and the value. Also if a part
        is out of the range of its nondimensional parameter (e.g. ``ct_n_s_per_m`` above
        kt / omega_s), or ``cs_rebound_n_s_per_m`` is given with ``cs = 0``.

    Examples
    --------
    >>> car = QuarterCar(ms=400, mu=50, ks=25_600, kt=200_000, cs=1920)
    >>> car.nondimensional()
    Suspension(alpha=7.905694150420948, eps=8.0, xi=0.3, y0=1.0)
    >>> round(car.body_frequency_hz, 3), round(car.wheel_hop_frequency_hz, 2)
    (1.273, 10.69)
    >>> QuarterCar(ms=-3, mu=50, ks=25_600, kt=200_000, cs=1920)
    Traceback (most recent call last):
    ...
    ValueError: ms must be a finite real number > 0 (kg); got -3.0
    >>> # kt given in kN/m by mistake:
    >>> QuarterCar(ms=400, mu=50, ks=25_600, kt=200, cs=1920)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: kt is softer than a tire can be: ... got 22072.5 mm (kt = 200 N/m, ...
    >>> QuarterCar(ms=400, mu=50, ks=25_600, kt=200_000, cs=1920, k_bump_n_per_m=-5)
    Traceback (most recent call last):
    ...
    ValueError: k_bump_n_per_m must be a finite real number >= 0 (N/m); got -5.0
    """

    ms: float
    mu: float
    ks: float
    kt: float
    cs: float
    g: float = 9.81
    # Keyword-only: PRESETS and older code build a QuarterCar from six positional numbers.
    ct_n_s_per_m: float = field(default=0.0, kw_only=True)
    bump_stop_gap_m: float = field(default=math.inf, kw_only=True)
    k_bump_n_per_m: float = field(default=0.0, kw_only=True)
    cs_rebound_n_s_per_m: float | None = field(default=None, kw_only=True)

    def __post_init__(self) -> None:
        for name, unit in (("ms", "kg"), ("mu", "kg"), ("ks", "N/m"), ("kt", "N/m")):
            object.__setattr__(self, name, check_real(name, getattr(self, name), lower=0.0, inclusive=False, unit=unit))
        object.__setattr__(self, "cs", check_real("cs", self.cs, lower=0.0, unit="N s/m"))
        object.__setattr__(self, "g", check_real("g", self.g, lower=0.0, inclusive=False, upper=GRAVITY_MAX, unit="m/s^2"))
        # The parts: inf is "no bump stop", None "the same damping in rebound as in bump".
        parts = [("ct_n_s_per_m", "N s/m", {}), ("bump_stop_gap_m", "m", dict(allow_inf=True)), ("k_bump_n_per_m", "N/m", {})]
        if self.cs_rebound_n_s_per_m is not None:
            parts.append(("cs_rebound_n_s_per_m", "N s/m", dict(inclusive=False)))
        for name, unit, rule in parts:
            object.__setattr__(self, name, check_real(name, getattr(self, name), lower=0.0, unit=unit, **rule))
        self._check_physical()
        self._check_parts()

    def __repr__(self) -> str:
        # A car without parts prints as it always has (doctests and notebooks show it); parts only when set.
        shown = [f"{name}={getattr(self, name)!r}" for name in ("ms", "mu", "ks", "kt", "cs", "g")]
        defaults = {"ct_n_s_per_m": 0.0, "bump_stop_gap_m": math.inf, "k_bump_n_per_m": 0.0, "cs_rebound_n_s_per_m": None}
        shown += [f"{name}={getattr(self, name)!r}" for name, default in defaults.items() if getattr(self, name) != default]
        return f"QuarterCar({', '.join(shown)})"

    def _check_physical(self) -> None:
        # The nondimensional car must exist (qcsep._validate.PARAMETER_MAX); the message names the
        # dimensional parameter that was given, not the ratio made of it.
        ratios = (
            (
                "cs",
                "the damping ratio xi = cs / (2 sqrt(ks ms))",
                self.cs / (2.0 * math.sqrt(self.ks) * math.sqrt(self.ms)),
                f"cs = {self.cs:g} N s/m, ks = {self.ks:g} N/m, ms = {self.ms:g} kg. Damping is in N s/m",
            ),
            ("mu", "the mass ratio eps = ms / mu", self.ms / self.mu, f"mu = {self.mu:g} kg, ms = {self.ms:g} kg"),
        )
        for name, what, value, given in ratios:
            if value > PARAMETER_MAX:
                raise ValueError(f"{name} is out of range: {what} must be at most {PARAMETER_MAX:g}; got {value:.6g} ({given})")
        lo, hi = STATIC_TIRE_DEFLECTION_RANGE_MM
        delta_mm = 1e3 * (self.ms + self.mu) * self.g / self.kt
        if not lo <= delta_mm <= hi:
            kind = "softer" if delta_mm > hi else "stiffer"
            raise ValueError(
                f"kt is {kind} than a tire can be: the static tire deflection (ms + mu) g / kt must be in "
                f"[{lo:g}, {hi:g}] mm; got {delta_mm:.6g} mm (kt = {self.kt:g} N/m, ms + mu = "
                f"{self.ms + self.mu:g} kg). Stiffnesses are in N/m (200 kN/m = 200000), masses in kg."
            )
        lo, hi = BODY_FREQUENCY_RANGE_HZ
        f_body = self.body_frequency_hz
        if not lo <= f_body <= hi:
            raise ValueError(
                f"ks is too {'soft' if f_body < lo else 'stiff'} for ms: the body natural frequency "
                f"sqrt(ks / ms) / (2 pi) must be in [{lo:g}, {hi:g}] Hz; got {f_body:.6g} Hz "
                f"(ks = {self.ks:g} N/m, ms = {self.ms:g} kg). "
                "Stiffnesses are in N/m (25 kN/m = 25000), masses in kg."
            )

    def _check_parts(self) -> None:
        # Each part must exist as a nondimensional one (qcsep._validate.PARAMETERS); the message names the
        # SI parameter that was given. A rebound damping on a car without a damper has no ratio to bump.
        if self.cs_rebound_n_s_per_m is not None and self.cs == 0.0:
            raise ValueError(
                f"cs_rebound_n_s_per_m = {self.cs_rebound_n_s_per_m:g} N s/m needs cs > 0: the model scales the "
                "damper's bump damping cs by cs_rebound / cs in rebound, and with cs = 0 there is nothing to scale. "
                "Give the bump damping as cs, or leave cs_rebound_n_s_per_m out."
            )
        omega_s = math.sqrt(self.ks / self.ms)
        limits = [
            (
                "ct_n_s_per_m",
                "the tyre damping eta_t = ct omega_s / kt",
                self.ct_n_s_per_m * omega_s / self.kt,
                TYRE_DAMPING_MAX,
                f"ct = {self.ct_n_s_per_m:g} N s/m, kt = {self.kt:g} N/m, omega_s = {omega_s:.6g} rad/s. Damping is in N s/m",
            ),
            (
                "k_bump_n_per_m",
                "the bump-stop stiffness k_bump / ks",
                self.k_bump_n_per_m / self.ks,
                BUMP_STOP_STIFFNESS_MAX,
                f"k_bump = {self.k_bump_n_per_m:g} N/m, ks = {self.ks:g} N/m",
            ),
        ]
        if self.cs_rebound_n_s_per_m is not None:
            limits.append(
                (
                    "cs_rebound_n_s_per_m",
                    "the rebound ratio cs_rebound / cs",
                    self.cs_rebound_n_s_per_m / self.cs,
                    REBOUND_RATIO_MAX,
                    f"cs_rebound = {self.cs_rebound_n_s_per_m:g} N s/m, cs = {self.cs:g} N s/m",
                )
            )
        for name, what, value, most, given in limits:
            if value > most:
                raise ValueError(f"{name} is out of range: {what} must be at most {most:g}; got {value:.6g} ({given})")

    @property
    def scales(self) -> Scales:
        """The :class:`Scales` (omega_s, delta, ms) of this car."""
        return Scales(omega_s=math.sqrt(self.ks / self.ms), delta=(self.ms + self.mu) * self.g / self.kt, ms=self.ms)

    @property
    def body_frequency_hz(self) -> float:
        """Body natural frequency sqrt(ks / ms) / (2 pi) in Hz (the paper's omega_s, in Hz)."""
        return math.sqrt(self.ks / self.ms) / (2.0 * math.pi)

    @property
    def wheel_hop_frequency_hz(self) -> float:
        """Wheel-hop frequency sqrt((ks + kt) / mu) / (2 pi) in Hz (body held still).

        The textbook estimate; the paper's omega_u = sqrt(kt / mu) = alpha omega_s leaves out ks.
        """
        return math.sqrt((self.ks + self.kt) / self.mu) / (2.0 * math.pi)

    def nondimensional(self, amplitude_mm: float | None = None) -> Suspension:
        """The paper's nondimensional car (alpha, eps, xi, Y0).

        Parameters
        ----------
        amplitude_mm : float, optional
            Road amplitude y0 in mm (half the peak-to-peak height of y = y0 cos(omega t)),
            > 0. By default Y0 = 1, the paper's choice: y0 equal to the static tire
            deflection.

        Returns
        -------
        Suspension
            alpha = sqrt(eps kt / ks), eps = ms / mu, xi = cs / (2 sqrt(ks ms)),
            y0 = amplitude / delta, and the parts: tyre_damping = ct omega_s / kt,
            bump_stop_gap = gap / delta, bump_stop_stiffness = k_bump / ks,
            rebound_ratio = cs_rebound / cs (1 without a rebound damping).

        Examples
        --------
        >>> preset("sedan").nondimensional(amplitude_mm=22.0725).y0
        1.0
        >>> preset("sedan", parts=True).nondimensional()  # doctest: +NORMALIZE_WHITESPACE
        Suspension(alpha=7.905694150420948, eps=8.0, xi=0.3, y0=1.0, tyre_damping=0.008,
                   bump_stop_gap=2.718314644920149, bump_stop_stiffness=5.0, rebound_ratio=2.5)
        """
        eps = self.ms / self.mu
        scales = self.scales
        y0 = 1.0 if amplitude_mm is None else _amplitude_ratio(amplitude_mm, scales)
        rebound = 1.0 if self.cs_rebound_n_s_per_m is None else self.cs_rebound_n_s_per_m / self.cs
        return Suspension(
            alpha=math.sqrt(eps * self.kt / self.ks),
            eps=eps,
            xi=self.cs / (2.0 * math.sqrt(self.ks * self.ms)),
            y0=y0,
            tyre_damping=self.ct_n_s_per_m * scales.omega_s / self.kt,
            bump_stop_gap=self.bump_stop_gap_m / scales.delta,
            bump_stop_stiffness=self.k_bump_n_per_m / self.ks,
            rebound_ratio=rebound,
        )

    @classmethod
    def from_nondimensional(cls, suspension: Suspension, scales: Scales) -> QuarterCar:
        """The dimensional car of a nondimensional one in given units (the inverse of
        :meth:`nondimensional` and :attr:`scales`).

        Parameters
        ----------
        suspension : Suspension
            alpha, eps, xi (its y0 is a road property: the amplitude in mm is
            ``suspension.y0 * scales.delta_mm``).
        scales : Scales

        Returns
        -------
        QuarterCar
            ms = scales.ms, mu = ms / eps, ks = ms omega_s^2, kt = alpha^2 ks / eps,
            cs = 2 xi ms omega_s and g = alpha^2 omega_s^2 delta / (1 + eps); the parts
            ct = tyre_damping kt / omega_s, gap = bump_stop_gap delta,
            k_bump = bump_stop_stiffness ks and cs_rebound = rebound_ratio cs (None when
            rebound_ratio = 1: a symmetric damper).

        Raises
        ------
        ValueError
            If the result is not a physical car (see :class:`QuarterCar`), e.g. when
            ``scales`` were made up and imply a strange g, or if ``rebound_ratio != 1`` with
            ``xi = 0`` (a damper that does not damp in bump has no rebound ratio in SI units).

        Examples
        --------
        >>> car = QuarterCar.from_nondimensional(Suspension(6, 9, 0.15), Scales(10.0, 0.025, 4500))
        >>> car.mu, car.ks, car.kt, car.cs, car.g
        (500.0, 450000.0, 1800000.0, 13500.0, 9.0)
        >>> car = QuarterCar.from_nondimensional(Suspension(6, 9, 0.15, bump_stop_gap=2.0, rebound_ratio=2.0), Scales(10.0, 0.025, 4500))
        >>> car.bump_stop_gap_m, car.cs_rebound_n_s_per_m
        (0.05, 27000.0)
        """
        check_instance("suspension", suspension, Suspension)
        _check_scales(scales)
        a2, eps, xi = suspension.alpha**2, suspension.eps, suspension.xi
        ws, ms = scales.omega_s, scales.ms
        ks = ms * ws * ws
        kt, cs = a2 * ks / eps, 2.0 * xi * ms * ws
        if suspension.rebound_ratio != 1.0 and xi == 0.0:
            raise ValueError(
                f"rebound_ratio = {suspension.rebound_ratio:g} needs xi > 0: the rebound damping is xi * rebound_ratio, "
                "and with xi = 0 the SI car has no bump damping cs to scale (cs_rebound_n_s_per_m needs cs > 0)"
            )
        return cls(
            ms=ms,
            mu=ms / eps,
            ks=ks,
            kt=kt,
            cs=cs,
            g=a2 * ws * ws * scales.delta / (1.0 + eps),
            ct_n_s_per_m=suspension.tyre_damping * kt / ws,
            bump_stop_gap_m=suspension.bump_stop_gap * scales.delta,
            k_bump_n_per_m=suspension.bump_stop_stiffness * ks,
            cs_rebound_n_s_per_m=None if suspension.rebound_ratio == 1.0 else suspension.rebound_ratio * cs,
        )


def _amplitude_ratio(amplitude_mm: float, scales: Scales) -> float:
    return check_real("amplitude_mm", amplitude_mm, lower=0.0, inclusive=False, unit="mm") / scales.delta_mm


# name: (ms kg, mu kg, ks N/m, kt N/m, cs N s/m)
_PRESET_VALUES = {
    "compact": (275.0, 35.0, 16_000.0, 180_000.0, 1_300.0),
    "sedan": (400.0, 50.0, 25_600.0, 200_000.0, 1_920.0),
    "suv": (550.0, 65.0, 38_000.0, 260_000.0, 2_800.0),
    "truck_axle": (4_500.0, 500.0, 450_000.0, 1_800_000.0, 13_500.0),
    "race_car": (150.0, 25.0, 53_000.0, 280_000.0, 2_800.0),
}

#: Read-only mapping of preset name to :class:`QuarterCar`; see :func:`preset` for the values.
PRESETS: Mapping[str, QuarterCar] = types.MappingProxyType({name: QuarterCar(*values) for name, values in _PRESET_VALUES.items()})

# The suspension parts of each preset, for preset(name, parts=True); kept apart so that PRESETS stay the
# paper's kind of car. Typical ranges as quoted in vehicle-dynamics and damper textbooks (e.g. Gillespie,
# "Fundamentals of Vehicle Dynamics"; Dixon, "The Shock Absorber Handbook"; Milliken, "Race Car Vehicle
# Dynamics"), not measurements of any car:
# * tyre damping ct: about 100-500 N s/m for a passenger tyre; the truck's two tyres are given about the
#   passenger value scaled with their stiffness (an estimate).
# * bump stop: engages after about 40-80 mm of compression from static, a progressive rubber or polyurethane
#   stop whose stiffness is here one linear value of about 3-10 ks. The race car's 25 mm is an estimate for a
#   car with little wheel travel that reaches its stops often.
# * rebound damping: about 2-3 times the bump damping for road cars (cs is then the bump damping); race dampers
#   are closer to symmetric, here 1.5 (an estimate).
# name: (ct N s/m, bump-stop gap m, k_bump N/m, cs_rebound N s/m)
_PRESET_PARTS = {
    "compact": (150.0, 0.050, 80_000.0, 3_250.0),  # k_bump = 5 ks, rebound 2.5 cs
    "sedan": (200.0, 0.060, 128_000.0, 4_800.0),  # k_bump = 5 ks, rebound 2.5 cs
    "suv": (300.0, 0.070, 190_000.0, 7_000.0),  # k_bump = 5 ks, rebound 2.5 cs
    "truck_axle": (1_500.0, 0.080, 1_350_000.0, 27_000.0),  # k_bump = 3 ks, rebound 2 cs
    "race_car": (200.0, 0.025, 159_000.0, 4_200.0),  # k_bump = 3 ks, rebound 1.5 cs
}


def preset(name: str, *, parts: bool = False) -> QuarterCar:
    """A representative quarter car of a vehicle class (g = 9.81 m/s^2).

    These are representative textbook values, not measurements of any specific model.
    Each was chosen inside the ranges commonly quoted in vehicle-dynamics textbooks
    (e.g. Gillespie, *Fundamentals of Vehicle Dynamics*; Wong, *Theory of Ground
    Vehicles*; Jazar, *Vehicle Dynamics: Theory and Application*): body natural frequency
    about 1-1.5 Hz for passenger cars and 2-3 Hz or more for race cars, wheel hop about
    10-15 Hz, mass ratio ms/mu about 5-10 for cars, tire stiffness about 150-300 kN/m
    for a car tire, damping ratio about 0.2-0.4 (lower for trucks, higher for race
    cars). The sedan's numbers were picked to give round nondimensional values.

    ==========  ====  ===  ====  ====  =====  ====  =====  ====  =====  =====  =====
    name        ms    mu   ks    kt    cs     f_s   f_hop  eps   alpha  xi     delta
    unit        kg    kg   kN/m  kN/m  N s/m  Hz    Hz                         mm
    ==========  ====  ===  ====  ====  =====  ====  =====  ====  =====  =====  =====
    compact      275   35    16   180   1300  1.21   11.9  7.86   9.40  0.310  16.90
    sedan        400   50  25.6   200   1920  1.27   10.7  8.00   7.91  0.300  22.07
    suv          550   65    38   260   2800  1.32   10.8  8.46   7.61  0.306  23.20
    truck_axle  4500  500   450  1800  13500  1.59   10.7  9.00   6.00  0.150  27.25
    race_car     150   25    53   280   2800  2.99   18.4  6.00   5.63  0.497   6.13
    ==========  ====  ===  ====  ====  =====  ====  =====  ====  =====  =====  =====

    f_s = sqrt(ks/ms)/(2 pi), f_hop = sqrt((ks + kt)/mu)/(2 pi), delta = (ms + mu) g / kt.

    * compact, sedan, suv: one corner of a passenger car of about 1.2, 1.8 and 2.5 t.
    * truck_axle: one side of a loaded rear (drive) axle of a heavy truck, about 10 t on
      the axle, with dual tires (two tires of 900 kN/m each) and leaf or air springs;
      trucks are damped less than cars (xi about 0.1-0.2).
    * race_car: one corner of a light single-seater or GT car, static (no downforce):
      stiff springs (3 Hz), light wheels and a stiff slick give a wheel hop above the
      passenger-car range, and race dampers run near xi = 0.5.

    With ``parts=True`` the car also has typical parts, inside the textbook ranges (Gillespie;
    Dixon, *The Shock Absorber Handbook*) of tyre damping 100-500 N s/m, a bump stop after
    40-80 mm of compression at 3-10 ks, rebound damping 2-3 times the bump damping ``cs``;
    the truck's ct and the race car's gap and rebound ratio are estimates outside them:

    ==========  =====  ===  ======  ==========  ======  =====  ==========  ==========
    name        ct     gap  k_bump  cs_rebound  eta_t   gap    k_bump/ks   cs_reb/cs
    unit        N s/m  mm   kN/m    N s/m               delta
    ==========  =====  ===  ======  ==========  ======  =====  ==========  ==========
    compact       150   50      80        3250  0.0064   2.96           5        2.5
    sedan         200   60     128        4800  0.0080   2.72           5        2.5
    suv           300   70     190        7000  0.0096   3.02           5        2.5
    truck_axle   1500   80    1350       27000  0.0083   2.94           3        2.0
    race_car      200   25     159        4200  0.0134   4.08           3        1.5
    ==========  =====  ===  ======  ==========  ======  =====  ==========  ==========

    Parameters
    ----------
    name : str
        One of ``"compact"``, ``"sedan"``, ``"suv"``, ``"truck_axle"``, ``"race_car"``
        (the keys of ``PRESETS``).
    parts : bool, default False
        Add the typical tyre damper, bump stop and rebound damping of the table above. By
        default the car has none (the paper's model), exactly as in ``PRESETS``.

    Returns
    -------
    QuarterCar

    Examples
    --------
    >>> preset("truck_axle")
    QuarterCar(ms=4500.0, mu=500.0, ks=450000.0, kt=1800000.0, cs=13500.0, g=9.81)
    >>> preset("sedan", parts=True)  # doctest: +NORMALIZE_WHITESPACE
    QuarterCar(ms=400.0, mu=50.0, ks=25600.0, kt=200000.0, cs=1920.0, g=9.81, ct_n_s_per_m=200.0,
               bump_stop_gap_m=0.06, k_bump_n_per_m=128000.0, cs_rebound_n_s_per_m=4800.0)
    >>> preset("bus")
    Traceback (most recent call last):
    ...
    ValueError: unknown preset 'bus'; allowed: compact, sedan, suv, truck_axle, race_car
    """
    try:
        car = PRESETS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown preset {name!r}; allowed: {', '.join(PRESETS)}") from None
    if not isinstance(parts, bool):
        raise ValueError(f"parts must be True or False; got {parts!r}")
    if not parts:
        return car
    ct, gap, k_bump, cs_rebound = _PRESET_PARTS[name]
    return dataclasses.replace(car, ct_n_s_per_m=ct, bump_stop_gap_m=gap, k_bump_n_per_m=k_bump, cs_rebound_n_s_per_m=cs_rebound)


def frequency_ratio(speed_kmh, wavelength_m: float, *, scales: Scales) -> np.ndarray:
    """Frequency ratio r = omega / omega_s of a sinusoidal road driven over at a speed.

    The wheel is excited at omega = 2 pi v / lambda (rad/s), v in m/s.

    Parameters
    ----------
    speed_kmh : float or array_like
        Speed in km/h, >= 0.
    wavelength_m : float
        Road wavelength lambda in m, > 0.
    scales : Scales
        For omega_s (e.g. ``car.scales``).

    Returns
    -------
    numpy.ndarray
        r with the shape of ``speed_kmh``.

    Examples
    --------
    >>> scales = preset("sedan").scales  # omega_s = 8 rad/s
    >>> round(float(frequency_ratio(36.0, 2 * np.pi, scales=scales)), 12)  # 10 m/s: omega = 10 rad/s
    1.25
    """
    speed = check_real_array("speed_kmh", speed_kmh, lower=0.0, unit="km/h")
    wavelength = check_real("wavelength_m", wavelength_m, lower=0.0, inclusive=False, unit="m")
    scales = _check_scales(scales)
    return 2.0 * np.pi * (speed / KMH_PER_M_PER_S) / (wavelength * scales.omega_s)


def road_speed_kmh(r, wavelength_m: float, *, scales: Scales) -> np.ndarray:
    """Speed in km/h at which a road of a given wavelength excites frequency ratio r.

    The inverse of :func:`frequency_ratio`: v = r omega_s lambda / (2 pi).

    Parameters
    ----------
    r : float or array_like
        Frequency ratio omega / omega_s, >= 0.
    wavelength_m : float
        Road wavelength in m, > 0.
    scales : Scales

    Returns
    -------
    numpy.ndarray
        Speeds in km/h, with the shape of ``r``.

    Examples
    --------
    >>> scales = preset("sedan").scales
    >>> road_speed_kmh([0.0, 1.25], 2 * np.pi, scales=scales).round(12)
    array([ 0., 36.])
    """
    r = check_parameter_array("r", r)
    wavelength = check_real("wavelength_m", wavelength_m, lower=0.0, inclusive=False, unit="m")
    scales = _check_scales(scales)
    return KMH_PER_M_PER_S * r * scales.omega_s * wavelength / (2.0 * np.pi)


def _check_scales(scales: object) -> Scales:
    hint = "For a QuarterCar, pass car.scales." if isinstance(scales, QuarterCar) else "A QuarterCar has them as car.scales."
    return check_instance("scales", scales, Scales, hint)
