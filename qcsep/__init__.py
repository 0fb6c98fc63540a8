"""qcsep: when does a tire lose contact with the road?

A nondimensional 2-DOF quarter car with an in-contact and a free-flight state
(after the paper "Limitation of the tire-road contact", eqs. 1-5, Figs. 2-6).

>>> import qcsep
>>> car = qcsep.Suspension(alpha=6, eps=4, xi=0.4)
>>> qcsep.separation_points(car).round(4)
array([4.3957])
"""

import importlib
import sys
import types
from typing import Any

# `import qcsep` is instant: each public name is imported from its module on first use (PEP 562), so
# sympy (the linear closed forms), scipy.linalg and numba (the switching model), and the atlas stack
# (xarray, dask, zarr, only when called) load when a notebook first needs them, not at `import qcsep`.
#: The public names, by the module that defines them.
_PUBLIC = {
    "qcsep.linear": (
        "ContactInterval",
        "UndampedResonanceError",
        "contact_intervals",
        "critical_damping",
        "damping_invariant_points",
        "is_separated",
        "relative_amplitude",
        "separation_band",
        "separation_boundary",
        "separation_points",
        "separation_points_many",
        "steady_state_amplitudes",
        "separation_boundary_with_tyre_damping",
        "separation_points_with_tyre_damping",
        "tyre_force_amplitude",
        "typical_tyre_damping",
        "separation_speeds",
    ),
    "qcsep.switching": (
        "PoincareSamples",
        "Response",
        "SteadyState",
        "Sweep",
        "SwitchEvent",
        "frequency_sweep",
        "poincare_samples",
        "simulate",
        "steady_state",
    ),
    "qcsep.switching.attractors": ("Attractor", "Attractors", "attractors"),
    "qcsep.suspension": ("Suspension",),
    "qcsep.atlas": ("atlas", "atlas_to_zarr"),
    "qcsep.road": (
        "ISO_BAND",
        "ROAD_CLASSES",
        "LiftOffComparison",
        "LiftOffRate",
        "RoadEvent",
        "RoadProfile",
        "RoadResponse",
        "dynamic_load_coefficient",
        "iso8608_profile",
        "iso8608_psd",
        "lift_off_probability",
        "lift_off_monte_carlo",
        "lift_off_rate",
        "simulate_road",
    ),
    "qcsep.design": (
        "RideMetrics",
        "SimulationCheck",
        "SuspensionDesign",
        "comfort_label",
        "design_chart",
        "iso2631_weighting",
        "optimize_suspension",
        "pareto_front",
        "ride_metrics",
        "verify_by_simulation",
    ),
    "qcsep.dimensional": ("PRESETS", "QuarterCar", "Scales", "frequency_ratio", "preset", "road_speed_kmh"),
}
_MODULE_OF = {name: module for module, names in _PUBLIC.items() for name in names}
#: Subpackages and modules reachable as attributes (``qcsep.plots``), imported on first use as well.
_SUBMODULES = ("atlas", "cli", "design", "dimensional", "linear", "paper", "plots", "road", "suspension", "switching", "widgets")

#: Every public name once, in the order of the table above (by module).
__all__ = list(_MODULE_OF)


def _version() -> str:
    # One home for the version: pyproject.toml, as installed (a source tree that was never installed has none).
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(__name__)
    except PackageNotFoundError:  # pragma: no cover - only outside an installation
        return "0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":  # read on first use: importlib.metadata costs more than the rest of `import qcsep`
        value: Any = _version()
    elif name in _MODULE_OF:
        value = getattr(importlib.import_module(_MODULE_OF[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__, *_SUBMODULES})


class _Package(types.ModuleType):
    """The package's module type: importing the package ``qcsep.atlas`` binds it on
    the package, which would hide the function of the same name; the function keeps the name."""

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _MODULE_OF and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
