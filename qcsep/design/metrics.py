"""Ride metrics of a linear quarter car on an ISO 8608 random road, as spectral integrals.

The in-contact car of eqs. (1)-(2) in SI units (tyre damping neglected), driven at speed v over
a road of one-sided displacement PSD Gd(n) (:func:`qcsep.iso8608_psd`), has for every response
x with transfer function H(omega) from the road height the variance

    sigma_x^2 = integral over the ISO band of |H(2 pi v n)|^2 Gd(n) dn.

With K = ks + i omega cs the three transfer functions share one denominator,

    D = ms omega^2 (mu omega^2 - kt) + K (kt - (ms + mu) omega^2),

    body acceleration  -omega^2 kt K / D,
    suspension travel  kt ms omega^2 / D,
    tyre force         kt omega^2 (ms mu omega^2 - (ms + mu) K) / D   (dynamic part, N),

so |D|^2 = (P + ks Q)^2 + (omega cs Q)^2 with the real P = ms omega^2 (mu omega^2 - kt) and
Q = kt - (ms + mu) omega^2 splits into a part that depends on ks and one that depends on cs.
For a chart over (ks, cs) every integrand is then a few real products on one grid of
frequencies shared by all designs: the whole chart is a handful of array operations, no loop
per design. The quadrature is composite Gauss-Legendre in log n, with panels narrower than half
the narrowest resonance of any design on the grid.

From the variances: the ISO 2631-1 weighted r.m.s. acceleration a_w (the acceleration's PSD
times |W_k(f)|^2, :func:`qcsep.design.iso2631_weighting`), the unweighted r.m.s., the r.m.s.
travel and the probability 2 Phi(-limit / sigma) that the (Gaussian) travel exceeds a limit,
the dynamic load coefficient DLC and, as in :mod:`qcsep.road`, the Gaussian lift-off
probability Phi(-1 / DLC) and Rice's rate of lift-offs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.special
from threadpoolctl import threadpool_limits

from qcsep._validate import check_instance, check_real, check_real_array
from qcsep.design.weighting import comfort_label, iso2631_weighting
from qcsep.dimensional import KMH_PER_M_PER_S, QuarterCar
from qcsep.linear import UndampedResonanceError
from qcsep.road import ISO_BAND, ROAD_CLASSES, iso8608_psd

__all__ = ["RideMetrics", "ride_metrics", "travel_exceedance_probability"]

_GAUSS_ORDER = 4
_MAX_PANEL = 0.05  # in ln n, near the resonances
_COARSE_PANEL = 0.25  # in ln n, away from them: the integrands vary there on scales of _MARGIN or more
_FINE_FACTOR = 1.0  # fine panel width over the smallest damping ratio (relative error ~5e-5)
_MARGIN = 0.3  # in ln n, around the span of resonance frequencies
_CHUNK_ELEMENTS = 1_500_000  # (designs x nodes) per pass: about 12 MB per temporary array


def _check_car(car) -> QuarterCar:
    return check_instance("car", car, QuarterCar, hint="use qcsep.preset(name) or qcsep.QuarterCar(...)")


def _check_class(road_class) -> str:
    if not isinstance(road_class, str) or road_class not in ROAD_CLASSES:
        raise ValueError(f"road_class must be one of the ISO 8608 classes A-H ({', '.join(ROAD_CLASSES)}); got {road_class!r}")
    return road_class


def _check_travel_limit(travel_limit_m) -> float | None:
    if travel_limit_m is None:
        return None
    return check_real("travel_limit_m", travel_limit_m, lower=0.0, inclusive=False, upper=2.0, unit="m")


def travel_exceedance_probability(travel_rms_m, travel_limit_m) -> np.ndarray:
    """Share of time the Gaussian suspension travel exceeds +-limit: 2 Phi(-limit / sigma).

    Parameters
    ----------
    travel_rms_m : float or array_like
        R.m.s. suspension travel sigma in m, > 0.
    travel_limit_m : float
        Travel limit (to the bump or rebound stop) in m, in (0, 2].

    Returns
    -------
    numpy.ndarray
        Probability in [0, 1], with the shape of ``travel_rms_m``.

    Examples
    --------
    >>> round(float(travel_exceedance_probability(0.03, 0.09)), 5)  # 3 sigma
    0.0027
    """
    sigma = check_real_array("travel_rms_m", travel_rms_m, lower=0.0, inclusive=False, unit="m")
    limit = _check_travel_limit(travel_limit_m)
    if limit is None:
        raise ValueError("travel_limit_m must be a finite real number in (0, 2] (m); got None")
    return 2.0 * scipy.special.ndtr(-limit / sigma)


def _modes(ms: float, mu: float, kt: float, ks: float) -> np.ndarray:
    """Undamped natural angular frequencies (rad/s) of the in-contact car, ascending."""
    k = np.array([[ks / ms, -ks / ms], [-ks / mu, (ks + kt) / mu]])
    return np.sqrt(np.sort(np.linalg.eigvals(k).real))


def _nodes(car: QuarterCar, speed: float, ks: np.ndarray, cs: np.ndarray, road_class: str, waviness: float):
    """Angular frequencies (rad/s), temporal frequencies (Hz) and weights w_j such that
    sum_j w_j F(omega_j) = integral over the ISO band of F(2 pi v n) Gd(n) dn, for every design.

    Composite Gauss-Legendre in ln n. A design's integrand is peaked only near its two resonances,
    as narrow (in ln n) as their damping ratio; the resonances of the grid's designs lie between
    those of its softest and stiffest spring, so the panels are fine (as wide as the smallest
    damping ratio of the grid) only there, with a margin, and coarse elsewhere. Against panels
    of 0.002 everywhere the metrics agree to about 5e-5 (relative).
    """
    v = speed / KMH_PER_M_PER_S
    lo, hi = math.log(ISO_BAND[0]), math.log(ISO_BAND[1])
    zeta = _smallest_damping_ratio(car.ms, car.mu, car.kt, ks, cs)
    fine = min(_MAX_PANEL, _FINE_FACTOR * zeta)
    soft, stiff = _modes(car.ms, car.mu, car.kt, float(ks.min())), _modes(car.ms, car.mu, car.kt, float(ks.max()))
    to_log_n = lambda omega: math.log(omega / (2.0 * math.pi * v))  # noqa: E731
    zones = sorted((to_log_n(a) - _MARGIN, to_log_n(b) + _MARGIN) for a, b in zip(soft, stiff))
    if zones[1][0] < zones[0][1]:
        zones = [(zones[0][0], max(zones[0][1], zones[1][1]))]
    edges, widths = [lo], []
    for a, b in zones:
        a, b = max(a, lo), min(b, hi)
        if a >= b:
            continue
        if a > edges[-1]:
            edges.append(a)
            widths.append(_COARSE_PANEL)
        edges.append(b)
        widths.append(fine)
    if edges[-1] < hi:
        edges.append(hi)
        widths.append(_COARSE_PANEL)
    x, wq = np.polynomial.legendre.leggauss(_GAUSS_ORDER)
    log_n_parts: list[np.ndarray] = []
    weight_parts: list[np.ndarray] = []
    for a, b, width in zip(edges[:-1], edges[1:], widths):
        panels = max(1, math.ceil((b - a) / width))
        left = a + (b - a) * np.arange(panels) / panels
        h = (b - a) / panels
        log_n_parts.append((left[:, None] + 0.5 * h * (x + 1.0)).ravel())
        weight_parts.append(np.tile(0.5 * h * wq, panels))
    log_n, weight = np.concatenate(log_n_parts), np.concatenate(weight_parts)
    n = np.exp(log_n)
    weight = weight * n * iso8608_psd(n, road_class, waviness=waviness)
    return 2.0 * math.pi * v * n, v * n, weight


def _smallest_damping_ratio(ms, mu, kt, ks, cs) -> float:
    # The body mode (about sqrt(ks / ms)) and the wheel hop (about sqrt((ks + kt) / mu)); the
    # smallest ratio of the grid sets the fine panels' width (the peaks are that narrow in ln n).
    body = float(cs.min()) / (2.0 * math.sqrt(float(ks.max()) * ms))
    hop = float(cs.min()) / (2.0 * math.sqrt((float(ks.max()) + kt) * mu))
    return min(body, hop)


def _spectral_variances(
    car: QuarterCar, road_class: str, speed_kmh: float, ks_n_per_m, cs_n_s_per_m, waviness: float = 2.0, *, nodes_for: tuple | None = None
) -> dict:
    """Variances of the in-contact responses for every design of the grid ks x cs (internal).

    ``nodes_for=(ks_range, cs_range)`` builds the quadrature for those ranges instead of the
    grid's own: the same nodes for every design in them, so the results are smooth functions of
    (ks, cs) (the optimiser differentiates them).

    Returns a dict of arrays of shape (len(ks), len(cs)): ``acceleration`` and ``weighted``
    ((m/s^2)^2), ``travel`` (m^2), ``force`` (N^2) and ``force_rate`` ((N/s)^2).
    """
    ms, mu, kt = car.ms, car.mu, car.kt
    ks = np.asarray(ks_n_per_m, float).ravel()
    cs = np.asarray(cs_n_s_per_m, float).ravel()
    ks_span, cs_span = (ks, cs) if nodes_for is None else (np.asarray(nodes_for[0], float), np.asarray(nodes_for[1], float))
    omega, f_hz, w = _nodes(car, speed_kmh, ks_span, cs_span, road_class, waviness)
    mass = ms + mu
    om2 = omega**2
    p = ms * om2 * (mu * om2 - kt)
    q = kt - mass * om2
    a = p[None, :] + ks[:, None] * q[None, :]  # (K, N)
    b = cs[:, None] * (omega * q)[None, :]  # (C, N)
    wk2 = iso2631_weighting(f_hz) ** 2
    # Node vectors: acceleration numerators kt^2 omega^4 (ks^2 + omega^2 cs^2), travel kt^2 ms^2 omega^4.
    base = w * kt**2 * om2**2
    vectors = np.stack([base, base * om2, base * wk2, base * wk2 * om2, base * ms**2, base * mass**2 * om2, base * mass**2 * om2**2], axis=1)
    # The tyre force's ks part (ms mu omega^2 - (ms + mu) ks)^2 stays a product (no expanded, cancelling sum).
    force_ks = (ms * mu * om2[None, :] - mass * ks[:, None]) ** 2  # (K, N)
    out = {name: np.empty((ks.size, cs.size)) for name in ("acceleration", "weighted", "travel", "force", "force_rate")}
    rows = max(1, _CHUNK_ELEMENTS // (cs.size * omega.size))
    # Many small matrix products: a multi-threaded BLAS only adds overhead (measured: 200 x 200
    # designs in 3-5 s with threads on a loaded 2-core machine, 0.4 s on one).
    with threadpool_limits(limits=1, user_api="blas"):
        _accumulate(out, a, b, ks, cs, vectors, force_ks, base, om2, rows)
    return out


def _accumulate(out, a, b, ks, cs, vectors, force_ks, base, om2, rows) -> None:
    for start in range(0, ks.size, rows):
        sl = slice(start, start + rows)
        inv = 1.0 / (a[sl, None, :] ** 2 + b[None, :, :] ** 2)  # (k, C, N)
        m = inv @ vectors  # (k, C, 7)
        k2, c2 = ks[sl, None] ** 2, cs[None, :] ** 2
        out["acceleration"][sl] = k2 * m[..., 0] + c2 * m[..., 1]
        out["weighted"][sl] = k2 * m[..., 2] + c2 * m[..., 3]
        out["travel"][sl] = m[..., 4]
        fk = force_ks[sl, None, :] * inv  # (k, C, N)
        out["force"][sl] = fk @ base + c2 * m[..., 5]
        out["force_rate"][sl] = fk @ (base * om2) + c2 * m[..., 6]


@dataclass(frozen=True)
class RideMetrics:
    """Ride metrics of one linear car on an ISO 8608 road, over speeds (arrays of the speeds' shape).

    Attributes
    ----------
    car : QuarterCar
    road_class : str
    speed_kmh : numpy.ndarray
    a_w_m_per_s2 : numpy.ndarray
        ISO 2631-1 W_k-weighted r.m.s. body acceleration, m/s^2.
    acceleration_rms_m_per_s2 : numpy.ndarray
        Unweighted r.m.s. body acceleration, m/s^2.
    travel_rms_m : numpy.ndarray
        R.m.s. suspension travel (body minus wheel), m.
    travel_limit_m : float or None
    travel_exceedance_probability : numpy.ndarray
        Share of time with the travel beyond +-``travel_limit_m`` (NaN without a limit).
    dlc : numpy.ndarray
        Dynamic load coefficient sigma(tyre force) / static load.
    lift_off_probability : numpy.ndarray
        Gaussian share of time with a pulling tyre, Phi(-1 / DLC).
    lift_offs_per_s, lift_offs_per_km : numpy.ndarray
        Rice's rate of lift-offs.
    """

    car: QuarterCar
    road_class: str
    speed_kmh: np.ndarray
    a_w_m_per_s2: np.ndarray
    acceleration_rms_m_per_s2: np.ndarray
    travel_rms_m: np.ndarray
    travel_limit_m: float | None
    travel_exceedance_probability: np.ndarray
    dlc: np.ndarray
    lift_off_probability: np.ndarray
    lift_offs_per_s: np.ndarray
    lift_offs_per_km: np.ndarray

    @property
    def comfort(self) -> np.ndarray:
        """ISO 2631-1 Annex C comfort reaction at each speed."""
        return np.asarray(comfort_label(self.a_w_m_per_s2))


def _metrics_from_variances(car: QuarterCar, speed_kmh: float, var: dict, travel_limit_m: float | None) -> dict:
    """The metrics of :class:`RideMetrics` from :func:`_spectral_variances` (internal)."""
    sigma_f = np.sqrt(var["force"])
    dlc = sigma_f / ((car.ms + car.mu) * car.g)
    travel = np.sqrt(var["travel"])
    per_s = np.sqrt(var["force_rate"]) / sigma_f * np.exp(-0.5 / dlc**2) / (2.0 * math.pi)
    return dict(
        a_w_m_per_s2=np.sqrt(var["weighted"]),
        acceleration_rms_m_per_s2=np.sqrt(var["acceleration"]),
        travel_rms_m=travel,
        travel_exceedance_probability=(
            np.full(travel.shape, np.nan) if travel_limit_m is None else 2.0 * scipy.special.ndtr(-travel_limit_m / travel)
        ),
        dlc=dlc,
        lift_off_probability=scipy.special.ndtr(-1.0 / dlc),
        lift_offs_per_s=per_s,
        lift_offs_per_km=per_s * 1e3 / (speed_kmh / KMH_PER_M_PER_S),
    )


def ride_metrics(car: QuarterCar, road_class: str, *, speed_kmh, travel_limit_m: float | None = None, waviness: float = 2.0) -> RideMetrics:
    """Comfort, rattle space and road holding of a linear car on an ISO 8608 road (spectral integrals).

    The in-contact car of eqs. (1)-(2) in SI units, tyre damping neglected, over the ISO band
    0.011-2.83 cycles/m (as :func:`qcsep.dynamic_load_coefficient`).

    Parameters
    ----------
    car : QuarterCar
        Needs some damping (cs > 0): undamped, the response variances are infinite.
    road_class : str
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float or array_like
        Speed(s) in km/h, > 0.
    travel_limit_m : float, optional
        Suspension travel to the stops in m, in (0, 2]; gives ``travel_exceedance_probability``.
    waviness : float, default 2.0
        Exponent w of the road PSD, in (0, 4].

    Returns
    -------
    RideMetrics
        Arrays with the shape of ``speed_kmh``.

    Raises
    ------
    qcsep.UndampedResonanceError
        For cs = 0.

    Examples
    --------
    >>> import qcsep
    >>> m = ride_metrics(qcsep.preset("sedan"), "C", speed_kmh=[60.0, 120.0], travel_limit_m=0.08)
    >>> m.a_w_m_per_s2.round(3), m.dlc.round(3), (m.travel_rms_m * 1e3).round(1)
    (array([0.994, 1.406]), array([0.17 , 0.244]), array([ 9.9, 14. ]))
    >>> m.comfort.tolist()
    ['fairly uncomfortable to uncomfortable', 'uncomfortable to very uncomfortable']
    """
    car = _check_car(car)
    road_class = _check_class(road_class)
    check_real("waviness", waviness, lower=0.0, upper=4.0, inclusive=False)
    speed = check_real_array("speed_kmh", speed_kmh, lower=0.0, inclusive=False, unit="km/h")
    limit = _check_travel_limit(travel_limit_m)
    if car.cs == 0.0:
        raise UndampedResonanceError(
            "cs = 0: the undamped car's resonances lie in the road band, so every response variance is infinite; give the car some damping (cs > 0)"
        )
    flat = speed.reshape(-1)
    rows = []
    for v in flat:
        var = _spectral_variances(car, road_class, float(v), [car.ks], [car.cs], waviness)
        rows.append({k: float(x[0, 0]) for k, x in _metrics_from_variances(car, float(v), var, limit).items()})
    arrays = {k: np.array([r[k] for r in rows]).reshape(speed.shape) for k in rows[0]}
    return RideMetrics(car=car, road_class=road_class, speed_kmh=speed, travel_limit_m=limit, **arrays)
