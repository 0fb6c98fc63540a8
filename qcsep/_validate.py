"""Input validation shared by every public function: one family of checks.

Bad input must fail early with an error that names the *caller's* parameter and the allowed
range, instead of surfacing later as a numpy warning, an OverflowError or a NaN:

* :func:`check_real` / :func:`check_real_array` for real numbers with bounds and an optional unit,
* :func:`check_integer` for counts,
* :func:`check_parameter` / :func:`check_parameter_array` for the model's own symbols
  (alpha, eps, xi, y0, r and the suspension parts' tyre_damping, bump_stop_gap,
  bump_stop_stiffness, rebound_ratio), whose rules live in :data:`PARAMETERS`,
* :func:`check_instance` for objects of the wrong type (a ``TypeError`` saying what was expected).

>>> check_real("gap", 0.5, lower=0.0)
0.5
>>> check_real("dpi", 0.5, lower=10, upper=2000)
Traceback (most recent call last):
...
ValueError: dpi must be a finite real number in [10, 2000]; got 0.5
"""

from __future__ import annotations

import math
import numbers
from typing import TypeVar

import numpy as np

T = TypeVar("T")

__all__ = [
    "TABLE1_RANGES",
    "PARAMETERS",
    "PARAMETER_MAX",
    "NONLINEAR_R_MAX",
    "TYRE_DAMPING_MAX",
    "BUMP_STOP_STIFFNESS_MAX",
    "REBOUND_RATIO_MAX",
    "check_real",
    "check_real_array",
    "check_integer",
    "check_parameter",
    "check_parameter_array",
    "check_instance",
]

# Typical ranges of Table 1 of the paper; used in messages and as slider ranges.
TABLE1_RANGES = {"alpha": (1.0, 10.0), "eps": (2.0, 20.0), "xi": (0.0, 2.0), "r": (0.0, 200.0), "y0": (1.0, 1.0)}

#: Largest allowed alpha, eps, xi and y0. Far beyond any car (Table 1: alpha <= 10, eps <= 20,
#: xi <= 2), and every linear result is exact and warning-free up to it; beyond about 1e60 squares
#: of the parameters overflow, so a bound with a clear message beats a numpy overflow warning.
PARAMETER_MAX = 1e6

#: Largest frequency ratio of the nonlinear (switching) model. Table 1 goes to r = 200, and far
#: above the wheel-hop resonance the tire only follows the road (|Xt| -> 1); beyond about 1e300
#: the propagator's matrices overflow. The linear model has no bound (its r -> infinity limit is exact).
NONLINEAR_R_MAX = 1e6

#: The largest tyre damping eta_t = ct omega_s / kt accepted: ct = kt / omega_s, far beyond any tyre
#: (typical 0.002-0.03, see :func:`qcsep.linear.tyre_damping.typical_tyre_damping`).
TYRE_DAMPING_MAX = 1.0
#: The largest bump-stop stiffness k_bump / ks accepted. Rubber and polyurethane stops end about 3-10 times
#: stiffer than the spring; 1000 is a rigid stop, and far beyond it the stop's frequency would need time steps
#: a thousand times shorter than the body's period for no new physics.
BUMP_STOP_STIFFNESS_MAX = 1000.0
#: The largest rebound-to-bump damping ratio cs_rebound / cs accepted; dampers are 1-4 times stiffer in
#: rebound, and 100 already acts as a one-way damper.
REBOUND_RATIO_MAX = 100.0

#: The rule of each model symbol: keyword arguments of :func:`check_real`.
PARAMETERS: dict[str, dict] = {
    "alpha": dict(lower=0.0, upper=PARAMETER_MAX, inclusive=False),
    "eps": dict(lower=0.0, upper=PARAMETER_MAX, inclusive=False),
    "xi": dict(lower=0.0, upper=PARAMETER_MAX, inclusive=True),
    "y0": dict(lower=0.0, upper=PARAMETER_MAX, inclusive=False),
    # r has no upper bound: r -> infinity has the analytic limit |Xt/Y0| -> 1 (qcsep.linear).
    "r": dict(lower=0.0, inclusive=True),
    # The suspension parts (qcsep.Suspension); each default is "no part".
    "tyre_damping": dict(lower=0.0, upper=TYRE_DAMPING_MAX, inclusive=True),
    # inf is the default and means "no bump stop", so it must pass the check.
    "bump_stop_gap": dict(lower=0.0, upper=math.inf, inclusive=True, allow_inf=True),
    "bump_stop_stiffness": dict(lower=0.0, upper=BUMP_STOP_STIFFNESS_MAX, inclusive=True),
    # 0 would be a damper that does not damp in rebound at all: a different model, not a ratio.
    "rebound_ratio": dict(lower=0.0, upper=REBOUND_RATIO_MAX, inclusive=False),
}


def _rule(name: str, lower: float, upper: float, inclusive: bool, unit: str | None, allow_inf: bool = False) -> str:
    if allow_inf:
        # "finite" would contradict the accepted inf; the bracket says inf is allowed.
        return f"{name} must be a real number in {'[' if inclusive else '('}{lower:g}, inf]" + (f" ({unit})" if unit else "")
    if upper == math.inf:
        bound = "" if lower == -math.inf else f" {'>=' if inclusive else '>'} {lower:g}"
    elif lower == -math.inf:
        bound = f" <= {upper:g}"
    else:
        bound = f" in {'[' if inclusive else '('}{lower:g}, {upper:g}]"
    return f"{name} must be a finite real number{bound}" + (f" ({unit})" if unit else "")


def check_real(
    name: str,
    value: object,
    *,
    lower: float = -math.inf,
    upper: float = math.inf,
    inclusive: bool = True,
    unit: str | None = None,
    allow_inf: bool = False,
) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name``, its range and unit.

    Parameters
    ----------
    name : str
        The caller's parameter name, as the user typed it.
    value : object
        A real number (int, float, numpy scalar); bool, complex, str and None are rejected.
    lower, upper : float
        Bounds; ``upper`` is inclusive, ``lower`` is inclusive when ``inclusive`` is True.
    inclusive : bool, default True
        Whether ``value == lower`` is allowed.
    unit : str, optional
        Shown in the message, e.g. ``"km/h"``.
    allow_inf : bool, default False
        Accept ``+inf`` as well (for a parameter whose infinity means "absent", such as a bump-stop
        gap); needs ``upper=inf``. NaN and ``-inf`` are still rejected.

    Returns
    -------
    float

    Examples
    --------
    >>> check_real("speed_kmh", 80, lower=0, inclusive=False, unit="km/h")
    80.0
    >>> check_real("ms", -3, lower=0, inclusive=False, unit="kg")
    Traceback (most recent call last):
    ...
    ValueError: ms must be a finite real number > 0 (kg); got -3.0
    >>> check_real("gap", float("inf"), lower=0, allow_inf=True)
    inf
    >>> check_real("gap", -1, lower=0, allow_inf=True)
    Traceback (most recent call last):
    ...
    ValueError: gap must be a real number in [0, inf]; got -1.0
    """
    if allow_inf and upper != math.inf:
        raise ValueError(f"allow_inf needs upper=inf; got upper={upper!r}")
    rule = _rule(name, lower, upper, inclusive, unit, allow_inf)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{rule}; got {value!r} of type {type(value).__name__}")
    try:
        x = float(value)
    except OverflowError:  # an int beyond the float range, e.g. 10**400
        raise ValueError(f"{rule}; got an integer too large for a float ({len(str(abs(math.trunc(value))))} digits)") from None
    finite = math.isfinite(x) or (allow_inf and x == math.inf)
    if not finite or x < lower or (x == lower and not inclusive) or x > upper:
        raise ValueError(f"{rule}; got {x!r}")
    return x


def check_real_array(
    name: str,
    value: object,
    *,
    lower: float = -math.inf,
    upper: float = math.inf,
    inclusive: bool = True,
    unit: str | None = None,
    allow_inf: bool = False,
) -> np.ndarray:
    """Array form of :func:`check_real`: a float array (scalars become 0-d arrays).

    Complex, string, object and boolean arrays are rejected rather than silently cast.

    Examples
    --------
    >>> check_real_array("r", [0.0, 2.5], lower=0.0)
    array([0. , 2.5])
    >>> check_real_array("r", [1.0, -2.0, -3.0], lower=0.0)
    Traceback (most recent call last):
    ...
    ValueError: r must be a finite real number >= 0; got -2.0 (2 invalid entries)
    """
    if allow_inf and upper != math.inf:
        raise ValueError(f"allow_inf needs upper=inf; got upper={upper!r}")
    rule = _rule(name, lower, upper, inclusive, unit, allow_inf)
    try:
        arr = np.asarray(value)
    except (OverflowError, ValueError) as exc:  # ragged lists, huge Python ints
        raise ValueError(f"{rule}; got {value!r} ({exc})") from None
    if arr.dtype.kind not in "iuf":
        raise ValueError(f"{rule}; got an array of dtype {arr.dtype}")
    arr = arr.astype(float, copy=False)
    # One pass for the common, valid case; the details only when it fails.
    with np.errstate(invalid="ignore"):
        finite = np.isfinite(arr) | (arr == np.inf) if allow_inf else np.isfinite(arr)
        ok = finite & ((arr >= lower) if inclusive else (arr > lower)) & (arr <= upper)
    if not ok.all():
        bad = ~ok
        first = float(arr[bad].flat[0])  # a plain float in the message, not np.float64(...)
        count = int(np.count_nonzero(bad))
        raise ValueError(f"{rule}; got {first!r} ({count} invalid entr{'y' if count == 1 else 'ies'})")
    return arr


def check_integer(name: str, value: object, lower: int, upper: int | None = None) -> int:
    """Return ``value`` as an int in ``[lower, upper]``, or raise ``ValueError`` naming ``name``.

    Booleans and floats are rejected (``periods=2.5`` is a mistake, not a request to round).

    Examples
    --------
    >>> check_integer("samples", 64, 1)
    64
    >>> check_integer("samples", 10**30, 1, 10**6)
    Traceback (most recent call last):
    ...
    ValueError: samples must be an integer in [1, 1000000]; got 1000000000000000000000000000000
    """
    rule = f"{name} must be an integer >= {lower}" if upper is None else f"{name} must be an integer in [{lower}, {upper}]"
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{rule}; got {value!r}")
    if value < lower or (upper is not None and value > upper):
        raise ValueError(f"{rule}; got {value!r}")
    return int(value)


def check_parameter(name: str, value: object) -> float:
    """A model symbol (alpha, eps, xi, y0, r or a suspension part) checked against its rule in :data:`PARAMETERS`.

    Examples
    --------
    >>> check_parameter("xi", 0)
    0.0
    >>> check_parameter("rebound_ratio", 0)
    Traceback (most recent call last):
    ...
    ValueError: rebound_ratio must be a finite real number in (0, 100]; got 0.0
    >>> check_parameter("alpha", 0)
    Traceback (most recent call last):
    ...
    ValueError: alpha must be a finite real number in (0, 1e+06]; got 0.0
    """
    return check_real(name, value, **PARAMETERS[name])


def check_parameter_array(name: str, value: object) -> np.ndarray:
    """Array form of :func:`check_parameter`."""
    return check_real_array(name, value, **PARAMETERS[name])


def check_instance(name: str, value: object, expected: type[T] | tuple[type[T], ...], hint: str = "") -> T:
    """Return ``value`` if it is an instance of ``expected``, else raise a ``TypeError`` that says so.

    Parameters
    ----------
    name : str
        The caller's parameter name.
    value : object
    expected : type or tuple of types
    hint : str, optional
        How to get the expected type from what was given (added to the message).

    Examples
    --------
    >>> check_instance("suspension", None, int)
    Traceback (most recent call last):
    ...
    TypeError: suspension must be a int; got None of type NoneType
    """
    if isinstance(value, expected):
        return value
    types = expected if isinstance(expected, tuple) else (expected,)
    # qcsep's own classes by their public path (qcsep.Suspension), others by module and name.
    wanted = " or ".join(
        t.__qualname__
        if t.__module__ == "builtins"
        else f"qcsep.{t.__qualname__}"
        if t.__module__.startswith("qcsep")
        else f"{t.__module__}.{t.__qualname__}"
        for t in types
    )
    shown = repr(value) if len(repr(value)) <= 80 else f"{repr(value)[:77]}..."
    msg = f"{name} must be a {wanted}; got {shown} of type {type(value).__name__}"
    raise TypeError(f"{msg}. {hint}" if hint else msg)
