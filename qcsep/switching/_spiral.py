"""A slow spiral onto an attracting orbit, told from a closed invariant curve by the orbit's Floquet coordinate.

A motion that contracts onto a weakly attracting periodic orbit (largest multiplier 0.9999, under 1 %
per window of 256 periods) passes a window's stationarity test, and its samples lie on a curve:
it looks quasi-periodic. Where the motion is linear about the orbit, its coordinate along the least
contracting Floquet mode shrinks by exactly that multiplier every period; on a closed invariant curve
it does not shrink. :func:`spiral_target` finds such an orbit near a window (Newton shooting at small
periods) and checks the fall; :func:`qcsep.switching.attractors.classify` then calls the motion unsettled.
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.switching._orbit_search import _Orbit, polish
from qcsep.switching._propagator import _System

#: Periods at which :func:`spiral_target` looks for an attracting orbit near a window.
SPIRAL_PERIODS = (1, 2, 3)
#: A spiral's fall in log Floquet coordinate over the window, in units of the scatter about the fitted line.
SPIRAL_SIGMAS = 4.0
#: Least share of the orbit's linear rate, log(max multiplier) per period, that the fitted fall must reach.
SPIRAL_RATE_SHARE = 0.5


def spiral_target(sys: _System, samples: np.ndarray, tol: float):
    """The attracting periodic orbit the motion of a window (Poincare ``samples`` (k, 4)) spirals onto, or None.

    Newton shooting (:func:`qcsep.switching._orbit_search.polish`) at each of ``SPIRAL_PERIODS`` from the
    window's last sample, and at period 1 from its centroid too (the centre of a spiral). For an
    attracting orbit of n periods with monodromy J = V diag(lam) V^-1, the samples taken every n periods
    from the one nearest the orbit's first point give deviations e_m; their coordinate along the mode of
    largest |lam|, c_m = (V^-1 e_m)_i, obeys |c_{m+1}| = |lam_i| |c_m| where the motion is linear about
    the orbit. A motion spiralling in shows log|c_m| falling along a line: the fitted fall over the window
    exceeds ``SPIRAL_SIGMAS`` times the scatter about the line, at a rate per period of at least
    ``SPIRAL_RATE_SHARE`` log(max multiplier) / n. A closed invariant curve around the orbit shows no
    steady fall; chaos scatters.
    """
    seeds = [(n, samples[-1]) for n in SPIRAL_PERIODS] + [(1, samples.mean(axis=0))]
    tried: list[_Orbit] = []
    for n, seed in seeds:
        orbit, _ = polish(sys, sys.to_balanced(seed), n, tol)
        if orbit is None or orbit.stability != "attracting" or not orbit.max_multiplier > 0:
            continue
        if any(o.n == orbit.n and float(np.abs(o.points - orbit.z).max(axis=1).min()) <= 1e-6 for o in tried):
            continue
        tried.append(orbit)
        lam, vecs = np.linalg.eig(orbit.jacobian)
        i = int(np.argmax(np.abs(lam)))
        dev = samples - orbit.z
        first = int(np.argmin(np.abs(dev[: orbit.n]).max(axis=1)))
        e = dev[first :: orbit.n]
        if e.shape[0] < 16:
            continue
        try:
            coord = np.abs(np.linalg.solve(vecs, e.T.astype(complex))[i])
        except np.linalg.LinAlgError:
            continue
        if not np.all(np.isfinite(coord)) or coord.min() <= 0:
            continue
        m = np.arange(coord.size, dtype=float)
        slope, icpt = np.polyfit(m, np.log(coord), 1)
        scatter = float(np.std(np.log(coord) - (slope * m + icpt)))
        fall = -slope * m[-1]
        rate = slope / orbit.n  # per forcing period
        if fall > SPIRAL_SIGMAS * scatter and rate <= SPIRAL_RATE_SHARE * math.log(orbit.max_multiplier) / orbit.n:
            return orbit
    return None
