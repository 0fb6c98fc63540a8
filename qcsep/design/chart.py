"""The designer's chart over (ks, cs): comfort, rattle space, road holding and the paper's separation check.

:func:`design_chart` evaluates every metric of :func:`qcsep.design.ride_metrics` on a grid of
spring stiffnesses and damper rates for one body, wheel and tyre (closed forms on one shared
frequency grid, :mod:`qcsep.design.metrics`), and, for a harmonic road of the paper, whether
the linear model separates anywhere in a band of speeds. That check is exact: the separation
points of eq. (5) (:func:`qcsep.separation_points_many`, roots of the separation polynomial)
bound the separated intervals of r, and the speed band maps to an interval of r; no speed grid.
:func:`pareto_front` picks the designs no other design beats in both comfort and road holding.
"""

from __future__ import annotations

import math

import numpy as np

from qcsep._validate import check_real, check_real_array
from qcsep.design.metrics import _check_car, _check_class, _check_travel_limit, _metrics_from_variances, _spectral_variances
from qcsep.dimensional import BODY_FREQUENCY_RANGE_HZ, KMH_PER_M_PER_S, QuarterCar
from qcsep.linear import separation_points_many

__all__ = ["design_chart", "pareto_front", "harmonic_separates", "HOLDING_METRICS"]

#: The road-holding measures :func:`pareto_front` can trade against comfort.
HOLDING_METRICS = ("dlc", "lift_off_probability")
_MAX_DESIGNS = 4_000_000


def _check_grid(name: str, values, unit: str, *, lower: float = 0.0) -> np.ndarray:
    """A 1-d, strictly increasing grid of at least 2 values > ``lower`` (internal)."""
    grid = check_real_array(name, values, lower=lower, inclusive=False, unit=unit)
    if grid.ndim != 1 or grid.size < 2:
        raise ValueError(f"{name} must be a 1-d grid of at least 2 values ({unit}); got shape {grid.shape}")
    steps = np.diff(grid)
    if not np.all(steps > 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ValueError(f"{name} must be strictly increasing; {name}[{i}] = {grid[i]:g} follows {name}[{i - 1}] = {grid[i - 1]:g}")
    return grid


def _check_ks_range(name: str, ks: np.ndarray, ms: float) -> None:
    """Every stiffness gives a body frequency in BODY_FREQUENCY_RANGE_HZ (the range QuarterCar allows)."""
    lo, hi = (ms * (2.0 * math.pi * f) ** 2 for f in BODY_FREQUENCY_RANGE_HZ)
    if ks.min() < lo or ks.max() > hi:
        bad = ks.min() if ks.min() < lo else ks.max()
        raise ValueError(
            f"{name} must lie in [{lo:.6g}, {hi:.6g}] N/m for ms = {ms:g} kg (body frequency "
            f"{BODY_FREQUENCY_RANGE_HZ[0]:g}-{BODY_FREQUENCY_RANGE_HZ[1]:g} Hz); got {bad:g}"
        )


def _check_harmonic(harmonic) -> dict | None:
    if harmonic is None:
        return None
    if not isinstance(harmonic, dict) or set(harmonic) != {"amplitude_mm", "wavelength_m", "speed_kmh"}:
        raise ValueError(f"harmonic must be a dict with the keys amplitude_mm, wavelength_m and speed_kmh=(low, high); got {harmonic!r}")
    band = harmonic["speed_kmh"]
    if isinstance(band, (str, bytes)) or not hasattr(band, "__len__") or len(band) != 2:
        raise ValueError(f"harmonic['speed_kmh'] must be a pair (low, high) of speeds in km/h; got {band!r}")
    low = check_real("harmonic['speed_kmh'] low", band[0], lower=0.0, unit="km/h")
    high = check_real("harmonic['speed_kmh'] high", band[1], lower=0.0, inclusive=False, unit="km/h")
    if not low < high:
        raise ValueError(f"harmonic['speed_kmh'] must have low < high; got ({low:g}, {high:g})")
    return dict(
        amplitude_mm=check_real("harmonic['amplitude_mm']", harmonic["amplitude_mm"], lower=0.0, inclusive=False, unit="mm"),
        wavelength_m=check_real("harmonic['wavelength_m']", harmonic["wavelength_m"], lower=0.0, inclusive=False, unit="m"),
        speed_kmh=(low, high),
    )


def harmonic_separates(car: QuarterCar, ks_n_per_m, cs_n_s_per_m, *, amplitude_mm: float, wavelength_m: float, speed_kmh) -> np.ndarray:
    """Whether the paper's linear model separates anywhere in a speed band, for each (ks, cs) design.

    For the road y0 cos(2 pi v t / lambda) the car separates at frequency ratio r iff
    Y0 |Xt/Y0|(r) > 1 (eq. 5). |Xt/Y0| is 0 at r = 0, so the separated set is (r1, r2), (r3, r4),
    ... between the ascending separation points (a last one unpaired: separated to r = inf); the
    band [v_low, v_high] is r in [2 pi v_low / (lambda omega_s), 2 pi v_high / (lambda omega_s)].

    Parameters
    ----------
    car : QuarterCar
        Its masses, tyre and g; its ks and cs are replaced by the grid's.
    ks_n_per_m, cs_n_s_per_m : array_like
        1-d grids of spring stiffness (N/m, > 0) and damping (N s/m, >= 0).
    amplitude_mm : float
        Road amplitude y0 (half the peak-to-peak height), mm, > 0.
    wavelength_m : float
        Road wavelength, m, > 0.
    speed_kmh : (float, float)
        The band of speeds (low, high) in km/h, 0 <= low < high.

    Returns
    -------
    numpy.ndarray of bool
        Shape (len(ks), len(cs)).

    Examples
    --------
    >>> import qcsep
    >>> sedan = qcsep.preset("sedan")
    >>> harmonic_separates(sedan, [20e3, 30e3], [500.0, 3000.0], amplitude_mm=10.0, wavelength_m=1.0, speed_kmh=(30, 60)).tolist()
    [[True, False], [True, False]]
    """
    car = _check_car(car)
    h = _check_harmonic(dict(amplitude_mm=amplitude_mm, wavelength_m=wavelength_m, speed_kmh=speed_kmh))
    assert h is not None  # a road was given, so the check returns it
    ks = check_real_array("ks_n_per_m", ks_n_per_m, lower=0.0, inclusive=False, unit="N/m").ravel()
    cs = check_real_array("cs_n_s_per_m", cs_n_s_per_m, lower=0.0, unit="N s/m").ravel()
    return _harmonic_separates(car, ks, cs, h)


def _harmonic_separates(car: QuarterCar, ks: np.ndarray, cs: np.ndarray, h: dict) -> np.ndarray:
    eps = car.ms / car.mu
    delta_mm = 1e3 * (car.ms + car.mu) * car.g / car.kt
    kk, cc = np.meshgrid(ks, cs, indexing="ij")
    alpha = np.sqrt(eps * car.kt / kk)
    xi = cc / (2.0 * np.sqrt(kk * car.ms))
    points = separation_points_many(alpha, eps, xi=xi, y0=h["amplitude_mm"] / delta_mm)  # (n, 4), NaN-padded
    omega_s = np.sqrt(kk.ravel() / car.ms)
    to_r = 2.0 * math.pi / (h["wavelength_m"] * omega_s) / KMH_PER_M_PER_S
    r_lo, r_hi = h["speed_kmh"][0] * to_r, h["speed_kmh"][1] * to_r
    starts, ends = points[:, 0::2], points[:, 1::2]
    ends = np.where(np.isnan(ends) & ~np.isnan(starts), np.inf, ends)  # an unpaired last point: separated beyond it
    with np.errstate(invalid="ignore"):  # NaN compares False: no interval there
        overlap = (starts < r_hi[:, None]) & (ends > r_lo[:, None])
    return overlap.any(axis=1).reshape(kk.shape)


def design_chart(
    car: QuarterCar,
    road_class: str,
    *,
    speed_kmh: float,
    ks_n_per_m,
    cs_n_s_per_m,
    travel_limit_m: float | None = None,
    harmonic: dict | None = None,
    waviness: float = 2.0,
):
    """The designer's chart: every ride metric over a grid of springs and dampers.

    Parameters
    ----------
    car : QuarterCar
        The body, wheel and tyre (ms, mu, kt, g); its own ks and cs are kept as attributes
        ``car_ks_n_per_m`` and ``car_cs_n_s_per_m`` (to mark the car's design).
    road_class : str
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float
        Driving speed in km/h, > 0.
    ks_n_per_m : array_like
        Strictly increasing spring stiffnesses (wheel rates) in N/m, each giving a body
        frequency in 0.3-20 Hz.
    cs_n_s_per_m : array_like
        Strictly increasing damping rates in N s/m, > 0.
    travel_limit_m : float, optional
        Suspension travel to the stops in m, in (0, 2]: adds ``travel_exceedance_probability``.
    harmonic : dict, optional
        ``dict(amplitude_mm=..., wavelength_m=..., speed_kmh=(low, high))``: adds
        ``harmonic_separates``, whether the paper's linear model separates anywhere in that band.
    waviness : float, default 2.0

    Returns
    -------
    xarray.Dataset
        (xarray comes with the ``atlas`` extra, which ``.[lab]`` includes.) Dimensions ``ks_n_per_m`` and ``cs_n_s_per_m``; variables ``a_w_m_per_s2``,
        ``acceleration_rms_m_per_s2``, ``travel_rms_m``, ``travel_exceedance_probability``
        (NaN without a limit), ``dlc``, ``lift_off_probability``, ``lift_offs_per_km`` and
        ``harmonic_separates`` (with ``harmonic``); the inputs as attributes.

    Examples
    --------
    >>> import numpy as np, qcsep
    >>> chart = design_chart(qcsep.preset("sedan"), "C", speed_kmh=100.0, ks_n_per_m=np.linspace(15e3, 60e3, 4),
    ...                      cs_n_s_per_m=np.linspace(1000.0, 4000.0, 3), travel_limit_m=0.08)
    >>> chart.a_w_m_per_s2.shape
    (4, 3)
    >>> float(chart.a_w_m_per_s2.min()) < float(chart.a_w_m_per_s2.max())
    True
    """
    import xarray as xr

    car = _check_car(car)
    road_class = _check_class(road_class)
    speed = check_real("speed_kmh", speed_kmh, lower=0.0, inclusive=False, unit="km/h")
    check_real("waviness", waviness, lower=0.0, upper=4.0, inclusive=False)
    ks = _check_grid("ks_n_per_m", ks_n_per_m, "N/m")
    cs = _check_grid("cs_n_s_per_m", cs_n_s_per_m, "N s/m")
    _check_ks_range("ks_n_per_m", ks, car.ms)
    if ks.size * cs.size > _MAX_DESIGNS:
        raise ValueError(f"ks_n_per_m x cs_n_s_per_m must hold at most {_MAX_DESIGNS} designs; got {ks.size} x {cs.size}")
    limit = _check_travel_limit(travel_limit_m)
    h = _check_harmonic(harmonic)
    metrics = _metrics_from_variances(car, speed, _spectral_variances(car, road_class, speed, ks, cs, waviness), limit)
    dims = ("ks_n_per_m", "cs_n_s_per_m")
    data = {name: (dims, values) for name, values in metrics.items() if name != "lift_offs_per_s"}
    if h is not None:
        data["harmonic_separates"] = (dims, _harmonic_separates(car, ks, cs, h))
    attrs = dict(
        road_class=road_class,
        speed_kmh=speed,
        waviness=waviness,
        ms=car.ms,
        mu=car.mu,
        kt=car.kt,
        g=car.g,
        car_ks_n_per_m=car.ks,
        car_cs_n_s_per_m=car.cs,
        travel_limit_m=np.nan if limit is None else limit,
    )
    if h is not None:
        attrs.update(harmonic_amplitude_mm=h["amplitude_mm"], harmonic_wavelength_m=h["wavelength_m"], harmonic_speed_kmh=list(h["speed_kmh"]))
    return xr.Dataset(data, coords={"ks_n_per_m": ks, "cs_n_s_per_m": cs}, attrs=attrs)


def pareto_front(chart, holding: str = "dlc", *, max_travel_exceedance_probability: float | None = None):
    """The designs of a chart that no other design beats in both comfort (a_w) and road holding.

    Parameters
    ----------
    chart : xarray.Dataset
        From :func:`design_chart`.
    holding : {"dlc", "lift_off_probability"}
        The road-holding measure traded against a_w.
    max_travel_exceedance_probability : float, optional
        Only designs whose travel exceeds the chart's limit at most this share of the time, in
        (0, 1) (the chart needs ``travel_limit_m``); default: every design.

    Returns
    -------
    xarray.Dataset
        Dimension ``design``, ordered by increasing a_w (so decreasing road-holding measure):
        ``ks_n_per_m``, ``cs_n_s_per_m``, ``a_w_m_per_s2``, ``dlc``, ``lift_off_probability``
        and ``travel_rms_m`` of each front design.

    Examples
    --------
    >>> import numpy as np, qcsep
    >>> chart = design_chart(qcsep.preset("sedan"), "C", speed_kmh=100.0, ks_n_per_m=np.linspace(15e3, 60e3, 10),
    ...                      cs_n_s_per_m=np.linspace(500.0, 6000.0, 12))
    >>> front = pareto_front(chart)
    >>> bool(np.all(np.diff(front.a_w_m_per_s2) > 0) and np.all(np.diff(front.dlc) < 0))
    True
    """
    import xarray as xr

    if not isinstance(chart, xr.Dataset) or "a_w_m_per_s2" not in chart:
        raise ValueError("chart must be an xarray.Dataset from qcsep.design_chart(...)")
    if holding not in HOLDING_METRICS:
        raise ValueError(f"holding must be one of {list(HOLDING_METRICS)}; got {holding!r}")
    kk, cc = np.meshgrid(chart.ks_n_per_m.values, chart.cs_n_s_per_m.values, indexing="ij")
    keep = np.ones(kk.shape, bool)
    if max_travel_exceedance_probability is not None:
        p = check_real("max_travel_exceedance_probability", max_travel_exceedance_probability, lower=0.0, upper=1.0, inclusive=False)
        if p >= 1.0:
            raise ValueError(f"max_travel_exceedance_probability must be a finite real number in (0, 1); got {p!r}")
        if np.isnan(chart.attrs.get("travel_limit_m", np.nan)):
            raise ValueError("max_travel_exceedance_probability needs a chart with travel_limit_m (design_chart(..., travel_limit_m=...))")
        keep = chart.travel_exceedance_probability.values <= p
    comfort = chart.a_w_m_per_s2.values[keep]
    road = chart[holding].values[keep]
    order = np.lexsort((road, comfort))  # by a_w, ties by the holding measure
    best = np.minimum.accumulate(road[order])
    # On the front: strictly better road holding than every design with less (or equal) a_w.
    front = order[np.concatenate([[True], road[order][1:] < best[:-1]])] if order.size else order
    pick = {name: chart[name].values[keep][front] for name in ("a_w_m_per_s2", "dlc", "lift_off_probability", "travel_rms_m")}
    return xr.Dataset(
        {name: ("design", v) for name, v in pick.items()} | {"ks_n_per_m": ("design", kk[keep][front]), "cs_n_s_per_m": ("design", cc[keep][front])},
        attrs=dict(holding=holding, **{k: chart.attrs[k] for k in ("road_class", "speed_kmh")}),
    )
