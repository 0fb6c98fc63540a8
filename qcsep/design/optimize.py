"""Choosing the spring and the damper: the most comfortable design that keeps the tyre on the road.

:func:`optimize_suspension` minimises the worst ISO 2631-1 weighted acceleration a_w over a set
of speeds, subject at every speed to the Gaussian lift-off probability Phi(-1 / DLC) and,
optionally, to the share of time the travel exceeds its limit. Every quantity is a closed-form
spectral integral (:mod:`qcsep.design.metrics`) on one fixed quadrature for the whole search
box, so the constraints are smooth in (ks, cs). The search: a 41 x 41 grid in log ks, log cs,
then SLSQP from the best grid designs. No design meeting the constraints is not an error: the
result says ``feasible=False`` and holds the design that violates them least, with the binding
constraint named. :func:`verify_by_simulation` checks the chosen design with the exact switching
car (:func:`qcsep.simulate_road`) on long random roads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.special

from qcsep._validate import check_instance, check_integer, check_real, check_real_array
from qcsep.design.chart import _check_ks_range
from qcsep.design.metrics import RideMetrics, _check_car, _check_class, _check_travel_limit, ride_metrics, _spectral_variances
from qcsep.dimensional import QuarterCar

__all__ = ["TRAVEL_EXCEEDANCE_PROBABILITY", "SuspensionDesign", "optimize_suspension", "SimulationCheck", "verify_by_simulation"]

#: Default share of time the travel may exceed its limit: 2 Phi(-3), the "3 sigma" rule.
TRAVEL_EXCEEDANCE_PROBABILITY = float(2.0 * scipy.special.ndtr(-3.0))
_GRID = 41
_STARTS = 4
_ACTIVE = 1e-3  # a constraint within 0.1 % of its limit is active
_FEASIBLE = 1e-6  # relative slack accepted as "meets the constraint" (SLSQP's own tolerance)
#: Gaussian and exact flight shares are compared only below this DLC (notebook 13: they part above ~0.5).
GAUSSIAN_DLC_LIMIT = 0.35
#: A simulated share of time in flight is judged only where Rice expects this many lift-offs or more.
MIN_EXPECTED_LIFT_OFFS = 10.0


@dataclass(frozen=True)
class SuspensionDesign:
    """What :func:`optimize_suspension` chose, and why.

    Attributes
    ----------
    car : QuarterCar
        The input car with the chosen ks and cs.
    feasible : bool
        Whether the design meets every constraint at every speed.
    worst_a_w_m_per_s2 : float
        The largest weighted r.m.s. acceleration over the speeds (what was minimised).
    metrics : RideMetrics
        Every metric at every speed (with the travel limit when one was given).
    active : tuple of str
        Constraints within 0.1 % of their limit at the design (and bounds it sits on).
    binding : str or None
        For an infeasible request: the constraint violated most by the least-violating design.
    max_lift_off_probability : float
    travel_limit_m : float or None
    max_travel_exceedance_probability : float
    ks_bounds_n_per_m, cs_bounds_n_s_per_m : (float, float)
    """

    car: QuarterCar
    feasible: bool
    worst_a_w_m_per_s2: float
    metrics: RideMetrics
    active: tuple[str, ...]
    binding: str | None
    max_lift_off_probability: float
    travel_limit_m: float | None
    max_travel_exceedance_probability: float
    ks_bounds_n_per_m: tuple[float, float]
    cs_bounds_n_s_per_m: tuple[float, float]

    def __str__(self) -> str:
        head = f"ks = {self.car.ks / 1e3:.2f} N/mm, cs = {self.car.cs:.0f} N s/m: worst a_w = {self.worst_a_w_m_per_s2:.3f} m/s^2"
        if self.feasible:
            return head + (f"; active: {', '.join(self.active)}" if self.active else "; no constraint active")
        return head + f"; infeasible, binding: {self.binding}"


class _Problem:
    """The constraints and the objective on one fixed quadrature per speed, in x = (ln ks, ln cs) scaled to [0, 1]^2."""

    def __init__(self, car, road_class, speeds, p_max, limit, p_travel, ks_bounds, cs_bounds, waviness):
        self.car, self.road_class, self.speeds, self.waviness = car, road_class, speeds, waviness
        self.ks_bounds, self.cs_bounds = ks_bounds, cs_bounds
        self.log_lo = np.log([ks_bounds[0], cs_bounds[0]])
        self.log_span = np.log([ks_bounds[1], cs_bounds[1]]) - self.log_lo
        self.dlc_max = -1.0 / float(scipy.special.ndtri(p_max))  # Phi(-1/DLC) <= p  <=>  DLC <= dlc_max
        self.limit = limit
        self.travel_max = None if limit is None else limit / float(scipy.special.ndtri(1.0 - 0.5 * p_travel))
        self.static_n = (car.ms + car.mu) * car.g
        # Nodes for the whole box: the ranges' corners set the resonance zones and the finest damping.
        self.span = (np.array(ks_bounds), np.array(cs_bounds))
        self._seen: dict[bytes, tuple] = {}

    def design(self, x) -> tuple[float, float]:
        ks, cs = np.exp(self.log_lo + self.log_span * np.clip(np.asarray(x, float)[:2], 0.0, 1.0))
        return float(ks), float(cs)

    def evaluate(self, ks, cs) -> tuple[np.ndarray, np.ndarray]:
        """(a_w, normalised constraint values g <= 0) of shape (S, K, C) and (S, J, K, C) for a grid."""
        a_w, g = [], []
        for v in self.speeds:
            var = _spectral_variances(self.car, self.road_class, float(v), ks, cs, self.waviness, nodes_for=self.span)
            a_w.append(np.sqrt(var["weighted"]))
            rows = [np.sqrt(var["force"]) / self.static_n / self.dlc_max - 1.0]
            if self.travel_max is not None:
                rows.append(np.sqrt(var["travel"]) / self.travel_max - 1.0)
            g.append(rows)
        return np.array(a_w), np.array(g)

    def at(self, x) -> tuple[np.ndarray, np.ndarray]:
        # SLSQP asks the objective's and each constraint's values at the same point: evaluate once.
        key = np.clip(np.asarray(x, float)[:2], 0.0, 1.0).tobytes()
        if key not in self._seen:
            ks, cs = self.design(x)
            a_w, g = self.evaluate([ks], [cs])
            self._seen[key] = a_w[:, 0, 0], g[:, :, 0, 0]
        return self._seen[key]

    def names(self) -> list[list[str]]:
        kinds = ["lift-off probability"] + (["travel limit"] if self.travel_max is not None else [])
        return [[f"{kind} at {v:g} km/h" for kind in kinds] for v in self.speeds]


def _check_bounds(name: str, bounds, unit: str, lower: float = 0.0) -> tuple[float, float]:
    if isinstance(bounds, (str, bytes)) or not hasattr(bounds, "__len__") or len(bounds) != 2:
        raise ValueError(f"{name} must be a pair (low, high) in {unit}; got {bounds!r}")
    low = check_real(f"{name} low", bounds[0], lower=lower, inclusive=False, unit=unit)
    high = check_real(f"{name} high", bounds[1], lower=lower, inclusive=False, unit=unit)
    if not low < high:
        raise ValueError(f"{name} must have low < high; got ({low:g}, {high:g})")
    return low, high


def optimize_suspension(
    car: QuarterCar,
    road_class: str,
    *,
    speeds_kmh,
    max_lift_off_probability: float = 1e-3,
    travel_limit_m: float | None = None,
    max_travel_exceedance_probability: float = TRAVEL_EXCEEDANCE_PROBABILITY,
    ks_bounds_n_per_m=None,
    cs_bounds_n_s_per_m=None,
    waviness: float = 2.0,
) -> SuspensionDesign:
    """The spring and damper with the least worst-case a_w that keep the lift-off probability (and travel) in bounds.

    Minimise max over ``speeds_kmh`` of a_w(ks, cs) (ISO 2631-1 W_k, m/s^2) subject at every
    speed to Phi(-1 / DLC) <= ``max_lift_off_probability`` and, with a ``travel_limit_m``,
    P(|travel| > limit) <= ``max_travel_exceedance_probability``; ks and cs in their bounds. The
    linear, in-contact car on an ISO 8608 road (as :func:`qcsep.design.ride_metrics`).

    Parameters
    ----------
    car : QuarterCar
        Body, wheel and tyre; its ks and cs set the default bounds.
    road_class : str
        ISO 8608 class ``"A"``-``"H"``.
    speeds_kmh : float or array_like
        Speeds in km/h (> 0) at which every constraint must hold.
    max_lift_off_probability : float, default 1e-3
        Largest allowed Gaussian share of time with a pulling tyre, in (0, 0.5).
    travel_limit_m : float, optional
        Suspension travel to the stops in m, in (0, 2].
    max_travel_exceedance_probability : float, default 2 Phi(-3) = 0.0027
        Largest share of time beyond the travel limit, in (0, 1).
    ks_bounds_n_per_m : (float, float), optional
        Spring range in N/m; default (0.3, 3) x car.ks, clipped to body frequencies of 0.3-20 Hz.
    cs_bounds_n_s_per_m : (float, float), optional
        Damper range in N s/m, > 0; default damping ratios 0.05-1.5 at the car's ks.
    waviness : float, default 2.0

    Returns
    -------
    SuspensionDesign
        Never raises for an infeasible request: ``feasible`` is then False, ``car`` the
        least-violating design and ``binding`` names the constraint that cannot be met.

    Examples
    --------
    >>> import qcsep
    >>> best = optimize_suspension(qcsep.preset("sedan"), "C", speeds_kmh=[60.0, 120.0], travel_limit_m=0.05)
    >>> best.feasible, best.active
    (True, ('travel limit at 120 km/h', 'ks lower bound (7.68 N/mm)'))
    >>> round(best.car.ks), round(best.car.cs), round(best.worst_a_w_m_per_s2, 3)
    (7680, 1328, 1.131)
    >>> tight = optimize_suspension(qcsep.preset("sedan"), "E", speeds_kmh=[120.0], max_lift_off_probability=1e-6)
    >>> tight.feasible, tight.binding
    (False, 'lift-off probability at 120 km/h')
    """
    car = _check_car(car)
    road_class = _check_class(road_class)
    speeds = np.unique(np.atleast_1d(check_real_array("speeds_kmh", speeds_kmh, lower=0.0, inclusive=False, unit="km/h")).ravel())
    if speeds.size == 0:
        raise ValueError("speeds_kmh must hold at least one speed (km/h); got none")
    p_max = check_real("max_lift_off_probability", max_lift_off_probability, lower=0.0, upper=0.5, inclusive=False)
    if p_max >= 0.5:
        raise ValueError(
            f"max_lift_off_probability must be a finite real number in (0, 0.5) (a Gaussian never pulls more than half the time); got {p_max!r}"
        )
    limit = _check_travel_limit(travel_limit_m)
    p_travel = check_real("max_travel_exceedance_probability", max_travel_exceedance_probability, lower=0.0, upper=1.0, inclusive=False)
    if p_travel >= 1.0:
        raise ValueError(f"max_travel_exceedance_probability must be a finite real number in (0, 1); got {p_travel!r}")
    check_real("waviness", waviness, lower=0.0, upper=4.0, inclusive=False)
    from qcsep.dimensional import BODY_FREQUENCY_RANGE_HZ

    ks_allowed = tuple(car.ms * (2.0 * math.pi * f) ** 2 for f in BODY_FREQUENCY_RANGE_HZ)
    if ks_bounds_n_per_m is None:
        ks_bounds_n_per_m = (max(0.3 * car.ks, ks_allowed[0]), min(3.0 * car.ks, ks_allowed[1]))
    ks_bounds = _check_bounds("ks_bounds_n_per_m", ks_bounds_n_per_m, "N/m")
    _check_ks_range("ks_bounds_n_per_m", np.array(ks_bounds), car.ms)
    if cs_bounds_n_s_per_m is None:
        critical = 2.0 * math.sqrt(car.ks * car.ms)
        cs_bounds_n_s_per_m = (0.05 * critical, 1.5 * critical)
    cs_bounds = _check_bounds("cs_bounds_n_s_per_m", cs_bounds_n_s_per_m, "N s/m")

    prob = _Problem(car, road_class, speeds, p_max, limit, p_travel, ks_bounds, cs_bounds, waviness)
    u = np.linspace(0.0, 1.0, _GRID)
    ks_grid = np.exp(prob.log_lo[0] + prob.log_span[0] * u)
    cs_grid = np.exp(prob.log_lo[1] + prob.log_span[1] * u)
    a_w, g = prob.evaluate(ks_grid, cs_grid)
    worst = a_w.max(axis=0)  # (K, C)
    violation = g.max(axis=(0, 1))
    grid_x = np.stack(np.meshgrid(u, u, indexing="ij"), axis=-1)  # (K, C, 2)

    def minimise_bound(x0, objective_values, constraint_values):
        # Epigraph form: minimise t over (x1, x2, t) with t >= objective_values(x) at every entry and
        # constraint_values(x) <= 0; SLSQP from x0 with t starting at the objective's worst value there.
        cons = [{"type": "ineq", "fun": lambda z: z[2] - objective_values(z[:2]).ravel()}]
        if constraint_values is not None:
            cons.append({"type": "ineq", "fun": lambda z: -constraint_values(z[:2]).ravel()})
        z0 = np.append(x0, objective_values(x0).max())
        import scipy.optimize  # ~0.2 s to import: loaded when a design is optimised, not with the panels

        res = scipy.optimize.minimize(
            lambda z: z[2],
            z0,
            method="SLSQP",
            constraints=cons,
            bounds=[(0.0, 1.0), (0.0, 1.0), (None, None)],
            options={"ftol": 1e-12, "maxiter": 200},
        )
        return np.clip(res.x[:2], 0.0, 1.0)

    def polish_feasible(x0):
        # The worst a_w over the speeds, subject to every constraint.
        return minimise_bound(x0, lambda x: prob.at(x)[0], lambda x: prob.at(x)[1])

    def least_violating(x0):
        # No design is feasible: the smallest worst violation of the constraints.
        return minimise_bound(x0, lambda x: prob.at(x)[1], None)

    feasible_grid = violation <= 0.0
    best_x, best_value = None, math.inf
    if not feasible_grid.any():
        # The violation is smooth and (in practice) has one minimum: two starts suffice, and each costs
        # SLSQP's finite differences at every speed.
        order = np.argsort(violation, axis=None)[:2]
        candidates = [least_violating(grid_x.reshape(-1, 2)[i]) for i in order]
        best_violation = min(candidates, key=lambda x: prob.at(x)[1].max())
        if prob.at(best_violation)[1].max() <= _FEASIBLE:
            feasible_grid_starts = [best_violation]  # a narrow feasible region the grid missed
        else:
            feasible_grid_starts = []
            best_x = best_violation
    else:
        order = np.argsort(np.where(feasible_grid, worst, np.inf), axis=None)[:_STARTS]
        feasible_grid_starts = [grid_x.reshape(-1, 2)[i] for i in order if feasible_grid.ravel()[i]]
    for x0 in feasible_grid_starts:
        for x in (x0, polish_feasible(x0)):
            value, gx = prob.at(x)
            if gx.max() <= _FEASIBLE and value.max() < best_value:
                best_x, best_value = x, value.max()
    feasible = best_value < math.inf
    assert best_x is not None  # a feasible optimum, or else the least violating point
    ks, cs = prob.design(best_x)
    chosen = QuarterCar(ms=car.ms, mu=car.mu, ks=ks, kt=car.kt, cs=cs, g=car.g)
    a_x, g_x = prob.at(best_x)
    names = prob.names()
    active = [names[i][j] for i in range(len(speeds)) for j in range(g_x.shape[1]) if g_x[i, j] >= -_ACTIVE] if feasible else []
    for k, (label, unit, scale) in enumerate((("ks", "N/mm", 1e-3), ("cs", "N s/m", 1.0))):
        bounds = (ks_bounds, cs_bounds)[k]
        if best_x[k] <= 1e-6:
            active.append(f"{label} lower bound ({bounds[0] * scale:g} {unit})")
        elif best_x[k] >= 1.0 - 1e-6:
            active.append(f"{label} upper bound ({bounds[1] * scale:g} {unit})")
    binding = None
    if not feasible:
        i, j = np.unravel_index(int(np.argmax(g_x)), g_x.shape)
        binding = names[i][j]
    return SuspensionDesign(
        car=chosen,
        feasible=bool(feasible),
        worst_a_w_m_per_s2=float(a_x.max()),
        metrics=ride_metrics(chosen, road_class, speed_kmh=speeds, travel_limit_m=limit, waviness=waviness),
        active=tuple(active),
        binding=binding,
        max_lift_off_probability=p_max,
        travel_limit_m=limit,
        max_travel_exceedance_probability=p_travel,
        ks_bounds_n_per_m=ks_bounds,
        cs_bounds_n_s_per_m=cs_bounds,
    )


@dataclass(frozen=True)
class SimulationCheck:
    """The Gaussian lift-off estimate of a design against the exact switching car, per speed.

    Attributes
    ----------
    speed_kmh, dlc, gaussian_fraction : numpy.ndarray
        The speeds, the linear DLC and Phi(-1 / DLC).
    exact_fraction, standard_error : numpy.ndarray
        Mean share of time in flight over the simulated roads, and its standard error (the
        scatter between roads / sqrt(runs)).
    expected_lift_offs : numpy.ndarray
        Rice's expected number of lift-offs on all the roads simulated at that speed.
    judged : numpy.ndarray of bool
        DLC < ``GAUSSIAN_DLC_LIMIT`` (0.35), where the Gaussian estimate is expected to hold, and
        at least ``MIN_EXPECTED_LIFT_OFFS`` (10) lift-offs expected, so that a share can be measured.
    consistent : numpy.ndarray of bool
        Where judged: |exact - Gaussian| within 3 standard errors plus 25 % of the Gaussian
        estimate (the linear model's own error at such DLC); True where not judged.
    length_m : float
        Road length per run.
    runs : int
    """

    speed_kmh: np.ndarray
    dlc: np.ndarray
    gaussian_fraction: np.ndarray
    exact_fraction: np.ndarray
    standard_error: np.ndarray
    expected_lift_offs: np.ndarray
    judged: np.ndarray
    consistent: np.ndarray
    length_m: float
    runs: int

    def report(self) -> str:
        """One line per speed: the two shares, and the verdict or the difference."""
        lines = []
        for i, v in enumerate(self.speed_kmh):
            text = (
                f"{v:g} km/h: DLC {self.dlc[i]:.3f}, Gaussian {self.gaussian_fraction[i]:.2e}, exact "
                f"{self.exact_fraction[i]:.2e} +- {self.standard_error[i]:.1e}"
            )
            if self.judged[i]:
                text += ": consistent" if self.consistent[i] else ": NOT consistent"
            elif self.dlc[i] < GAUSSIAN_DLC_LIMIT:
                text += f": too rare to measure (Rice expects {self.expected_lift_offs[i]:.2g} lift-offs on these roads)"
            else:
                text += f": DLC >= {GAUSSIAN_DLC_LIMIT}, exact - Gaussian = {self.exact_fraction[i] - self.gaussian_fraction[i]:+.2e}"
            lines.append(text)
        return "\n".join(lines)


def verify_by_simulation(
    design: SuspensionDesign, *, length_m: float = 5000.0, runs: int = 4, seed: int = 0, progress: bool | None = None
) -> SimulationCheck:
    """Drive the chosen design, exactly (switching, :func:`qcsep.simulate_road`), over long random roads.

    Parameters
    ----------
    design : SuspensionDesign
        From :func:`optimize_suspension`.
    length_m : float, default 5000.0
        Road per run, m (> 0).
    runs : int, default 4
        Independent roads (seeds ``seed`` ... ``seed + runs - 1``), at least 2 for an error bar.
    seed : int, default 0
    progress : bool or None

    Returns
    -------
    SimulationCheck

    Examples
    --------
    >>> import qcsep
    >>> best = optimize_suspension(qcsep.preset("sedan"), "D", speeds_kmh=[50.0], max_lift_off_probability=2e-3)
    >>> check = verify_by_simulation(best, length_m=2000.0, runs=2, progress=False)
    >>> print(check.report())
    50 km/h: DLC 0.347, Gaussian 2.00e-03, exact 1.96e-03 +- 2.9e-04: consistent
    """
    from qcsep.road import lift_off_monte_carlo

    check_instance("design", design, SuspensionDesign, hint="use qcsep.optimize_suspension(...)")
    length = check_real("length_m", length_m, lower=0.0, inclusive=False, unit="m")
    runs = check_integer("runs", runs, 2, 1000)
    seed = check_integer("seed", seed, 0)
    speeds = np.atleast_1d(design.metrics.speed_kmh).ravel()
    shares, km = [], 0.0
    for k in range(runs):
        mc = lift_off_monte_carlo(design.car, design.metrics.road_class, speed_kmh=speeds, length_m=length, seed=seed + k, progress=progress)
        shares.append(mc.exact_fraction)
        km += mc.length_m / 1e3
    share_rows = np.array(shares)  # (runs, speeds)
    exact = share_rows.mean(axis=0)
    se = share_rows.std(axis=0, ddof=1) / math.sqrt(runs)
    dlc = np.atleast_1d(design.metrics.dlc).ravel()
    gaussian = np.atleast_1d(design.metrics.lift_off_probability).ravel()
    expected = np.atleast_1d(design.metrics.lift_offs_per_km).ravel() * km
    judged = (dlc < GAUSSIAN_DLC_LIMIT) & (expected >= MIN_EXPECTED_LIFT_OFFS)
    consistent = ~judged | (np.abs(exact - gaussian) <= 3.0 * se + 0.25 * gaussian)
    return SimulationCheck(speeds, dlc, gaussian, exact, se, expected, judged, consistent, length, runs)
