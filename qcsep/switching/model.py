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
    """The balancing scale (7,) of one car's mode matrices (K, 7, 7), or (L, 7) of many lanes (L, K, 7, 7).

    One diagonal scaling by powers of 2 (exact) for all modes: LAPACK's gebal on ``sum_m |M_m|``,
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
    if mats.ndim == 3:  # one car's modes (K, 7, 7): the paper's two, or more with suspension parts
        return scipy.linalg.lapack.dgebal(np.abs(mats).sum(axis=0), scale=1, permute=0)[3]
    absm = np.abs(mats).sum(axis=1)
    return np.stack([scipy.linalg.lapack.dgebal(m, scale=1, permute=0)[3] for m in absm])


def balanced(mats: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """The mode matrices (K, 7, 7) of one car in the balanced coordinates ``w_b = w / scale``."""
    return mats * scale[None, None, :] / scale[None, :, None]


# ---------------------------------------------------------------------------------------------------
# The model with suspension parts: a table of modes and linear switching functions.
#
# A part is one more factor of the mode and one more switching function; the product of the factors'
# states is the mode. The paper's car is the table with one factor (the tyre: contact, flight) and one
# function (the gap), and its two modes keep the indices CONTACT = 0, FLIGHT = 1, so the kernels do
# exactly the same arithmetic for it as before the parts existed.
#
# * Tyre damping eta_t (the no-pull rule): in contact the tyre force is alpha^2 ((1 - Xt) - eta_t Xt'),
#   never negative. The tyre has three states: contact (force > 0), compressed but unloaded (the
#   tyre springs back slower than the wheel rises: compression > 0, force 0) and airborne
#   (compression < 0). Lift-off is the force reaching 0; touch-down is the compression returning
#   through 0 from the air, where the force jumps to alpha^2 eta_t Xt' > 0 (the state is continuous,
#   the vector field is not: the monodromy needs that switch's saltation matrix).
# * A bump stop: kappa (Xu - Xs - gap) pushes body and wheel apart while the suspension is
#   compressed beyond the gap (Xu - Xs > gap); continuous at engagement.
# * Bump/rebound damping: the damper's ratio is xi in compression (Xu' - Xs' > 0) and
#   xi * rebound_ratio in rebound; its force is 0 where it switches, so the field is continuous.

#: Tyre states (the first factor of a mode); with tyre damping there is a third.
TYRE_CONTACT, TYRE_AIRBORNE, TYRE_UNLOADED = 0, 1, 2
#: The switching functions a table can have, in the order of their rows (the gap is always row 0).
FUNCTION_NAMES = ("tyre deflection", "tyre force", "bump stop", "damper")


class Table:
    """The modes, mode matrices and switching functions of one car at one road (see the comment above).

    Attributes
    ----------
    mats : numpy.ndarray
        (K, 7, 7) unbalanced mode matrices.
    rows : numpy.ndarray
        (F, 7) the switching functions over the state; row 0 is the gap ``Xt - 1``.
    functions : tuple of str
        The name of each row (from :data:`FUNCTION_NAMES`).
    exit_function, exit_target : numpy.ndarray
        (K, E) int64: the row and the mode of each way out of a mode (E: the most any mode has).
    exit_sign : numpy.ndarray
        (K, E): the sign that makes the row's function positive inside the mode.
    exit_count : numpy.ndarray
        (K,) int64: how many exits each mode has.
    exit_jump : numpy.ndarray
        (K, E) bool: whether the vector field jumps at that switch (the saltation matrix is not I).
    tyre_state : numpy.ndarray
        (K,) int64: the tyre factor of each mode (TYRE_CONTACT, TYRE_AIRBORNE, TYRE_UNLOADED).
    factors : numpy.ndarray
        (K, 3) int64: (tyre, bump stop engaged, damper in rebound) of each mode.

    Examples
    --------
    >>> paper = table(6.0, 4.0, 0.4, 1.0, 3.0)
    >>> paper.modes, paper.functions, paper.exit_target.tolist()
    (('contact', 'flight'), ('tyre deflection',), [[1], [0]])
    >>> bool(np.array_equal(paper.mats, mode_matrices(6.0, 4.0, 0.4, 1.0, 3.0)))
    True
    >>> parts = table(6.0, 4.0, 0.4, 1.0, 3.0, tyre_damping=0.02, bump_stop_gap=2.0, bump_stop_stiffness=5.0, rebound_ratio=2.5)
    >>> len(parts.modes), parts.functions
    (12, ('tyre deflection', 'tyre force', 'bump stop', 'damper'))
    """

    def __init__(self, modes, mats, rows, functions, exits, factors):
        self.modes = tuple(modes)
        self.mats = mats
        self.rows = rows
        self.functions = tuple(functions)
        k = len(modes)
        width = max(len(e) for e in exits)
        self.exit_function = np.zeros((k, width), dtype=np.int64)
        self.exit_target = np.zeros((k, width), dtype=np.int64)
        self.exit_sign = np.zeros((k, width))
        self.exit_jump = np.zeros((k, width), dtype=np.bool_)
        self.exit_count = np.array([len(e) for e in exits], dtype=np.int64)
        for m, mode_exits in enumerate(exits):
            for e, (function, sign, target, jump) in enumerate(mode_exits):
                self.exit_function[m, e], self.exit_sign[m, e] = function, sign
                self.exit_target[m, e], self.exit_jump[m, e] = target, jump
        self.factors = np.array(factors, dtype=np.int64)
        self.tyre_state = self.factors[:, 0].copy()

    @property
    def in_contact(self) -> np.ndarray:
        """(K,) bool: the tyre carries load in this mode."""
        return self.tyre_state == TYRE_CONTACT

    def describe(self, old: int, new: int) -> str:
        """What a switch from mode ``old`` to ``new`` is, in a word or two ("lift-off", "bump stop on", ...)."""
        a, b = self.factors[old], self.factors[new]
        if a[0] != b[0]:
            if b[0] == TYRE_CONTACT:
                return "touch-down"
            if a[0] == TYRE_CONTACT:
                return "lift-off"
            return "tyre clears the road" if b[0] == TYRE_AIRBORNE else "tyre meets the road unloaded"
        if a[1] != b[1]:
            return "bump stop on" if b[1] else "bump stop off"
        return "damper to rebound" if b[2] else "damper to bump"


def table(
    alpha: float,
    eps: float,
    xi: float,
    y0: float,
    r: float | None = None,
    forcing: str = "harmonic",
    *,
    tyre_damping: float = 0.0,
    bump_stop_gap: float = math.inf,
    bump_stop_stiffness: float = 0.0,
    rebound_ratio: float = 1.0,
) -> Table:
    """The :class:`Table` of one car with its parts (the defaults: the paper's car, eqs. 1-3).

    Parameters
    ----------
    alpha, eps, xi, y0 : float
        As in :class:`qcsep.Suspension`; ``xi`` is the damping in compression.
    r : float, optional
        Frequency ratio of the harmonic road (not used for "ramp").
    forcing : {"harmonic", "ramp"}
    tyre_damping : float, default 0
        eta_t = ct omega_s / kt (the tyre force is alpha^2 max(0, (1 - Xt) - eta_t Xt')).
    bump_stop_gap, bump_stop_stiffness : float, default inf, 0
        The suspension compression Xu - Xs at which the stop engages, and its stiffness over ks.
    rebound_ratio : float, default 1
        Damping in rebound over damping in compression.

    Returns
    -------
    Table
    """
    base = mode_matrices(alpha, eps, xi, y0, r, forcing)
    # Xt' over the state: Xu' - Y' with Y' = -y0 r sin (harmonic) or the ramp's slope.
    road_rate = -1.0 if forcing == "ramp" or r is None else y0 * float(r)  # (mode_matrices needs r for the harmonic road)
    rate = np.array([0.0, 0.0, 0.0, 1.0, 0.0, road_rate, 0.0])
    rows, functions = [gap_row(y0, forcing)], ["tyre deflection"]
    damped_tyre = tyre_damping > 0.0
    stop = bump_stop_stiffness > 0.0 and math.isfinite(bump_stop_gap)
    asymmetric = rebound_ratio != 1.0
    if damped_tyre:
        rows.append(-rows[0] - tyre_damping * rate)  # the tyre force over alpha^2: (1 - Xt) - eta_t Xt'
        functions.append("tyre force")
    if stop:
        rows.append(np.array([-1.0, 1.0, 0.0, 0.0, 0.0, 0.0, -bump_stop_gap]))  # Xu - Xs - gap
        functions.append("bump stop")
    if asymmetric:
        rows.append(np.array([0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0]))  # Xu' - Xs': > 0 in compression
        functions.append("damper")
    index = {name: i for i, name in enumerate(functions)}
    tyres = (TYRE_CONTACT, TYRE_AIRBORNE, TYRE_UNLOADED) if damped_tyre else (TYRE_CONTACT, TYRE_AIRBORNE)
    bumps, dampers = ((0, 1) if stop else (0,)), ((0, 1) if asymmetric else (0,))
    factors = [(t, b, d) for d in dampers for b in bumps for t in tyres]  # the tyre varies fastest
    number = {f: m for m, f in enumerate(factors)}
    a2 = float(alpha) ** 2
    mats, names, exits = [], [], []
    for t, b, d in factors:
        m = base[TYRE_CONTACT if t == TYRE_CONTACT else 1].copy()
        if d:  # rebound: the damper's terms of eq. (1) scaled by the rebound ratio
            m[2, 2:4] = [-2 * xi * rebound_ratio, 2 * xi * rebound_ratio]
            m[3, 2:4] = [2 * eps * xi * rebound_ratio, -2 * eps * xi * rebound_ratio]
        if t == TYRE_CONTACT and damped_tyre:
            m[3] -= a2 * tyre_damping * rate
        if b:
            m[2] += bump_stop_stiffness * rows[index["bump stop"]]
            m[3] -= eps * bump_stop_stiffness * rows[index["bump stop"]]
        mats.append(m)
        names.append(("contact", "flight", "unloaded")[t] + (" bump stop" if b else "") + (" rebound" if d else ""))
        out = []  # (function, sign that is positive inside, target, the field jumps)
        if t == TYRE_CONTACT:
            if damped_tyre:
                out.append((index["tyre force"], 1.0, number[(TYRE_UNLOADED, b, d)], False))
            else:
                out.append((0, -1.0, number[(TYRE_AIRBORNE, b, d)], False))
        elif t == TYRE_AIRBORNE:
            out.append((0, 1.0, number[(TYRE_CONTACT, b, d)], damped_tyre))
        else:
            out.append((index["tyre force"], -1.0, number[(TYRE_CONTACT, b, d)], False))
            out.append((0, -1.0, number[(TYRE_AIRBORNE, b, d)], False))
        if stop:
            out.append((index["bump stop"], 1.0 if b else -1.0, number[(t, 1 - b, d)], False))
        if asymmetric:
            out.append((index["damper"], -1.0 if d else 1.0, number[(t, b, 1 - d)], False))
        exits.append(out)
    return Table(names, np.array(mats), np.array(rows), functions, exits, factors)


def car_table(susp, r: float | None = None, forcing: str = "harmonic") -> Table:
    """The :class:`Table` of a :class:`qcsep.Suspension` (its parts included) at frequency ratio ``r``."""
    return table(
        susp.alpha,
        susp.eps,
        susp.xi,
        susp.y0,
        r,
        forcing,
        tyre_damping=susp.tyre_damping,
        bump_stop_gap=susp.bump_stop_gap,
        bump_stop_stiffness=susp.bump_stop_stiffness,
        rebound_ratio=susp.rebound_ratio,
    )
