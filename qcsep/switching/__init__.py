"""The exact switching model of eqs. (1)-(3): time responses, steady states, sweeps and attractors of the car in contact and in flight.

The functions :func:`qcsep.attractors` and :func:`qcsep.plots.time_history` share their names with the
modules :mod:`qcsep.switching.attractors` and :mod:`qcsep.switching.time_history`; this package keeps the
modules under those names and the functions are reached from ``qcsep``.

One model and one rule set: :mod:`qcsep.switching.model` is the state-space form every engine propagates
(the periodic propagator, the atlas lanes of :mod:`qcsep.switching.lanes`, the road propagator), and the
orbit rules (Newton shooting, verification, "the motion reaches this orbit") are compiled once in
:mod:`qcsep.switching._shooting_kernels` and called by every path; :mod:`qcsep.switching.contracts` holds
the status table and recorder buffers of the compiled boundary.
"""

from qcsep.switching.attractors import LYAPUNOV_CHAOS, Attractor, Attractors, MotionWindow, classify_motion, is_stationary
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
    "Attractors",
    "MotionWindow",
    "LYAPUNOV_CHAOS",
    "classify_motion",
    "is_stationary",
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
