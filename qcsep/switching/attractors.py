"""Every steady response at one frequency ratio: coexisting orbits, quasi-periodic and chaotic motion.

At low damping the switching quarter car (eqs. 1-3) can settle on different responses depending on
where it starts: a contact orbit and a hopping orbit, orbits of period 2 and 3, a quasi-periodic
motion (a closed invariant curve on the Poincare section) or chaos. :func:`attractors` starts the
motion from many states, follows each one until it reaches a verified periodic orbit (see
:mod:`qcsep.switching._orbit_search`) or, failing that, measures its largest Lyapunov exponent from the exact
Jacobians of the propagator (the vector field is continuous at ``Xt = 1``, so the saltation matrix
of a switch is the identity and the Jacobian of a period is a plain product of matrix exponentials).

Periods are found by recurrence of the Poincare samples (up to ``max_multiple`` = 64 by default), then
Newton shooting at that period; a start is counted for the attractor its own motion is seen to reach
(:func:`qcsep.switching._shooting_kernels.reaches`). A motion that does not become periodic is looked at over a
window (:class:`MotionWindow`) and classified only if the window is *stationary*
(:func:`is_stationary`): the balance mean(min(Xt, 1)) is 0 to its sampling error (every steady motion
has exactly 0 on average: eqs. 1-2 averaged) and the Xt envelope does not drift between the window's
halves; a high bounce still decaying is neither. Then, from the largest Lyapunov exponent per forcing
period and its uncertainty (the two quarters of the estimate, plus the shear floor):

* positive beyond twice its uncertainty: **chaotic**;
* zero to twice its uncertainty (and at most ``LYAPUNOV_CHAOS`` = 0.02 in size), with Poincare samples
  spread alike in both halves of the window (a slow spiral onto a weakly attracting orbit shrinks) and
  on a curve (locally one-dimensional: the median ratio of the second to the first singular value of
  sampled neighbourhoods is under 0.2): **quasi-periodic**;
* anything else is a motion that has not settled within the limits: it is followed longer, or
  counted in :attr:`Attractors.unsettled_share`.

A window that looks quasi-periodic or chaotic is then checked for a slow spiral onto an attracting
orbit (:func:`classify`, :func:`qcsep.switching._spiral.spiral_target`): a stationarity test over a
window cannot tell a spiral that contracts by under 1 % per window from a closed invariant curve, but the orbit's Floquet
coordinate can. If Newton shooting at a small period from the window's samples finds an attracting
orbit, and the window's coordinate along its least contracting Floquet mode shrinks steadily (a
clear fall beyond its scatter, at least half as fast as the orbit's largest multiplier predicts),
the motion is approaching that orbit: not settled (it is followed on, and reported periodic only if
the reach rule then accepts it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, NamedTuple

import numpy as np

from qcsep.switching._orbit_search import check_r, check_tol, linear_steady_start, measures, reach_known, settle
from qcsep.switching._propagator import _Recorder, _System
from qcsep.switching._spiral import spiral_target
from qcsep._validate import check_integer, check_real_array
from qcsep.suspension import check_suspension

# follow_motion and lyapunov_window take the propagator's private _System: internal to qcsep.switching, not exported.
__all__ = ["Attractor", "Attractors", "MotionWindow", "attractors", "LYAPUNOV_CHAOS", "classify_motion", "is_stationary"]
# classify takes the private _System too.

#: Largest Lyapunov exponent per forcing period above which a motion counts as chaotic.
LYAPUNOV_CHAOS = 0.02

Kind = Literal["periodic", "quasi-periodic", "chaotic"]


@dataclass(frozen=True)
class Attractor:
    """One steady response that motions from a share of the starts settle on.

    Attributes
    ----------
    kind : {"periodic", "quasi-periodic", "chaotic"}
    period_multiple : int or None
        Minimal period in forcing periods T = 2 pi / r (None unless periodic).
    max_xt, min_xt : float
        Largest and smallest relative tire displacement Xt on it (over the orbit, or over the
        sampled window of a non-periodic motion); max_xt > 1 means the wheel leaves the road.
    flight_fraction : float
        Share of the time with the tire off the road.
    max_multiplier : float
        Largest Floquet multiplier modulus (< 1) of a periodic orbit; NaN otherwise.
    lyapunov : float
        Largest Lyapunov exponent per forcing period: log(max_multiplier) / period for an orbit
        (negative), ~0 for quasi-periodic motion, > 0 for chaos.
    state : numpy.ndarray
        (Xs, Xu, Xs', Xu') at tau = 0 (mod T) on the attractor.
    basin_share : float
        Share of all the starts whose motion reached it (with the result's ``unsettled_share``, the
        shares sum to 1).
    samples : numpy.ndarray
        (k, 4) states at tau = 0 (mod T) on it: the orbit's k = period points, or the sampled window.
    """

    kind: Kind
    period_multiple: int | None
    max_xt: float
    min_xt: float
    flight_fraction: float
    max_multiplier: float
    lyapunov: float
    state: np.ndarray = field(repr=False)
    basin_share: float = 0.0
    samples: np.ndarray | None = field(repr=False, default=None)  # Poincare samples (k, 4): its points


class Attractors(tuple):
    """The attractors found at one r (a tuple of :class:`Attractor`, largest basin share first).

    ``unsettled_share``: the share of the starts whose motion settled on none of them within the
    limits; with the attractors' ``basin_share`` it sums to 1.

    Examples
    --------
    >>> from qcsep import Suspension
    >>> found = attractors(Suspension(alpha=3, eps=8, xi=0.08), 0.45, starts=2)
    >>> round(sum(a.basin_share for a in found) + found.unsettled_share, 12)
    1.0
    """

    unsettled_share: float

    def __new__(cls, items=(), unsettled_share: float = 0.0):
        obj = super().__new__(cls, items)
        obj.unsettled_share = float(unsettled_share)
        return obj

    def __repr__(self) -> str:
        return f"Attractors({tuple.__repr__(self)}, unsettled_share={self.unsettled_share!r})"


class MotionWindow(NamedTuple):
    """What a window of ``periods`` forcing periods, integrated with the exact Jacobians, says about a motion.

    ``lyapunov``: the largest exponent per period over the window's second half; ``uncertainty``: half the
    difference of its two quarters' estimates plus the shear floor ``2 log 2 / (second half)`` (on an
    invariant curve a tangent vector grows only linearly, which the estimate reads as up to that).
    ``balance``: the window's mean of min(Xt, 1), exactly 0 on average for a steady motion (eqs. 1-2
    averaged), with ``balance_error`` its sampling error; ``drift``: the change of the Xt envelope
    (max and min) between the window's halves, relative to its span. ``measures``: the fields of
    :func:`qcsep.switching._orbit_search.measures` over the window; ``samples`` (periods, 4): the Poincare samples.
    """

    lyapunov: float
    uncertainty: float
    balance: float
    balance_error: float
    drift: float
    measures: dict
    samples: np.ndarray
    v: np.ndarray
    mode: int


def lyapunov_window(sys: _System, v: np.ndarray, mode: int, periods: int) -> MotionWindow:
    """Integrate ``periods`` forcing periods with the exact Jacobian of each; the :class:`MotionWindow`.

    The tangent vector is renormalised every period; its log growth over the second half of the window
    (the first half aligns it with the most unstable direction), averaged, is the largest exponent,
    and the two quarters of that half give its uncertainty. The balanced coordinates are a fixed
    diagonal rescaling, which does not change exponents.

    The balance: adding eq. (1) to eq. (2)/eps gives ``Xs'' + Xu''/eps = -(alpha^2/eps) min(Xt, 1)``,
    so over the window ``mean min(Xt, 1) = -(eps/alpha^2) (p_end - p_start) / (periods T)`` with
    ``p = Xs' + Xu'/eps``. On a stationary motion p_end - p_start is the difference of two samples of a
    bounded stationary sequence: its sampling error is ``sqrt(2) std(p)`` over the window's samples.
    A decaying transient (a high bounce losing height) drifts instead.
    """
    from qcsep.switching import _shooting_kernels as _orbit_kernels  # (numba: loaded on first use)

    half = periods // 2
    recs = (_Recorder(polys=True, events=False), _Recorder(polys=True, events=False))
    parts = []
    for rec, count in zip(recs, (half, periods - half)):
        v, mode, _, vs, phis = sys.periods(v, mode, count, rec, each_phi=True)
        parts.append((vs, phis))
    phis = np.concatenate([parts[0][1], parts[1][1]])
    samples = sys.to_physical(np.concatenate([parts[0][0], parts[1][0]]))
    tail = periods - half
    quarter = tail // 2
    total = _orbit_kernels.lyapunov_sum(phis, half)
    late = _orbit_kernels.lyapunov_sum(phis, half + quarter)
    lyap = total / tail
    lyap_a, lyap_b = (total - late) / quarter, late / (tail - quarter)
    uncertainty = 0.5 * abs(lyap_a - lyap_b) + 2.0 * math.log(2.0) / tail
    a2, eps = sys.susp.alpha**2, sys.susp.eps
    duration = periods * sys.period
    balance = 1.0 + (recs[0].contact_integral() + recs[1].contact_integral()) / duration
    momentum = samples[:, 2] + samples[:, 3] / eps
    balance_error = (eps / a2) * math.sqrt(2.0) * float(np.std(momentum)) / duration + 1e-12
    (hi_a, lo_a), (hi_b, lo_b) = recs[0].extremes(), recs[1].extremes()
    span = max(hi_a, hi_b) - min(lo_a, lo_b)
    drift = max(abs(hi_a - hi_b), abs(lo_a - lo_b)) / span if span > 0 else 0.0
    from qcsep.switching._orbit_search import sweep_measures

    flight = float(recs[0].time[1] + recs[1].time[1])
    m = sweep_measures(max(hi_a, hi_b), min(lo_a, lo_b), flight, duration, a2, sys.susp.tyre_damping)
    return MotionWindow(float(lyap), float(uncertainty), float(balance), float(balance_error), float(drift), m, samples, v, mode)


def first_look(xi: float, r: float, max_periods: int, window: int) -> tuple[int, int]:
    """(periods followed before a motion is first checked for being non-periodic, the periods limit).

    The time a damped transient needs to decay by e^8: 8 / xi in tau (the modes' decay rates are
    of order xi), i.e. 8 r / (2 pi xi) forcing periods; at least 64. Looking earlier would call
    a long transient chaotic. At xi = 0 nothing attracts: a start on a (neutral) orbit is recognised
    at once and any other motion never settles, so one window classifies it and the search ends
    (no wait either without a window to classify in).
    """
    if xi == 0:
        first = 0 if window < 32 else min(max_periods, window)
        return first, first + window
    return int(min(max_periods, max(64, math.ceil(8 * r / (2 * math.pi * xi))))), max_periods


def follow_motion(sys: _System, z0, tol: float, max_periods: int, max_multiple: int, guess=None, window: int = 256, resume=None) -> dict:
    """The fields of a :class:`qcsep.SteadyState`: the response the motion from z0 reaches.

    A verified orbit (:func:`qcsep.switching._orbit_search.settle`) if the motion reaches one. Otherwise the motion
    is looked at (Lyapunov exponent, stationarity) once a damped transient would have decayed
    (:func:`_first_look`), and again after every doubling; the search stops early when two
    windows in a row classify it alike (a transient can look chaotic for a window or so), else at
    ``max_periods``. At xi = 0 after ``window`` periods and one window: undamped motion reaches no
    orbit it did not start on.

    ``resume``: where a first try of :func:`qcsep.switching._orbit_search.settle` left the motion (its argument).
    """
    first, max_periods = first_look(sys.susp.xi, sys.r, max_periods, window)
    orbit, v, mode, _, _, used = settle(sys, z0, tol, first, max_multiple, guess, follow_limit=max_periods, resume=resume)
    followed, previous = first, None
    while orbit is None:
        win = lyapunov_window(sys, v, mode, window)
        v, mode = win.v, win.mode
        used += window
        followed += window
        kind = classify(sys, win, tol)
        if (kind is not None and kind == previous) or followed >= max_periods:
            return dict(
                r=sys.r,
                period_multiple=None,
                converged=False,
                state=sys.to_physical(v),
                periods_integrated=used,
                max_multiplier=math.nan,
                kind=kind or "unconverged",
                stability=None,
                lyapunov=win.lyapunov,
                **win.measures,
            )
        previous = kind
        if kind is not None:
            continue  # look again at once
        orbit, v, mode, _, k, cost = settle(
            sys, sys.to_physical(v), tol, min(max_periods - followed, followed), max_multiple, follow_limit=max_periods - followed
        )
        used += cost
        followed += k
    return dict(
        r=sys.r,
        period_multiple=orbit.n,
        converged=True,
        state=orbit.z,
        periods_integrated=used,
        max_multiplier=orbit.max_multiplier,
        kind="periodic",
        stability=orbit.stability,
        lyapunov=orbit.lyapunov,
        **measures(sys, orbit.rec, orbit.n),
    )


def _is_curve(samples: np.ndarray) -> bool:
    """Poincare samples that fill a closed curve: locally 1-d, and not shrinking onto a point."""
    n = samples.shape[0]
    spread = np.ptp(samples, axis=0)
    if n < 32 or spread.max() <= 1e-9:
        return False
    x = samples / np.maximum(spread, 1e-12 * spread.max())
    from scipy.spatial import cKDTree  # scipy.spatial costs ~0.35 s to import: loaded when a motion is classified

    tree = cKDTree(x)
    picks = np.linspace(0, n - 1, 24).astype(int)
    _, idx = tree.query(x[picks], k=min(10, n))
    ratios = []
    for row in idx:
        nb = x[row] - x[row].mean(axis=0)
        s = np.linalg.svd(nb, compute_uv=False)
        ratios.append(s[1] / s[0] if s[0] > 0 else 1.0)
    return float(np.median(ratios)) < 0.2


#: Largest change of the Xt envelope (max and min) between a window's halves, relative to its span,
#: for the window to count as stationary.
ENVELOPE_DRIFT = 0.1
#: Sampling errors the window's balance may be off by (mean min(Xt, 1) = 0 on a steady motion).
BALANCE_SIGMAS = 4.0


def _stationary(samples: np.ndarray) -> bool:
    """Both halves of the window cover the same region: the motion is on its attractor, not in a transient."""
    half = samples.shape[0] // 2
    a, b = samples[:half], samples[half:]
    # 5-95 % ranges, not extremes: chaos with rare large excursions is still stationary.
    qa, qb = np.quantile(a, [0.05, 0.95], axis=0), np.quantile(b, [0.05, 0.95], axis=0)
    ra, rb = float((qa[1] - qa[0]).max()), float((qb[1] - qb[0]).max())
    shift = float(np.abs(np.median(a, axis=0) - np.median(b, axis=0)).max())
    return rb >= 0.7 * ra and ra >= 0.7 * rb and shift <= 0.25 * max(ra, rb)


def is_stationary(window: MotionWindow) -> bool:
    """A motion is on an attractor only if its window is stationary.

    Three conditions: the balance mean(min(Xt, 1)) is 0 to ``BALANCE_SIGMAS`` sampling errors (every
    steady motion has exactly 0 on average), the Xt envelope does not drift between the window's halves
    by more than ``ENVELOPE_DRIFT`` of its span, and the halves' Poincare samples cover the same region.
    """
    return abs(window.balance) <= BALANCE_SIGMAS * window.balance_error and window.drift <= ENVELOPE_DRIFT and _stationary(window.samples)


def classify_motion(window: MotionWindow) -> str | None:
    """ "chaotic", "quasi-periodic" or None (not settled) for a motion that did not become periodic.

    A window shorter than 32 periods, or one that is not stationary (:func:`is_stationary`: e.g. a high
    bounce still decaying), is not classified. Chaotic: the exponent is positive beyond twice its
    uncertainty, in both quarters of the estimate. Quasi-periodic: the exponent is 0 to twice its
    uncertainty and at most ``LYAPUNOV_CHAOS`` in size, and the samples fill a closed curve (spread alike
    in both halves of the window: :data:`CURVE_SPREAD_RATIO`). Anything
    else (a motion still converging, an uncertain exponent) is not settled.
    """
    samples = window.samples
    if samples.shape[0] < 32 or not is_stationary(window):
        return None
    lyap, unc = window.lyapunov, window.uncertainty
    if lyap > 2.0 * unc:
        return "chaotic"
    if abs(lyap) <= min(2.0 * unc, LYAPUNOV_CHAOS) and _same_spread(samples) and _is_curve(samples):
        return "quasi-periodic"
    return None


def classify(sys: _System, window: MotionWindow, tol: float) -> str | None:
    """:func:`classify_motion`, except that a motion seen to spiral onto an attracting orbit is not settled.

    A window that looks quasi-periodic or chaotic but whose motion approaches an attracting periodic
    orbit (:func:`qcsep.switching._spiral.spiral_target`) is a transient, however slow: None (followed
    on; periodic only if the reach rule accepts it).
    """
    kind = classify_motion(window)
    if kind is not None and spiral_target(sys, window.samples, tol) is not None:
        return None
    return kind


#: An invariant curve is sampled evenly by the motion on it: the halves of a window spread the same
#: to this ratio (a slow spiral onto a weakly attracting orbit shrinks by more, and is not settled).
CURVE_SPREAD_RATIO = 0.95


def _same_spread(samples: np.ndarray) -> bool:
    """The two halves' RMS distance from the window's centroid agree to CURVE_SPREAD_RATIO."""
    half = samples.shape[0] // 2
    scale = np.maximum(np.ptp(samples, axis=0), 1e-300)
    x = (samples - samples.mean(axis=0)) / scale
    ra, rb = (float(np.sqrt(np.mean(np.sum(part**2, axis=1)))) for part in (x[:half], x[half:]))
    return min(ra, rb) >= CURVE_SPREAD_RATIO * max(ra, rb)


START_BOX_SPAN = 10.0  # the largest box is this many times the smallest


def _default_starts(susp, r: float, count: int, seed: int) -> np.ndarray:
    """The linear steady state, rest, and ``count`` seeded draws from nested boxes (see :func:`attractors`)."""
    zlin = linear_steady_start(susp, r)
    c = 1.5 * max(1.0, susp.y0, float(np.abs(zlin[:2]).max()))
    half = np.array([c, c, c * max(1.0, r), c * max(1.0, r)])
    rng = np.random.default_rng(seed)
    # Hopping orbits fly tens of static deflections high: the box size is log-uniform, so starts
    # near the road and far above it are both represented.
    size = START_BOX_SPAN ** rng.uniform(0.0, 1.0, size=(count, 1))
    return np.vstack([zlin, np.zeros(4), size * rng.uniform(-half, half, size=(count, 4))])


def attractors(
    car,
    r: float,
    *,
    starts: int | np.ndarray = 24,
    seed: int = 0,
    tol: float = 1e-10,
    max_periods: int = 1000,
    max_multiple: int = 64,
    window: int = 400,
) -> Attractors:
    """Every attractor the motion from a spread of starts settles on, sorted by basin share.

    Each start is followed (integrated, then Newton-polished, see :func:`qcsep.steady_state`) until
    it reaches a verified periodic orbit of period <= ``max_multiple``; a motion that does not within
    ``max_periods`` is integrated ``window`` more periods with the exact Jacobians and classified as
    quasi-periodic or chaotic by its largest Lyapunov exponent (module docstring). A motion that
    meets an attractor already found (its Floquet neighbourhood, or for 16 periods in a row the
    point cloud of a non-periodic one) is counted for it without being followed further.

    Parameters
    ----------
    car : Suspension
        Must be damped (xi > 0): undamped motion never settles, so nothing attracts.
    r : float
        Frequency ratio, > 0.
    starts : int or array_like (k, 4), default 24
        An int: the linear steady state, rest (static equilibrium), and that many seeded draws.
        Each draw is uniform in the box ``|Xs|, |Xu| <= s c``, ``|Xs'|, |Xu'| <= s c max(1, r)``
        with ``c = 1.5 max(1, y0, |Xs_lin|, |Xu_lin|)`` (the linear steady state's displacements at
        tau = 0) and a size ``s`` drawn log-uniform in [1, 10]: states near the road and states high
        in the air (hopping orbits fly tens of static deflections at low damping) are both covered.
        Basin shares are shares of this set. Or an array: the starts themselves.
    seed : int, default 0
        Seed of the draws (numpy's default_rng): the same seed gives the same result.
    tol : float, default 1e-10
        Absolute shooting tolerance, in (0, 1e-6] (see :func:`qcsep.steady_state`).
    max_periods : int, default 1000
        Periods a start is followed before it is classified as non-periodic.
    max_multiple : int, default 64
        Longest period searched for (by recurrence of the Poincare samples, then Newton shooting at it).
    window : int, default 400
        Periods over which a non-periodic motion's Lyapunov exponent and measures are taken.

    Returns
    -------
    Attractors
        A tuple of :class:`Attractor`, largest basin share first (empty only if no start settled within
        the limits), with ``unsettled_share``: the share of the starts whose motion settled on none of
        them within the limits. The shares are of the whole start set: they and ``unsettled_share``
        sum to 1.

    Raises
    ------
    ValueError
        For xi = 0, and for invalid parameters.

    Examples
    --------
    >>> from qcsep import Suspension
    >>> car = Suspension(alpha=3, eps=8, xi=0.08)
    >>> found = attractors(car, 0.45)  # below r1 = 0.586: contact and hopping coexist
    >>> sorted((a.kind, a.period_multiple, a.flight_fraction > 0) for a in found)
    [('periodic', 1, False), ('periodic', 1, True)]
    """
    susp = check_suspension(car)
    if susp.xi == 0:
        raise ValueError(
            "attractors needs xi > 0: undamped motion (xi = 0) never settles, so nothing attracts; "
            "use qcsep.simulate or qcsep.poincare_samples to look at undamped motion"
        )
    r = check_r(r, "a nonlinear response")
    tol = check_tol(tol)
    max_periods = check_integer("max_periods", max_periods, 1, 1_000_000)
    max_multiple = check_integer("max_multiple", max_multiple, 1, 64)
    window = check_integer("window", window, 32, 1_000_000)
    if isinstance(starts, (int, np.integer)) and not isinstance(starts, bool):
        count = check_integer("starts", starts, 0, 10_000)
        seed = check_integer("seed", seed, 0)
        z_starts = _default_starts(susp, r, count, seed)
    else:
        rule = "starts must be an int (how many) or a (k, 4) array of finite states (Xs, Xu, Xs', Xu')"
        shown = repr(starts) if len(repr(starts)) <= 60 else f"{repr(starts)[:57]}..."
        try:  # strings, booleans, objects and ragged lists are refused here, not cast
            z_starts = check_real_array("starts", starts)
        except ValueError:
            raise ValueError(f"{rule}; got {shown} of type {type(starts).__name__}") from None
        if z_starts.ndim != 2 or z_starts.shape[1] != 4 or z_starts.shape[0] == 0:
            raise ValueError(f"{rule}; got shape {z_starts.shape}")
    sys = _System(susp, r)
    found: list[dict] = []
    for z0 in z_starts:
        j = _follow_start(sys, z0, found, tol, max_periods, max_multiple, window)
        if j is not None:
            found[j]["count"] += 1
    total = z_starts.shape[0]
    result = [
        Attractor(**{k: v for k, v in a.items() if k not in ("count", "orbit", "tree", "delta", "scale")}, basin_share=a["count"] / total)
        for a in found
        if a["count"]
    ]
    settled = sum(a["count"] for a in found)
    return Attractors(sorted(result, key=lambda a: -a.basin_share), unsettled_share=(total - settled) / total)


def _add_orbit(sys: _System, orbit, found: list[dict], orbits: list) -> int:
    """Index of ``orbit`` in ``found``: an earlier one it duplicates, or itself appended."""
    if isinstance(orbit, int):  # met an attractor found before
        return orbit
    for j, a in orbits:
        if a.n == orbit.n and float(np.abs(a.points - orbit.z).max(axis=1).min()) <= 1e-6:
            return j
    m = measures(sys, orbit.rec, orbit.n)
    found.append(
        dict(
            kind="periodic",
            period_multiple=orbit.n,
            max_xt=m["max_xt"],
            min_xt=m["min_xt"],
            flight_fraction=m["flight_fraction"],
            max_multiplier=orbit.max_multiplier,
            lyapunov=orbit.lyapunov,
            state=orbit.z,
            samples=orbit.points,
            count=0,
            orbit=orbit,
            tree=None,
            delta=None,
            scale=None,
        )
    )
    return len(found) - 1


def _follow_start(sys: _System, z0, found: list[dict], tol, max_periods, max_multiple, window) -> int | None:
    """Index in ``found`` of the attractor the motion from z0 reaches (appended if new), or None."""
    clouds = [(j, a["tree"], a["delta"], a["scale"]) for j, a in enumerate(found) if a["tree"] is not None]
    orbits = [(j, a["orbit"]) for j, a in enumerate(found) if a["orbit"] is not None]
    orbit, v, mode, _, _, _ = settle(sys, z0, tol, max_periods, max_multiple, known=orbits, clouds=clouds)
    if orbit is not None:
        return _add_orbit(sys, orbit, found, orbits)
    for attempt in range(3):  # a transient still under way gets two more chances to settle
        win = lyapunov_window(sys, v, mode, window)
        v, mode = win.v, win.mode
        kind = classify(sys, win, tol)
        if kind is not None:
            # Not periodic by its window, unless the motion, followed on, reaches a known orbit (a
            # slow approach along an invariant curve to a locked orbit looks quasi-periodic).
            j, v, mode, _, _ = reach_known(sys, v, mode, orbits, tol, max_periods)
            if j is not None:
                return j
            break
        if attempt == 2:
            break
        orbit, v, mode, _, _, _ = settle(sys, sys.to_physical(v), tol, max_periods, max_multiple, known=orbits, clouds=clouds)
        if orbit is not None:
            return _add_orbit(sys, orbit, found, orbits)
    if kind is None:
        return None
    samples = win.samples
    scale = np.maximum(np.ptp(samples, axis=0), 1e-12)
    for j, tree, delta, cloud_scale in clouds:
        d, _ = tree.query(samples / cloud_scale)
        if np.mean(d <= delta) >= 0.9:
            return j
    from scipy.spatial import cKDTree

    tree = cKDTree(samples / scale)
    d, _ = tree.query(samples / scale, k=2)
    delta = 3.0 * float(np.quantile(d[:, 1], 0.9))  # a few point spacings: "on the cloud"
    m = win.measures
    found.append(
        dict(
            kind=kind,
            period_multiple=None,
            max_xt=m["max_xt"],
            min_xt=m["min_xt"],
            flight_fraction=m["flight_fraction"],
            max_multiplier=math.nan,
            lyapunov=win.lyapunov,
            state=samples[-1],
            samples=samples,
            count=0,
            orbit=None,
            tree=tree,
            delta=delta,
            scale=scale,
        )
    )
    return len(found) - 1
