"""The one registry of the figures the notebooks show: name, builder, the command's parameters, notebook, description.

``python -m qcsep figures`` (its ``--list``, ``--only`` and what it draws), the documentation and the
tests read :data:`REGISTRY`; a figure added here is drawn, listed and tested without another edit.
Builders are named, not imported: reading the table (``--list``, ``--help``) loads no matplotlib.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any


__all__ = ["FigureEntry", "REGISTRY", "PAPER", "DESIGN_HARMONIC", "entry"]

#: The harmonic road of the design chart (notebook 14): 10 mm ripples of 1 m wavelength, 30-80 km/h.
DESIGN_HARMONIC = dict(amplitude_mm=10.0, wavelength_m=1.0, speed_kmh=(30.0, 80.0))


def _sedan_on_a_washboard() -> dict[str, Any]:
    # The sedan preset in the real-car figure's units (N/mm), on notebook 10's road.
    from qcsep.dimensional import preset

    sedan = preset("sedan")
    return dict(
        ms_kg=sedan.ms,
        mu_kg=sedan.mu,
        ks_n_per_mm=sedan.ks / 1e3,
        kt_n_per_mm=sedan.kt / 1e3,
        cs_n_s_per_m=sedan.cs,
        amplitude_mm=20.0,
        wavelength_m=1.0,
        speed_kmh=60.0,
    )


def _low_damping(*names: str, **extra: Any) -> Callable[[], dict[str, Any]]:
    # The notebooks' low-damping demo car, read when the figure is built (qcsep.paper loads scipy).
    def params() -> dict[str, Any]:
        from qcsep.paper import LOW_DAMPING

        return {**{name: LOW_DAMPING[name] for name in names}, **extra}

    return params


@dataclass(frozen=True)
class FigureEntry:
    """One figure of the figures command.

    Attributes
    ----------
    name : str
        File-name stem and ``--only`` name.
    build : str
        The name of its public builder in :mod:`qcsep.plots` (returns a ``LiveFigure``).
    params : mapping or callable
        The builder's keywords as the command passes them (a callable returns them, for values read
        at build time).
    notebook : str
        The notebook(s) that show it, e.g. ``"04, 08"``.
    description : str
        One line for ``--list``.
    aspect : float or None
        Height / width in the paper style; None: the command's default 4.8 / 7.5.
    paper : bool
        One of the paper's Figs. 1-6 (``--only paper``).
    """

    name: str
    build: str
    params: Mapping[str, Any] | Callable[[], Mapping[str, Any]] = field(default_factory=dict)
    notebook: str = ""
    description: str = ""
    aspect: float | None = None
    paper: bool = False

    def figure(self, figsize: tuple[float, float], *, nonlinear: bool = True, talk: bool = False) -> Any:
        """Build the figure at ``figsize`` (16:9 as given for ``talk``; else the width at :attr:`aspect`).

        Parameters
        ----------
        figsize : (float, float)
            Inches.
        nonlinear : bool, default True
            False leaves the switching model's curve out of Fig. 2 (the command's ``--no-nonlinear``).
        talk : bool, default False
            Keep ``figsize`` as given (a slide) instead of the entry's aspect.

        Returns
        -------
        LiveFigure

        Examples
        --------
        >>> entry("fig3_stiffness_ratio").figure((6.0, 4.0)).name
        'fig3_stiffness_ratio'
        """
        params = dict(self.params() if callable(self.params) else self.params)
        if self.build == "frequency_response_figure":
            params["nonlinear"] = nonlinear
        size = figsize if talk or self.aspect is None else (figsize[0], figsize[0] * self.aspect)
        return self.builder(**params, figsize=size)

    @property
    def builder(self) -> Callable[..., Any]:
        """The builder itself (imports :mod:`qcsep.plots`)."""
        return getattr(importlib.import_module("qcsep.plots"), self.build)


#: Every figure the notebooks show, in the order the command writes them.
REGISTRY: tuple[FigureEntry, ...] = (
    FigureEntry("fig1_model", "model_figure", {}, "01", "Fig. 1: the quarter car in contact and in flight", 5.0 / 8.0, True),
    FigureEntry(
        "fig2_frequency_response",
        "frequency_response_figure",
        {"nonlinear_points": 121},
        "02",
        "Fig. 2: linear and nonlinear frequency response, S",
        paper=True,
    ),
    FigureEntry("fig3_stiffness_ratio", "stiffness_ratio_figure", {}, "03", "Fig. 3: a softer tire separates earlier (S1, S2)", paper=True),
    FigureEntry("fig4_separation_boundary", "separation_boundary_figure", {}, "04, 08", "Fig. 4: the separation boundary and P(3, 2)", paper=True),
    FigureEntry("fig5_two_branches", "two_branches_figure", {}, "05, 08", "Fig. 5: two branches at low damping, r1-r3", paper=True),
    FigureEntry("fig6_mass_ratio_series", "mass_ratio_series_figure", {}, "06", "Fig. 6: boundaries for five mass ratios", paper=True),
    FigureEntry("time_response_r4", "time_response_figure", {"r": 4.0}, "07", "time response of the Fig. 2 car at r = 4 (in contact)"),
    FigureEntry("time_response_r6", "time_response_figure", {"r": 6.0}, "07", "time response at r = 6 (flights)"),
    FigureEntry(
        "time_response_from_rest",
        "time_response_figure",
        {"r": 4.0, "initial": "rest", "periods": 6},
        "07",
        "time response from rest at r = 4 (the transient lifts off)",
    ),
    FigureEntry("real_car_sedan", "real_car_figure", _sedan_on_a_washboard, "10", "the sedan on a 20 mm, 1 m washboard road, in km/h", 8.0 / 7.5),
    FigureEntry("damping_invariant", "damping_invariant_figure", {"alpha": 9, "eps": 8}, "11", "damping-invariant points"),
    FigureEntry("high_frequency", "high_frequency_figure", {"alpha": 6, "eps": 4, "xi": 0.4}, "11", "why every car separates at high r"),
    FigureEntry("critical_damping", "critical_damping_figure", {"xi": 0.3}, "11", "critical damping xi_c(eps)"),
    FigureEntry(
        "two_way_spring", "two_way_spring_figure", {"alpha": 6, "eps": 4, "xi": 0.4, "r": 6.0}, "11", "a tire cannot pull: linear against unilateral"
    ),
    FigureEntry("hysteresis", "hysteresis_figure", _low_damping("alpha", "eps", "xi"), "11", "hysteresis: sweeping up and down (takes ~10 s)"),
    FigureEntry("bifurcation", "bifurcation_figure", _low_damping("alpha", "eps", "xi"), "11", "a bifurcation diagram at low damping (takes ~30 s)"),
    # A coarse atlas (10 x 20 cells) computed in this process: a process pool's start-up would cost more than it saves.
    FigureEntry(
        "atlas",
        "atlas_figure",
        _low_damping("eps", "xi", workers=1),
        "12",
        "the nonlinear separation atlas of (eps, xi) = (8, 0.08) over the linear boundary (takes ~10 s)",
        0.56,
    ),
    # As notebook 13 draws them (same roads: the profiles are seeded).
    FigureEntry(
        "lift_off_speed",
        "lift_off_speed_figure",
        {"car": "sedan", "classes": "BCDE", "length_m": 1000.0},
        "13",
        "share of time off an ISO 8608 road against speed, classes B-E, Gaussian and exact",
    ),
    FigureEntry(
        "road_drive",
        "road_drive_figure",
        {"car": "sedan", "road_class": "D", "speed_kmh": 100.0, "length_m": 5000.0, "seed": 1},
        "13",
        "the sedan on a class D road at 100 km/h: heights, tire force, lift-offs",
        6.0 / 7.5,
    ),
    # As notebook 14 draws it.
    FigureEntry(
        "design_chart",
        "design_chart_figure",
        {"car": "sedan", "road_class": "C", "speed_kmh": 100.0, "harmonic": DESIGN_HARMONIC},
        "14",
        "the designer's chart: comfort, lift-off and travel over (ks, cs) for the sedan, class C at 100 km/h",
        0.56,
    ),
    # As notebook 11 draws it.
    FigureEntry(
        "tyre_damping_boundary",
        "tyre_damping_boundary_figure",
        {"eps": 4.0, "xi": 0.4},
        "11",
        "tyre damping moves the separation boundary (eps = 4, xi = 0.4; tyre dampings of typical size, closed form)",
    ),
    # As notebook 15 draws them: the Fig. 2 car with each part of typical size alone (each under 2 s).
    FigureEntry(
        "parts_response",
        "parts_response_figure",
        {"r": 5.0},
        "15",
        "time response of the Fig. 2 car at r = 5 with a tyre damper, a bump stop, a rebound damper, each alone; every switch marked",
        0.8,
    ),
    FigureEntry(
        "parts_sweep",
        "parts_sweep_figure",
        {},
        "15",
        "flight fraction and least tyre force against r for the Fig. 2 car and each suspension part alone (switching model)",
        6.0 / 9.0,
    ),
)

#: The paper's Figs. 1-6 (``--only paper``), in order.
PAPER: tuple[str, ...] = tuple(e.name for e in REGISTRY if e.paper)


def entry(name: str) -> FigureEntry:
    """The entry called ``name``.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known ones).

    Examples
    --------
    >>> entry("atlas").notebook
    '12'
    """
    for e in REGISTRY:
        if e.name == name:
            return e
    raise ValueError(f"unknown figure {name!r}; known: {[e.name for e in REGISTRY]}")
