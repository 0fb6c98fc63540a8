"""From a real road to the risk of lift-off: ISO 8608 random roads, dynamic load, exact switching.

The paper excites the car with one sine; a real road is random. ISO 8608 classifies roads by the
displacement power spectral density (one-sided, m^3 = m^2 per cycle/m) of their profile,

    Gd(n) = Gd(n0) (n / n0)^(-w),   n0 = 0.1 cycles/m,

with the geometric-mean Gd(n0) of class A = 16e-6 m^3 and each class four times the previous
(B = 64e-6, ..., H = 262144e-6) and the waviness w = 2.

Two answers to "how often does my wheel leave the road?":

* **linear (Gaussian)**: the in-contact car (eqs. 1-2, tire damping neglected) is a linear
  filter; the tire force is Gaussian with standard deviation sigma_F, the dynamic load
  coefficient is DLC = sigma_F / static load, the share of time with a negative (pulling) tire
  force is Phi(-1 / DLC), and Rice's formula gives the rate of such events,
  (sigma_F' / sigma_F) exp(-1 / (2 DLC^2)) / (2 pi).
* **exact**: :func:`simulate_road` runs the switching car (eqs. 1-3) over a sampled profile,
  exactly (see :mod:`qcsep.switching.road_propagator`), and counts what really happens.

The Gaussian answer assumes that a wheel which "would pull" is still attached, and a symmetric
distribution never puts more than half the time below zero. The real wheel flies instead, on a
ballistic arc that lands later than the linear force turns positive, and its clipped force
still carries the weight on average. So the two agree for small DLC (up to about 0.5) and part
at large DLC, where the exact share of time in the air keeps growing towards 1 (notebook 13).

Examples
--------
>>> import qcsep
>>> car = qcsep.preset("sedan")
>>> float(iso8608_psd(0.1, "C"))  # m^3, at n0
0.000256
>>> round(float(dynamic_load_coefficient(car, "D", speed_kmh=100.0)), 4)
0.4442
>>> round(float(lift_off_probability(car, "D", speed_kmh=100.0)), 4)  # Phi(-1 / DLC)
0.0122
>>> road = iso8608_profile("C", length_m=200.0, seed=1)
>>> response = simulate_road(car, road, speed_kmh=100.0)
>>> response.lift_offs, round(response.flight_fraction, 5)
(0, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.special

from qcsep.road.response import DX_MIN_M, MIN_SAMPLES_PER_WHEEL_HOP, RoadProfile, check_speed_kmh, simulate_road
from qcsep._progress import progress_bar
from qcsep._validate import check_instance, check_integer, check_real, check_real_array
from qcsep.dimensional import KMH_PER_M_PER_S, QuarterCar
from qcsep.linear import UndampedResonanceError, relative_amplitude

__all__ = [
    "ROAD_CLASSES",
    "ISO_BAND",
    "N0",
    "LiftOffRate",
    "iso8608_psd",
    "iso8608_profile",
    "dynamic_load_coefficient",
    "lift_off_probability",
    "lift_off_rate",
    "LiftOffComparison",
    "lift_off_monte_carlo",
    "SPATIAL_FREQUENCY_RANGE",
]

#: Geometric-mean Gd(n0) of each ISO 8608 class in m^3 (A = 16e-6, each class 4x the previous).
ROAD_CLASSES: dict[str, float] = {name: 16e-6 * 4.0**i for i, name in enumerate("ABCDEFGH")}
#: Reference spatial frequency n0 of ISO 8608, cycles/m.
N0 = 0.1
#: Spatial-frequency band of ISO 8608 (cycles/m): wavelengths from 0.35 m to 91 m.
ISO_BAND = (0.011, 2.83)
#: Largest number of profile samples (1000 km at 5 cm), about 160 MB of state.
MAX_ROAD_SAMPLES = 20_000_000
#: Spatial frequencies :func:`iso8608_psd` takes, cycles/m: wavelengths from 1 nm to a million km,
#: far beyond any road, where Gd stays a finite, normal number for every class and waviness.
SPATIAL_FREQUENCY_RANGE = (1e-9, 1e9)
_MAX_NODES = 2_000_000  # quadrature nodes evaluated at once (16 MB per array)


def _check_class(road_class) -> float:
    if not isinstance(road_class, str) or road_class not in ROAD_CLASSES:
        raise ValueError(f"road_class must be one of the ISO 8608 classes A-H ({', '.join(ROAD_CLASSES)}); got {road_class!r}")
    return ROAD_CLASSES[road_class]


def _check_waviness(waviness) -> float:
    return check_real("waviness", waviness, lower=0.0, upper=4.0, inclusive=False)


def iso8608_psd(n, road_class: str, *, waviness: float = 2.0) -> np.ndarray:
    """ISO 8608 displacement PSD Gd(n) = Gd(n0) (n / n0)^(-w) of a road class, in m^3.

    One-sided: the profile's variance is the integral of Gd over n >= 0.

    Parameters
    ----------
    n : float or array_like
        Spatial frequency in cycles/m, in ``SPATIAL_FREQUENCY_RANGE`` (1e-9 to 1e9).
    road_class : str
        ISO 8608 class, ``"A"`` (very good) to ``"H"`` (very poor).
    waviness : float, default 2.0
        Exponent w of the power law, in (0, 4].

    Returns
    -------
    numpy.ndarray
        Gd(n) in m^3 (m^2 per cycle/m), with the shape of ``n``.

    Examples
    --------
    >>> iso8608_psd([0.1, 1.0], "A").tolist()
    [1.6e-05, 1.6e-07]
    >>> iso8608_psd(0.1, "Z")
    Traceback (most recent call last):
    ...
    ValueError: road_class must be one of the ISO 8608 classes A-H (A, B, C, D, E, F, G, H); got 'Z'
    """
    gd0 = _check_class(road_class)
    w = _check_waviness(waviness)
    n = check_real_array("n", n, lower=SPATIAL_FREQUENCY_RANGE[0], upper=SPATIAL_FREQUENCY_RANGE[1], unit="cycles/m")
    return gd0 * (n / N0) ** (-w)


def iso8608_profile(road_class: str, length_m: float, *, dx_m: float = 0.05, seed: int | None = None, waviness: float = 2.0) -> RoadProfile:
    """A random road profile with the ISO 8608 PSD of a class over the band 0.011-2.83 cycles/m.

    A sum of harmonics at the spatial frequencies k / L of the band, each with the amplitude
    sqrt(2 Gd(n_k) / L) that carries the PSD's share of variance and a uniformly random phase
    (Da Silva 2004; summed by one inverse real FFT). The profile is periodic with period
    L = ``dx_m * round(length_m / dx_m)`` and Gaussian to a good approximation (many
    independent harmonics). No library was used: the well-known package ``roadprofile``
    does the same sum but is GPL-licensed (qcsep is MIT) and gives no control of the band.

    Parameters
    ----------
    road_class : str
        ISO 8608 class ``"A"``-``"H"``.
    length_m : float
        Road length in m, > 0 (at least 2 ``dx_m``); wavelengths above it are absent.
    dx_m : float, default 0.05
        Sample spacing in m, in [``DX_MIN_M``, 1 / (2 x 2.83)] = [1e-6, 0.176678]: the band's
        upper edge 2.83 cycles/m must lie at or below the Nyquist frequency 1 / (2 dx).
    seed : int or None
        Seed of numpy's default generator; the same seed gives the same profile.
        None draws a fresh one.
    waviness : float, default 2.0
        Exponent w of the PSD.

    Returns
    -------
    RoadProfile
        ``x_m = dx_m * arange(N + 1)`` from 0 to L; the heights (m) have zero mean.

    Examples
    --------
    >>> road = iso8608_profile("C", length_m=1000.0, seed=7)
    >>> road.x_m.size, road.dx_m
    (20001, 0.05)
    >>> round(float(road.height_m.std()) * 1e3, 2)  # mm; the law over the band gives 15.23 mm
    15.58
    >>> iso8608_profile("C", length_m=-5.0)
    Traceback (most recent call last):
    ...
    ValueError: length_m must be a finite real number > 0 (m); got -5.0
    """
    gd0 = _check_class(road_class)
    w = _check_waviness(waviness)
    length = check_real("length_m", length_m, lower=0.0, inclusive=False, unit="m")
    dx = check_real("dx_m", dx_m, lower=DX_MIN_M, upper=1.0 / (2.0 * ISO_BAND[1]), unit="m")
    if seed is not None:
        seed = check_integer("seed", seed, 0)
    ratio = length / dx  # may be inf (1e308 m, or dx_m = 1e-308): compared before it is rounded
    if ratio > MAX_ROAD_SAMPLES + 0.5:
        raise ValueError(
            f"length_m / dx_m = {ratio:.6g} samples exceeds MAX_ROAD_SAMPLES = {MAX_ROAD_SAMPLES}; "
            f"use length_m <= {MAX_ROAD_SAMPLES * dx:g} m or a coarser dx_m"
        )
    n_samples = round(ratio)
    if n_samples < 2:
        raise ValueError(f"length_m must be at least 2 dx_m = {2 * dx:g} m; got {length:g} m")
    period = n_samples * dx
    n = np.arange(n_samples // 2 + 1) / period  # cycles/m
    in_band = (n >= ISO_BAND[0]) & (n <= ISO_BAND[1])
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * math.pi, size=n.size)
    amplitude = np.zeros(n.size)
    amplitude[in_band] = np.sqrt(2.0 * gd0 * (n[in_band] / N0) ** (-w) / period)
    # irfft(X)[m] = (1/N) sum_k X_k e^(2 pi i k m / N) + c.c.: X_k = N A_k / 2 e^(i phi_k)
    height = np.fft.irfft(0.5 * n_samples * amplitude * np.exp(1j * phase), n=n_samples)
    return RoadProfile(x_m=dx * np.arange(n_samples + 1), height_m=np.append(height, height[0]))


# --------------------------------------------------------------------------- linear statistics


def _check_car(car) -> QuarterCar:
    return check_instance("car", car, QuarterCar, hint="use qcsep.preset(name) or qcsep.QuarterCar(...)")


def _force_moments(car: QuarterCar, road_class: str, speed_kmh, waviness: float):
    """(speeds, sigma of F / static load, sigma of dF/dt / static load in 1/s) over the ISO band.

    With displacements in static tire deflections delta, the dynamic tire force over the
    static load is -Xt, whose transfer function from the road Y is eq. (5)'s Xt/Y at
    r = 2 pi v n / omega_s; the road's PSD in delta units is Gd(n) / delta^2. The integral
    runs over log r: the resonances sit at fixed r for every speed, so they are panel edges,
    and the panels are narrower than half the resonance peaks (composite Gauss-Legendre).
    """
    car = _check_car(car)
    gd0 = _check_class(road_class)
    w = _check_waviness(waviness)
    speed = check_speed_kmh(speed_kmh, array=True)
    susp, scales = car.nondimensional(), car.scales
    v = speed.reshape(-1, 1) / KMH_PER_M_PER_S
    to_r = 2.0 * math.pi * v / scales.omega_s  # r per (cycle/m), per speed
    lo, hi = np.log(ISO_BAND[0] * to_r), np.log(ISO_BAND[1] * to_r)  # (S, 1)
    r_res, zeta = _resonances(susp)
    if susp.xi == 0.0:
        inside = (np.log(r_res) > lo) & (np.log(r_res) < hi)
        if inside.any():
            i, j = np.argwhere(inside)[0]
            raise UndampedResonanceError(
                f"cs = 0: the undamped car's resonance at {r_res[j] * scales.frequency_hz:.3g} Hz lies in the "
                f"road band at speed_kmh = {speed.reshape(-1)[i]:g}, so the linear dynamic load is unbounded; "
                "give the car some damping (cs > 0)"
            )
    edges = np.concatenate([lo, np.clip(np.log(r_res)[None, :], lo, hi), hi], axis=1)  # (S, 4)
    width = min(0.02, 0.5 * max(float(zeta.min()), 1e-4))  # in log r
    panels = max(4, math.ceil(float(np.diff(edges, axis=1).max()) / width))
    x, wq = np.polynomial.legendre.leggauss(8)
    u = ((np.arange(panels)[:, None] + 0.5 * (x + 1.0)) / panels).ravel()  # nodes on [0, 1]
    wu = np.tile(0.5 * wq / panels, panels)
    m0 = np.zeros(v.shape[0])
    m2 = np.zeros(v.shape[0])
    batch = max(1, _MAX_NODES // u.size)  # speeds per pass: a lightly damped car needs many nodes
    for s in range(0, v.shape[0], batch):
        rows = slice(s, s + batch)
        for p in range(3):
            a, b = edges[rows, p : p + 1], edges[rows, p + 1 : p + 2]
            r = np.exp(a + (b - a) * u)
            n = r / to_r[rows]
            g = (b - a) * wu * relative_amplitude(susp, r) ** 2 * gd0 * (n / N0) ** (-w) * n / scales.delta**2
            m0[rows] += g.sum(axis=1)
            m2[rows] += (g * (r * scales.omega_s) ** 2).sum(axis=1)
    return speed, np.sqrt(m0).reshape(speed.shape), np.sqrt(m2).reshape(speed.shape)


def _resonances(susp) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequency ratios of the in-contact car (eqs. 1-2) and their damping ratios."""
    a2, eps, xi = susp.alpha**2, susp.eps, susp.xi
    m = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-1, 1, -2 * xi, 2 * xi], [eps, -eps - a2, 2 * eps * xi, -2 * eps * xi]])
    lam = np.linalg.eigvals(m)
    lam = lam[lam.imag >= 0]
    if lam.size != 2:  # an overdamped mode: two real eigenvalues; use the undamped frequencies
        k = np.array([[1.0, -1.0], [-eps, eps + a2]])
        return np.sqrt(np.sort(np.linalg.eigvals(k).real)), np.ones(2)
    order = np.argsort(np.abs(lam))
    return np.abs(lam)[order], (-lam.real / np.abs(lam))[order]


def dynamic_load_coefficient(car: QuarterCar, road_class: str, *, speed_kmh, waviness: float = 2.0) -> np.ndarray:
    """Dynamic load coefficient DLC = sigma(tire force) / static load of the linear car.

    The in-contact car of eqs. (1)-(2) (tire damping neglected), driven over an ISO 8608 road
    at a constant speed, integrated over the ISO band 0.011-2.83 cycles/m (composite
    Gauss-Legendre in log frequency, the resonances as panel edges, panels narrower than half
    a resonance peak).

    Parameters
    ----------
    car : QuarterCar
    road_class : str
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float or array_like
        Speed(s) in km/h, at least one, in ``SPEED_RANGE_KMH`` (1e-3 to 1e4).
    waviness : float, default 2.0

    Returns
    -------
    numpy.ndarray
        DLC with the shape of ``speed_kmh``.

    Raises
    ------
    qcsep.UndampedResonanceError
        For an undamped car (cs = 0) with a resonance in the band: the variance is infinite.

    Examples
    --------
    >>> import qcsep
    >>> dynamic_load_coefficient(qcsep.preset("sedan"), "B", speed_kmh=[30.0, 60.0, 120.0]).round(4)
    array([0.0576, 0.0849, 0.122 ])
    """
    _, sigma, _ = _force_moments(car, road_class, speed_kmh, waviness)
    return sigma


def lift_off_probability(car: QuarterCar, road_class: str, *, speed_kmh, waviness: float = 2.0) -> np.ndarray:
    """Gaussian estimate Phi(-1 / DLC) of the share of time the wheel is off the road.

    The linear tire force is Gaussian with mean = static load and standard deviation
    DLC * static load; this is the probability that it is negative (the wheel would pull).

    Parameters
    ----------
    car, road_class, speed_kmh, waviness
        As in :func:`dynamic_load_coefficient`.

    Returns
    -------
    numpy.ndarray
        Probability in [0, 0.5), with the shape of ``speed_kmh``.

    Examples
    --------
    >>> import qcsep
    >>> lift_off_probability(qcsep.preset("sedan"), "D", speed_kmh=[50.0, 100.0]).round(4)
    array([0.0006, 0.0122])
    """
    dlc = dynamic_load_coefficient(car, road_class, speed_kmh=speed_kmh, waviness=waviness)
    return scipy.special.ndtr(-1.0 / dlc)


class LiftOffRate(NamedTuple):
    """Rice's rate of lift-offs of the linear (Gaussian) car: ``per_s`` in 1/s, ``per_km`` in 1/km."""

    per_s: np.ndarray
    per_km: np.ndarray


def lift_off_rate(car: QuarterCar, road_class: str, *, speed_kmh, waviness: float = 2.0) -> LiftOffRate:
    """Rice's formula for the rate at which the linear tire force crosses zero downwards.

    nu = (sigma_F' / sigma_F) exp(-1 / (2 DLC^2)) / (2 pi), with sigma_F' the standard
    deviation of the force's time derivative. With tire damping neglected and w = 2 the road's
    slope is white up to the band's edge, so sigma_F' (and the rate) depends on the upper band
    limit 2.83 cycles/m: the rate is a property of the band-limited road.

    Parameters
    ----------
    car, road_class, speed_kmh, waviness
        As in :func:`dynamic_load_coefficient`.

    Returns
    -------
    LiftOffRate
        Lift-offs per second and per km of road, with the shape of ``speed_kmh``.

    Examples
    --------
    >>> import qcsep
    >>> rate = lift_off_rate(qcsep.preset("sedan"), "D", speed_kmh=100.0)
    >>> round(float(rate.per_s), 3), round(float(rate.per_km), 2)
    (1.363, 49.07)
    """
    speed, sigma, sigma_dot = _force_moments(car, road_class, speed_kmh, waviness)
    per_s = sigma_dot / sigma * np.exp(-0.5 / sigma**2) / (2.0 * math.pi)
    return LiftOffRate(per_s=per_s, per_km=per_s * 1e3 / (speed / KMH_PER_M_PER_S))


# --------------------------------------------------------------------------- linear against exact


@dataclass(frozen=True)
class LiftOffComparison:
    """The linear (Gaussian) and the exact (Monte Carlo) lift-off statistics over speeds.

    Attributes
    ----------
    road_class : str
    length_m : float
        Length of the simulated road per speed (the same profile at every speed).
    speed_kmh : numpy.ndarray
    dlc : numpy.ndarray
        Dynamic load coefficient of the linear car.
    gaussian_fraction : numpy.ndarray
        Phi(-1 / DLC): the linear share of time with a pulling tire.
    rice_per_km : numpy.ndarray
        Rice's lift-offs per km.
    exact_fraction : numpy.ndarray
        Share of time in flight of the switching car, after the start-up transient.
    exact_per_km : numpy.ndarray
        Lift-offs per km of the switching car.
    """

    road_class: str
    length_m: float
    speed_kmh: np.ndarray
    dlc: np.ndarray
    gaussian_fraction: np.ndarray
    rice_per_km: np.ndarray
    exact_fraction: np.ndarray
    exact_per_km: np.ndarray


def lift_off_monte_carlo(
    car: QuarterCar,
    road_class: str,
    *,
    speed_kmh,
    length_m: float = 2000.0,
    dx_m: float = 0.05,
    seed: int = 0,
    waviness: float = 2.0,
    progress: bool | None = None,
) -> LiftOffComparison:
    """Linear estimates and exact switching simulations side by side, over speeds.

    One random profile (``seed``) is driven over at every speed, so the curves over speed
    are smooth (common random numbers); its length sets the Monte Carlo scatter, roughly
    1 / sqrt(number of lift-offs).

    Parameters
    ----------
    car : QuarterCar
    road_class : str
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float or array_like
        Speeds in km/h, at least one, in ``SPEED_RANGE_KMH`` and each at least what ``dx_m``
        allows (see :func:`simulate_road`).
    length_m : float, default 2000.0
    dx_m : float, default 0.05
    seed : int, default 0
    waviness : float, default 2.0
    progress : bool or None
        Progress bar over the speeds for runs longer than 2 s; False hides it.

    Returns
    -------
    LiftOffComparison
        Arrays of the shape of ``speed_kmh`` flattened to 1-d.

    Examples
    --------
    >>> import qcsep
    >>> mc = lift_off_monte_carlo(qcsep.preset("sedan"), "E", speed_kmh=[60.0, 120.0], length_m=1000.0)
    >>> mc.dlc.round(3), mc.gaussian_fraction.round(3), mc.exact_fraction.round(3)
    (array([0.679, 0.976]), array([0.07 , 0.153]), array([0.084, 0.197]))
    """
    car = _check_car(car)
    speed = np.atleast_1d(check_speed_kmh(speed_kmh, array=True)).ravel()
    road = iso8608_profile(road_class, length_m, dx_m=dx_m, seed=seed, waviness=waviness)
    slowest = dx_m * MIN_SAMPLES_PER_WHEEL_HOP * car.wheel_hop_frequency_hz * KMH_PER_M_PER_S
    if speed.min() < slowest:
        raise ValueError(
            f"speed_kmh must be >= {slowest:.3g} km/h for dx_m = {dx_m:g} m (the wheel hop at "
            f"{car.wheel_hop_frequency_hz:.3g} Hz needs {MIN_SAMPLES_PER_WHEEL_HOP} samples per period); "
            f"got {speed.min():g}; use a finer dx_m"
        )
    _, sigma, sigma_dot = _force_moments(car, road_class, speed, waviness)
    rice = sigma_dot / sigma * np.exp(-0.5 / sigma**2) / (2.0 * math.pi)
    exact_fraction, exact_per_km = np.empty(speed.size), np.empty(speed.size)
    bar = progress_bar(speed, desc=f"class {road_class}", progress=progress)
    for i, v in enumerate(bar):
        response = simulate_road(car, road, speed_kmh=float(v), progress=False)
        exact_fraction[i], exact_per_km[i] = response.flight_fraction, response.lift_offs_per_km
    return LiftOffComparison(
        road_class=road_class,
        length_m=road.length_m,
        speed_kmh=speed,
        dlc=sigma,
        gaussian_fraction=scipy.special.ndtr(-1.0 / sigma),
        rice_per_km=rice * 1e3 / (speed / KMH_PER_M_PER_S),
        exact_fraction=exact_fraction,
        exact_per_km=exact_per_km,
    )
