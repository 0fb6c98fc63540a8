"""Forms of :mod:`qcsep.linear.symbolic`'s expressions without cancellation or overflow, and their numeric versions.

The expanded polynomials of :mod:`qcsep.linear.symbolic` are right in exact arithmetic but lose digits
in floating point: the s^4 terms of Y0^2 |N|^2 and |D|^2 cancel as r -> oo,
2 - 2 eps - 4 + 2 + 2 eps cancels in the boundary at r = 1, and s^4 overflows for r >~ 1e77.
The forms here are built from factors that are each a difference of two numbers only where the
quantity itself vanishes (a resonance, the boundary's own zero), and each is proved equal to the
expression derived from eqs. (1)-(2) in :mod:`qcsep.linear.symbolic` when it is first built. They are
written homogeneously in x = s / m and w = 1 / m with m = max(s, 1), so every factor is O(1) at
any r: a polynomial p of degree k in s becomes p / m^k. :mod:`qcsep.linear` evaluates these, through their
lambdified code in :mod:`qcsep.linear._numeric_forms`.
"""

from __future__ import annotations

import functools

import sympy as sp

from qcsep.linear.symbolic import (
    Fn,
    Y0,
    _lambdify,
    _lambdify_broadcast,
    a,
    alpha,
    amplitude_squared_parts,
    critical_damping_expr,
    eps,
    eq5_printed_z1,
    r,
    s,
    separation_polynomial,
    xi,
)


x = sp.Symbol("x", nonnegative=True)  # s / m, in [0, 1]
w = sp.Symbol("w", positive=True)  # 1 / m, in (0, 1]
s_1, s_2 = sp.symbols("s_1 s_2", positive=True)  # squared undamped resonances, s_1 <= s_2


def _homogeneous(expr: sp.Expr, degree: int, of: sp.Expr) -> None:
    """Assert that ``expr`` (in x, w) is ``of`` (a polynomial in s of ``degree``) divided by m^degree."""
    assert sp.expand(expr.subs(x, s * w) - w**degree * of) == 0, "homogeneous form differs from the derivation"


@functools.cache
def undamped_resonances_squared() -> tuple[sp.Expr, sp.Expr]:
    """s_1 <= s_2, the roots in s of the paper's Z1 (the undamped in-contact resonances, squared).

    s_2 = (alpha^2 + 1 + eps + sqrt((alpha^2 - 1 - eps)^2 + 4 alpha^2 eps)) / 2 adds positive terms
    only, and s_1 = alpha^2 / s_2 (their product), so neither cancels.

    Returns
    -------
    s_1, s_2 : sympy.Expr

    Examples
    --------
    >>> low, high = undamped_resonances_squared()
    >>> sp.nsimplify(low.subs({alpha: 1, eps: sp.Rational(9, 4)})), high.subs({alpha: 1, eps: sp.Rational(9, 4)})
    (1/4, 4)
    """
    total = alpha**2 + 1 + eps
    high = (total + sp.sqrt((alpha**2 - 1 - eps) ** 2 + 4 * alpha**2 * eps)) / 2
    low = alpha**2 / high
    z1 = sp.expand(eq5_printed_z1())  # the real part of the derived denominator (tested), as printed
    assert sp.simplify(sp.expand((r**2 - low) * (r**2 - high)) - z1) == 0
    return low, high


@functools.cache
def amplitude_squared_homogeneous() -> tuple[sp.Expr, sp.Expr]:
    """|Xt/Y0|^2 = M / D in x, w (see the section comment), with s_1, s_2 of :func:`undamped_resonances_squared`.

    M = x^2 ((x - (1 + eps) w)^2 + 4 xi^2 (1 + eps)^2 x w)  (|N|^2 / m^4),
    D = (x - s_1 w)^2 (x - s_2 w)^2 + 4 xi^2 x w (alpha^2 w - (1 + eps) x)^2  (|D|^2 / m^4).

    Returns
    -------
    numerator, denominator : sympy.Expr
        In x, w, alpha, epsilon, xi, s_1, s_2.

    Examples
    --------
    >>> m, d = amplitude_squared_homogeneous()
    >>> m.subs({x: 1, w: 0}), d.subs({x: 1, w: 0})  # r -> oo: |Xt/Y0| -> 1
    (1, 1)
    """
    c = 1 + eps
    numerator = x**2 * ((x - c * w) ** 2 + 4 * xi**2 * c**2 * x * w)
    denominator = (x - s_1 * w) ** 2 * (x - s_2 * w) ** 2 + 4 * xi**2 * x * w * (alpha**2 * w - c * x) ** 2
    num_s, den_s = amplitude_squared_parts()
    _homogeneous(numerator, 4, num_s)
    low, high = undamped_resonances_squared()
    expanded = sp.expand(denominator.subs(x, s * w) - w**4 * den_s)
    # The difference is symmetric in s_1, s_2: write it in s_1 + s_2 and s_1 s_2 (formal
    # symbols), then put in their values alpha^2 + 1 + eps and alpha^2.
    symmetric, rest, definitions = sp.polys.polyfuncs.symmetrize(expanded, s_1, s_2, formal=True)
    values = {sym: sp.simplify(expr.subs({s_1: low, s_2: high})) for sym, expr in definitions}
    assert rest == 0 and sp.expand(symmetric.subs(values)) == 0, "factored |D|^2 differs from the derivation"
    return numerator, denominator


@functools.cache
def separation_terms_homogeneous() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Q, R, M with Y0^2 |N|^2 - |D|^2 = s^2 m^2 (-Q beta^2 + 2 R beta + (Y0^2 - 1) M), beta = alpha^2 / s.

    Q = (x - w)^2 + 4 xi^2 x w,  R = (x - w)(x - (1 + eps) w) + 4 xi^2 (1 + eps) x w,
    M = (x - (1 + eps) w)^2 + 4 xi^2 (1 + eps)^2 x w = |N|^2 / (s^2 m^2), all of degree 2 in x, w.
    The separation condition is a quadratic in beta = (alpha / r)^2, positive exactly where the
    wheel separates; at Y0 = 1 it is linear: alpha_b^2 = 2 R s / Q, the closed-form boundary.

    Returns
    -------
    Q, R, M : sympy.Expr
        In x, w, epsilon, xi.

    Examples
    --------
    >>> q, rr, m = separation_terms_homogeneous()
    >>> sp.factor((2 * rr / q).subs({x: 1, w: 1, xi: 1}))  # r = 1: alpha_b^2 = 2 (1 + eps)
    2*(epsilon + 1)
    """
    c = 1 + eps
    q = (x - w) ** 2 + 4 * xi**2 * x * w
    rr = (x - w) * (x - c * w) + 4 * xi**2 * c * x * w
    m = (x - c * w) ** 2 + 4 * xi**2 * c**2 * x * w
    beta = sp.Symbol("beta")
    bracket = sp.expand((-q * beta**2 + 2 * rr * beta + (Y0**2 - 1) * m).subs(x, s * w) / w**2)
    assert sp.expand(s**2 * bracket.subs(beta, alpha**2 / s) - separation_polynomial().as_expr()) == 0
    _homogeneous(x**2 * m, 4, amplitude_squared_parts()[0])
    return q, rr, m


@functools.cache
def separation_function() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The separation polynomial P(s) = Y0^2 |N|^2 - |D|^2 and its first two s-derivatives, unexpanded.

    P = -alpha^4 Q + 2 alpha^2 s R + (Y0 - 1)(Y0 + 1) s^2 M (the terms of
    :func:`separation_terms_homogeneous` at m = 1), for evaluating P accurately where its
    expanded coefficients cancel (close pairs of roots, tangencies).

    Returns
    -------
    P, dP/ds, d2P/ds2 : sympy.Expr
        In s, alpha, epsilon, xi, Y_0.

    Examples
    --------
    >>> p, dp, ddp = separation_function()
    >>> p.subs({s: 0, alpha: 6, eps: 4, xi: sp.Rational(2, 5), Y0: 1})
    -1296
    """
    q, rr, m = (e.subs({x: s, w: 1}) for e in separation_terms_homogeneous())
    p = -(alpha**4) * q + 2 * alpha**2 * s * rr + (Y0 - 1) * (Y0 + 1) * s**2 * m
    assert sp.expand(p - separation_polynomial().as_expr()) == 0
    dp = sp.diff(p, s)
    return p, dp, sp.diff(dp, s)


@functools.cache
def separation_function_forms() -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
    """Two unexpanded forms of P(s) with the size of their terms (each form's rounding error scale).

    Form A (:func:`separation_function`) is exact where Y0 = 1 and |D|^2 >> |N|^2 - |D|^2, form
    B = Y0^2 |N|^2 - |D|^2 with |D|^2 from :func:`amplitude_squared_homogeneous` (factored
    at the undamped resonances s_1, s_2) where Y0 << 1 and the roots sit on a resonance; the
    caller evaluates both and keeps the one whose terms are smaller.

    Returns
    -------
    p_a, scale_a, p_b, scale_b : sympy.Expr
        In s, alpha, epsilon, xi, Y_0, s_1, s_2.

    Examples
    --------
    >>> p_a, scale_a, p_b, scale_b = separation_function_forms()
    >>> values = {s: 2, alpha: 6, eps: 4, xi: sp.Rational(2, 5), Y0: sp.Rational(1, 2)}
    >>> low, high = undamped_resonances_squared()
    >>> sp.simplify((p_a - p_b).subs({s_1: low, s_2: high}).subs(values))
    0
    """
    q, rr, m = (e.subs({x: s, w: 1}) for e in separation_terms_homogeneous())
    p_a = separation_function()[0]
    scale_a = alpha**4 * q + 2 * alpha**2 * s * sp.Abs(rr) + sp.Abs((Y0 - 1) * (Y0 + 1)) * s**2 * m
    m_b, d_b = (e.subs({x: s, w: 1}) for e in amplitude_squared_homogeneous())
    # (amplitude_squared_homogeneous proved m_b = |N|^2 and d_b = |D|^2.)
    return p_a, scale_a, Y0**2 * m_b - d_b, Y0**2 * m_b + d_b


@functools.cache
def boundary_discriminant_homogeneous() -> sp.Expr:
    """R^2 + Q (Y0^2 - 1) M = Y0^2 Q M - 4 xi^2 eps^2 x^3 w (terms of :func:`separation_terms_homogeneous`).

    The discriminant of the quadratic in beta = alpha^2 / s. Lagrange's identity turns R^2 - Q M
    into -(2 xi eps)^2 x^3 w, so the remaining difference vanishes only where the band of
    separating alpha closes (its own zero), not through cancellation elsewhere.

    Returns
    -------
    sympy.Expr

    Examples
    --------
    >>> sp.factor(boundary_discriminant_homogeneous().subs({xi: 0}) - (Y0 * (x - w) * (x - (1 + eps) * w)) ** 2)
    0
    """
    q, rr, m = separation_terms_homogeneous()
    disc = Y0**2 * q * m - 4 * xi**2 * eps**2 * x**3 * w
    assert sp.expand(disc - (rr**2 + q * (Y0**2 - 1) * m)) == 0
    return disc


def critical_damping_stable() -> sp.Expr:
    """xi_c(epsilon) = epsilon / (2 (1 + epsilon + sqrt(1 + epsilon))), :func:`critical_damping_expr` without cancellation.

    (1 - 1/sqrt(1 + eps)) / 2 subtracts two numbers near 1 for small eps; multiplying by the
    conjugate leaves a sum of positive terms.

    Examples
    --------
    >>> critical_damping_stable().subs(eps, 8)
    1/3
    """
    stable = eps / (2 * (1 + eps + sp.sqrt(1 + eps)))
    assert sp.simplify(sp.radsimp(critical_damping_expr() ** 2 - stable**2)) == 0
    return stable


@functools.cache
def numeric_undamped_resonances_squared() -> Fn:
    """Numeric (s_1, s_2)(alpha, eps) of :func:`undamped_resonances_squared`."""
    return _lambdify((alpha, eps), list(undamped_resonances_squared()))


@functools.cache
def numeric_amplitude_squared_homogeneous() -> Fn:
    """Numeric (M, D)(x, w, alpha, eps, xi, s_1, s_2) of :func:`amplitude_squared_homogeneous`."""
    return _lambdify((x, w, alpha, eps, xi, s_1, s_2), list(amplitude_squared_homogeneous()))


@functools.cache
def numeric_separation_terms_homogeneous() -> Fn:
    """Numeric (Q, R, M)(x, w, eps, xi) of :func:`separation_terms_homogeneous`."""
    return _lambdify_broadcast((x, w, eps, xi), list(separation_terms_homogeneous()))


@functools.cache
def numeric_separation_function() -> Fn:
    """Numeric (P_A, scale_A, P_B, scale_B, dP/ds)(s, alpha, eps, xi, Y0, s_1, s_2), see :func:`separation_function_forms`."""
    forms = list(separation_function_forms())
    return _lambdify((s, alpha, eps, xi, Y0, s_1, s_2), [*forms, separation_function()[1]])


@functools.cache
def numeric_separation_slope() -> Fn:
    """Numeric (dP/ds, d2P/ds2)(s, alpha, eps, xi, Y0) of :func:`separation_function`."""
    _, dp, ddp = separation_function()
    return _lambdify((s, alpha, eps, xi, Y0), [dp, ddp])


@functools.cache
def numeric_boundary_discriminant_homogeneous() -> Fn:
    """Numeric disc(x, w, eps, xi, Y0) of :func:`boundary_discriminant_homogeneous`."""
    return _lambdify((x, w, eps, xi, Y0), boundary_discriminant_homogeneous())


@functools.cache
def numeric_critical_damping_stable() -> Fn:
    """Numeric xi_c(eps) of :func:`critical_damping_stable`."""
    return _lambdify((eps,), critical_damping_stable())


# The hot path of relative_amplitude (10^6 r per call): the same M and D at m = 1 with the
# scalar coefficients grouped, so numpy does one array operation per term; valid for
# r <~ 1e38 (s^4 < 1e308), beyond which the homogeneous form is used. Both give |Xt/Y0| as
# x sqrt(M / (x^2 D)): M = x^2 (...) would underflow for r < 1e-77 although |Xt/Y0| ~ r^2 does not.
k_n, k_d, c_1 = sp.symbols("k_n k_d c_1", positive=True)


@functools.cache
def amplitude_grouped() -> tuple[sp.Expr, sp.Expr]:
    """M / s^2 and D of :func:`amplitude_squared_homogeneous` at m = 1 (x = s), with
    k_n = 4 xi^2 (1 + eps)^2, k_d = 4 xi^2, c_1 = 1 + eps and a = alpha^2: |Xt/Y0| = s sqrt(M / (s^2 D)).

    Examples
    --------
    >>> amplitude_grouped()[0]
    k_n*s + (-c_1 + s)**2
    """
    numerator = k_n * s + (s - c_1) ** 2
    denominator = k_d * s * (a - c_1 * s) ** 2 + (s - s_1) ** 2 * (s - s_2) ** 2
    values = {k_n: 4 * xi**2 * (1 + eps) ** 2, k_d: 4 * xi**2, c_1: 1 + eps, a: alpha**2}
    for grouped, full in zip((s**2 * numerator, denominator), amplitude_squared_homogeneous()):
        assert sp.expand(grouped.subs(values) - full.subs({x: s, w: 1})) == 0
    return numerator, denominator


@functools.cache
def numeric_amplitude_grouped() -> Fn:
    """Numeric (M / s^2, D)(s, k_n, k_d, c_1, a, s_1, s_2) of :func:`amplitude_grouped`."""
    return _lambdify((s, k_n, k_d, c_1, a, s_1, s_2), list(amplitude_grouped()))


@functools.cache
def numeric_amplitude_homogeneous() -> Fn:
    """Numeric (M / x^2, D)(x, w, alpha, eps, xi, s_1, s_2) of :func:`amplitude_squared_homogeneous`."""
    numerator, denominator = amplitude_squared_homogeneous()
    return _lambdify((x, w, alpha, eps, xi, s_1, s_2), [sp.cancel(numerator / x**2), denominator])
