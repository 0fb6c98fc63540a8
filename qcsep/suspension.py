"""The nondimensional quarter car of the paper: stiffness, mass and damping ratios and road amplitude.

It knows nothing of SI units: :class:`qcsep.QuarterCar` converts (``QuarterCar(...).nondimensional()``,
``QuarterCar.from_nondimensional(suspension, scales)``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from qcsep._validate import check_instance, check_parameter


@dataclass(frozen=True)
class Suspension:
    """A nondimensional quarter car (paper, eqs. 1-3 and Table 1).

    Parameters
    ----------
    alpha : float
        Stiffness ratio omega_u / omega_s = sqrt(eps * kt / ks), > 0 (Table 1: 1-10).
    eps : float
        Mass ratio ms / mu (sprung over unsprung mass), > 0 (Table 1: 2-20).
    xi : float
        Damping ratio cs / (2 sqrt(ks ms)), >= 0; 0 is the undamped car (Table 1: 0-2).
    y0 : float, default 1.0
        Road amplitude in static tire deflections delta = (ms + mu) g / kt, > 0
        (the paper uses 1).

    Raises
    ------
    ValueError
        If a parameter is not a finite real number in its allowed range; the message
        names the parameter, the range and the value.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> car
    Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    >>> car.replace(xi=0.2).xi
    0.2
    >>> Suspension(alpha=-1, eps=4, xi=0.4)
    Traceback (most recent call last):
    ...
    ValueError: alpha must be a finite real number > 0; got -1.0
    """

    alpha: float
    eps: float
    xi: float
    y0: float = 1.0

    def __post_init__(self) -> None:
        # Frozen dataclass: normalise through object.__setattr__ so fields are plain floats.
        for field in dataclasses.fields(self):
            object.__setattr__(self, field.name, check_parameter(field.name, getattr(self, field.name)))

    def replace(self, **changes: float) -> Suspension:
        """Return a validated copy with some parameters changed.

        Parameters
        ----------
        **changes : float
            New values for any of ``alpha``, ``eps``, ``xi``, ``y0``.

        Returns
        -------
        Suspension
            The changed copy; ``self`` is unchanged.

        Examples
        --------
        >>> Suspension(6, 4, 0.4).replace(alpha=4)
        Suspension(alpha=4.0, eps=4.0, xi=0.4, y0=1.0)
        """
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise ValueError(f"unknown Suspension parameter(s) {sorted(unknown)}; allowed: alpha, eps, xi, y0")
        return dataclasses.replace(self, **changes)


def check_suspension(value: object, name: str = "suspension") -> Suspension:
    """Return ``value`` if it is a :class:`Suspension`, else raise a ``TypeError`` naming ``name``.

    A :class:`qcsep.QuarterCar` (SI units) is the likely mistake: the message then says how to
    convert it. It is recognised by its name and method, so this module need not import
    :mod:`qcsep.dimensional` (which imports this one).

    Examples
    --------
    >>> check_suspension(Suspension(6, 4, 0.4)).alpha
    6.0
    >>> check_suspension(None)
    Traceback (most recent call last):
    ...
    TypeError: suspension must be a qcsep.Suspension; got None of type NoneType
    """
    is_quarter_car = type(value).__name__ == "QuarterCar" and hasattr(value, "nondimensional")
    hint = "Convert a QuarterCar with car.nondimensional() (or car.nondimensional(amplitude_mm=...))."
    return check_instance(name, value, Suspension, hint if is_quarter_car else "")
