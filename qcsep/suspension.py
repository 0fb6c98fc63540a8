"""The nondimensional quarter car of the paper: stiffness, mass and damping ratios and road amplitude.

It knows nothing of SI units: :class:`qcsep.QuarterCar` converts (``QuarterCar(...).nondimensional()``,
``QuarterCar.from_nondimensional(suspension, scales)``).

Beside the paper's four numbers a :class:`Suspension` can carry three parts of a real suspension, each off by
default so that ``Suspension(alpha, eps, xi)`` is exactly the paper's car: a tyre damper, a bump stop, and a
damper that is stiffer in rebound than in bump. Only the models that say so take them into account.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from qcsep._validate import check_instance, check_parameter

#: The paper's four numbers, in the order of the positional arguments of :class:`Suspension`.
PAPER_FIELDS = ("alpha", "eps", "xi", "y0")
#: The suspension parts' fields and their "no part" defaults.
PART_DEFAULTS = {"tyre_damping": 0.0, "bump_stop_gap": math.inf, "bump_stop_stiffness": 0.0, "rebound_ratio": 1.0}


@dataclass(frozen=True, repr=False)
class Suspension:
    """A nondimensional quarter car (paper, eqs. 1-3 and Table 1), optionally with suspension parts.

    Displacements are measured from static equilibrium in static tyre deflections delta = (ms + mu) g / kt and
    time in units of 1 / omega_s (omega_s = sqrt(ks / ms)); Xs, Xu are the body and wheel displacements and
    Xt = Xu - Y the tyre's deflection beyond the static one (positive: less compressed). The part fields are
    keyword-only and default to "no part", so ``Suspension(alpha, eps, xi)`` is the paper's car.

    Parameters
    ----------
    alpha : float
        Stiffness ratio omega_u / omega_s = sqrt(eps * kt / ks), in (0, 1e6] (Table 1: 1-10).
    eps : float
        Mass ratio ms / mu (sprung over unsprung mass), in (0, 1e6] (Table 1: 2-20).
    xi : float
        Damping ratio cs / (2 sqrt(ks ms)), in [0, 1e6]; 0 is the undamped car (Table 1: 0-2). With
        ``rebound_ratio`` it is the damping in bump (compression, Xu' - Xs' > 0).
    y0 : float, default 1.0
        Road amplitude in static tire deflections delta = (ms + mu) g / kt, in (0, 1e6]
        (the paper uses 1).
    tyre_damping : float, default 0.0
        eta_t = ct omega_s / kt, the tyre damper's time constant ct / kt in units of 1 / omega_s, in [0, 1]
        (passenger tyres: about 0.004-0.02). The tyre then pushes on the wheel with
        alpha^2 max(0, (1 - Xt) - eta_t Xt') (per unit sprung mass, in the paper's units): the force of spring
        and damper while that is positive, nothing once it would pull (the no-pull rule). 0: no tyre damper.
    bump_stop_gap : float, default inf
        The suspension compression Xu - Xs (from static equilibrium, in static tyre deflections delta) at which
        the bump stop engages, in [0, inf]. inf: no bump stop.
    bump_stop_stiffness : float, default 0.0
        kappa = k_bump / ks, in [0, 1000]. While Xu - Xs > gap the stop adds kappa (Xu - Xs - gap) to the body
        equation and -eps kappa (Xu - Xs - gap) to the wheel equation. 0: no bump stop.
    rebound_ratio : float, default 1.0
        cs_rebound / cs, in (0, 100]: the damping ratio is ``xi`` in bump (Xu' - Xs' > 0) and
        ``xi * rebound_ratio`` in rebound (extension, Xu' - Xs' < 0). 1: a symmetric damper.

    Raises
    ------
    ValueError
        If a parameter is not a real number in its allowed range (NaN never is); the message
        names the parameter, the range and the value.
    TypeError
        If a part is given positionally (they are keyword-only, so a positional tuple of the paper's four
        numbers keeps its meaning).

    Notes
    -----
    A bump stop is present only if it has both a finite gap and a stiffness > 0 (:attr:`has_parts`); the
    fields are kept as given, so equality and hashing compare them field by field.

    Examples
    --------
    >>> car = Suspension(alpha=6, eps=4, xi=0.4)
    >>> car
    Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    >>> car.replace(xi=0.2).xi
    0.2
    >>> car.has_parts, car.parts
    (False, {})
    >>> real = car.replace(tyre_damping=0.01, bump_stop_gap=3.0, bump_stop_stiffness=5, rebound_ratio=2.5)
    >>> real
    Suspension(alpha=6.0, eps=4.0, xi=0.4, y0=1.0, tyre_damping=0.01, bump_stop_gap=3.0, bump_stop_stiffness=5.0, rebound_ratio=2.5)
    >>> real.has_parts
    True
    >>> Suspension(alpha=-1, eps=4, xi=0.4)
    Traceback (most recent call last):
    ...
    ValueError: alpha must be a finite real number in (0, 1e+06]; got -1.0
    >>> Suspension(6, 4, 0.4, bump_stop_gap=-1)
    Traceback (most recent call last):
    ...
    ValueError: bump_stop_gap must be a real number in [0, inf]; got -1.0
    """

    alpha: float
    eps: float
    xi: float
    y0: float = 1.0
    # The parts are keyword-only, so that a positional tuple of the paper's four numbers keeps its meaning.
    tyre_damping: float = field(default=0.0, kw_only=True)
    bump_stop_gap: float = field(default=math.inf, kw_only=True)
    bump_stop_stiffness: float = field(default=0.0, kw_only=True)
    rebound_ratio: float = field(default=1.0, kw_only=True)

    def __post_init__(self) -> None:
        # Frozen dataclass: normalise through object.__setattr__ so fields are plain floats.
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, check_parameter(f.name, getattr(self, f.name)))

    def __repr__(self) -> str:
        # The paper's car prints as it always has (doctests, notebooks and test ids show it); parts only when set.
        shown = [(name, getattr(self, name)) for name in PAPER_FIELDS] + list(self.parts.items())
        return f"Suspension({', '.join(f'{name}={value!r}' for name, value in shown)})"

    @property
    def has_bump_stop(self) -> bool:
        """Whether a bump stop acts: a finite ``bump_stop_gap`` and ``bump_stop_stiffness > 0``.

        Examples
        --------
        >>> Suspension(6, 4, 0.4, bump_stop_stiffness=5).has_bump_stop  # no gap: the stop is never reached
        False
        >>> Suspension(6, 4, 0.4, bump_stop_gap=2.0, bump_stop_stiffness=5).has_bump_stop
        True
        """
        return self.bump_stop_stiffness > 0.0 and math.isfinite(self.bump_stop_gap)

    @property
    def has_parts(self) -> bool:
        """Whether any part changes the paper's equations: a tyre damper, a bump stop or an asymmetric damper.

        Examples
        --------
        >>> Suspension(6, 4, 0.4).has_parts, Suspension(6, 4, 0.4, rebound_ratio=2).has_parts
        (False, True)
        """
        return self.tyre_damping > 0.0 or self.has_bump_stop or self.rebound_ratio != 1.0

    @property
    def parts(self) -> dict[str, float]:
        """The part fields that differ from their "no part" defaults, in field order (empty for the paper's car).

        It lists the fields as given, so ``Suspension(car.alpha, car.eps, car.xi, car.y0, **car.parts) == car``;
        a half-given bump stop (a stiffness without a gap) appears here although :attr:`has_parts` is False.

        Examples
        --------
        >>> Suspension(6, 4, 0.4, rebound_ratio=2).parts
        {'rebound_ratio': 2.0}
        """
        return {name: getattr(self, name) for name, default in PART_DEFAULTS.items() if getattr(self, name) != default}

    def replace(self, **changes: float) -> Suspension:
        """Return a validated copy with some parameters changed.

        Parameters
        ----------
        **changes : float
            New values for any of ``alpha``, ``eps``, ``xi``, ``y0``, ``tyre_damping``, ``bump_stop_gap``,
            ``bump_stop_stiffness``, ``rebound_ratio``.

        Returns
        -------
        Suspension
            The changed copy; ``self`` is unchanged.

        Examples
        --------
        >>> Suspension(6, 4, 0.4).replace(alpha=4)
        Suspension(alpha=4.0, eps=4.0, xi=0.4, y0=1.0)
        >>> Suspension(6, 4, 0.4).replace(damping=1)
        Traceback (most recent call last):
        ...
        ValueError: unknown Suspension parameter(s) ['damping']; allowed: alpha, eps, xi, y0, tyre_damping, bump_stop_gap, bump_stop_stiffness, rebound_ratio
        """
        names = [f.name for f in dataclasses.fields(self)]
        unknown = set(changes) - set(names)
        if unknown:
            raise ValueError(f"unknown Suspension parameter(s) {sorted(unknown)}; allowed: {', '.join(names)}")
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


def check_paper_car(value: object, name: str = "suspension", *, where: str) -> Suspension:
    """Return ``value`` if it is a :class:`Suspension` without parts, else raise naming the parts.

    For the functions that model only the paper's car (the linear separation and frequency response, the
    design charts, ...): a car with a tyre damper, a bump stop or an asymmetric damper would otherwise be
    answered silently as if it had none.

    Parameters
    ----------
    value : object
        The caller's car.
    name : str, default "suspension"
        The caller's parameter name, for the ``TypeError`` of a wrong type.
    where : str
        The function that refuses, named in the message.

    Returns
    -------
    Suspension

    Raises
    ------
    TypeError
        If ``value`` is not a :class:`Suspension`.
    ValueError
        If it has parts (:attr:`Suspension.has_parts`); the message names them.

    Examples
    --------
    >>> check_paper_car(Suspension(6, 4, 0.4), where="separation_points").xi
    0.4
    >>> check_paper_car(Suspension(6, 4, 0.4, tyre_damping=0.01), where="separation_points")
    Traceback (most recent call last):
    ...
    ValueError: separation_points models the paper's car only, without suspension parts; got tyre_damping=0.01. Drop the parts with Suspension(car.alpha, car.eps, car.xi, car.y0).
    """
    car = check_suspension(value, name)
    if car.has_parts:
        given = ", ".join(f"{k}={v!r}" for k, v in car.parts.items())
        raise ValueError(
            f"{where} models the paper's car only, without suspension parts; got {given}. "
            "Drop the parts with Suspension(car.alpha, car.eps, car.xi, car.y0)."
        )
    return car
