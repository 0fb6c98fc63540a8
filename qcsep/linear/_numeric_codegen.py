"""Write :mod:`qcsep.linear._numeric_forms`: the numpy code of every closed form :mod:`qcsep.linear` evaluates.

The closed forms are derived with sympy from eqs. (1)-(2) (:mod:`qcsep.linear.symbolic`, :mod:`qcsep.linear.stable_forms`,
each form proved equal to the derivation when it is built) and lambdified. That derivation takes seconds of
sympy per process (``solve``, ``simplify``, the proofs), which a student would pay before the first figure of
every notebook. So the lambdified code is written once into a committed module, which imports numpy only;
``tests/test_symbolic.py`` re-derives, lambdifies and checks the module against the derivation (the same code
text under the sympy version that wrote it, the same numbers at random points under any version).

Regenerate after changing a derivation: ``python tools/generate_numeric_forms.py``.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import sympy as sp

from qcsep.linear import stable_forms
from qcsep.linear import symbolic

TARGET = Path(__file__).with_name("_numeric_forms.py")
COMMAND = "python tools/generate_numeric_forms.py"


@dataclass(frozen=True)
class Form:
    """One generated function: its name in :mod:`qcsep.linear._numeric_forms`, the numeric factory it is the code of.

    ``factory`` is one of the cached ``numeric_*`` functions of :mod:`qcsep.linear.symbolic` and
    :mod:`qcsep.linear.stable_forms`: it derives the expression(s) with sympy and lambdifies them. A factory
    built by ``_lambdify_broadcast`` (every result of the broadcast shape of the inputs) carries sympy's
    function as ``.lambdified``; the generated function broadcasts the same way.
    """

    name: str
    factory: Callable[[], Callable]
    doc: str


S, F = symbolic, stable_forms
#: Every closed form qcsep.linear evaluates, in the order of the generated module.
FORMS: tuple[Form, ...] = (
    Form(
        "separation_coefficients_unit",
        lambda: S.numeric_separation_coefficients(True),
        "Coefficients (highest power of s first) of the separation cubic at Y0 = 1.",
    ),
    Form(
        "separation_coefficients",
        lambda: S.numeric_separation_coefficients(False),
        "Coefficients (highest power of s first) of the separation quartic.",
    ),
    Form(
        "damping_invariant_coefficients",
        S.numeric_damping_invariant_coefficients,
        "Coefficients (highest first) of the polynomial whose positive roots are the damping-invariant s.",
    ),
    Form("undamped_resonances_squared", F.numeric_undamped_resonances_squared, "(s_1, s_2): the squared undamped in-contact resonances."),
    Form("amplitude_squared_homogeneous", F.numeric_amplitude_squared_homogeneous, "(M, D): |Xt/Y0|^2 = M / D in the homogeneous x, w."),
    Form(
        "separation_terms_homogeneous",
        F.numeric_separation_terms_homogeneous,
        "(Q, R, M) of the separation condition -Q beta^2 + 2 R beta + (Y0^2 - 1) M.",
    ),
    Form(
        "separation_function",
        F.numeric_separation_function,
        "(P_A, scale_A, P_B, scale_B, dP/ds): two forms of the separation polynomial, their term sizes, its slope.",
    ),
    Form("separation_slope", F.numeric_separation_slope, "(dP/ds, d2P/ds2) of the separation polynomial."),
    Form(
        "boundary_discriminant_homogeneous",
        F.numeric_boundary_discriminant_homogeneous,
        "The discriminant of the separation quadratic in beta, without cancellation.",
    ),
    Form("critical_damping_stable", F.numeric_critical_damping_stable, "xi_c(eps), below which the Y0 = 1 boundary has two branches."),
    Form(
        "amplitude_grouped",
        F.numeric_amplitude_grouped,
        "(M / s^2, D) at m = 1 with the scalar coefficients grouped (the hot path of relative_amplitude).",
    ),
    Form("amplitude_homogeneous", F.numeric_amplitude_homogeneous, "(M / x^2, D): |Xt/Y0| = x sqrt(M / (x^2 D)) at any r."),
)


def _function_source(form: Form) -> tuple[str, set[str]]:
    """The lambdified code of ``form`` under its own name, and the numpy names it uses."""
    made = form.factory()
    fn = getattr(made, "lambdified", made)
    broadcast = fn is not made
    code = inspect.getsource(fn)
    names = set(fn.__code__.co_names)
    for name in sorted(names):
        if fn.__globals__.get(name) is not getattr(np, name, object()):
            raise ValueError(f"{form.name}: the lambdified code uses {name!r}, which is not numpy's")
    params = ", ".join(inspect.signature(fn).parameters)
    if broadcast:
        code = re.sub(r"^def _lambdifygenerated\(", f"def _{form.name}(", code, count=1)
        return (
            code + f"\n\ndef {form.name}({params}):\n"
            f'    """{form.doc} Each has the broadcast shape of the inputs."""\n'
            f"    return _broadcast(_{form.name}({params}), {params})\n"
        ), names
    header, body = re.sub(r"^def _lambdifygenerated\(", f"def {form.name}(", code, count=1).split("\n", 1)
    return f'{header}\n    """{form.doc}"""\n{body}', names


HEADER = '''"""Generated by {command} from qcsep.linear.symbolic and qcsep.linear.stable_forms (sympy {version}): do not edit.

The numpy code sympy's lambdify writes for the closed forms qcsep.linear evaluates, so that no figure
waits for the sympy derivation; tests/test_symbolic.py checks it against the derivation.
"""

# fmt: off
# ruff: noqa
from numpy import {imports}
from numpy import asarray as _asarray, broadcast_shapes as _broadcast_shapes, broadcast_to as _broadcast_to, shape as _shape

SYMPY_VERSION = "{version}"


def _broadcast(results, *values):
    """Every result as a float array of the broadcast shape of ``values`` (a constant coefficient included)."""
    shape = _broadcast_shapes(*(_shape(v) for v in values))
    return [_broadcast_to(_asarray(v, dtype=float), shape) for v in results]
'''


def module_source() -> str:
    """The text of :mod:`qcsep.linear._numeric_forms` as the current derivation and sympy write it."""
    pieces, names = [], set()
    for form in FORMS:
        code, used = _function_source(form)
        pieces.append(code)
        names |= used
    header = HEADER.format(command=COMMAND, version=sp.__version__, imports=", ".join(sorted(names)))
    return header + "".join(f"\n\n{piece.rstrip()}\n" for piece in pieces)


def write(path: Path = TARGET) -> bool:
    """Write the module; return whether its text changed."""
    text = module_source()
    old = path.read_text() if path.exists() else None
    if old != text:
        path.write_text(text)
    return old != text
