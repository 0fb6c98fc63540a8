"""The exact switching model of eqs. (1)-(3): time responses, steady states, sweeps and attractors of the car in contact and in flight.

The functions :func:`qcsep.attractors` and :func:`qcsep.plots.time_history` share their names with the
modules :mod:`qcsep.switching.attractors` and :mod:`qcsep.switching.time_history`; this package keeps the
modules under those names and the functions are reached from ``qcsep``.
"""

from qcsep.switching.attractors import LYAPUNOV_CHAOS, Attractor, classify_motion
from qcsep.switching.cross_check import CrossCheck, cross_check
from qcsep.switching.responses import (
    MAX_PERIODS,
    MAX_SAMPLES,
    MAX_STEPS_PER_PERIOD,
    TOL_MAX,
    WINDOW,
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
from qcsep.switching.time_history import TIME_INITIAL, TimeHistory

__all__ = [
    "simulate",
    "steady_state",
    "frequency_sweep",
    "poincare_samples",
    "Response",
    "SteadyState",
    "Sweep",
    "PoincareSamples",
    "SwitchEvent",
    "Attractor",
    "LYAPUNOV_CHAOS",
    "classify_motion",
    "CrossCheck",
    "cross_check",
    "TimeHistory",
    "TIME_INITIAL",
    "MAX_SAMPLES",
    "MAX_STEPS_PER_PERIOD",
    "MAX_PERIODS",
    "TOL_MAX",
    "WINDOW",
]
