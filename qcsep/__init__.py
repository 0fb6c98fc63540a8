"""qcsep: when does a tire lose contact with the road?

A nondimensional 2-DOF quarter car with an in-contact and a free-flight state
(after the paper "Limitation of the tire-road contact", eqs. 1-5, Figs. 2-6).

>>> import qcsep
>>> car = qcsep.Suspension(alpha=6, eps=4, xi=0.4)
>>> qcsep.separation_points(car).round(4)
array([4.3957])
"""

from qcsep.linear import (
    ContactInterval,
    UndampedResonanceError,
    contact_intervals,
    critical_damping,
    damping_invariant_points,
    is_separated,
    relative_amplitude,
    separation_band,
    separation_boundary,
    separation_points,
    separation_points_many,
    steady_state_amplitudes,
)
from qcsep.nonlinear import (
    PoincareSamples,
    Response,
    SteadyState,
    Sweep,
    SwitchEvent,
    frequency_sweep,
    poincare_samples,
    simulate,
    steady_state,
)
from qcsep.attractors import Attractor, attractors
from qcsep.suspension import Suspension
# The atlas needs the optional extra "atlas" (xarray, dask, zarr) only when it is called.
from qcsep.atlas import atlas, atlas_to_zarr
from qcsep.road import (
    ISO_BAND,
    ROAD_CLASSES,
    LiftOffComparison,
    LiftOffRate,
    RoadEvent,
    RoadProfile,
    RoadResponse,
    dynamic_load_coefficient,
    iso8608_profile,
    iso8608_psd,
    lift_off_probability,
    lift_off_monte_carlo,
    lift_off_rate,
    simulate_road,
)
from qcsep.design import (
    RideMetrics,
    SimulationCheck,
    SuspensionDesign,
    comfort_label,
    design_chart,
    iso2631_weighting,
    optimize_suspension,
    pareto_front,
    ride_metrics,
    verify_by_simulation,
)
from qcsep.dimensional import (
    PRESETS,
    QuarterCar,
    Scales,
    frequency_ratio,
    preset,
    road_speed_kmh,
    separation_speeds,
)

__all__ = [
    "Suspension",
    "relative_amplitude",
    "separation_points",
    "separation_points_many",
    "separation_boundary",
    "separation_band",
    "is_separated",
    "contact_intervals",
    "critical_damping",
    "damping_invariant_points",
    "steady_state_amplitudes",
    "ContactInterval",
    "UndampedResonanceError",
    "QuarterCar",
    "Scales",
    "PRESETS",
    "preset",
    "frequency_ratio",
    "road_speed_kmh",
    "separation_speeds",
    "simulate",
    "steady_state",
    "frequency_sweep",
    "poincare_samples",
    "Response",
    "SteadyState",
    "Sweep",
    "PoincareSamples",
    "SwitchEvent",
    "attractors",
    "Attractor",
    "atlas",
    "atlas_to_zarr",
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
    "iso2631_weighting",
    "comfort_label",
    "ride_metrics",
    "RideMetrics",
    "design_chart",
    "pareto_front",
    "optimize_suspension",
    "SuspensionDesign",
    "verify_by_simulation",
    "SimulationCheck",
]
__version__ = "0.1.0"
