"""Linear (in-contact) frequency response, exact separation points and the closed-form boundary.

All formulas are lambdified from :mod:`qcsep.symbolic`; nothing here is a grid search.
The wheel is *separated* at a frequency ratio r when the linear relative tire displacement
reaches the static tire deflection, y0 * |Xt/Y0| > 1 (paper, section 2.2 and eq. 5):
beyond that the tire would have to pull on the road, which it cannot.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from qcsep import symbolic
from qcsep._validate import check_parameter, check_parameter_array, check_real
from qcsep.suspension import Suspension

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

# A root of the separation polynomial counts as real when its imaginary part is this small
# relative to its modulus; the real part is then polished by Newton steps.
_REAL_ROOT_TOL = 1e-7
_NEWTON_STEPS = 3
MAX_SEPARATION_POINTS = 4  # the separation polynomial is at most a quartic in r^2


def _moduli(r: np.ndarray, alpha, eps, xi) -> tuple[np.ndarray, np.ndarray]:
    """|N|^2 and |D|^2 of Xt/Y0 = N/D."""
    return symbolic.numeric_transfer_moduli()(r, r * r, alpha, eps, xi)


def relative_amplitude(r, suspension: Suspension) -> np.ndarray:
    """Linear relative tire displacement amplitude |Xt/Y0| (paper, eq. 5).

    Parameters
    ----------
    r : float or array_like
        Frequency ratio omega / omega_s (angular frequencies), >= 0.
    suspension : Suspension
        The car; ``y0`` does not enter (the ratio is independent of the road amplitude).

    Returns
    -------
    numpy.ndarray
        |Xt/Y0| with the shape of ``r``: 0 at r = 0, tending to 1 as r grows, and
        ``inf`` exactly at an undamped (xi = 0) resonance.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> float(relative_amplitude(0.0, car))
    0.0
    >>> round(float(relative_amplitude(4.39574, car)), 5)
    1.0
    """
    r = check_parameter_array("r", r)
    num2, den2 = _moduli(r, suspension.alpha, suspension.eps, suspension.xi)
    # den2 is a sum of squares: 0 only at an undamped resonance, where the answer is inf.
    with np.errstate(divide="ignore"):
        return np.sqrt(num2 / den2)


def is_separated(r, alpha, eps, xi, y0=1.0) -> np.ndarray:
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
    >>> is_separated([4.0, 4.5], 6, 4, 0.4).tolist()
    [False, True]
    >>> bool(is_separated(3, 2, 4, 0.4))  # the paper's point P of Fig. 4
    True
    """
    r, alpha, eps, xi, y0 = _broadcast_checked(r=r, alpha=alpha, eps=eps, xi=xi, y0=y0)
    num2, den2 = _moduli(r, alpha, eps, xi)
    # Compared without division, so an undamped resonance (den2 = 0) needs no special case.
    return y0 * y0 * num2 > den2


def _broadcast_checked(**arrays) -> list[np.ndarray]:
    return np.broadcast_arrays(*(check_parameter_array(name, value) for name, value in arrays.items()))


def _companion_roots(coeffs: np.ndarray) -> np.ndarray:
    """Roots of many polynomials at once; ``coeffs`` is (n, degree + 1), highest first.

    ``numpy.roots`` takes one polynomial; stacking companion matrices lets one batched
    LAPACK eigenvalue call serve 10^4 suspensions.
    """
    n, deg1 = coeffs.shape
    deg = deg1 - 1
    comp = np.zeros((n, deg, deg))
    comp[:, 0, :] = -coeffs[:, 1:] / coeffs[:, :1]
    comp[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
    return np.linalg.eigvals(comp)


def _polish_positive_real(roots: np.ndarray, coeffs: np.ndarray) -> np.ndarray:
    """Keep positive real roots (NaN elsewhere) and refine them with Newton steps."""
    real = roots.real
    keep = (np.abs(roots.imag) <= _REAL_ROOT_TOL * np.abs(roots)) & (real > 0)
    x = np.where(keep, real, 1.0)
    deriv = coeffs[:, :-1] * np.arange(coeffs.shape[1] - 1, 0, -1)
    for _ in range(_NEWTON_STEPS):
        p = np.zeros_like(x)
        dp = np.zeros_like(x)
        for k in range(coeffs.shape[1]):
            p = p * x + coeffs[:, k : k + 1]
        for k in range(deriv.shape[1]):
            dp = dp * x + deriv[:, k : k + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(dp != 0, p / dp, 0.0)
        # A Newton step may only refine: never move a root by more than 1 % of itself.
        x = x - np.clip(step, -0.01 * np.abs(x), 0.01 * np.abs(x))
    return np.where(keep & (x > 0), x, np.nan)


def separation_points_many(alpha, eps, xi, y0=1.0) -> np.ndarray:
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
    >>> np.round(separation_points_many([6, 2], 4, [0.4, 0.2]), 5)
    array([[4.39574,     nan,     nan,     nan],
           [0.55108, 1.07009, 2.39817,     nan]])
    """
    alpha, eps, xi, y0 = (x.ravel() for x in _broadcast_checked(alpha=alpha, eps=eps, xi=xi, y0=y0))
    n = alpha.size
    s_roots = np.full((n, MAX_SEPARATION_POINTS), np.nan)
    unit = y0 == 1.0
    # At Y0 = 1 the s^4 terms cancel: use the cubic, whose leading coefficient is 2.
    for rows, degree, fn, args in (
        (unit, 3, symbolic.numeric_separation_coefficients(True), (alpha, eps, xi)),
        (~unit, 4, symbolic.numeric_separation_coefficients(False), (alpha, eps, xi, y0)),
    ):
        if not rows.any():
            continue
        coeffs = np.stack(fn(*(arg[rows] for arg in args)), axis=-1)
        s_roots[rows, :degree] = _polish_positive_real(_companion_roots(coeffs), coeffs)
    return np.sqrt(np.sort(s_roots, axis=1))


def separation_points(suspension: Suspension) -> np.ndarray:
    """Every frequency ratio r > 0 where the wheel reaches separation, y0 * |Xt/Y0| = 1.

    They are the positive roots of the separation polynomial in s = r^2 (a cubic at
    y0 = 1, a quartic otherwise), found as eigenvalues and polished; no grid search.

    Parameters
    ----------
    suspension : Suspension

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
    row = separation_points_many(suspension.alpha, suspension.eps, suspension.xi, suspension.y0)[0]
    return row[~np.isnan(row)]


def separation_band(r, eps, xi, y0=1.0) -> tuple[np.ndarray, np.ndarray]:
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
    >>> low, high = separation_band(3.0, 4, 0.4)
    >>> float(low), round(float(high), 4)
    (0.0, 3.9608)
    """
    r, eps, xi, y0 = _broadcast_checked(r=r, eps=eps, xi=xi, y0=y0)
    c2, c1, c0 = symbolic.numeric_boundary_quadratic()(r * r, eps, xi, y0)
    # c2 = -((1 - s)^2 + 4 xi^2 s) <= 0 and c0 = (y0^2 - 1) |N|^2: a downward parabola in a.
    disc = c1 * c1 - 4.0 * c2 * c0
    # c2 = 0 only at xi = 0, r = 1, where c1 = 0 too: there y0 * |Xt/Y0| = y0 for every
    # alpha, so the wheel separates for all alpha iff c0 > 0 (y0 > 1) and never otherwise.
    degenerate = c2 == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        # Stable quadratic formula: no cancellation between -c1 and sqrt(disc).
        q = -0.5 * (c1 + np.copysign(np.sqrt(np.maximum(disc, 0.0)), c1))
        root_1 = q / np.where(degenerate, 1.0, c2)
        root_2 = np.where(q != 0, c0 / q, 0.0)
    a_hi = np.maximum(root_1, root_2)
    a_lo = np.maximum(np.minimum(root_1, root_2), 0.0)
    exists = (disc > 0) & (a_hi > 0)
    a_hi = np.where(degenerate, np.where(c0 > 0, np.inf, np.nan), np.where(exists, a_hi, np.nan))
    a_lo = np.where(degenerate, np.where(c0 > 0, 0.0, np.nan), np.where(exists, a_lo, np.nan))
    return np.sqrt(a_lo), np.sqrt(a_hi)


def separation_boundary(r, eps, xi, y0=1.0) -> np.ndarray:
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
    >>> round(float(separation_boundary(4.39574, 4, 0.4)), 4)  # Fig. 2's S lies on it
    6.0
    >>> bool(np.isnan(separation_boundary(1.5, 4, 0.2)))  # between Fig. 5's branches
    True
    """
    if np.all(np.asarray(y0) == 1.0):
        r, eps, xi = _broadcast_checked(r=r, eps=eps, xi=xi)
        check_parameter_array("y0", y0)
        num_fn, den_fn = symbolic.numeric_boundary_unit_amplitude_parts()
        s = r * r
        num, den = num_fn(s, eps, xi), den_fn(s, eps, xi)
        with np.errstate(divide="ignore", invalid="ignore"):
            a_b = np.where(den > 0, num / den, np.where(num > 0, np.inf, np.nan))
        return np.sqrt(np.where(a_b > 0, a_b, np.nan))
    return separation_band(r, eps, xi, y0)[1]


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
    return np.asarray(symbolic.numeric_critical_damping()(check_parameter_array("eps", eps)), dtype=float)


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
    coeffs = np.array([float(c) for c in symbolic.numeric_damping_invariant_coefficients()(alpha, eps)])
    roots = np.roots(coeffs)
    keep = (np.abs(roots.imag) <= _REAL_ROOT_TOL * np.abs(roots)) & (roots.real > 0)
    return np.sqrt(np.sort(roots.real[keep]))


def steady_state_amplitudes(r: float, suspension: Suspension) -> tuple[complex, complex]:
    """Complex amplitudes of the in-contact steady state under the road Y = y0 exp(i r tau).

    Solves eqs. (1)-(2) for Xs = Zs exp(i r tau), Xu = Zu exp(i r tau); the real motion under
    Y = y0 cos(r tau) is Xs = Re(Zs exp(i r tau)), likewise Xu, and Xt = Re((Zu - y0) exp(i r tau)).

    Parameters
    ----------
    r : float
        Frequency ratio, >= 0.
    suspension : Suspension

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
    >>> zs, zu = steady_state_amplitudes(4.39574, car)
    >>> round(abs(zu - car.y0), 5)  # |Xt| reaches 1 at the separation point of Fig. 2
    1.0
    """
    r = check_parameter("r", r)
    a2, eps, xi, y0 = suspension.alpha**2, suspension.eps, suspension.xi, suspension.y0
    d = 1.0 + 2j * xi * r
    mat = np.array([[d - r * r, -d], [-eps * d, eps * d + a2 - r * r]])
    if abs(np.linalg.det(mat)) <= 1e-14 * np.abs(mat).max() ** 2:
        raise UndampedResonanceError(
            f"r = {r:g} is an undamped resonance of the in-contact car (xi = 0): it has no linear steady state"
        )
    zs, zu = np.linalg.solve(mat, np.array([0.0, a2 * y0]))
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


def contact_intervals(suspension: Suspension, r_max: float) -> list[ContactInterval]:
    """Split 0 <= r <= r_max into contact and separation intervals.

    Parameters
    ----------
    suspension : Suspension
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
    points = separation_points(suspension)
    edges = np.concatenate([[0.0], points[points < r_max], [r_max]])
    mids = 0.5 * (edges[:-1] + edges[1:])
    states = is_separated(mids, suspension.alpha, suspension.eps, suspension.xi, suspension.y0)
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


def all_contact_intervals(suspension: Suspension) -> list[ContactInterval]:
    """Split 0 <= r < inf at every separation point into contact and separation intervals.

    As :func:`contact_intervals`, without an upper end: the last interval, beyond the last
    separation point, ends at ``inf`` (its state no longer changes there).

    Parameters
    ----------
    suspension : Suspension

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
    points = separation_points(suspension)
    edges = np.concatenate([[0.0], points])
    # Any r beyond the last edge has the final state; 2 r_last + 1 is safely past it.
    probes = np.concatenate([0.5 * (edges[:-1] + edges[1:]), [2.0 * edges[-1] + 1.0]])
    states = is_separated(probes, suspension.alpha, suspension.eps, suspension.xi, suspension.y0)
    ends = np.concatenate([points, [np.inf]])
    return [ContactInterval(float(lo), float(hi), bool(sep)) for lo, hi, sep in zip(edges, ends, states)]
