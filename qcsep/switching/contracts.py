"""The named contracts at the compiled boundary of the switching engine (numpy only, no numba).

Every kernel (:mod:`qcsep.switching._propagation_kernels`, :mod:`qcsep.switching._shooting_kernels`, the atlas lanes of
:mod:`qcsep.switching.lanes`) returns a status from the one table :data:`STATUS_MESSAGES`, and records into
the buffers of one :class:`RecorderArrays`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

MAX_SWITCHES_PER_STEP = 64  # (qcsep.switching._propagation_kernels.MAX_SWITCHES_PER_STEP)

#: The status table of the compiled boundary: every code a kernel returns, and what it means.
OK, CANCEL, OVERFLOW, TOO_MANY, NOT_CONVERGED = 0, 1, 2, 3, 4
STATUS_MESSAGES = (
    "done",
    "the excursion across the switching surface is below rounding: no switch",
    "a recorder buffer is full (the caller grows it and repeats the call from its saved state)",
    f"more than {MAX_SWITCHES_PER_STEP} switches in one step (chattering: the motion slides along a switching surface, which the model cannot follow)",
    "Newton shooting did not converge (an iterate diverged or was not finite, the Jacobian was singular, or the closure stopped improving)",
)


def status_message(status: int) -> str:
    """The message of a kernel status code (:data:`STATUS_MESSAGES`)."""
    return STATUS_MESSAGES[int(status)]


class RecorderArrays(NamedTuple):
    """The buffers a run records into, as the kernels receive them (:class:`qcsep.switching._propagator._Recorder`).

    ``time`` (2,): time per mode; ``ev_t``, ``ev_m``: switch times and old modes, ``counts[0]`` of them;
    ``st_t``, ``st_z`` (4, k), ``st_m``: stored states, ``counts[1]`` of them (physical, ``scale``
    undoes the balancing); ``top_*``: the best samples for the max and min of Xt - 1 (see
    :func:`add_segment`); ``contact`` (1,): the contact integral of Xt - 1.
    """

    time: np.ndarray
    ev_t: np.ndarray
    ev_m: np.ndarray
    st_t: np.ndarray
    st_z: np.ndarray
    st_m: np.ndarray
    counts: np.ndarray
    top_val: np.ndarray
    top_coef: np.ndarray
    top_hi: np.ndarray
    top_u: np.ndarray
    contact: np.ndarray
    scale: np.ndarray
