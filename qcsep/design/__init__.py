"""Choosing the spring and the damper: ride comfort, rattle space and road holding over (ks, cs).

SI in and out (unit-suffixed names). ``weighting`` (ISO 2631-1 W_k and the comfort reactions of
its Annex C), ``metrics`` (spectral integrals of the linear in-contact car on an ISO 8608 road),
``chart`` (the designer's chart over a (ks, cs) grid with the paper's harmonic separation check,
and its Pareto front), ``optimize`` (the most comfortable design meeting the lift-off and travel
constraints, and its check by the exact switching car).

Examples
--------
>>> import qcsep
>>> m = qcsep.ride_metrics(qcsep.preset("sedan"), "B", speed_kmh=60.0)
>>> round(float(m.a_w_m_per_s2), 3), str(m.comfort)
(0.497, 'a little uncomfortable')
"""

from qcsep.design.chart import HOLDING_METRICS, design_chart, harmonic_separates, pareto_front
from qcsep.design.metrics import RideMetrics, ride_metrics, travel_exceedance_probability
from qcsep.design.optimize import (
    GAUSSIAN_DLC_LIMIT,
    MIN_EXPECTED_LIFT_OFFS,
    TRAVEL_EXCEEDANCE_PROBABILITY,
    SimulationCheck,
    SuspensionDesign,
    optimize_suspension,
    verify_by_simulation,
)
from qcsep.design.weighting import COMFORT_REACTIONS, WK_PARAMETERS, comfort_label, iso2631_weighting

__all__ = [
    "iso2631_weighting",
    "comfort_label",
    "COMFORT_REACTIONS",
    "WK_PARAMETERS",
    "RideMetrics",
    "ride_metrics",
    "travel_exceedance_probability",
    "design_chart",
    "pareto_front",
    "harmonic_separates",
    "HOLDING_METRICS",
    "SuspensionDesign",
    "optimize_suspension",
    "SimulationCheck",
    "verify_by_simulation",
    "TRAVEL_EXCEEDANCE_PROBABILITY",
    "GAUSSIAN_DLC_LIMIT",
    "MIN_EXPECTED_LIFT_OFFS",
]
