"""Input validation shared by every public function.

Bad input must fail early with a ``ValueError`` that names the parameter and the
allowed range, instead of surfacing later as a numpy warning or a NaN.
"""

from __future__ import annotations

import numbers

import numpy as np

# Typical ranges of Table 1 of the paper; used in messages and as slider ranges.
TABLE1_RANGES = {
    "alpha": (1.0, 10.0),
    "eps": (2.0, 20.0),
    "xi": (0.0, 2.0),
    "r": (0.0, 200.0),
    "y0": (1.0, 1.0),
}

# What each parameter must satisfy: (lower bound, lower bound allowed?).
_RULES = {
    "alpha": (0.0, False),
    "eps": (0.0, False),
    "xi": (0.0, True),
    "y0": (0.0, False),
    "r": (0.0, True),
    "periods": (0.0, False),
    "tol": (0.0, False),
}


def _rule_text(name: str) -> str:
    lower, inclusive = _RULES[name]
    op = ">=" if inclusive else ">"
    return f"{name} must be a finite real number {op} {lower:g}"


def check_scalar(name: str, value: object) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{_rule_text(name)}; got {value!r} of type {type(value).__name__}")
    x = float(value)
    lower, inclusive = _RULES[name]
    if not np.isfinite(x) or x < lower or (x == lower and not inclusive):
        raise ValueError(f"{_rule_text(name)}; got {x!r}")
    return x


def check_array(name: str, value: object) -> np.ndarray:
    """Return ``value`` as a float array, or raise ``ValueError`` naming ``name``.

    Scalars become 0-d arrays. Complex, string, object and boolean input is rejected
    rather than silently cast.
    """
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise ValueError(f"{_rule_text(name)}; got an array of dtype {arr.dtype}")
    arr = arr.astype(float, copy=False)
    lower, inclusive = _RULES[name]
    # One pass for the common, valid case; the details only when it fails.
    bad = ~np.isfinite(arr) | (arr < lower) if inclusive else ~(arr > lower) | ~np.isfinite(arr)
    if bad.any():
        first = float(arr[bad].flat[0])  # a plain float in the message, not np.float64(...)
        count = int(np.count_nonzero(bad))
        raise ValueError(f"{_rule_text(name)}; got {first!r} ({count} invalid entr{'y' if count == 1 else 'ies'})")
    return arr


def _quantity_rule(name: str, unit: str, lower: float, inclusive: bool, upper: float | None) -> str:
    op = ">=" if inclusive else ">"
    bound = f"{op} {lower:g}" if upper is None else f"in {'[' if inclusive else '('}{lower:g}, {upper:g}]"
    return f"{name} must be a finite real number {bound} ({unit})"


def check_quantity(
    name: str, value: object, unit: str, *, lower: float = 0.0, inclusive: bool = False, upper: float | None = None
) -> float:
    """Return a dimensional scalar as a float, or raise ``ValueError`` naming it, its range and its unit.

    ``"ms must be a finite real number > 0 (kg); got -3.0"``; ``upper`` (inclusive) is optional.
    """
    rule = _quantity_rule(name, unit, lower, inclusive, upper)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{rule}; got {value!r} of type {type(value).__name__}")
    x = float(value)
    if not np.isfinite(x) or x < lower or (x == lower and not inclusive) or (upper is not None and x > upper):
        raise ValueError(f"{rule}; got {x!r}")
    return x


def check_quantity_array(
    name: str, value: object, unit: str, *, lower: float = 0.0, inclusive: bool = False
) -> np.ndarray:
    """Array form of :func:`check_quantity` (no upper bound); scalars become 0-d arrays."""
    rule = _quantity_rule(name, unit, lower, inclusive, None)
    arr = np.asarray(value)
    if arr.dtype.kind not in "iuf":
        raise ValueError(f"{rule}; got an array of dtype {arr.dtype}")
    arr = arr.astype(float, copy=False)
    bad = ~np.isfinite(arr) | ((arr < lower) if inclusive else (arr <= lower))
    if bad.any():
        count = int(np.count_nonzero(bad))
        first = float(arr[bad].flat[0])  # a plain float: its repr is "-1.0", not "np.float64(-1.0)"
        raise ValueError(f"{rule}; got {first!r} ({count} invalid entr{'y' if count == 1 else 'ies'})")
    return arr


def check_integer(name: str, value: object, lower: int) -> int:
    """Return ``value`` as an int >= ``lower``, or raise ``ValueError`` naming ``name``.

    Booleans and floats are rejected (``periods=2.5`` is a mistake, not a request to round).
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lower:
        raise ValueError(f"{name} must be an integer >= {lower}; got {value!r}")
    return int(value)

