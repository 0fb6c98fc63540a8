"""ISO 2631-1 frequency weighting of whole-body vibration and the standard's comfort reactions.

The weighting W_k (vertical, seated, standing or recumbent under the pelvis) is the product of
three analogue filters of ISO 2631-1:1997, Annex A, in the Laplace variable s = 2 pi i f:

* **band limiting**, a second-order Butterworth high pass at f1 = 0.4 Hz times a low pass at
  f2 = 100 Hz (Q = 1/sqrt(2)):
  ``H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)``, ``H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)``;
* **acceleration-velocity transition** (proportional to acceleration below f3 = f4 = 12.5 Hz, to
  velocity above): ``H_t = (s + w3) w4^2 / ((s^2 + w4 s / Q4 + w4^2) w3)`` with Q4 = 0.63;
* **upward step** between f5 = 2.37 Hz and f6 = 3.35 Hz (Q5 = Q6 = 0.91):
  ``H_s = (s^2 + w5 s / Q5 + w5^2) / (s^2 + w6 s / Q6 + w6^2)``: (f5/f6)^2 = 0.5 below, 1 above.

Written with this gain of the step the product reproduces the standard's Table 3 (W_k from 0.1 to
400 Hz) to its three printed digits; a factor (w6/w5)^2 on ``H_s`` (seen in some transcriptions)
would double every entry.

The comfort reactions of Annex C (public transport; the ranges overlap on purpose):

=============================  ========================
weighted r.m.s. a_w (m/s^2)    reaction
=============================  ========================
< 0.315                        not uncomfortable
0.315 - 0.63                   a little uncomfortable
0.5 - 1                        fairly uncomfortable
0.8 - 1.6                      uncomfortable
1.25 - 2.5                     very uncomfortable
> 2                            extremely uncomfortable
=============================  ========================
"""

from __future__ import annotations

import math

import numpy as np

from qcsep._validate import check_real_array

__all__ = ["WK_PARAMETERS", "COMFORT_REACTIONS", "iso2631_weighting", "comfort_label"]

#: ISO 2631-1 Table A.2, weighting W_k: corner frequencies (Hz) and quality factors.
WK_PARAMETERS = {"f1": 0.4, "f2": 100.0, "Q1": 1.0 / math.sqrt(2.0), "f3": 12.5, "f4": 12.5, "Q4": 0.63,
                 "f5": 2.37, "Q5": 0.91, "f6": 3.35, "Q6": 0.91}
_CURVES = {"Wk": WK_PARAMETERS}

#: ISO 2631-1 Annex C: (reaction, lower a_w, upper a_w) in m/s^2; neighbouring ranges overlap.
COMFORT_REACTIONS: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)


def _filter_response(s: np.ndarray, p: dict) -> np.ndarray:
    w1, w2, w3, w4, w5, w6 = (2.0 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4", "f5", "f6"))
    q1 = q2 = p["Q1"]
    high_pass = s**2 / (s**2 + w1 * s / q1 + w1**2)
    low_pass = w2**2 / (s**2 + w2 * s / q2 + w2**2)
    transition = (s + w3) * w4**2 / ((s**2 + w4 * s / p["Q4"] + w4**2) * w3)
    step = (s**2 + w5 * s / p["Q5"] + w5**2) / (s**2 + w6 * s / p["Q6"] + w6**2)
    return high_pass * low_pass * transition * step


def iso2631_weighting(f_hz, curve: str = "Wk", *, complex_response: bool = False) -> np.ndarray:
    """The ISO 2631-1 frequency weighting factor |W(f)| (dimensionless) of whole-body vibration.

    Parameters
    ----------
    f_hz : float or array_like
        Frequency in Hz, >= 0.
    curve : {"Wk"}
        The weighting: ``"Wk"``, vertical whole-body vibration (z axis) for comfort and health.
    complex_response : bool, default False
        Return the complex frequency response H(2 pi i f) (for filtering) instead of its modulus.

    Returns
    -------
    numpy.ndarray
        The weighting factor (or the complex response), with the shape of ``f_hz``.

    Examples
    --------
    >>> iso2631_weighting([1.0, 5.0, 16.0]).round(3)  # ISO 2631-1 Table 3: 0.482, 1.039, 0.768
    array([0.482, 1.039, 0.769])
    >>> iso2631_weighting(1.0, curve="Wd")
    Traceback (most recent call last):
    ...
    ValueError: curve must be one of ['Wk']; got 'Wd'
    """
    if curve not in _CURVES:
        raise ValueError(f"curve must be one of {sorted(_CURVES)}; got {curve!r}")
    f = check_real_array("f_hz", f_hz, lower=0.0, unit="Hz")
    response = _filter_response(2j * math.pi * f, _CURVES[curve])
    return response if complex_response else np.abs(response)


def comfort_label(a_w) -> str | np.ndarray:
    """The likely comfort reaction to a weighted r.m.s. acceleration (ISO 2631-1, Annex C).

    The standard's ranges overlap; a value in two ranges gets both names, joined by " to ".

    Parameters
    ----------
    a_w : float or array_like
        Frequency-weighted r.m.s. acceleration in m/s^2, >= 0.

    Returns
    -------
    str or numpy.ndarray of str
        A string for a scalar, else an array of strings of the shape of ``a_w``.

    Examples
    --------
    >>> comfort_label(0.2)
    'not uncomfortable'
    >>> comfort_label(0.55)
    'a little uncomfortable to fairly uncomfortable'
    >>> comfort_label([0.9, 3.0]).tolist()
    ['fairly uncomfortable to uncomfortable', 'extremely uncomfortable']
    >>> comfort_label(-1)
    Traceback (most recent call last):
    ...
    ValueError: a_w must be a finite real number >= 0 (m/s^2); got -1.0 (1 invalid entry)
    """
    a = check_real_array("a_w", a_w, lower=0.0, unit="m/s^2")

    def label(x: float) -> str:
        # Boundaries belong to the upper range ("less than 0.315" is not uncomfortable).
        names = [name for name, lo, hi in COMFORT_REACTIONS if lo <= x < hi]
        return " to ".join(names)

    if a.ndim == 0:
        return label(float(a))
    return np.array([label(float(x)) for x in a.ravel()], dtype=object).reshape(a.shape).astype(str)
