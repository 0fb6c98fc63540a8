"""Linear (in-contact) frequency response, exact separation points and the closed-form boundary.

All formulas are derived with sympy in :mod:`qcsep.linear.symbolic` and :mod:`qcsep.linear.stable_forms`; their lambdified
numpy code is committed as :mod:`qcsep.linear._numeric_forms` (checked against the derivation by the tests), so no
answer here waits for sympy. Nothing here is a grid search.
The wheel is *separated* at a frequency ratio r when the linear relative tire displacement
reaches the static tire deflection, y0 * |Xt/Y0| > 1 (paper, section 2.2 and eq. 5):
beyond that the tire would have to pull on the road, which it cannot.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from qcsep.linear import _numeric_forms as forms
from qcsep.linear._batched_roots import MAX_SEPARATION_POINTS, squared_separation_points
from qcsep._validate import check_parameter, check_parameter_array, check_real
from qcsep.suspension import Suspension, check_suspension

__all__ = [
    "relative_amplitude",
    "separation_points",
    "separation_points_many",
    "separation_boundary",
    "separation_band",
    "is_separated",
    "contact_intervals",
    "critical_damping",
    "damping_invariant_points",
    "steady_state_amplitudes",
    "ContactInterval",
]

# damping_invariant_points: a root counts as real when its imaginary part is this small
# relative to its modulus.
_REAL_ROOT_TOL = 1e-7
# Cars per batch in separation_points_many: large enough that numpy's per-call overhead is
# negligible, small enough that the working arrays stay bounded (10^7 cars at once).
_CHUNK = 1 << 16
# Below this r, s^4 cannot overflow and relative_amplitude skips the homogeneous coordinates.
_R_GROUPED_MAX = 1e30


def _homogeneous_coordinates(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x = s / m and w = 1 / m with m = max(s, 1), s = r^2, without forming s (no overflow at any r).

    Every polynomial of degree k in s divided by m^k is then a polynomial in x, w with O(1) terms
    (see :mod:`qcsep.linear.stable_forms`); at r <= 1, x = s and w = 1 exactly.
    """
    m = np.maximum(r, 1.0)
    t = r / m
    inv = 1.0 / m
    return t * t, inv * inv


def relative_amplitude(car: Suspension, r) -> np.ndarray:
    """Linear relative tire displacement amplitude |Xt/Y0| (paper, eq. 5).

    Parameters
    ----------
    car : Suspension
        The car; ``y0`` does not enter (the ratio is independent of the road amplitude).
    r : float or array_like
        Frequency ratio omega / omega_s (angular frequencies), >= 0.

    Returns
    -------
    numpy.ndarray
        |Xt/Y0| with the shape of ``r``: 0 at r = 0, tending to 1 as r grows, and
        ``inf`` exactly at an undamped (xi = 0) resonance.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> float(relative_amplitude(car, 0.0))
    0.0
    >>> round(float(relative_amplitude(car, 4.39574)), 5)
    1.0
    """
    r = check_parameter_array("r", r)
    car = check_suspension(car)
    alpha, eps, xi = car.alpha, car.eps, car.xi
    s_1, s_2 = forms.undamped_resonances_squared(alpha, eps)
    if r.size and r.max() > _R_GROUPED_MAX:
        x, w = _homogeneous_coordinates(r)
        num, den = forms.amplitude_homogeneous(x, w, alpha, eps, xi, s_1, s_2)
    else:  # the same form at m = 1, scalar coefficients grouped (speed: bench/bench_linear.py)
        x = r * r
        k_d = 4.0 * xi * xi
        num, den = forms.amplitude_grouped(x, k_d * (1.0 + eps) ** 2, k_d, 1.0 + eps, alpha * alpha, s_1, s_2)
    # den is a sum of squares: 0 only at an undamped resonance, where the answer is inf.
    with np.errstate(divide="ignore", invalid="ignore"):
        return x * np.sqrt(num / den)


def is_separated(r, alpha, *, eps, xi, y0=1.0) -> np.ndarray:
    """Whether the linear response would make the tire pull: y0 * |Xt/Y0| > 1.

    Parameters
    ----------
    r, alpha, eps, xi, y0 : float or array_like
        Frequency ratio (>= 0), stiffness ratio (> 0), mass ratio (> 0), damping ratio
        (>= 0) and road amplitude (> 0); broadcast against each other.

    Returns
    -------
    numpy.ndarray of bool
        True where the wheel separates from the road (strictly beyond the boundary).

    Examples
    --------
    >>> is_separated([4.0, 4.5], 6, eps=4, xi=0.4).tolist()
    [False, True]
    >>> bool(is_separated(3, 2, eps=4, xi=0.4))  # the paper's point P of Fig. 4
    True
    """
    r, alpha, eps, xi, y0 = _broadcast_checked(r=r, alpha=alpha, eps=eps, xi=xi, y0=y0)
    return _separation_margin(r, alpha, eps, xi, y0) > 0


def _separation_margin(r, alpha, eps, xi, y0) -> np.ndarray:
    """A number with the sign of y0^2 |N|^2 - |D|^2: positive exactly where the wheel separates.

    The bracket -Q beta^2 + 2 R beta + (y0^2 - 1) M of :mod:`qcsep.linear.symbolic`
    (beta = (alpha / r)^2, all terms O(1) at any r), so the s^4 terms that cancel in
    y0^2 |N|^2 - |D|^2 at y0 = 1 are never formed; at y0 = 1 its factor beta > 0 is left out,
    so the sign survives even where beta underflows (r > 1e154). Far below y0 = 1 (separation
    only on a resonance) y0^2 M - |D|^2 / (x^2 m^2) with |D|^2 factored at the resonances is
    the accurate form; the one with the smaller terms is used.
    """
    x, w = _homogeneous_coordinates(r)
    q, rr, m = forms.separation_terms_homogeneous(x, w, eps, xi)
    s_1, s_2 = forms.undamped_resonances_squared(alpha, eps)
    _, den2 = forms.amplitude_squared_homogeneous(x, w, alpha, eps, xi, s_1, s_2)
    # r = 0 gives beta = inf and a margin of -inf: in contact, as |Xt/Y0| = 0 there.
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        beta = alpha * alpha * w / x
        linear_part = 2.0 * rr - q * beta
        y2m = (y0 - 1.0) * (y0 + 1.0) * m
        margin_a = np.where(y0 == 1.0, linear_part, beta * linear_part + y2m)
        scale_a = beta * (2.0 * np.abs(rr) + q * beta) + np.abs(y2m)
        d = den2 / (x * x)
        margin_b = y0 * y0 * m - d
        scale_b = y0 * y0 * m + d
        margin = np.where((y0 == 1.0) | (scale_a <= scale_b), margin_a, margin_b)
    return np.where(r > 0, margin, -1.0)


def _broadcast_checked(**arrays) -> tuple[np.ndarray, ...]:
    return np.broadcast_arrays(*(check_parameter_array(name, value) for name, value in arrays.items()))


def separation_points_many(alpha, eps, *, xi, y0=1.0) -> np.ndarray:
    """Separation points of many suspensions at once (batched, no Python loop over cars).

    Parameters
    ----------
    alpha, eps, xi, y0 : float or array_like
        Stiffness, mass and damping ratio and road amplitude; broadcast to one shape
        and flattened to n suspensions.

    Returns
    -------
    numpy.ndarray
        Shape (n, 4): for each suspension the frequency ratios r > 0 where
        y0 * |Xt/Y0| = 1, ascending, padded with NaN.

    Examples
    --------
    >>> np.round(separation_points_many([6, 2], 4, xi=[0.4, 0.2]), 5)
    array([[4.39574,     nan,     nan,     nan],
           [0.55108, 1.07009, 2.39817,     nan]])
    """
    alpha, eps, xi, y0 = (x.ravel() for x in _broadcast_checked(alpha=alpha, eps=eps, xi=xi, y0=y0))
    s_roots = np.full((alpha.size, MAX_SEPARATION_POINTS), np.nan)
    # In chunks, so memory stays bounded for any number of cars (10^7 at once).
    for start in range(0, alpha.size, _CHUNK):
        rows = slice(start, start + _CHUNK)
        s_roots[rows] = squared_separation_points(alpha[rows], eps[rows], xi[rows], y0[rows])
    return np.sqrt(s_roots, out=s_roots)


def separation_points(car: Suspension) -> np.ndarray:
    """Every frequency ratio r > 0 where the wheel reaches separation, y0 * |Xt/Y0| = 1.

    They are the positive roots of the separation polynomial in s = r^2 (a cubic at
    y0 = 1, a quartic otherwise): each bracketed between critical points of the polynomial,
    evaluated in a form without cancellation, and found by Newton; no grid search. A close
    pair of roots near a tangency is reported exactly when the polynomial, evaluated that way,
    changes sign between them (a double root twice).

    Parameters
    ----------
    car : Suspension

    Returns
    -------
    numpy.ndarray
        Ascending separation frequency ratios (1 or 3 of them at y0 = 1).

    Examples
    --------
    >>> separation_points(Suspension(alpha=6, eps=4, xi=0.4)).round(5)  # Fig. 2
    array([4.39574])
    >>> separation_points(Suspension(alpha=2, eps=4, xi=0.2)).round(5)  # Fig. 5
    array([0.55108, 1.07009, 2.39817])
    """
    car = check_suspension(car)
    row = separation_points_many(car.alpha, car.eps, xi=car.xi, y0=car.y0)[0]
    return row[~np.isnan(row)]


def separation_band(r, eps, *, xi, y0=1.0) -> tuple[np.ndarray, np.ndarray]:
    """The range of stiffness ratios alpha for which the wheel separates at r.

    The separation condition is a quadratic in alpha^2 (closed form), negative for large
    alpha: the wheel separates iff alpha_low < alpha < alpha_high.

    Parameters
    ----------
    r, eps, xi, y0 : float or array_like
        Frequency ratio (>= 0), mass ratio (> 0), damping ratio (>= 0), road amplitude (> 0).

    Returns
    -------
    alpha_low, alpha_high : numpy.ndarray
        alpha_low is 0 for y0 >= 1; both are NaN where the wheel stays in contact for
        every alpha, and alpha_high is ``inf`` where it separates for every alpha.

    Examples
    --------
    >>> low, high = separation_band(3.0, 4, xi=0.4)
    >>> float(low), round(float(high), 4)
    (0.0, 3.9608)
    """
    r, eps, xi, y0 = _broadcast_checked(r=r, eps=eps, xi=xi, y0=y0)
    # The condition is -Q beta^2 + 2 R beta + (y0^2 - 1) M > 0 in beta = (alpha / r)^2
    # (qcsep.linear.stable_forms.separation_terms_homogeneous, all terms O(1) at any r): a downward
    # parabola in beta, as Q >= 0.
    x, w = _homogeneous_coordinates(r)
    q, rr, m = forms.separation_terms_homogeneous(x, w, eps, xi)
    c0 = (y0 - 1.0) * (y0 + 1.0) * m
    # Two forms of the discriminant: R^2 + Q c0 adds positive terms for y0 >= 1 (and is R^2,
    # exactly, at y0 = 1, so the gap's edges where R = 0 stay sharp); for y0 < 1 it cancels
    # where the band closes, and so does the Lagrange form y0^2 Q M - 4 xi^2 eps^2 x^3 w
    # (qcsep.linear.stable_forms): of the two, the one with the smaller terms is kept.
    disc_direct = rr * rr + q * c0
    disc_lagrange = forms.boundary_discriminant_homogeneous(x, w, eps, xi, y0)
    y2qm = y0 * y0 * q * m
    lagrange_smaller = (y0 < 1.0) & (y2qm + np.abs(disc_lagrange - y2qm) < rr * rr + q * np.abs(c0))
    disc = np.where(lagrange_smaller, disc_lagrange, disc_direct)
    # Q = 0 only at xi = 0, r = 1, where R = 0 too: there y0 * |Xt/Y0| = y0 for every
    # alpha, so the wheel separates for all alpha iff c0 > 0 (y0 > 1) and never otherwise.
    at_one = (x == w) & (xi > 0)  # r = 1 exactly, damped: see below
    degenerate = (q == 0) & ~at_one
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # Stable quadratic formula: no cancellation between R and sqrt(disc).
        sqrt_disc = np.sqrt(disc)  # NaN where disc < 0: no band
        root = rr + np.copysign(sqrt_disc, rr)
        b_1 = root / np.where(degenerate, 1.0, q)
        b_2 = np.where(root != 0, -c0 / root, 0.0)
        # At r = 1 exactly, Q = 4 xi^2 and R = 4 xi^2 (1 + eps) underflow for xi < 1e-154: there,
        # divided by Q, beta = c +- sqrt(c^2 + C / (4 xi^2)) with c = 1 + eps, C = c0, and
        # t = sqrt(|C|) / (2 xi) keeps the squares from overflowing.
        if np.any(at_one):
            c = 1.0 + eps
            t = np.sqrt(np.abs(c0)) / (2.0 * xi)
            sqrt_hat = np.where(c0 >= 0, np.hypot(c, t), np.sqrt((c - t) * (c + t)))
            root_hat = c + sqrt_hat
            sqrt_disc = np.where(at_one, sqrt_hat, sqrt_disc)
            b_1 = np.where(at_one, root_hat, b_1)
            b_2 = np.where(at_one, -np.sign(c0) * t * (t / root_hat), b_2)
    b_hi = np.fmax(b_1, b_2)
    b_lo = np.maximum(np.fmin(b_1, b_2), 0.0)
    # At r = 0, |Xt/Y0| = 0: in contact for every alpha.
    exists = (sqrt_disc > 0) & (b_hi > 0) & (r > 0)
    b_hi = np.where(degenerate, np.where(c0 > 0, np.inf, np.nan), np.where(exists, b_hi, np.nan))
    b_lo = np.where(degenerate, np.where(c0 > 0, 0.0, np.nan), np.where(exists, b_lo, np.nan))
    # alpha = r sqrt(beta): no overflow however large r is, no underflow however small.
    alpha_hi = r * np.sqrt(b_hi)
    if np.any(at_one):
        # For xi below ~1e-300 even t = sqrt(C) / (2 xi) overflows although alpha_b ~ r sqrt(t) is a
        # float: there sqrt(beta) = sqrt(t) sqrt(u + hypot(u, 1)), u = c / t, from sqrt(t) = C^(1/4) / sqrt(2 xi).
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            root_t = np.sqrt(np.sqrt(np.abs(c0))) / np.sqrt(2.0 * xi)
            u = (1.0 + eps) / root_t / root_t
            huge = at_one & (c0 > 0) & ~np.isfinite(t) & np.isfinite(root_t)
            alpha_hi = np.where(huge, r * root_t * np.sqrt(u + np.hypot(u, 1.0)), alpha_hi)
    return r * np.sqrt(b_lo), alpha_hi


def separation_boundary(r, eps, *, xi, y0=1.0) -> np.ndarray:
    """Closed-form separation boundary alpha_b(r) in the (r, alpha) plane (Figs. 4-6).

    At y0 = 1 (the paper's case)

        alpha_b^2 = s (2 s^2 + (8 (1 + eps) xi^2 - 2 eps - 4) s + 2 (1 + eps)) / ((s - 1)^2 + 4 xi^2 s),

    with s = r^2, and the wheel separates iff alpha < alpha_b(r). For y0 != 1 the
    condition is a quadratic in alpha^2 and this returns its upper root; for y0 < 1 the
    wheel also needs alpha above a lower edge, given by :func:`separation_band`.

    Parameters
    ----------
    r, eps, xi, y0 : float or array_like
        Frequency ratio (>= 0), mass ratio (> 0), damping ratio (>= 0), road amplitude (> 0).

    Returns
    -------
    numpy.ndarray
        alpha_b, NaN where the wheel stays in contact for every alpha (the gap between
        the two branches of Fig. 5), ``inf`` where it separates for every alpha.

    Examples
    --------
    >>> round(float(separation_boundary(4.39574, 4, xi=0.4)), 4)  # Fig. 2's S lies on it
    6.0
    >>> bool(np.isnan(separation_boundary(1.5, 4, xi=0.2)))  # between Fig. 5's branches
    True
    """
    if np.all(np.asarray(y0) == 1.0):
        r, eps, xi = _broadcast_checked(r=r, eps=eps, xi=xi)
        check_parameter_array("y0", y0)
        # alpha_b^2 = 2 R s / Q (qcsep.linear.stable_forms.separation_terms_homogeneous): R and Q are
        # products of differences, so nothing cancels at r = 1 as xi -> 0 (the limit is
        # 2 (1 + eps)) and nothing overflows as r -> oo (alpha_b -> sqrt(2) r).
        x, w = _homogeneous_coordinates(r)
        q, rr, _ = forms.separation_terms_homogeneous(x, w, eps, xi)
        with np.errstate(divide="ignore", invalid="ignore"):
            beta = np.where(q > 0, 2.0 * rr / q, np.where(rr > 0, np.inf, np.nan))
        # At r = 1 exactly 2 R / Q = 2 (1 + eps) for every xi > 0, also where xi^2 underflows.
        beta = np.where((x == w) & (xi > 0), 2.0 * (1.0 + eps), beta)
        # At r = 0, |Xt/Y0| = 0: in contact for every alpha.
        return r * np.sqrt(np.where((beta > 0) & (r > 0), beta, np.nan))
    return separation_band(r, eps, xi=xi, y0=y0)[1]


def critical_damping(eps) -> np.ndarray:
    """Critical damping xi_c(eps) = (1 - 1/sqrt(1 + eps)) / 2 (at y0 = 1).

    For xi < xi_c the separation boundary has a gap: it splits into the low-frequency
    ("parabolic") and the high-frequency ("exponential") branch of Fig. 5, and a car can
    lose contact, regain it and lose it again as r grows.

    Parameters
    ----------
    eps : float or array_like
        Mass ratio, > 0.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> round(float(critical_damping(4)), 6), round(float(critical_damping(8)), 6)
    (0.276393, 0.333333)
    """
    # eps / (2 (1 + eps + sqrt(1 + eps))): the printed form cancels for small eps.
    return np.asarray(forms.critical_damping_stable(check_parameter_array("eps", eps)), dtype=float)


def damping_invariant_points(alpha: float, eps: float) -> np.ndarray:
    """Frequency ratios where |Xt/Y0| is the same for every damping ratio xi.

    Parameters
    ----------
    alpha, eps : float
        Stiffness ratio (> 0) and mass ratio (> 0).

    Returns
    -------
    numpy.ndarray
        Ascending r > 0 (every xi-curve of eq. 5 passes through these points).

    Examples
    --------
    >>> damping_invariant_points(9, 8).round(4)
    array([1.2426, 7.2426])
    """
    alpha, eps = check_parameter("alpha", alpha), check_parameter("eps", eps)
    coeffs = np.array([float(c) for c in forms.damping_invariant_coefficients(alpha, eps)])
    roots = np.roots(coeffs)
    keep = (np.abs(roots.imag) <= _REAL_ROOT_TOL * np.abs(roots)) & (roots.real > 0)
    return np.sqrt(np.sort(roots.real[keep]))


def steady_state_amplitudes(car: Suspension, r: float) -> tuple[complex, complex]:
    """Complex amplitudes of the in-contact steady state under the road Y = y0 exp(i r tau).

    Solves eqs. (1)-(2) for Xs = Zs exp(i r tau), Xu = Zu exp(i r tau); the real motion under
    Y = y0 cos(r tau) is Xs = Re(Zs exp(i r tau)), likewise Xu, and Xt = Re((Zu - y0) exp(i r tau)).

    Parameters
    ----------
    car : Suspension
        The car (alpha, eps, xi, y0).
    r : float
        Frequency ratio, >= 0.

    Returns
    -------
    zs, zu : complex
        Amplitudes of the sprung and unsprung displacement (static tire deflections).

    Raises
    ------
    UndampedResonanceError
        (a ValueError) At an undamped resonance (xi = 0), where the linear car has no steady state.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> zs, zu = steady_state_amplitudes(car, 4.39574)
    >>> round(abs(zu - car.y0), 5)  # |Xt| reaches 1 at the separation point of Fig. 2
    1.0
    """
    r = check_parameter("r", r)
    car = check_suspension(car)
    a2, eps, xi, y0 = car.alpha**2, car.eps, car.xi, car.y0
    if r <= 1.0:
        d = 1.0 + 2j * xi * r
        mat = np.array([[d - r * r, -d], [-eps * d, eps * d + a2 - r * r]])
        rhs = a2 * y0
    else:
        # Both equations divided by r^2: the same solution, with entries of order one at any r
        # (unscaled, r^2 overflows beyond r ~ 1e154 and the determinant, of order r^4, beyond
        # 1e77). 1 / r^2 underflows to 0 at the largest r, where it is negligible beside 1.
        inv = 1.0 / r
        s = inv * inv
        d = s + 2j * xi * inv  # (1 + 2 i xi r) / r^2
        mat = np.array([[d - 1.0, -d], [-eps * d, eps * d + a2 * s - 1.0]])
        rhs = a2 * y0 * s
    if abs(np.linalg.det(mat)) <= 1e-14 * np.abs(mat).max() ** 2:
        raise UndampedResonanceError(f"r = {r:g} is an undamped resonance of the in-contact car (xi = 0): it has no linear steady state")
    zs, zu = np.linalg.solve(mat, np.array([0.0, rhs]))
    return complex(zs), complex(zu)


class UndampedResonanceError(ValueError):
    """The in-contact linear car has no steady state: xi = 0 exactly at one of its resonances.

    A ``ValueError``, so callers that only validate input need not know it; callers that can
    fall back (start from rest instead) catch this class, not a message text.
    """


class ContactInterval(NamedTuple):
    """A range of frequency ratios with one contact state."""

    r_start: float
    r_end: float
    separated: bool

    def __str__(self) -> str:
        state = "separates" if self.separated else "in contact"
        return f"{self.r_start:9.5f} <= r <= {self.r_end:9.5f}: {state}"


def contact_intervals(car: Suspension, r_max: float) -> list[ContactInterval]:
    """Split 0 <= r <= r_max into contact and separation intervals.

    Parameters
    ----------
    car : Suspension
    r_max : float
        Upper end of the frequency-ratio range, > 0.

    Returns
    -------
    list of ContactInterval
        Consecutive intervals, starting at r = 0, with their state.

    Examples
    --------
    >>> for interval in contact_intervals(Suspension(alpha=2, eps=4, xi=0.2), 4.0):
    ...     print(interval)
      0.00000 <= r <=   0.55108: in contact
      0.55108 <= r <=   1.07009: separates
      1.07009 <= r <=   2.39817: in contact
      2.39817 <= r <=   4.00000: separates
    """
    r_max = check_real("r_max", r_max, lower=0.0, inclusive=False)
    car = check_suspension(car)
    points = separation_points(car)
    edges = np.concatenate([[0.0], points[points < r_max], [r_max]])
    mids = 0.5 * (edges[:-1] + edges[1:])
    states = is_separated(mids, car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)
    return [ContactInterval(float(lo), float(hi), bool(sep)) for lo, hi, sep in zip(edges[:-1], edges[1:], states)]


def critical_mass_ratio(xi) -> np.ndarray:
    """The mass ratio where xi_c(eps) = xi: the inverse of :func:`critical_damping`.

    xi_c = (1 - 1/sqrt(1 + eps)) / 2 grows from 0 to 1/2 with eps, so the separation boundary
    of a car with damping xi has two branches exactly for eps > critical_mass_ratio(xi) =
    1 / (1 - 2 xi)^2 - 1 (Fig. 6). ``inf`` for xi >= 1/2 (one boundary curve for every eps);
    0 at xi = 0 (two branches for every eps > 0).

    Parameters
    ----------
    xi : float or array_like
        Damping ratio, >= 0.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> float(critical_mass_ratio(0.3))  # Fig. 6: two branches for eps > 5.25 at xi = 0.3
    5.25
    >>> round(float(critical_damping(critical_mass_ratio(0.2))), 12)
    0.2
    """
    xi = check_parameter_array("xi", xi)
    with np.errstate(divide="ignore"):
        return np.where(xi < 0.5, 1.0 / np.square(1.0 - 2.0 * np.minimum(xi, 0.5)) - 1.0, np.inf)


def all_contact_intervals(car: Suspension) -> list[ContactInterval]:
    """Split 0 <= r < inf at every separation point into contact and separation intervals.

    As :func:`contact_intervals`, without an upper end: the last interval, beyond the last
    separation point, ends at ``inf`` (its state no longer changes there).

    Parameters
    ----------
    car : Suspension

    Returns
    -------
    list of ContactInterval
        Consecutive intervals from r = 0; the last has ``r_end = inf``.

    Examples
    --------
    >>> for interval in all_contact_intervals(Suspension(alpha=6, eps=4, xi=0.4)):
    ...     print(interval)
      0.00000 <= r <=   4.39574: in contact
      4.39574 <= r <=       inf: separates
    """
    points = separation_points(car)
    edges = np.concatenate([[0.0], points])
    # Any r beyond the last edge has the final state; 2 r_last + 1 is safely past it.
    probes = np.concatenate([0.5 * (edges[:-1] + edges[1:]), [2.0 * edges[-1] + 1.0]])
    states = is_separated(probes, car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)
    ends = np.concatenate([points, [np.inf]])
    return [ContactInterval(float(lo), float(hi), bool(sep)) for lo, hi, sep in zip(edges, ends, states)]
