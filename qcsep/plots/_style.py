"""Look of every figure: the Okabe-Ito palette, zone colours, axis labels, parameter texts, legend handles."""

from __future__ import annotations

import matplotlib
import matplotlib.colors as mcolors
import numpy as np
from matplotlib.patches import Patch

from qcsep import linear

# Okabe & Ito (2008), the colour-blind safe qualitative palette.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
CONTACT_COLOR = OKABE_ITO["blue"]
SEPARATION_COLOR = OKABE_ITO["orange"]
SEPARATION_HATCH = "//"


def _tint(color: str, amount: float) -> tuple[float, float, float]:
    """``color`` mixed with white; opaque tints so overlapping zones never blend into a third colour."""
    rgb = np.array(mcolors.to_rgb(color))
    return tuple(1.0 - amount * (1.0 - rgb))


CONTACT_FILL = _tint(CONTACT_COLOR, 0.14)
SEPARATION_FILL = _tint(SEPARATION_COLOR, 0.28)
# Hatch lines take the edge colour: a mid orange, visible in grey scale yet quiet.
SEPARATION_EDGE = _tint(SEPARATION_COLOR, 0.75)

#: Default size of a figure in inches (page-wide; 1125 x 720 px at 150 dpi): every builder without an aspect of its own.
FIGSIZE = (7.5, 4.8)

R_LABEL = r"frequency ratio $r = \omega/\omega_s$ (angular frequencies)"
XT_LABEL = "relative tire displacement\n" r"$|X_t| = Y_0\,|X_t/Y_0|$ (static tire deflections)"
ALPHA_LABEL = r"stiffness ratio $\alpha = \omega_u/\omega_s$"
CONTACT_LABEL = "contact zone (tire presses on the road)"
SEPARATION_LABEL = "separation zone SZ (linear model invalid)"
THRESHOLD_LABEL = r"$y = 1$: tire force reaches zero"

# An undamped resonance gives |Xt| = inf; it is drawn as a value far above any axis.
_DRAW_CEILING = 1e6
_MAX_POINTS = linear.MAX_SEPARATION_POINTS
_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _fmt(x: float) -> str:
    return f"{x:.5f}"


def _params_text(**values: float) -> str:
    # Plain Unicode, not mathtext: texts that change on every slider step would be re-parsed each frame.
    symbols = {"alpha": "α", "alpha_ref": "α_ref", "eps": "ε", "xi": "ξ", "y0": "Y₀"}
    return ",  ".join(f"{symbols[k]} = {v:g}" for k, v in values.items())


def _zone_legend_handles() -> list[Patch]:
    return [
        Patch(facecolor=CONTACT_FILL, edgecolor=CONTACT_COLOR, label=CONTACT_LABEL),
        Patch(facecolor=SEPARATION_FILL, edgecolor=SEPARATION_EDGE, hatch=SEPARATION_HATCH, label=SEPARATION_LABEL),
    ]


_XI_LINE_STYLES = ("-", "--", "-.", ":", (0, (5, 1.5, 1, 1.5)), (0, (8, 2)), (0, (2, 1)), "-")


def _cividis(n: int) -> list:
    """n colours of the perceptually uniform, colour-blind safe 'cividis' map (dark = low)."""
    cmap = matplotlib.colormaps["cividis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, n)]
