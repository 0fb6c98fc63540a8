"""THE state-space form of the switching quarter car (eqs. 1-3), for every engine that propagates it.

The state is ``w = (Xs, Xu, Xs', Xu', f1, f2, 1)``: the four mechanical coordinates, two forcing
coordinates and a constant. Between switches the motion is linear, ``w' = M_mode w``; the forcing
coordinates carry the road:

* ``"harmonic"`` (the paper's road ``Y = y0 cos(r tau)``): ``(f1, f2) = (cos r tau, sin r tau)``,
  ``(f1, f2)' = r (-f2, f1)``; ``Y = y0 f1``.
* ``"ramp"`` (a sampled road, linear between samples): ``(f1, f2) = (Y, S)`` with ``Y' = S``,
  ``S' = 0`` on an interval (the slope S is reset from one interval to the next).

A model is a table of modes and *linear switching functions* of the state. The paper's car has one
switching function, the gap ``g = Xt - 1 = Xu - Y - 1`` (:func:`gap_row`), and two modes: contact
(``g < 0``) and flight (``g > 0``). The tire force on the wheel is ``-alpha^2 min(Xt, 1)`` (eq. 2 in
contact, the static preload alone, eq. 3, in flight), i.e. ``-alpha^2 (g + 1)`` in contact and
``-alpha^2`` in flight: continuous at ``g = 0`` (no impact; the saltation matrix is the identity).
A further suspension part (tyre damping, a bump stop, bump/rebound damping) is one more row of
:data:`SWITCHING_FUNCTIONS` and one more force term per mode, not another engine.

Balancing: one exact power-of-2 diagonal scaling for all modes (LAPACK's gebal, scaling only) keeps
the norms near the spectral radius, so the step of the Taylor rule (``||M h / 2||_1 <= TAU``) is
as long as accuracy allows.
"""

from __future__ import annotations

import math

import numpy as np

#: The modes, in the order of the mode index the kernels use.
MODES = ("contact", "flight")
CONTACT, FLIGHT = 0, 1
#: The linear switching functions of the state: name -> the mode it separates (below 0, above 0).
SWITCHING_FUNCTIONS = {"gap Xt - 1": (CONTACT, FLIGHT)}
#: The forcings: what the two forcing coordinates are.
FORCINGS = ("harmonic", "ramp")
#: Taylor degree of the switching function within a step, and the step rule ||M h / 2||_1 <= TAU:
#: the truncation of the degree-24 sums is then <= 1.5^25 / 25! ~ 1e-21.
DEGREE = 24
TAU = 1.5
FACTORIALS = np.array([float(math.factorial(k)) for k in range(DEGREE + 1)])
#: The state at phase 0 of the harmonic road with the mechanical coordinates zero: the forcing
#: coordinates (cos 0, sin 0) and the constant. Every forcing period starts from it (the forcing
#: coordinates are reset to it after each period, which keeps them exact over long runs).
PHASE_ZERO = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0])


def gap_row(y0, forcing: str = "harmonic") -> np.ndarray:
    """Coefficients of the switching function ``Xt - 1 = Xu - Y - 1`` over the state (7,) (unbalanced).

    Parameters
    ----------
    y0 : float
        Road amplitude in static tire deflections (harmonic forcing; unused for "ramp").
    forcing : {"harmonic", "ramp"}

    Returns
    -------
    numpy.ndarray
        (7,): ``row @ w = Xt - 1``.

    Examples
    --------
    >>> gap_row(0.5).tolist()
    [0.0, 1.0, 0.0, 0.0, -0.5, 0.0, -1.0]
    """
    road = y0 if forcing == "harmonic" else 1.0
    return np.array([0.0, 1.0, 0.0, 0.0, -road, 0.0, -1.0])


def mode_matrices(alpha, eps, xi, y0, r=None, forcing: str = "harmonic") -> np.ndarray:
    """The (unbalanced) mode matrices ``M_mode`` of ``w' = M_mode w``, for one car or many lanes.

    Parameters
    ----------
    alpha : float or array_like (L,)
        Tire-to-suspension frequency ratio; an array gives one lane per value.
    eps, xi, y0 : float
        Mass ratio, damping ratio, road amplitude (see :class:`qcsep.Suspension`).
    r : float or array_like (L,), optional
        Frequency ratio of the harmonic road (not used for "ramp").
    forcing : {"harmonic", "ramp"}

    Returns
    -------
    numpy.ndarray
        (2, 7, 7) for a scalar ``alpha``, (L, 2, 7, 7) for an array; index 0 contact, 1 flight.

    Examples
    --------
    >>> m = mode_matrices(6.0, 4.0, 0.4, 1.0, 3.0)
    >>> m.shape, float(m[0, 3, 1]), float(m[1, 3, 6])  # contact: -eps - alpha^2 on Xu; flight: the preload
    ((2, 7, 7), -40.0, -36.0)
    """
    if forcing not in FORCINGS:
        raise ValueError(f"forcing must be one of {FORCINGS}; got {forcing!r}")
    scalar = np.ndim(alpha) == 0
    alpha = np.atleast_1d(np.asarray(alpha, dtype=float))
    lanes = alpha.size
    a2 = alpha**2
    mats = np.zeros((lanes, 2, 7, 7))
    mats[:, :, 0, 2] = mats[:, :, 1, 3] = 1.0
    mats[:, :, 2, :4] = [-1.0, 1.0, -2 * xi, 2 * xi]  # eq. (1)
    mats[:, :, 3, :4] = [eps, -eps, 2 * eps * xi, -2 * eps * xi]
    # The tire force on the wheel, -alpha^2 min(Xt, 1): -alpha^2 (Xu - Y) in contact (eq. 2), the
    # static preload -alpha^2 in flight (eq. 3).
    mats[:, CONTACT, 3, 1] -= a2
    mats[:, FLIGHT, 3, 6] = -a2
    if forcing == "harmonic":
        mats[:, CONTACT, 3, 4] = a2 * y0
        rr = np.broadcast_to(np.asarray(r, dtype=float), (lanes,))
        mats[:, :, 4, 5] = -rr[:, None]  # (cos, sin)' = r (-sin, cos)
        mats[:, :, 5, 4] = rr[:, None]
    else:
        mats[:, CONTACT, 3, 4] = a2
        mats[:, :, 4, 5] = 1.0  # Y' = S; S' = 0 within an interval
    return mats[0] if scalar else mats


def balancing(mats: np.ndarray) -> np.ndarray:
    """The balancing scale (7,) of one car's mode matrices (2, 7, 7), or (L, 7) of many lanes (L, 2, 7, 7).

    One diagonal scaling by powers of 2 (exact) for both modes: LAPACK's gebal on ``|M_0| + |M_1|``,
    scaling only (what ``scipy.linalg.matrix_balance(permute=False, separate=True)`` returns,
    without its checks). Balanced matrices are ``M * scale[None, :] / scale[:, None]``.

    Examples
    --------
    >>> s = balancing(mode_matrices(6.0, 4.0, 0.4, 1.0, 3.0))
    >>> s.shape, bool(np.all(np.log2(s) == np.round(np.log2(s))))
    ((7,), True)
    """
    import scipy.linalg.lapack  # ~0.2 s on first import: loaded by the first propagation, not by the figures' modules

    mats = np.asarray(mats, dtype=float)
    if mats.ndim == 3:
        return scipy.linalg.lapack.dgebal(np.abs(mats[0]) + np.abs(mats[1]), scale=1, permute=0)[3]
    absm = np.abs(mats[:, 0]) + np.abs(mats[:, 1])
    return np.stack([scipy.linalg.lapack.dgebal(m, scale=1, permute=0)[3] for m in absm])


def balanced(mats: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """The mode matrices (2, 7, 7) of one car in the balanced coordinates ``w_b = w / scale``."""
    return mats * scale[None, None, :] / scale[None, :, None]
