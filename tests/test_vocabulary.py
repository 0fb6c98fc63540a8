"""One vocabulary over every name in qcsep.__all__: the rules of the API, checked from the signatures and docstrings.

Rules (each an id below):

* ``documented``: every parameter is in the numpydoc Parameters section;
* ``no-catch-all``: no ``*args`` / ``**kwargs``, so an unknown keyword raises TypeError;
* ``keyword-only``: every parameter after the first two is keyword-only;
* ``car-first``: a car (a Suspension or a QuarterCar) is the first parameter and is called ``car``;
* ``names``: frequency ratios are ``r`` (not ``r_values``), periods ``period_multiple`` (not ``period``),
  and a dimensional parameter carries its unit (``speed_kmh``, ``wavelength_m``, ``ks_n_per_m``, ...).

:data:`PENDING` lists the violations not fixed yet, exactly: a new violation fails, and so does a fixed
one still listed (drop it from the table), so the table only shrinks.
"""

import dataclasses
import inspect
import re

import pytest

import qcsep
from test_api_keywords import documented

#: Parameter and field names the vocabulary replaces (with what).
BANNED = {
    "suspension": "car",
    "r_values": "r",
    "period": "period_multiple",
    "speed": "speed_kmh",
    "wavelength": "wavelength_m",
    "amplitude": "amplitude_mm",
    "length": "length_m",
    "ks": "ks_n_per_m",
    "kt": "kt_n_per_m",
    "cs": "cs_n_s_per_m",
}

#: Violations not fixed yet: name -> rule ids (none left; a new one fails, and so does a row left here).
PENDING: dict[str, set[str]] = {}

PUBLIC = [(name, getattr(qcsep, name)) for name in qcsep.__all__]
FUNCTIONS = [(name, obj) for name, obj in PUBLIC if inspect.isfunction(obj)]
RECORDS = [(name, obj) for name, obj in PUBLIC if inspect.isclass(obj) and (dataclasses.is_dataclass(obj) or hasattr(obj, "_fields"))]


def _is_car(p: inspect.Parameter) -> bool:
    return p.name in ("car", "suspension") or re.search(r"\b(Suspension|QuarterCar)\b", str(p.annotation)) is not None


def function_violations(func) -> set[str]:
    params = list(inspect.signature(func).parameters.values())
    out = set()
    if not {p.name for p in params} <= documented(func):
        out.add("documented")
    if any(p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) for p in params):
        out.add("no-catch-all")
    if any(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params[2:]):
        out.add("keyword-only")
    cars = [i for i, p in enumerate(params) if _is_car(p)]
    if cars and (cars != [0] or params[0].name != "car"):
        out.add("car-first")
    if any(p.name in BANNED for p in params):
        out.add("names")
    return out


#: The names a result's fields may not have (a QuarterCar's ks, kt, cs are SI by definition; ``amplitude`` of a
#: steady state is in static deflections, nondimensional).
BANNED_FIELDS = ("suspension", "r_values", "period")


def record_violations(cls) -> set[str]:
    fields = [f.name for f in dataclasses.fields(cls)] if dataclasses.is_dataclass(cls) else list(cls._fields)
    return {"names"} if any(f in BANNED_FIELDS for f in fields) else set()


@pytest.mark.parametrize("name, func", FUNCTIONS, ids=[n for n, _ in FUNCTIONS])
def test_every_public_function_speaks_the_vocabulary(name, func):
    assert function_violations(func) == PENDING.get(name, set())


@pytest.mark.parametrize("name, cls", RECORDS, ids=[n for n, _ in RECORDS])
def test_every_public_result_names_its_fields_in_the_vocabulary(name, cls):
    assert record_violations(cls) == PENDING.get(name, set())


def test_the_pending_table_names_public_names_only():
    assert set(PENDING) <= set(qcsep.__all__)


def test_an_unknown_keyword_is_a_type_error():
    car = qcsep.Suspension(6, 4, 0.4)
    with pytest.raises(TypeError, match="r_values"):
        qcsep.frequency_sweep(car, r_values=[3.0])
    with pytest.raises(TypeError, match="positional"):
        qcsep.frequency_sweep(car, [3.0], "up")  # keyword-only after the car and r
    with pytest.raises(TypeError, match="suspension"):
        qcsep.separation_points(suspension=car)


def test_the_checker_sees_each_rule():
    # Each rule fires on a function made to break it (the checker is not vacuous).
    def bad(r, suspension, tol=1.0, **kwargs):
        """Bad.

        Parameters
        ----------
        r : float
        """

    assert function_violations(bad) == {"documented", "no-catch-all", "keyword-only", "car-first", "names"}


PACKAGES = ("qcsep", "qcsep.linear", "qcsep.switching", "qcsep.road", "qcsep.atlas", "qcsep.design", "qcsep.plots", "qcsep.widgets", "qcsep.cli")


def _exported():
    import importlib

    for package in PACKAGES:
        module = importlib.import_module(package)
        for name in module.__all__:
            yield package, name, getattr(module, name)


@pytest.mark.parametrize(
    "package, name, obj", [e for e in _exported() if inspect.isclass(e[2]) or inspect.isfunction(e[2])], ids=lambda v: v if isinstance(v, str) else ""
)
def test_public_names_live_in_public_modules_and_take_no_private_types(package, name, obj):
    # A user who reads obj.__module__ (tracebacks, help(), the docs) lands in a module they may import,
    # and no public function asks for an object only qcsep's internals can make.
    assert not any(part.startswith("_") for part in obj.__module__.split(".")), f"{package}.{name} is defined in {obj.__module__}"
    if inspect.isfunction(obj):
        for parameter in inspect.signature(obj).parameters.values():
            assert not re.search(r"\b_[A-Z]\w*", str(parameter.annotation)), f"{package}.{name}({parameter.name}: {parameter.annotation})"
