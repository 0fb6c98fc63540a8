"""The in-contact (linear) model: eq. (5), its exact separation points, the closed-form boundary, tyre damping, speeds.

The sympy derivation (:mod:`qcsep.linear.symbolic`, :mod:`qcsep.linear.stable_forms`) loads on first use;
the answers below evaluate its committed numpy forms and never wait for sympy.
"""

import importlib
from typing import Any

from qcsep.linear._batched_roots import MAX_SEPARATION_POINTS
from qcsep.linear.separation import (
    ContactInterval,
    UndampedResonanceError,
    all_contact_intervals,
    contact_intervals,
    critical_damping,
    critical_mass_ratio,
    damping_invariant_points,
    is_separated,
    relative_amplitude,
    separation_band,
    separation_boundary,
    separation_points,
    separation_points_many,
    steady_state_amplitudes,
)
from qcsep.linear.speeds import SpeedInterval, separation_speeds, speed_intervals
from qcsep.linear.tyre_damping import (
    separation_boundary_with_tyre_damping,
    separation_points_with_tyre_damping,
    tyre_force_amplitude,
    typical_tyre_damping,
)

__all__ = [
    "MAX_SEPARATION_POINTS",
    "ContactInterval",
    "UndampedResonanceError",
    "all_contact_intervals",
    "contact_intervals",
    "critical_damping",
    "critical_mass_ratio",
    "damping_invariant_points",
    "is_separated",
    "relative_amplitude",
    "separation_band",
    "separation_boundary",
    "separation_points",
    "separation_points_many",
    "steady_state_amplitudes",
    "SpeedInterval",
    "separation_speeds",
    "speed_intervals",
    "separation_boundary_with_tyre_damping",
    "separation_points_with_tyre_damping",
    "tyre_force_amplitude",
    "typical_tyre_damping",
]

#: The derivation's modules, imported on first use (sympy takes about a second to load).
_LAZY_SUBMODULES = ("symbolic", "stable_forms")


def __getattr__(name: str) -> Any:
    if name in _LAZY_SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
