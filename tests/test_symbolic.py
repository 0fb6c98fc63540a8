"""The sympy derivation agrees with the paper's printed eq. (5) and the design notes."""

import inspect
import types

import numpy as np
import pytest
import sympy as sp

from qcsep.linear import _numeric_codegen as codegen
from qcsep.linear import _numeric_forms as numeric_forms
from qcsep.linear import stable_forms as F
from qcsep.linear import symbolic as S


def test_derived_amplitude_equals_printed_eq5():
    # Derived from eqs. (1)-(2) by complex amplitudes; printed in the paper as eq. (5).
    assert sp.cancel(S.amplitude_squared() - S.eq5_printed()) == 0


def test_derivation_checks_itself_against_a_wrong_eq5():
    # The comparison above can fail: flip the sign of one term of the printed numerator.
    r, a, e, x = S.r, S.alpha, S.eps, S.xi
    z1 = r**2 * (r**2 - a**2) + (a**2 - (1 + e) * r**2)
    z2 = 2 * r * x * (a**2 - (1 + e) * r**2)
    top = 4 * x**2 * r**2 * (e + 1) ** 2 + (r**2 - 1) ** 2 + e**2 + 2 * e * (r**2 - 1)
    wrong = top / (z1**2 + z2**2) * r**4
    assert sp.cancel(S.amplitude_squared() - wrong) != 0


def test_flight_and_contact_equations_agree_at_the_switch():
    # Eq. (3) is eq. (2) with the tire force frozen at its value at Xt = Xu - Y = 1:
    # the vector field is continuous across the switch (design notes, section 1).
    eqs = S.equations_of_motion()
    difference = sp.expand(eqs["unsprung_contact"].lhs - eqs["unsprung_flight"].lhs)
    assert sp.simplify(difference - S.alpha**2 * (S.Xu - S.Y - 1)) == 0


def test_transfer_function_matches_design_notes_form():
    # Design notes section 2: Xt/Y = r^2 ((1 + eps) D - r^2) / ((alpha^2 - r^2)(D - r^2) - eps r^2 D).
    r, a, e, x = S.r, S.alpha, S.eps, S.xi
    d = 1 + 2 * sp.I * x * r
    notes = r**2 * ((1 + e) * d - r**2) / ((a**2 - r**2) * (d - r**2) - e * r**2 * d)
    num, den = S.transfer_function()
    assert sp.cancel(sp.expand(num / den - notes)) == 0


def test_separation_cubic_matches_design_notes():
    s, a, e, x = S.s, S.alpha, S.eps, S.xi
    notes = 2 * s**3 + (8 * (1 + e) * x**2 - 2 * e - 4 - a**2) * s**2 + (2 * a**2 - 4 * a**2 * x**2 + 2 * (1 + e)) * s - a**2
    assert sp.expand(S.separation_polynomial(unit_amplitude=True).as_expr() - notes) == 0


def test_separation_quartic_has_leading_coefficient_y0_squared_minus_one():
    quartic = S.separation_polynomial()
    assert sp.expand(quartic.LC() - (S.Y0**2 - 1)) == 0
    # and reduces to alpha^2 times the cubic at Y0 = 1
    cubic = S.separation_polynomial(unit_amplitude=True).as_expr()
    assert sp.expand(quartic.as_expr().subs(S.Y0, 1) - S.alpha**2 * cubic) == 0


def test_closed_form_boundary_matches_design_notes():
    s, e, x = S.s, S.eps, S.xi
    notes = s * (2 * s**2 + (8 * (1 + e) * x**2 - 2 * e - 4) * s + 2 * (1 + e)) / ((s - 1) ** 2 + 4 * x**2 * s)
    assert sp.cancel(S.boundary_unit_amplitude() - notes) == 0


def test_boundary_root_solves_the_cubic():
    # Substituting alpha^2 = alpha_b^2 into the cubic gives zero identically.
    cubic = S.separation_polynomial(unit_amplitude=True).as_expr()
    substituted = cubic.subs(S.alpha, sp.sqrt(S.boundary_unit_amplitude()))
    assert sp.cancel(sp.expand(substituted)) == 0


def test_critical_damping_closed_form():
    e = S.eps
    notes = (1 - 1 / sp.sqrt(1 + e)) / 2
    expr = S.critical_damping_expr()
    # Compare squares (both sides are positive) so sympy need not denest the radical.
    assert sp.simplify(sp.expand(expr**2 - notes**2)) == 0
    assert abs(float(expr.subs(e, 4)) - 0.276393) < 5e-7
    assert expr.subs(e, 8) == sp.Rational(1, 3)


def test_boundary_asymptote_is_sqrt2_r():
    # alpha_b ~ sqrt(2) r as r -> oo (design notes section 4).
    assert sp.limit(S.boundary_unit_amplitude() / S.s, S.s, sp.oo) == 2


# --- forms without cancellation ---------------------------------------------------------


def test_high_frequency_limit_of_eq5_is_one():
    # |Xt/Y0| -> 1 as r -> oo, analytically: the forms evaluated numerically give it exactly at w = 0.
    assert sp.limit(S.eq5_printed(), S.r, sp.oo) == 1
    m, d = F.amplitude_squared_homogeneous()
    assert m.subs({F.x: 1, F.w: 0}) == 1 and d.subs({F.x: 1, F.w: 0}) == 1


def test_factored_forms_equal_printed_eq5_at_exact_points():
    # Independent of the assertions inside the derivation: exact rational arithmetic at a few points.
    low, high = F.undamped_resonances_squared()
    m, d = F.amplitude_squared_homogeneous()
    for r_, a_, e_, x_ in [(sp.Rational(3, 2), 6, 4, sp.Rational(2, 5)), (7, 2, sp.Rational(1, 3), 3), (sp.Rational(1, 9), 9, 8, 0)]:
        s_ = sp.Rational(r_) ** 2
        point = {S.alpha: a_, S.eps: e_, S.xi: x_}
        w_ = 1 / sp.Max(s_, 1)
        ratio = (m / d).subs({F.s_1: low, F.s_2: high}).subs(point).subs({F.x: s_ * w_, F.w: w_})
        assert sp.simplify(ratio - S.eq5_printed().subs(point).subs(S.r, r_)) == 0
        q, rr, mm = (e.subs({F.x: s_ * w_, F.w: w_, **point}) for e in F.separation_terms_homogeneous())
        # At Y0 = 1 the closed-form boundary is alpha_b^2 = 2 R s / Q.
        assert sp.simplify(2 * rr * s_ / q - S.boundary_unit_amplitude().subs(point).subs(S.s, s_)) == 0


def test_stable_critical_damping_equals_the_notes_form():
    notes = (1 - 1 / sp.sqrt(1 + S.eps)) / 2
    for value in [sp.Rational(1, 10**8), 4, 1000]:
        assert abs(sp.N(F.critical_damping_stable().subs(S.eps, value) - notes.subs(S.eps, value), 60)) < 1e-55


# --- the committed numpy code of the closed forms (qcsep/linear/_numeric_forms.py) ---------------

STALE = f"qcsep/linear/_numeric_forms.py is not what the derivation writes: run {codegen.COMMAND}"


def _mismatches(module) -> list[str]:
    """Forms of ``module`` whose values differ from a fresh lambdify of the derivation, at random points."""
    rng = np.random.default_rng(20261223)
    wrong = []
    for form in codegen.FORMS:
        generated = getattr(module, form.name, None)
        if generated is None:
            wrong.append(f"{form.name}: missing")
            continue
        derived = form.factory()
        # Generic points in (0.1, 10) for every argument: x, w, s, the resonances and the car parameters alike.
        args = rng.uniform(0.1, 10.0, size=(len(inspect.signature(generated).parameters), 500))
        for ours, theirs in zip(generated(*args), derived(*args), strict=True):
            if not np.allclose(ours, theirs, rtol=1e-12, atol=0.0):
                wrong.append(f"{form.name}: differs from the derivation by up to {np.max(np.abs(ours / theirs - 1)):.1e} (relative)")
    return wrong


def test_committed_numeric_forms_equal_the_derivation():
    # qcsep.linear evaluates the committed code, never sympy: it must be the derivation's, under any sympy.
    assert _mismatches(numeric_forms) == [], STALE
    defined = {name for name, value in vars(numeric_forms).items() if inspect.isfunction(value) and value.__module__ == numeric_forms.__name__}
    assert {name for name in defined if not name.startswith("_")} == {form.name for form in codegen.FORMS}


def test_the_comparison_finds_a_changed_form():
    # The check above can fail: the module's text with one exponent changed is caught.
    text = codegen.TARGET.read_text()
    assert text.count("x0 = alpha**2\n") >= 1
    changed = types.ModuleType("changed_forms")
    exec(compile(text.replace("x0 = alpha**2\n", "x0 = alpha**2.001\n", 1), "changed_forms", "exec"), changed.__dict__)
    assert {line.split(":")[0] for line in _mismatches(changed)} == {"separation_coefficients_unit"}


@pytest.mark.skipif(numeric_forms.SYMPY_VERSION != sp.__version__, reason="written by another sympy: the values are compared above")
def test_committed_numeric_forms_are_the_text_the_derivation_writes():
    assert codegen.TARGET.read_text() == codegen.module_source(), STALE
