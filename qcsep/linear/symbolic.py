"""Symbolic derivation (sympy) of the paper's linear results, and their lambdified numeric forms.

Everything numeric in :mod:`qcsep.linear` is the lambdified code of the expressions derived here and in
:mod:`qcsep.linear.stable_forms`, written once into :mod:`qcsep.linear._numeric_forms` (``tools/generate_numeric_forms.py``):
the derivation takes seconds of sympy, which no figure should wait for. ``tests/test_symbolic.py`` re-derives
and checks the committed code against it. The ``numeric_*`` functions below lambdify in-process (cached).

The derivation follows the paper:

* eqs. (1)-(3): the sprung and unsprung equations of motion, in contact and in flight;
* eq. (4): the relative tire displacement Xt = Xu - Y;
* eq. (5): |Xt/Y0|^2 of the in-contact (linear) system under Y = Y0 cos(r tau),
  derived here from (1)-(2) and compared with the printed form;
* the separation polynomial: Y0^2 |Xt/Y0|^2 = 1 cleared of denominators, a polynomial in
  s = r^2 (a cubic at Y0 = 1, a quartic otherwise);
* the closed-form separation boundary alpha_b(r) (the polynomial is linear in alpha^2
  at Y0 = 1 once the trivial root alpha = 0 is removed, quadratic otherwise);
* the critical damping xi_c(eps) below which the boundary splits into two branches (Fig. 5);
* forms of all of these without cancellation or overflow, each proved equal to the derived
  expression, are in :mod:`qcsep.linear.stable_forms`; those are what :mod:`qcsep.linear` evaluates.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
import sympy as sp

# Symbols. Declaring them real (and positive where the model says so) lets sympy take
# complex conjugates and square roots without case distinctions.
tau = sp.Symbol("tau", real=True)
r = sp.Symbol("r", nonnegative=True)
s = sp.Symbol("s", nonnegative=True)  # s = r**2
alpha = sp.Symbol("alpha", positive=True)
a = sp.Symbol("a", positive=True)  # a = alpha**2
eps = sp.Symbol("epsilon", positive=True)
xi = sp.Symbol("xi", nonnegative=True)
Y0 = sp.Symbol("Y_0", positive=True)

Xs = sp.Function("X_s", real=True)(tau)
Xu = sp.Function("X_u", real=True)(tau)
Y = sp.Function("Y", real=True)(tau)


def equations_of_motion() -> dict[str, sp.Eq]:
    """Return the paper's eqs. (1)-(3) as sympy equations in tau.

    Returns
    -------
    dict of str to sympy.Eq
        ``"sprung"`` (eq. 1), ``"unsprung_contact"`` (eq. 2) and
        ``"unsprung_flight"`` (eq. 3), each ``lhs = 0``.

    Examples
    --------
    >>> eqs = equations_of_motion()
    >>> sorted(eqs)
    ['sprung', 'unsprung_contact', 'unsprung_flight']
    """
    d = sp.Derivative
    sprung = sp.Eq(d(Xs, (tau, 2)) + 2 * xi * (d(Xs, tau) - d(Xu, tau)) + (Xs - Xu), 0)
    unsprung_common = d(Xu, (tau, 2)) + 2 * eps * xi * (d(Xu, tau) - d(Xs, tau)) + eps * (Xu - Xs)
    contact = sp.Eq(unsprung_common + alpha**2 * (Xu - Y), 0)
    flight = sp.Eq(unsprung_common + alpha**2, 0)
    return {"sprung": sprung, "unsprung_contact": contact, "unsprung_flight": flight}


@functools.cache
def transfer_function() -> tuple[sp.Expr, sp.Expr]:
    """Derive the complex amplitude ratio Xt/Y0 of eqs. (1)-(2) under Y = Y0 exp(i r tau).

    Returns
    -------
    numerator, denominator : sympy.Expr
        Polynomials in r (with the imaginary unit) such that Xt/Y0 = numerator / denominator.

    Examples
    --------
    >>> num, den = transfer_function()
    >>> sp.simplify((num / den).subs(r, 0))
    0
    """
    A, B = sp.symbols("A B")  # complex amplitudes of Xs and Xu
    phase = sp.exp(sp.I * r * tau)
    trial = {Xs: A * phase, Xu: B * phase, Y: Y0 * phase}
    eqs = equations_of_motion()
    linear_eqs = []
    for key in ("sprung", "unsprung_contact"):
        lhs = eqs[key].lhs.subs(trial).doit()
        linear_eqs.append(sp.expand(sp.simplify(lhs / phase)))
    sol = sp.solve(linear_eqs, [A, B], dict=True)[0]
    ratio = sp.together((sol[B] - Y0) / Y0)
    num, den = sp.fraction(ratio)
    return sp.expand(num), sp.expand(den)


def _abs2(expr: sp.Expr) -> sp.Expr:
    """|expr|^2 of a polynomial with real symbols, as a real polynomial."""
    re, im = sp.expand(expr).as_real_imag()
    return sp.expand(re**2 + im**2)


@functools.cache
def amplitude_squared_parts() -> tuple[sp.Expr, sp.Expr]:
    """|Xt/Y0|^2 = numerator / denominator, both real polynomials in s = r^2.

    Returns
    -------
    numerator, denominator : sympy.Expr
        |N|^2 and |D|^2 of the transfer function, with r^2 replaced by s.

    Examples
    --------
    >>> num, den = amplitude_squared_parts()
    >>> sp.degree(num, s), sp.degree(den, s)
    (4, 4)
    """
    num, den = transfer_function()
    num2, den2 = _abs2(num), _abs2(den)
    # Only even powers of r survive the modulus; write them in s = r^2.
    to_s = lambda e: sp.expand(sp.Poly(e, r).as_expr().subs(r, sp.sqrt(s)))  # noqa: E731
    num_s, den_s = to_s(num2), to_s(den2)
    assert not num_s.has(r) and not den_s.has(r) and not num_s.has(sp.sqrt(s))
    return num_s, den_s


def amplitude_squared() -> sp.Expr:
    """The derived |Xt/Y0|^2 as a function of r, alpha, epsilon, xi.

    Returns
    -------
    sympy.Expr

    Examples
    --------
    >>> sp.cancel(amplitude_squared() - eq5_printed())
    0
    """
    num, den = amplitude_squared_parts()
    return (num / den).subs(s, r**2)


def eq5_printed() -> sp.Expr:
    """The paper's eq. (5) exactly as printed, with its Z1 and Z2.

    Returns
    -------
    sympy.Expr
        |Xt/Y0|^2 as a function of r, alpha, epsilon, xi.

    Examples
    --------
    >>> float(eq5_printed().subs({r: 0, alpha: 6, eps: 4, xi: 0.4}))
    0.0
    """
    z1 = eq5_printed_z1()
    z2 = 2 * r * xi * (alpha**2 - (1 + eps) * r**2)
    top = 4 * xi**2 * r**2 * (eps + 1) ** 2 + (r**2 - 1) ** 2 + eps**2 - 2 * eps * (r**2 - 1)
    return top / (z1**2 + z2**2) * r**4


@functools.cache
def separation_polynomial(unit_amplitude: bool = False) -> sp.Poly:
    """The separation condition Y0^2 |Xt/Y0|^2 = 1 as a polynomial in s = r^2.

    Parameters
    ----------
    unit_amplitude : bool, default False
        If True, set Y0 = 1 and divide out the factor alpha^2: the result is the
        cubic of notebook 01 (the s^4 terms cancel).

    Returns
    -------
    sympy.Poly
        In s, with coefficients in alpha, epsilon, xi (and Y_0). Its positive real roots
        are the squared separation frequency ratios.

    Examples
    --------
    >>> separation_polynomial(unit_amplitude=True).degree()
    3
    >>> separation_polynomial().degree()
    4
    """
    num, den = amplitude_squared_parts()
    poly = sp.expand(Y0**2 * num - den)
    if unit_amplitude:
        poly = sp.expand(sp.cancel(poly.subs(Y0, 1) / alpha**2))
    return sp.Poly(poly, s)


@functools.cache
def boundary_quadratic() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The separation polynomial as a quadratic c2 a^2 + c1 a + c0 in a = alpha^2.

    Returns
    -------
    c2, c1, c0 : sympy.Expr
        Coefficients in s, epsilon, xi, Y_0. The wheel separates where the
        polynomial is positive. c0 vanishes at Y0 = 1.

    Examples
    --------
    >>> c2, c1, c0 = boundary_quadratic()
    >>> sp.simplify(c0.subs(Y0, 1))
    0
    """
    poly = sp.expand(separation_polynomial().as_expr().subs(alpha, sp.sqrt(a)))
    quad = sp.Poly(poly, a)
    assert quad.degree() == 2
    c2, c1, c0 = (quad.coeff_monomial(a**k) for k in (2, 1, 0))
    return sp.factor(c2), sp.factor(c1), sp.factor(c0)


@functools.cache
def boundary_unit_amplitude() -> sp.Expr:
    """Closed-form boundary alpha_b(r)^2 at Y0 = 1, as a function of s = r^2.

    Returns
    -------
    sympy.Expr
        alpha_b^2; the wheel separates iff alpha^2 < alpha_b^2, and stays in contact
        for every alpha where the expression is not positive.

    Examples
    --------
    >>> sp.limit(boundary_unit_amplitude() / s, s, sp.oo)
    2
    """
    c2, c1, c0 = boundary_quadratic()
    (root,) = sp.solve(sp.Eq(c2 * a + c1, 0), a)
    return sp.factor(sp.simplify(root))


@functools.cache
def critical_damping_expr() -> sp.Expr:
    """xi_c(epsilon): below it the Y0 = 1 boundary has two branches (Fig. 5).

    The numerator of alpha_b^2 / s is a quadratic in s; the boundary has a gap (and so
    two branches) iff that quadratic has two positive roots, and the critical damping is
    where its discriminant vanishes.

    Returns
    -------
    sympy.Expr

    Examples
    --------
    >>> critical_damping_expr().subs(eps, 8)
    1/3
    """
    num, _ = sp.fraction(sp.cancel(boundary_unit_amplitude() / s))
    q = sp.Poly(num, s)
    assert q.degree() == 2
    disc = sp.discriminant(q.as_expr(), s)
    # Two roots for xi^2; the positive branch with a negative middle coefficient is the
    # one where the gap opens (the other root makes both roots of q negative).
    candidates = [sp.sqrt(root) for root in sp.solve(disc, xi**2)]
    middle = q.coeff_monomial(s)
    for cand in candidates:
        cand = sp.simplify(cand)
        if sp.simplify(middle.subs(xi, cand)).subs(eps, 4) < 0:
            return sp.simplify(cand)
    raise AssertionError("no critical damping found")  # pragma: no cover - derivation invariant


# --------------------------------------------------------------------------------------
# Lambdified numeric forms, built once per process.

# A lambdified expression: numpy in, numpy out (a scalar, an array or a list of them, as sympy built it).
Fn = Callable[..., Any]


def _lambdify(args: tuple, expr: sp.Expr) -> Fn:
    return sp.lambdify(args, expr, modules="numpy", cse=True)


def _lambdify_broadcast(args: tuple, exprs: list[sp.Expr]) -> Fn:
    """Lambdify a list of expressions; every result gets the broadcast shape of the inputs.

    (A constant coefficient such as 2 would otherwise come back as a Python scalar.)
    """
    fn = _lambdify(args, exprs)

    def evaluate(*values):
        shape = np.broadcast_shapes(*(np.shape(v) for v in values))
        return [np.broadcast_to(np.asarray(v, dtype=float), shape) for v in fn(*values)]

    evaluate.lambdified = fn  # type: ignore[attr-defined]  # sympy's code, which qcsep.linear._numeric_codegen writes out
    return evaluate


@functools.cache
def numeric_separation_coefficients(unit_amplitude: bool) -> Fn:
    """Numeric coefficients of the separation polynomial, highest power first.

    Parameters
    ----------
    unit_amplitude : bool
        True: the cubic at Y0 = 1, called as f(alpha, eps, xi).
        False: the quartic, called as f(alpha, eps, xi, Y0).

    Returns
    -------
    callable
        Returns a list of coefficient arrays (4 for the cubic, 5 for the quartic).

    Examples
    --------
    >>> [float(c) for c in numeric_separation_coefficients(True)(9.0, 8.0, 0.0)]
    [2.0, -101.0, 180.0, -81.0]
    """
    poly = separation_polynomial(unit_amplitude)
    coeffs = poly.all_coeffs()
    args = (alpha, eps, xi) if unit_amplitude else (alpha, eps, xi, Y0)
    # Broadcast constants too, so every coefficient has the shape of the inputs.
    return _lambdify_broadcast(args, coeffs)


def eq5_printed_z1() -> sp.Expr:
    """The paper's Z1 of eq. (5), as printed."""
    return r**2 * (r**2 - alpha**2) + (alpha**2 - (1 + eps) * r**2)


@functools.cache
def damping_invariant_polynomial() -> sp.Poly:
    """Polynomial in s whose positive roots are the damping-invariant points.

    With |Xt/Y0|^2 = (A + xi^2 B) / (C + xi^2 E), the value is independent of xi
    exactly where A E - B C = 0 (every damping curve passes through these points).
    The trivial factors s^k are removed.

    Returns
    -------
    sympy.Poly

    Examples
    --------
    >>> damping_invariant_polynomial().degree()
    2
    """
    num, den = amplitude_squared_parts()
    A, B = num.subs(xi, 0), sp.expand((num - num.subs(xi, 0)) / xi**2)
    C, E = den.subs(xi, 0), sp.expand((den - den.subs(xi, 0)) / xi**2)
    poly = sp.factor(sp.expand(A * E - B * C))
    poly = sp.cancel(poly / s ** sp.Poly(sp.expand(A * E - B * C), s).monoms()[-1][0])
    return sp.Poly(sp.expand(poly), s)


@functools.cache
def numeric_damping_invariant_coefficients() -> Fn:
    """Numeric coefficients (highest first) of :func:`damping_invariant_polynomial`, f(alpha, eps)."""
    args = (alpha, eps)
    return _lambdify_broadcast(args, damping_invariant_polynomial().all_coeffs())
