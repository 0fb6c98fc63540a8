"""Batched real roots of the separation polynomial (the engine of :func:`qcsep.separation_points_many`).

The separation condition y0^2 |N|^2 = |D|^2 is a polynomial P in s = r^2 (:mod:`qcsep.linear.symbolic`):
a cubic at y0 = 1, a quartic otherwise. Its expanded coefficients cancel badly near tangencies
(close pairs of roots) and at small y0, so they only give the critical points (roots of dP/ds);
the roots themselves come from P evaluated in the forms of :mod:`qcsep.linear.stable_forms`, bracketed
between consecutive critical points (where P is monotone) and found by Newton with bisection as
the fallback.
"""

from __future__ import annotations

import numpy as np

from qcsep.linear import _numeric_forms as forms

MAX_SEPARATION_POINTS = 4  # the separation polynomial is at most a quartic in s = r^2
_ULP = np.finfo(float).eps
_MAX_ITERATIONS = 200  # bracketed Newton: quadratic near a root, bisection (log scale) elsewhere
# The roots' Cauchy bound is capped so that P(s) (degree 4 in s) cannot overflow.
_S_CAP = 1e60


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


def _separation_function(s, alpha, eps, xi, y0, s_1, s_2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """P(s), dP/ds and the size of P's terms, evaluated unexpanded (accurate where the expanded
    coefficients cancel).

    Of the two forms of :func:`qcsep.linear.stable_forms.separation_function_forms` the one with the
    smaller terms, so the smaller rounding error, is kept point by point.
    """
    p_a, scale_a, p_b, scale_b, dp = forms.separation_function(s, alpha, eps, xi, y0, s_1, s_2)
    better_a = scale_a <= scale_b
    return np.where(better_a, p_a, p_b), dp, np.where(better_a, scale_a, scale_b)


def _critical_points(coeffs: np.ndarray, params: tuple) -> np.ndarray:
    """Positive real critical points of P (roots of dP/ds), polished by Newton on the unexpanded form.

    A nearly real complex pair counts with its real part: a superfluous breakpoint only splits
    an interval on which P is monotone, a missing one could hide a pair of roots.
    """
    degree = coeffs.shape[1] - 1
    deriv = coeffs[:, :-1] * np.arange(degree, 0, -1)
    roots = _quadratic_roots(deriv) if degree == 3 else _companion_roots(deriv)
    keep = (np.abs(roots.imag) <= 1e-3 * np.abs(roots)) & (roots.real > 0)
    crit = np.where(keep, roots.real, np.nan)
    slope = forms.separation_slope
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(2):
            dp, ddp = slope(crit, *(p[:, None] for p in params))
            step = dp / ddp
            # Only small corrections of an already close eigenvalue; elsewhere keep it.
            crit = np.where(np.abs(step) < 0.1 * crit, crit - step, crit)
    return crit


def _quadratic_roots(coeffs: np.ndarray) -> np.ndarray:
    """Both roots of each quadratic (rows of ``coeffs``, highest first), complex; the stable formula."""
    a, b, c = coeffs.T
    root = np.sqrt((b * b - 4.0 * a * c).astype(complex))
    # q = -(b + sign(b) sqrt(disc)) / 2 does not cancel; the roots are q / a and c / q.
    q = -0.5 * (b + np.where(b >= 0, 1.0, -1.0) * root)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.column_stack([q / a, np.where(q != 0, c / q, 0.0)])


def _bracketed_newton(x, lo, hi, sign_lo, params) -> np.ndarray:
    """The root of P in each bracket (lo, hi), P(lo) of sign ``sign_lo``: Newton, bisection as fallback.

    P is monotone in each bracket (between consecutive critical points), so the root is unique
    and the bracket shrinks every step; a Newton step that leaves it is replaced by a bisection
    (geometric for wide brackets), so no step is clipped and tangent roots are not pushed off.
    """
    active = np.arange(x.size)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(_MAX_ITERATIONS):
            if active.size == 0:
                break
            xa = x[active]
            p, dp, scale = _separation_function(xa, *(v[active] for v in params))
            left = np.sign(p) == sign_lo[active]
            la = np.where(left, xa, lo[active])
            ha = np.where(left, hi[active], xa)
            lo[active], hi[active] = la, ha
            newton = xa - p / dp
            wide = ha > 4.0 * la
            mid = np.where(wide, np.sqrt(np.maximum(la, 1e-12 * ha) * ha), 0.5 * (la + ha))
            # (A Newton step below one ulp lands on xa, which is a bracket end by now.)
            step = np.where(((newton > la) & (newton < ha)) | (newton == xa), newton, mid)
            # Done when P is down to its own rounding error (no method can tell points
            # apart there: keep xa), when converged, or when the bracket is one ulp wide.
            at_noise = np.abs(p) <= 4 * _ULP * scale
            done = at_noise | (np.abs(step - xa) <= 2 * _ULP * xa) | (ha - la <= 2 * _ULP * ha)
            x[active] = np.where(at_noise, xa, step)
            active = active[~done]
    return x


def squared_separation_points(alpha, eps, xi, y0) -> np.ndarray:
    """Squared separation points s = r^2 of n cars (1-d float arrays, validated), (n, 4), ascending, NaN-padded.

    The expanded separation polynomial gives, through its derivative (closed form for the cubic,
    one batched LAPACK eigenvalue call for the quartic), the critical points; between consecutive critical points
    (and 0 and a bound on the roots) P is monotone, so each sign change of the accurately
    evaluated P brackets exactly one root, found by bracketed Newton. Whether a close pair of
    roots exists near a tangency is decided by the sign of P at the critical point between them,
    evaluated without cancellation, not by the eigenvalues' tiny imaginary parts.
    """
    n = alpha.size
    params = (alpha, eps, xi, y0, *forms.undamped_resonances_squared(alpha, eps))
    crit = np.full((n, MAX_SEPARATION_POINTS - 1), np.nan)
    bound = np.empty(n)
    unit = y0 == 1.0
    # At Y0 = 1 the s^4 terms cancel: use the cubic (P / alpha^2), whose leading coefficient is 2.
    for rows, degree, fn, args in (
        (unit, 3, forms.separation_coefficients_unit, (alpha, eps, xi)),
        (~unit, 4, forms.separation_coefficients, (alpha, eps, xi, y0)),
    ):
        if not rows.any():
            continue
        coeffs = np.stack(fn(*(arg[rows] for arg in args)), axis=-1)
        crit[rows, : degree - 1] = _critical_points(coeffs, tuple(p[rows] for p in params[:4]))
        with np.errstate(divide="ignore", over="ignore"):
            cauchy = 1.0 + np.max(np.abs(coeffs[:, 1:] / coeffs[:, :1]), axis=1)
        bound[rows] = np.minimum(2.0 * cauchy, _S_CAP)
    # The signs of P at the edges: -alpha^4 < 0 at s = 0, the leading coefficient's beyond the
    # bound (2 at y0 = 1, y0^2 - 1 otherwise), and evaluated at the critical points.
    sign_far = np.where(unit, 1.0, np.sign(y0 - 1.0))
    inner = (crit > 0) & (crit < bound[:, None])
    car, k = np.nonzero(inner)
    sign_crit = np.repeat(sign_far[:, None], crit.shape[1], axis=1)
    with np.errstate(over="ignore", invalid="ignore"):
        sign_crit[car, k] = np.sign(_separation_function(crit[car, k], *(p[car] for p in params))[0])
    edges = np.column_stack([np.zeros(n), np.where(inner, crit, bound[:, None]), bound])
    sign = np.column_stack([-np.ones(n), sign_crit, sign_far])
    order = np.argsort(edges, axis=1)
    edges, sign = np.take_along_axis(edges, order, axis=1), np.take_along_axis(sign, order, axis=1)
    out = np.full((n, 2 * MAX_SEPARATION_POINTS + 2), np.nan)
    # A root of P exactly at a critical point is a tangency: a double root, listed twice.
    car, k = np.nonzero(sign[:, 1:-1] == 0)
    out[car, MAX_SEPARATION_POINTS + 2 * k] = out[car, MAX_SEPARATION_POINTS + 2 * k + 1] = edges[car, k + 1]
    car, k = np.nonzero(sign[:, :-1] * sign[:, 1:] < 0)
    lo, hi = edges[car, k].copy(), edges[car, k + 1].copy()
    # Start in the middle of each bracket (geometric for wide ones). The eigenvalues of P itself
    # would be closer starts, but one batched eigenvalue call costs more than the few extra
    # bracketed steps (measured: 7 % faster for 10,000 cars, the same roots).
    start = np.where(hi > 4.0 * lo, np.sqrt(np.maximum(lo, 1e-12 * hi) * hi), 0.5 * (lo + hi))
    out[car, k] = _bracketed_newton(start, lo, hi, sign[car, k], tuple(p[car] for p in params))
    return np.sort(out, axis=1)[:, :MAX_SEPARATION_POINTS]
