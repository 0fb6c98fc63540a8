"""A real car on a washboard road (notebook 10): the answer in km/h and the car on the (r, alpha) map."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from qcsep import linear
from qcsep._validate import check_integer, check_real
from qcsep.dimensional import QuarterCar, Scales, frequency_ratio, road_speed_kmh
from qcsep.linear import SpeedInterval, speed_intervals
from qcsep.plots._artists import _band_polygons, _boundary_line, _contact_background, _separation_collection, _set_texts, _text_pool
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots._style import (
    _DRAW_CEILING,
    _MAX_POINTS,
    ALPHA_LABEL,
    CONTACT_COLOR,
    OKABE_ITO,
    R_LABEL,
    THRESHOLD_LABEL,
    _params_text,
    _zone_legend_handles,
)
from qcsep.plots.boundary import _band_with_edges
from qcsep.suspension import Suspension

#: The real-car figure's parameters, their units and what they are.
REAL_CAR_UNITS = {
    "ms_kg": ("kg", "sprung mass (the body's share on this wheel)"),
    "mu_kg": ("kg", "unsprung mass (wheel, tire, brake, part of the suspension)"),
    "ks_n_per_mm": ("N/mm", "suspension stiffness at the wheel (wheel rate)"),
    "kt_n_per_mm": ("N/mm", "tire vertical stiffness"),
    "cs_n_s_per_m": ("N s/m", "suspension damping at the wheel"),
    "amplitude_mm": ("mm", "road amplitude y0 (half the peak-to-peak height)"),
    "wavelength_m": ("m", "road wavelength lambda"),
    "speed_kmh": ("km/h", "driving speed"),
}
SPEED_LABEL = "driving speed $v$ (km/h)"


@dataclass(frozen=True)
class RealCarData:
    params: dict  # in the figure's units (REAL_CAR_UNITS)
    quarter_car: QuarterCar
    car: Suspension  # nondimensional, y0 of this road
    scales: Scales
    kmh_per_r: float
    r_max: float  # r at speed_max
    speeds: np.ndarray  # every separation speed, km/h
    intervals: list  # SpeedInterval from 0 to inf
    xt: np.ndarray  # y0 |Xt/Y0| over the speed grid (capped for drawing)
    r_car: float  # r at the chosen speed
    xt_car: float
    separated: bool
    band: tuple  # (r, low, high) of the map
    points: np.ndarray  # separation points on the map's r axis
    alpha_max: float


class RealCarFigure(LiveFigure):
    """A dimensional car on a sinusoidal road: |Xt| against speed, and the car on the (r, alpha) map.

    ``update(ms_kg=, mu_kg=, ks_n_per_mm=, kt_n_per_mm=, cs_n_s_per_m=, amplitude_mm=, wavelength_m=, speed_kmh=)``; the parameters are those
    of :func:`real_car_figure`.
    """

    number = 0
    name = "real_car"

    def __init__(
        self,
        ms_kg,
        mu_kg,
        ks_n_per_mm,
        kt_n_per_mm,
        cs_n_s_per_m,
        amplitude_mm,
        wavelength_m,
        speed_kmh,
        *,
        speed_max=250.0,
        n_points=801,
        figure=None,
        figsize=(7.5, 8.0),
    ):
        self.speed_max = check_real("speed_max", speed_max, lower=0.0, inclusive=False, unit="km/h")
        self.n_points = check_integer("n_points", n_points, 2)
        params = dict(
            ms_kg=ms_kg,
            mu_kg=mu_kg,
            ks_n_per_mm=ks_n_per_mm,
            kt_n_per_mm=kt_n_per_mm,
            cs_n_s_per_m=cs_n_s_per_m,
            amplitude_mm=amplitude_mm,
            wavelength_m=wavelength_m,
            speed_kmh=speed_kmh,
        )
        super().__init__(params, figure=figure, figsize=figsize)

    @property
    def ax_speed(self):
        """The axes of |Xt| against speed."""
        return self.figure.axes[0]

    @property
    def ax_map(self):
        """The axes of the (r, alpha) map."""
        return self.figure.axes[1]

    def _checked(self, params):
        out = {}
        for key, (unit, _) in REAL_CAR_UNITS.items():
            out[key] = check_real(key, params[key], lower=0.0, inclusive=key in ("cs_n_s_per_m", "speed_kmh"), unit=unit)
        # Building the car checks that it is physical (a unit slip gives a clear message).
        _quarter_car(out)
        return out

    def _compute(self, params) -> RealCarData:
        qc = _quarter_car(params)
        car, scales = qc.nondimensional(amplitude_mm=params["amplitude_mm"]), qc.scales
        lam = params["wavelength_m"]
        kmh_per_r = float(road_speed_kmh(1.0, lam, scales=scales))
        r_max = float(frequency_ratio(self.speed_max, lam, scales=scales))
        intervals = speed_intervals(qc, lam, amplitude_mm=params["amplitude_mm"])
        speeds = np.array([iv.v_start for iv in intervals[1:]])
        v = np.linspace(0.0, self.speed_max, self.n_points)
        xt = np.minimum(car.y0 * linear.relative_amplitude(car, v / kmh_per_r), _DRAW_CEILING)
        r_car = float(frequency_ratio(params["speed_kmh"], lam, scales=scales))
        xt_car = float(car.y0 * linear.relative_amplitude(car, r_car))
        separated = bool(linear.is_separated(r_car, car.alpha, eps=car.eps, xi=car.xi, y0=car.y0))
        points = linear.separation_points(car)
        band = _band_with_edges(np.linspace(0.0, r_max, self.n_points), car.eps, car.xi, car.y0)
        return RealCarData(
            dict(params),
            qc,
            car,
            scales,
            kmh_per_r,
            r_max,
            speeds,
            intervals,
            xt,
            r_car,
            xt_car,
            separated,
            band,
            points[points <= r_max],
            max(10.0, 1.35 * car.alpha),
        )

    # --- queries
    def quarter_car(self) -> QuarterCar:
        """The current :class:`qcsep.QuarterCar` (SI units)."""
        return self.data.quarter_car

    def suspension(self) -> Suspension:
        """The nondimensional car on this road (its y0 = amplitude / static tire deflection)."""
        return self.data.car

    def separation_speeds(self) -> np.ndarray:
        """Speeds (km/h) where the wheel starts or stops separating (:func:`qcsep.separation_speeds`)."""
        return self.data.speeds

    def speed_intervals(self) -> list[SpeedInterval]:
        """0 km/h to infinity split at the separation speeds, each with its contact state (eq. 5)."""
        return self.data.intervals

    def verdict(self) -> tuple[float, float, bool]:
        """(r, |Xt|, separated) of the car at the chosen speed, from eq. (5)."""
        return self.data.r_car, self.data.xt_car, self.data.separated

    def summary(self) -> str:
        p = self.data.params
        speeds = self.separation_speeds()
        head = f"road λ = {p['wavelength_m']:g} m, amplitude {p['amplitude_mm']:g} mm: "
        if speeds.size == 0:
            head += "the wheel never leaves the road (linear model, eq. 5)"
        else:
            head += "separation speeds " + ", ".join(f"{s:.1f}" for s in speeds) + " km/h"
        lines = [head, *(str(iv) for iv in self.speed_intervals())]
        r, xt, separated = self.verdict()
        lines.append(f"at {p['speed_kmh']:g} km/h: r = {r:.4f}, |Xt| = {xt:.4f} -> " + ("wheel leaves the road" if separated else "in contact"))
        return "\n".join(lines)

    # --- drawing
    def _build(self) -> None:
        fig = self.figure
        ax_v, ax_m = fig.subplots(2, 1, height_ratios=[1.0, 1.15])
        a = self.artists
        # Top: the linear |Xt| over speed, with the contact state of every speed interval.
        ax_v.set_xlim(0.0, self.speed_max)
        ax_v.set_xlabel(SPEED_LABEL)
        ax_v.set_ylabel("relative tire displacement $|X_t|$\n(static tire deflections)")
        a["speed_contact"] = _contact_background(ax_v)
        a["speed_separation"] = _separation_collection(ax_v, transform=ax_v.get_xaxis_transform())
        a["threshold"] = ax_v.axhline(1.0, color="k", lw=1.0, ls="--", zorder=2, label=THRESHOLD_LABEL)
        a["response"] = ax_v.plot([], [], color=CONTACT_COLOR, lw=2.0, zorder=3, label=r"linear $|X_t| = Y_0 |X_t/Y_0|$ (eq. 5)")[0]
        a["speed_marker"] = ax_v.axvline(self.params["speed_kmh"], color=OKABE_ITO["bluish_green"], lw=1.6, zorder=4, label="chosen speed")
        a["speed_points"] = ax_v.plot([], [], "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=5, label="separation speeds")[0]
        a["speed_labels"] = _text_pool(
            ax_v,
            _MAX_POINTS,
            fontsize=8.5,
            ha="center",
            va="bottom",
            zorder=6,
            bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
        )
        self._legend([a["response"], a["threshold"], a["speed_marker"], a["speed_points"], *_zone_legend_handles()], loc="upper right", fontsize=7.5)
        # Bottom: the separation map of this car's eps, xi and Y0, with the car's line and the car at its speed.
        ax_m.set_xlabel(R_LABEL)
        ax_m.set_ylabel(ALPHA_LABEL)
        a["map_contact"] = _contact_background(ax_m)
        a["map_separation"] = _separation_collection(ax_m)
        a["boundary"] = ax_m.plot([], [], "k-", lw=1.8, zorder=3, label="separation boundary (eq. 5, this road)")[0]
        a["car_line"] = ax_m.plot(
            [], [], color=OKABE_ITO["bluish_green"], lw=1.4, zorder=3.5, label=rf"this car's $\alpha$, 0 to {self.speed_max:g} km/h"
        )[0]
        a["map_points"] = ax_m.plot([], [], "o", ms=6, mfc="white", mec="k", mew=1.4, zorder=5, label="separation points")[0]
        a["car"] = ax_m.plot([], [], "D", ms=8, mfc=OKABE_ITO["bluish_green"], mec="k", zorder=6, label="the car at the chosen speed")[0]
        ax_m.legend(handles=[a["boundary"], a["car_line"], a["map_points"], a["car"]], loc="upper left", fontsize=7.5, framealpha=0.92)
        # Top axis of the map in km/h; the conversion reads the current road and car at draw time.
        self._kmh_per_r = 1.0
        top = ax_m.secondary_xaxis("top", functions=(lambda r: r * self._kmh_per_r, lambda v: v / self._kmh_per_r))
        top.set_xlabel("driving speed (km/h) on this road", fontsize=9)

    def _draw(self, d: RealCarData) -> None:
        a, p, car = self.artists, d.params, d.car
        self._kmh_per_r = d.kmh_per_r
        # Top: |Xt| over speed.
        v = np.linspace(0.0, self.speed_max, self.n_points)
        a["response"].set_data(v, d.xt)
        ax_v = self.ax_speed
        finite_top = float(np.max(d.xt[np.isfinite(d.xt)])) if np.isfinite(d.xt).any() else 2.0
        ax_v.set_ylim(0.0, max(1.6, min(1.15 * finite_top, 6.0)))
        a["speed_separation"].set_verts(
            [
                np.array([[iv.v_start, 0.0], [min(iv.v_end, self.speed_max), 0.0], [min(iv.v_end, self.speed_max), 1.0], [iv.v_start, 1.0]])
                for iv in d.intervals
                if iv.separated and iv.v_start < self.speed_max
            ]
        )
        shown = d.speeds[d.speeds <= self.speed_max]
        a["speed_marker"].set_xdata([p["speed_kmh"], p["speed_kmh"]])
        a["speed_points"].set_data(shown, np.ones_like(shown))
        # Alternately above and below the line, so labels of close speeds do not collide.
        y_top = ax_v.get_ylim()[1]
        _set_texts(a["speed_labels"], [(s, 1.0 + (0.04 if k % 2 == 0 else -0.11) * y_top, f"{s:.1f}") for k, s in enumerate(shown)])
        ax_v.set_title(
            f"road λ = {p['wavelength_m']:g} m, amplitude {p['amplitude_mm']:g} mm (Y₀ = {car.y0:.3f}): at {p['speed_kmh']:g} km/h "
            + ("the wheel LEAVES the road" if d.separated else "the wheel stays on the road"),
            fontsize=9.5,
        )
        # Bottom: the map for this eps, xi and Y0.
        ax_m = self.ax_map
        ax_m.set_xlim(0.0, d.r_max)
        ax_m.set_ylim(0.0, d.alpha_max)
        a["map_separation"].set_verts(_band_polygons(*d.band, d.alpha_max * 1.05))
        a["boundary"].set_data(*_boundary_line(*d.band, d.alpha_max))
        a["car_line"].set_data([0.0, d.r_max], [car.alpha, car.alpha])
        a["map_points"].set_data(d.points, np.full_like(d.points, car.alpha))
        a["car"].set_data([d.r_car], [car.alpha])
        ax_m.set_title(
            "separation map: "
            + _params_text(alpha=car.alpha, eps=car.eps, xi=car.xi, y0=car.y0)
            + f";  ωs = {d.scales.omega_s:.3f} rad/s, δ = {d.scales.delta_mm:.2f} mm",
            fontsize=9.5,
        )


def _quarter_car(params) -> QuarterCar:
    # The figure takes stiffnesses in N/mm, as on a spec sheet; QuarterCar takes SI units.
    return QuarterCar(
        ms=params["ms_kg"], mu=params["mu_kg"], ks=1e3 * params["ks_n_per_mm"], kt=1e3 * params["kt_n_per_mm"], cs=params["cs_n_s_per_m"]
    )


def real_car_figure(
    ms_kg: float = 400.0,
    mu_kg: float = 50.0,
    ks_n_per_mm: float = 25.6,
    kt_n_per_mm: float = 200.0,
    cs_n_s_per_m: float = 1920.0,
    amplitude_mm: float = 20.0,
    wavelength_m: float = 1.0,
    speed_kmh: float = 60.0,
    *,
    speed_max: float = 250.0,
    n_points: int = 801,
    figure: Figure | None = None,
    figsize=(7.5, 8.0),
) -> RealCarFigure:
    """A real car on a sinusoidal (washboard) road: at what speeds does the wheel lose contact?

    Top: the linear relative tire displacement |Xt| = Y0 |Xt/Y0| (eq. 5) against driving
    speed, the line y = 1, the separation speeds and the shaded speed intervals in which the
    wheel leaves the road. Bottom: the separation map in the (r, alpha) plane for the car's
    eps, xi and the road's Y0, the car's horizontal line from 0 to ``speed_max`` and the car
    at the chosen speed; the top axis of the map is in km/h. The speed of frequency ratio r
    is v = r omega_s lambda / (2 pi).

    Parameters
    ----------
    ms_kg, mu_kg : float
        Sprung and unsprung mass, kg (default: the "sedan" preset).
    ks_n_per_mm, kt_n_per_mm : float
        Suspension and tire stiffness, **N/mm** (as on a spec sheet; 25.6 N/mm = 25 600 N/m).
    cs_n_s_per_m : float
        Suspension damping, N s/m.
    amplitude_mm : float
        Road amplitude y0 in mm (half the peak-to-peak height).
    wavelength_m : float
        Road wavelength lambda in m.
    speed_kmh : float
        The chosen driving speed, km/h.
    speed_max : float, default 250
        The plotted range of speeds, km/h, > 0.
    n_points : int, default 801
        Points of the speed axis and of the map's r axis.
    figure, figsize
        As for :func:`frequency_response_figure`.

    Returns
    -------
    RealCarFigure
        ``update(ms_kg=, mu_kg=, ks_n_per_mm=, kt_n_per_mm=, cs_n_s_per_m=, amplitude_mm=, wavelength_m=, speed_kmh=)``;
        ``separation_speeds()``, ``speed_intervals()``, ``verdict()``, ``summary()``.

    Examples
    --------
    >>> fig = real_car_figure()  # the sedan, lambda = 1 m, y0 = 20 mm
    >>> fig.separation_speeds().round(1)
    array([ 28.8, 116.5])
    >>> print(fig.summary())  # doctest: +NORMALIZE_WHITESPACE
    road λ = 1 m, amplitude 20 mm: separation speeds 28.8, 116.5 km/h
        0.0 to    28.8 km/h: in contact
       28.8 to   116.5 km/h: wheel leaves the road
    above   116.5 km/h          : in contact
    at 60 km/h: r = 13.0900, |Xt| = 1.3259 -> wheel leaves the road
    """
    return RealCarFigure(
        ms_kg,
        mu_kg,
        ks_n_per_mm,
        kt_n_per_mm,
        cs_n_s_per_m,
        amplitude_mm,
        wavelength_m,
        speed_kmh,
        speed_max=speed_max,
        n_points=n_points,
        figure=figure,
        figsize=figsize,
    )
