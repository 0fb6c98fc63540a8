"""From a real road to the risk of lift-off: ISO 8608 random roads, the Gaussian lift-off estimates, exact road drives."""

from qcsep.road.random_road import (
    ISO_BAND,
    N0,
    ROAD_CLASSES,
    SPATIAL_FREQUENCY_RANGE,
    LiftOffComparison,
    LiftOffRate,
    dynamic_load_coefficient,
    iso8608_profile,
    iso8608_psd,
    lift_off_monte_carlo,
    lift_off_probability,
    lift_off_rate,
)
from qcsep.road.response import MIN_SAMPLES_PER_WHEEL_HOP, SPEED_RANGE_KMH, RoadEvent, RoadProfile, RoadResponse, simulate_road

__all__ = [
    "ROAD_CLASSES",
    "ISO_BAND",
    "N0",
    "SPATIAL_FREQUENCY_RANGE",
    "iso8608_psd",
    "iso8608_profile",
    "dynamic_load_coefficient",
    "lift_off_probability",
    "LiftOffRate",
    "lift_off_rate",
    "LiftOffComparison",
    "lift_off_monte_carlo",
    "RoadProfile",
    "RoadEvent",
    "RoadResponse",
    "simulate_road",
    "MIN_SAMPLES_PER_WHEEL_HOP",
    "SPEED_RANGE_KMH",
]
