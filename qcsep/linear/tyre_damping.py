"""Tyre damping in the in-contact (linear) model: the tyre force, its separation points and boundary, exactly.

A real tyre damps as well as springs. With a tyre damper ct beside the tyre spring kt, the force the road puts on
the wheel is, relative to the static load kt delta,

    F / (kt delta) = 1 - Xt - eta_t Xt',    eta_t = ct omega_s / kt,

and the tyre pushes only while that is positive (the no-pull rule). The wheel equation (2) of the paper gains the
damper's force alpha^2 eta_t (Xu' - Y'), and the wheel leaves the road when the *force* reaches zero,
Xt + eta_t Xt' = 1, not when the deflection does (Xt = 1). ``eta_t`` is the tyre's damping time constant
ct / kt in units of 1 / omega_s; the tyre's own damping ratio is ct / (2 sqrt(kt mu)) = alpha eta_t / 2.

Why this parameter: the tyre's complex stiffness is then alpha^2 (1 + i eta_t r), linear in alpha^2, so the
separation condition stays a quadratic in alpha^2 and the boundary alpha_b(r) keeps a closed form, as for the
paper's car (where the quadratic loses its constant term and becomes linear). In s = r^2 the separation polynomial
is a quintic: the damper's force amplitude grows as eta_t r |Xt| while |Xt/Y0| tends to 1, so the force amplitude
per road amplitude tends to sqrt(1 + eta_t^2 r^2) > 1. At y0 = 1 a wheel separates at high enough r with or without
the damper (the paper's |Xt/Y0| tends to 1 from above). At y0 < 1 the paper's car returns to contact at high r, but
with tyre damping a last separation point appears near r = sqrt(1 / y0^2 - 1) / eta_t, above which it separates.

The derivation is done with sympy from the equations of motion (:func:`force_transfer_function`); the numeric
forms below are plain arithmetic, and the tests evaluate them on sympy symbols to prove them equal to it. At
``tyre_damping=0`` every function returns what :mod:`qcsep.linear` returns for the paper's car, bit for bit.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from qcsep._validate import TYRE_DAMPING_MAX as TYRE_DAMPING_MAX  # re-exported: the figures read it here
from qcsep._validate import check_parameter, check_parameter_array, check_real, check_real_array
from qcsep.suspension import Suspension, check_suspension

# TYRE_DAMPING_MAX (ct = kt / omega_s, far beyond any tyre) lives in qcsep._validate beside the rule of
# Suspension.tyre_damping, so the linear model and the car accept one range.

#: Above this r the quintic's coefficients (powers up to r^10) would overflow a float.
R_MAX = 1e6


def check_tyre_damping(value: object) -> float:
    """``tyre_damping`` as a float in [0, 1], or a ValueError naming it and the range.

    Examples
    --------
    >>> check_tyre_damping(0.01)
    0.01
    >>> check_tyre_damping(-0.1)
    Traceback (most recent call last):
    ...
    ValueError: tyre_damping must be a finite real number in [0, 1]; got -0.1
    """
    return check_parameter("tyre_damping", value)


def typical_tyre_damping(ct_n_s_per_m: float, kt_n_per_m: float, *, body_frequency_hz: float) -> float:
    """eta_t = ct omega_s / kt of a tyre in SI units.

    Measured passenger-car tyres have ct of the order of 100-500 N s/m at kt about 200 kN/m (rolling tyres damp
    less than standing ones); with a body frequency near 1.2 Hz that is eta_t about 0.004-0.02.

    Parameters
    ----------
    ct_n_s_per_m : float
        Tyre damping coefficient, >= 0 (N s/m).
    kt_n_per_m : float
        Tyre stiffness, > 0 (N/m).
    body_frequency_hz : float
        omega_s / (2 pi) = sqrt(ks / ms) / (2 pi), > 0 (Hz).

    Returns
    -------
    float

    Examples
    --------
    >>> round(typical_tyre_damping(300, 200e3, body_frequency_hz=1.2), 4)
    0.0113
    """
    ct = check_real("ct_n_s_per_m", ct_n_s_per_m, lower=0.0, unit="N s/m")
    kt = check_real("kt_n_per_m", kt_n_per_m, lower=0.0, inclusive=False, unit="N/m")
    f = check_real("body_frequency_hz", body_frequency_hz, lower=0.0, inclusive=False, unit="Hz")
    return check_tyre_damping(ct * 2.0 * np.pi * f / kt)


# ---------------------------------------------------------------------------------------------------------------
# The derivation (sympy, loaded on first use)


@functools.cache
def force_transfer_function() -> tuple[Any, Any]:
    """Derive F/Y0, the in-contact dynamic tyre force per road amplitude, from eqs. (1)-(2) with a tyre damper.

    The force is in units of the static load kt delta and positive in compression beyond the static one:
    F = -(Xt + eta_t Xt'), so the tyre pushes while 1 + F > 0 and separation is Y0 |F/Y0| = 1.

    Returns
    -------
    numerator, denominator : sympy.Expr
        Polynomials in r, alpha, epsilon, xi and eta_t (with the imaginary unit), F/Y0 = numerator / denominator.

    Examples
    --------
    >>> import sympy as sp
    >>> from qcsep.linear import symbolic
    >>> num, den = force_transfer_function()
    >>> paper_num, paper_den = symbolic.transfer_function()
    >>> sp.cancel((num / den).subs(ETA_T(), 0) + paper_num / paper_den)  # no damper: -Xt/Y0 of the paper
    0
    """
    import sympy as sp

    from qcsep.linear import symbolic as sy

    eta = ETA_T()
    d = sp.Derivative
    eqs = sy.equations_of_motion()
    # The tyre damper acts on the tyre's deflection rate, beside the tyre spring alpha^2 (Xu - Y) of eq. (2).
    wheel = eqs["unsprung_contact"].lhs + sy.alpha**2 * eta * d(sy.Xu - sy.Y, sy.tau)
    A, B = sp.symbols("A B")
    phase = sp.exp(sp.I * sy.r * sy.tau)
    trial = {sy.Xs: A * phase, sy.Xu: B * phase, sy.Y: sy.Y0 * phase}
    # Each term carries the phase once, so dividing by it leaves two linear equations in A and B; Cramer's rule
    # solves them without sympy.solve's case analysis.
    linear = [sp.expand(e.subs(trial).doit() / phase) for e in (eqs["sprung"].lhs, wheel)]
    (m, rhs) = sp.linear_eq_to_matrix(linear, [A, B])
    b = sp.Matrix([[m[0, 0], rhs[0]], [m[1, 0], rhs[1]]]).det() / m.det()
    xt = (b - sy.Y0) / sy.Y0
    force = sp.together(-(1 + sp.I * eta * sy.r) * xt)
    num, den = sp.fraction(force)
    return sp.expand(num), sp.expand(den)


@functools.cache
def ETA_T() -> Any:  # noqa: N802 - the symbol's name, as in the derivation
    """The sympy symbol of the tyre damping eta_t (nonnegative)."""
    import sympy as sp

    return sp.Symbol("eta_t", nonnegative=True)


@functools.cache
def separation_polynomial_derived() -> Any:
    """The separation polynomial y0^2 |num|^2 - |den|^2 of F/Y0 = num/den, in s = r^2 (denominators cleared).

    Positive where the linear tyre force would pull, i.e. where the wheel separates.

    Examples
    --------
    >>> import sympy as sp
    >>> from qcsep.linear import symbolic as sy
    >>> sp.degree(separation_polynomial_derived(), sy.s)
    5
    """
    import sympy as sp

    from qcsep.linear import symbolic as sy

    num, den = force_transfer_function()

    def abs2(e):
        re, im = sp.expand(e).as_real_imag()
        return sp.expand(re**2 + im**2)

    g = sy.Y0**2 * abs2(num) - abs2(den)
    g = sp.expand(sp.Poly(g, sy.r).as_expr().subs(sy.r, sp.sqrt(sy.s)))
    assert not g.has(sy.r) and not g.has(sp.sqrt(sy.s))
    return g


# ---------------------------------------------------------------------------------------------------------------
# Numeric forms (plain arithmetic: they accept numpy arrays, and sympy symbols in the tests)


def boundary_coefficients(s, eps, xi, eta, y0):
    """c2, c1, c0 of the separation condition c2 a^2 + c1 a + c0 < 0 in a = alpha^2 (s = r^2).

    The in-contact denominator is (a P + Q) + i r (a R + S) and the numerator's squared modulus
    N = Q^2 + s S^2 does not involve the tyre, so c0 = N (1 - y0^2 (1 + eta^2 s)).
    """
    p = 1 - s - 2 * eta * xi * s
    q = -s * (1 - s + eps)
    rr = 2 * xi + eta * (1 - s)
    ss = -2 * xi * (1 + eps) * s
    n = q * q + s * ss * ss
    return p * p + s * rr * rr, 2 * (p * q + s * rr * ss), n * (1 - y0 * y0 * (1 + eta * eta * s))


def _separation_quintic(car: Suspension, eta: float) -> np.polynomial.Polynomial:
    """The separation polynomial in s of one car, -(c2 a^2 + c1 a + c0), built exactly from its factors."""
    poly = np.polynomial.Polynomial
    s = poly([0.0, 1.0])
    c2, c1, c0 = boundary_coefficients(s, car.eps, car.xi, eta, car.y0)
    a = car.alpha**2
    return -(c2 * a * a + c1 * a + c0)


# ---------------------------------------------------------------------------------------------------------------
# Public answers


def tyre_force_amplitude(car: Suspension, r, *, tyre_damping: float) -> np.ndarray:
    """|F/Y0|: the in-contact dynamic tyre force per road amplitude, in static loads (the wheel separates at y0 |F/Y0| = 1).

    Without tyre damping this is the paper's |Xt/Y0| (eq. 5).

    Parameters
    ----------
    car : Suspension
        The nondimensional car (alpha, eps, xi, y0).
    r : float or array_like
        Frequency ratio, in [0, 1e6].
    tyre_damping : float
        eta_t = ct omega_s / kt, in [0, 1].

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> round(float(tyre_force_amplitude(car, 4.39574, tyre_damping=0.0)), 5)  # Fig. 2's S: |Xt/Y0| = 1
    1.0
    >>> round(float(tyre_force_amplitude(car, 4.39574, tyre_damping=0.02)), 4)  # it damps the wheel hop more than it adds
    0.9197
    """
    car = check_suspension(car, "car")
    eta = check_tyre_damping(tyre_damping)
    r = check_real_array("r", r, lower=0.0, upper=R_MAX)
    if eta == 0.0:
        from qcsep.linear.separation import relative_amplitude

        return np.asarray(relative_amplitude(car, r), dtype=float)
    alpha2, eps, xi = car.alpha**2, car.eps, car.xi
    d = 1 + 2j * xi * r
    k = alpha2 * (1 + 1j * eta * r)
    s = r * r
    xt = s * ((1 + eps) * d - s) / ((k - s) * (d - s) - eps * s * d)
    return np.abs((1 + 1j * eta * r) * xt)


def separation_points_with_tyre_damping(car: Suspension, tyre_damping: float) -> np.ndarray:
    """Every r > 0 where the linear tyre force reaches the static load, y0 |F/Y0| = 1.

    The roots of the separation quintic in s = r^2: the roots of its derivative cut (0, oo) into intervals on
    which it is monotone, and each interval whose ends differ in sign holds exactly one root, found by brentq. No
    grid search. At y0 < 1 the last point is the high-frequency one near r = sqrt(1 / y0^2 - 1) / eta_t.

    Parameters
    ----------
    car : Suspension
        The nondimensional car (alpha, eps, xi, y0).
    tyre_damping : float
        eta_t = ct omega_s / kt, in [0, 1]; 0 gives :func:`qcsep.separation_points` exactly.

    Returns
    -------
    numpy.ndarray
        Ascending separation frequency ratios.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> separation_points_with_tyre_damping(car, 0.0).round(5)  # Fig. 2
    array([4.39574])
    >>> separation_points_with_tyre_damping(car, 0.02).round(5)  # the tyre damper calms the wheel hop: S moves up
    array([4.56428])
    >>> separation_points_with_tyre_damping(car.replace(y0=0.5), 0.02).round(2)  # the damper's own lift-off
    array([86.08])
    """
    car = check_suspension(car, "car")
    eta = check_tyre_damping(tyre_damping)
    if eta == 0.0:
        from qcsep.linear.separation import separation_points

        return separation_points(car)
    from scipy.optimize import brentq

    g = _separation_quintic(car, eta)
    coef = g.coef
    # Cauchy's bound: every root has |s| < 1 + max |c_k / c_n|.
    bound = 1.0 + float(np.max(np.abs(coef[:-1] / coef[-1])))
    # Every root of g' is an edge, complex ones by their real part: an edge too many costs one sign test, a real
    # critical point lost to rounding (its imaginary part not quite 0) could hide a pair of roots.
    critical = np.asarray(g.deriv().roots().real, dtype=float)
    critical = np.sort(critical[critical > 0.0])
    edges = np.concatenate([[0.0], critical[critical < bound], [bound]])
    roots = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        glo, ghi = g(lo), g(hi)
        if glo == 0.0 and lo > 0.0:
            roots.append(lo)
        elif glo * ghi < 0.0:
            roots.append(brentq(g, lo, hi, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=500))
    return np.sqrt(np.unique(np.asarray(roots, dtype=float)))


def separation_boundary_with_tyre_damping(r, *, eps, xi, tyre_damping: float, y0=1.0) -> np.ndarray:
    """Closed-form separation boundary alpha_b(r) of a car with tyre damping (Figs. 4-6 with a tyre damper).

    The wheel separates at r iff c2 alpha^4 + c1 alpha^2 + c0 < 0 (:func:`boundary_coefficients`), a quadratic
    in alpha^2 with c2 > 0; alpha_b^2 is its upper root, taken in the form without cancellation. At y0 >= 1 and
    eta_t > 0 the constant term is negative, so the wheel separates iff alpha < alpha_b(r).

    Parameters
    ----------
    r, eps, xi : float or array_like
        Frequency ratio (in [0, 1e6]), mass ratio (> 0), damping ratio (>= 0).
    tyre_damping : float
        eta_t = ct omega_s / kt, in [0, 1]; 0 gives :func:`qcsep.separation_boundary` exactly.
    y0 : float, default 1.0
        Road amplitude in static tyre deflections (> 0).

    Returns
    -------
    numpy.ndarray
        alpha_b, NaN where the wheel stays in contact for every alpha.

    Examples
    --------
    >>> round(float(separation_boundary_with_tyre_damping(4.39574, eps=4, xi=0.4, tyre_damping=0.0)), 4)  # Fig. 2's S
    6.0
    >>> round(float(separation_boundary_with_tyre_damping(4.39574, eps=4, xi=0.4, tyre_damping=0.02)), 4)  # a softer tyre may separate
    5.7636
    """
    eta = check_tyre_damping(tyre_damping)
    if eta == 0.0:
        from qcsep.linear.separation import separation_boundary

        return separation_boundary(r, eps, xi=xi, y0=y0)
    r = check_real_array("r", r, lower=0.0, upper=R_MAX)
    eps = check_parameter_array("eps", eps)
    xi = check_parameter_array("xi", xi)
    y0 = check_parameter("y0", y0)
    r, eps, xi = np.broadcast_arrays(r, eps, xi)
    c2, c1, c0 = boundary_coefficients(r * r, eps, xi, eta, y0)
    with np.errstate(invalid="ignore", divide="ignore"):
        disc = c1 * c1 - 4.0 * c2 * c0
        root = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
        q = -0.5 * (c1 + np.copysign(root, c1))  # the root of larger magnitude, q / c2 or c0 / q
        upper = np.fmax(q / c2, np.where(q != 0.0, c0 / q, np.nan))
        alpha_b = np.where(upper > 0.0, np.sqrt(np.where(upper > 0.0, upper, 1.0)), np.nan)
    return alpha_b
