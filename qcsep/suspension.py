"""The nondimensional quarter car of the paper: stiffness, mass and damping ratios and road amplitude."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

from qcsep._validate import check_parameter

if TYPE_CHECKING:  # qcsep.dimensional imports this module; import it lazily at run time.
    from qcsep.dimensional import QuarterCar, Scales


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

    @classmethod
    def from_dimensional(
        cls,
        ms: float,
        mu: float,
        ks: float,
        kt: float,
        cs: float,
        g: float = 9.81,
        *,
        amplitude_mm: float | None = None,
    ) -> tuple[Suspension, Scales]:
        """The nondimensional car and its units from SI values (see :mod:`qcsep.dimensional`).

        Parameters
        ----------
        ms, mu : float
            Sprung and unsprung mass, kg, > 0.
        ks, kt : float
            Suspension (wheel rate) and tire stiffness, N/m, > 0.
        cs : float
            Suspension damping, N s/m, >= 0.
        g : float, default 9.81
            Gravitational acceleration, m/s^2.
        amplitude_mm : float, optional
            Road amplitude in mm, giving y0 = amplitude / delta; by default y0 = 1.

        Returns
        -------
        suspension : Suspension
            alpha = sqrt(eps kt / ks), eps = ms / mu, xi = cs / (2 sqrt(ks ms)).
        scales : qcsep.dimensional.Scales
            omega_s = sqrt(ks / ms) (rad/s; ``.frequency_hz`` in Hz), delta = (ms + mu) g / kt
            (m; ``.delta_mm`` in mm) and ms.

        Raises
        ------
        ValueError
            For a value out of its range or a car that is not physical (a unit mistake),
            naming the parameter and the range.

        Examples
        --------
        >>> car, scales = Suspension.from_dimensional(ms=400, mu=50, ks=25_600, kt=200_000, cs=1920)
        >>> car
        Suspension(alpha=7.905694150420948, eps=8.0, xi=0.3, y0=1.0)
        >>> scales.omega_s, round(scales.frequency_hz, 4), round(scales.delta_mm, 4)
        (8.0, 1.2732, 22.0725)
        """
        from qcsep.dimensional import QuarterCar

        quarter_car = QuarterCar(ms=ms, mu=mu, ks=ks, kt=kt, cs=cs, g=g)
        return quarter_car.nondimensional(amplitude_mm=amplitude_mm), quarter_car.scales

    def to_dimensional(self, scales: Scales) -> QuarterCar:
        """The dimensional quarter car in the units ``scales`` (inverse of :meth:`from_dimensional`).

        Parameters
        ----------
        scales : qcsep.dimensional.Scales
            omega_s (rad/s), delta (m) and ms (kg).

        Returns
        -------
        qcsep.dimensional.QuarterCar
            Its y0 is not part of the car: the road amplitude is ``self.y0 * scales.delta_mm`` mm.

        Examples
        --------
        >>> car, scales = Suspension.from_dimensional(ms=400, mu=50, ks=25_600, kt=200_000, cs=1920)
        >>> car.to_dimensional(scales)
        QuarterCar(ms=400.0, mu=50.0, ks=25600.0, kt=200000.0, cs=1920.0, g=9.81)
        """
        from qcsep.dimensional import QuarterCar

        return QuarterCar.from_nondimensional(self, scales)
