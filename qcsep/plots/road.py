"""A real car on a random road (notebook 13): the risk of lift-off against speed, and one drive.

Both figures draw what :mod:`qcsep.road` computes (their ``_compute`` calls it and nothing
else): the linear (Gaussian) estimates from the dynamic load coefficient and the exact
switching response over an ISO 8608 profile.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter

from qcsep import road
from qcsep._validate import check_instance, check_integer, check_real, check_real_array
from qcsep.dimensional import KMH_PER_M_PER_S, PRESETS, QuarterCar, preset
from qcsep.plots.live_figure import LiveFigure
from qcsep.plots._style import FIGSIZE, CONTACT_COLOR, OKABE_ITO, SEPARATION_COLOR, SEPARATION_FILL

SPEED_LABEL = "driving speed $v$ (km/h)"
SHARE_LABEL = "share of time with the wheel off the road"
#: One colour per ISO class drawn (Okabe-Ito, colour-blind safe), in class order.
CLASS_COLORS = {
    "A": OKABE_ITO["sky_blue"],
    "B": OKABE_ITO["bluish_green"],
    "C": OKABE_ITO["blue"],
    "D": OKABE_ITO["orange"],
    "E": OKABE_ITO["vermillion"],
    "F": OKABE_ITO["reddish_purple"],
    "G": OKABE_ITO["black"],
    "H": OKABE_ITO["yellow"],
}
_SHARE_FLOOR = 1e-5  # the log axis starts here; an exact share of 0 is not drawn


def _checked_car(car) -> QuarterCar:
    if isinstance(car, str):
        return preset(car)
    return check_instance("car", car, QuarterCar, hint=f"a QuarterCar or a preset name ({', '.join(PRESETS)})")


def _checked_classes(classes) -> tuple[str, ...]:
    if isinstance(classes, str):
        classes = tuple(classes)
    classes = tuple(classes)
    if not classes:
        raise ValueError("classes must name at least one ISO 8608 class A-H; got none")
    for name in classes:
        road.iso8608_psd(road.N0, name)  # raises the class message for an unknown one
    return classes


# --------------------------------------------------------------------------- risk against speed


@dataclass(frozen=True)
class LiftOffSpeedData:
    car: QuarterCar
    speed_fine: np.ndarray  # km/h, for the linear curves
    gaussian: dict  # class -> Phi(-1 / DLC) over speed_fine
    exact: dict  # class -> qcsep.road.LiftOffComparison at the simulated speeds


class LiftOffSpeedFigure(LiveFigure):
    """Share of time off the road against speed for several ISO classes: Gaussian estimate and exact.

    ``update(car=, length_m=, seed=)``; see :func:`lift_off_speed_figure`.
    """

    name = "road_lift_off_speed"

    def __init__(self, car, classes, speeds_kmh, length_m, seed, *, figure=None, figsize=FIGSIZE):
        self.classes = _checked_classes(classes)
        self.speeds = _checked_speeds(speeds_kmh)
        super().__init__(dict(car=car, length_m=length_m, seed=seed), figure=figure, figsize=figsize)

    def _checked(self, params):
        return dict(
            car=_checked_car(params["car"]),
            length_m=check_real("length_m", params["length_m"], lower=0.0, inclusive=False, unit="m"),
            seed=check_integer("seed", params["seed"], 0),
        )

    def _compute(self, params) -> LiftOffSpeedData:
        car = params["car"]
        fine = np.linspace(self.speeds.min(), self.speeds.max(), 200)
        gaussian = {c: road.lift_off_probability(car, c, speed_kmh=fine) for c in self.classes}
        exact = {c: road.lift_off_monte_carlo(car, c, speed_kmh=self.speeds, length_m=params["length_m"], seed=params["seed"]) for c in self.classes}
        return LiftOffSpeedData(car, fine, gaussian, exact)

    def _build(self) -> None:
        ax = self.figure.subplots()
        ax.set_yscale("log")
        ax.set_xlim(float(self.speeds.min()), float(self.speeds.max()))
        ax.set_ylim(_SHARE_FLOOR, 1.0)
        ax.set_xlabel(SPEED_LABEL)
        ax.set_ylabel(SHARE_LABEL)
        ax.grid(True, which="major", color="0.9", lw=0.8)
        a = self.artists
        for c in self.classes:
            color = CLASS_COLORS[c]
            a[f"gaussian_{c}"] = ax.plot([], [], ls="--", lw=1.6, color=color)[0]
            a[f"exact_{c}"] = ax.plot([], [], ls="-", lw=1.2, marker="o", ms=4.5, color=color, label=f"class {c}")[0]
        a["title"] = ax.set_title("", fontsize=9.5)
        style = [
            Line2D([], [], ls="--", color="0.3", lw=1.6, label=r"linear, Gaussian $\Phi(-1/\mathrm{DLC})$"),
            Line2D([], [], ls="-", marker="o", ms=4.5, color="0.3", lw=1.2, label="exact switching (Monte Carlo)"),
        ]
        self._legend([a[f"exact_{c}"] for c in self.classes] + style, loc="lower right", fontsize=8)

    def _draw(self, data: LiftOffSpeedData) -> None:
        for c in self.classes:
            self.artists[f"gaussian_{c}"].set_data(data.speed_fine, np.maximum(data.gaussian[c], 0.1 * _SHARE_FLOOR))
            share = data.exact[c].exact_fraction
            self.artists[f"exact_{c}"].set_data(self.speeds, np.where(share > 0, share, np.nan))
            never = not np.any(share > 0)
            self.artists[f"exact_{c}"].set_label(f"class {c}" + (": never off the road (exact)" if never else ""))
        length_km = next(iter(data.exact.values())).length_m / 1e3
        self.artists["title"].set_text(f"{_car_name(data.car)}; exact: {length_km:g} km of random road per speed")

    def summary(self) -> str:
        lines = []
        for c, mc in self.data.exact.items():
            worst = int(np.argmax(mc.exact_fraction))
            lines.append(
                f"class {c}: at {mc.speed_kmh[worst]:g} km/h DLC = {mc.dlc[worst]:.3f}, Gaussian "
                f"{mc.gaussian_fraction[worst]:.4f}, exact {mc.exact_fraction[worst]:.4f}"
            )
        return "\n".join(lines)


def _checked_speeds(speeds_kmh) -> np.ndarray:
    speeds = np.atleast_1d(check_real_array("speeds_kmh", speeds_kmh, lower=0.0, inclusive=False, unit="km/h")).ravel()
    if speeds.size < 2:
        raise ValueError(f"speeds_kmh must hold at least 2 speeds; got {speeds.size}")
    return np.sort(speeds)


def _car_name(car: QuarterCar) -> str:
    name = next((n for n, c in PRESETS.items() if c == car), None)
    return f"{name} preset" if name else "custom quarter car"


def _car_title(car: QuarterCar) -> str:
    return f"{_car_name(car)} (ms {car.ms:g} kg, mu {car.mu:g} kg, ks {car.ks / 1e3:g} N/mm, kt {car.kt / 1e3:g} N/mm, cs {car.cs:g} N s/m)"


def lift_off_speed_figure(
    car="sedan",
    classes=("B", "C", "D", "E"),
    speeds_kmh=(20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0, 160.0),
    length_m: float = 1000.0,
    seed: int = 0,
    *,
    figure=None,
    figsize=FIGSIZE,
) -> LiftOffSpeedFigure:
    """Share of time with the wheel off the road against speed: linear estimate and exact simulation.

    Parameters
    ----------
    car : QuarterCar or str, default "sedan"
        The car, or a preset name of :data:`qcsep.PRESETS`.
    classes : sequence of str, default ("B", "C", "D", "E")
        ISO 8608 classes, one colour each.
    speeds_kmh : sequence of float
        Speeds of the exact simulations, km/h (at least 2); the linear curves span them.
    length_m : float, default 1000.0
        Road simulated at each speed (one profile per class, the same at every speed).
    seed : int, default 0
        Seed of the profiles.
    figure : matplotlib.figure.Figure, optional
    figsize : (float, float)

    Returns
    -------
    LiftOffSpeedFigure

    Examples
    --------
    >>> fig = lift_off_speed_figure(classes="DE", speeds_kmh=[40, 80, 120], length_m=300.0)
    >>> sorted(fig.data.exact)
    ['D', 'E']
    """
    return LiftOffSpeedFigure(car, classes, speeds_kmh, length_m, seed, figure=figure, figsize=figsize)


# --------------------------------------------------------------------------- one drive


@dataclass(frozen=True)
class RoadDriveData:
    car: QuarterCar
    road_class: str | None  # None: a given profile (RoadResponse.plot()), no ISO class, no linear estimates
    speed_kmh: float
    dlc: float | None
    gaussian: float | None
    rice_per_km: float | None
    response: road.RoadResponse
    window: tuple  # (x0, x1) in m, the stretch drawn
    x: np.ndarray  # m, inside the window
    road_mm: np.ndarray
    wheel_mm: np.ndarray
    force: np.ndarray  # tire force / static load
    flights: list  # (x_start, x_end) of every flight inside the window, m


class RoadDriveFigure(LiveFigure):
    """This car on this road: the road and the wheel over a stretch, the tire force, and the answers.

    ``update(car=, road_class=, speed_kmh=, seed=)``; see :func:`road_drive_figure`.
    """

    name = "road_drive"

    def __init__(self, car, road_class, speed_kmh, length_m, seed, window_m, *, figure=None, figsize=(7.5, 6.0), response=None):
        # A response computed already (RoadResponse.plot()) is drawn while the car and speed are its own.
        self._given = None if response is None else check_instance("response", response, road.RoadResponse)
        self.length_m = check_real("length_m", length_m, lower=0.0, inclusive=False, unit="m")
        self.window_m = check_real("window_m", window_m, lower=0.0, inclusive=False, upper=self.length_m, unit="m")
        super().__init__(dict(car=car, road_class=road_class, speed_kmh=speed_kmh, seed=seed), figure=figure, figsize=figsize)

    def _is_given(self, params) -> bool:
        given = self._given
        return given is not None and params["road_class"] is None and params["car"] == given.car and params["speed_kmh"] == given.speed_kmh

    @property
    def ax_road(self):
        """The axes of road and wheel heights."""
        return self.figure.axes[0]

    @property
    def ax_force(self):
        """The axes of the tire force."""
        return self.figure.axes[1]

    def _checked(self, params):
        road_class = params["road_class"]
        params = dict(
            car=_checked_car(params["car"]),
            road_class=road_class,
            speed_kmh=check_real("speed_kmh", params["speed_kmh"], lower=0.0, inclusive=False, unit="km/h"),
            seed=None if params["seed"] is None else check_integer("seed", params["seed"], 0),
        )
        if not self._is_given(params):
            # No class (a given road) for this car and speed: the class message asks for one.
            road.iso8608_psd(road.N0, road_class)  # the class message for an unknown class
            if params["seed"] is None:
                raise ValueError("seed must be an integer >= 0 to draw a new ISO 8608 road; got None")
        return params

    def _compute(self, params) -> RoadDriveData:
        car, road_class, speed_kmh = params["car"], params["road_class"], params["speed_kmh"]
        if self._is_given(params):
            response = self._given
            dlc = gaussian = rice = None
        else:
            profile = road.iso8608_profile(road_class, self.length_m, seed=params["seed"])
            response = road.simulate_road(car, profile, speed_kmh=speed_kmh)
            rice = float(road.lift_off_rate(car, road_class, speed_kmh=speed_kmh).per_km)
            dlc = float(road.dynamic_load_coefficient(car, road_class, speed_kmh=speed_kmh))
            gaussian = float(road.lift_off_probability(car, road_class, speed_kmh=speed_kmh))
        start = float(response.x_m[0])
        x0 = start + min(response.transient_s * speed_kmh / KMH_PER_M_PER_S, self.length_m - self.window_m)
        x1 = x0 + self.window_m
        inside = (response.x_m >= x0) & (response.x_m <= x1)
        static = (car.ms + car.mu) * car.g
        flights = []
        for a, b in response.flight_intervals_s:
            xa, xb = start + a * speed_kmh / KMH_PER_M_PER_S, start + b * speed_kmh / KMH_PER_M_PER_S
            if xb >= x0 and xa <= x1:
                flights.append((max(xa, x0), min(xb, x1)))
        return RoadDriveData(
            car,
            road_class,
            speed_kmh,
            dlc,
            gaussian,
            rice,
            response,
            (x0, x1),
            response.x_m[inside],
            1e3 * response.road_m[inside],
            1e3 * response.wheel_m[inside],
            response.tire_force_n[inside] / static,
            flights,
        )

    def _build(self) -> None:
        ax_r, ax_f = self.figure.subplots(2, 1, sharex=True, height_ratios=[1.0, 1.0])
        a = self.artists
        ax_r.set_ylabel("height (mm)")
        # The layout is frozen after the first draw: pad tick labels to a fixed width (figure
        # spaces are as wide as digits) so a rougher road's wider labels never hit the axis label.
        ax_r.yaxis.set_major_formatter(_FIXED_WIDTH)
        ax_f.yaxis.set_major_formatter(_FIXED_WIDTH)
        a["road"] = ax_r.plot([], [], color="0.35", lw=1.3, label="road $y$")[0]
        a["wheel"] = ax_r.plot([], [], color=CONTACT_COLOR, lw=1.3, label=r"wheel $x_u$ (from its static position)")[0]
        a["flights_road"] = PolyCollection([], facecolor=SEPARATION_FILL, edgecolor="none", zorder=0, label="wheel in the air")
        ax_r.add_collection(a["flights_road"])
        ax_r.legend(handles=[a["road"], a["wheel"], a["flights_road"]], loc="upper right", fontsize=8)
        ax_f.set_xlabel("distance along the road (m)")
        ax_f.set_ylabel("tire force / static load")
        a["flights_force"] = PolyCollection([], facecolor=SEPARATION_FILL, edgecolor="none", zorder=0)
        ax_f.add_collection(a["flights_force"])
        a["static"] = ax_f.axhline(1.0, color="0.5", lw=0.9, ls=":")
        a["zero"] = ax_f.axhline(0.0, color="k", lw=0.9)
        a["force"] = ax_f.plot([], [], color=CONTACT_COLOR, lw=1.2, label="tire force (0 in the air)")[0]
        a["flight_marks"] = ax_f.plot(
            [], [], ls="none", marker="v", ms=6, color=SEPARATION_COLOR, zorder=4, label="a flight (lift-off to touch-down)"
        )[0]
        ax_f.legend(handles=[a["force"], a["flight_marks"]], loc="upper right", fontsize=8)
        a["answer"] = ax_r.set_title("", fontsize=8.5, loc="left")

    def _draw(self, data: RoadDriveData) -> None:
        a = self.artists
        a["road"].set_data(data.x, data.road_mm)
        a["wheel"].set_data(data.x, data.wheel_mm)
        a["force"].set_data(data.x, data.force)
        x0, x1 = data.window
        for ax in (self.ax_road, self.ax_force):
            ax.set_xlim(x0, x1)
        lo = float(min(data.road_mm.min(), data.wheel_mm.min()))
        hi = float(max(data.road_mm.max(), data.wheel_mm.max()))
        pad = 0.08 * (hi - lo) + 1e-3
        self.ax_road.set_ylim(lo - pad, hi + pad)
        f_hi = max(2.0, 1.1 * float(data.force.max()))
        self.ax_force.set_ylim(-0.1, f_hi)
        a["flights_road"].set_verts([_bar(xa, xb, lo - pad, hi + pad) for xa, xb in data.flights])
        a["flights_force"].set_verts([_bar(xa, xb, -0.1, f_hi) for xa, xb in data.flights])
        mids = [0.5 * (xa + xb) for xa, xb in data.flights]
        a["flight_marks"].set_data(mids, [0.0] * len(mids))
        a["answer"].set_text(self.summary_line(data))

    @staticmethod
    def summary_line(data: RoadDriveData) -> str:
        r = data.response
        if data.road_class is None:
            return (
                f"{_car_name(data.car)}, the road given, {data.speed_kmh:g} km/h\n"
                f"off the road (exact) {100 * r.flight_fraction:.2f} %;  lift-offs per km (exact) {r.lift_offs_per_km:.1f}"
            )
        return (
            f"{_car_name(data.car)}, ISO 8608 class {data.road_class}, {data.speed_kmh:g} km/h: DLC = {data.dlc:.3f}\n"
            f"off the road: Gaussian {100 * data.gaussian:.2f} %, exact {100 * r.flight_fraction:.2f} %;  "
            f"lift-offs per km: Rice {data.rice_per_km:.1f}, exact {r.lift_offs_per_km:.1f}"
        )

    def summary(self) -> str:
        d, r = self.data, self.data.response
        km = r.duration_s * d.speed_kmh / KMH_PER_M_PER_S / 1e3
        air = f"mean airtime {1e3 * r.airtimes_s.mean():.1f} ms" if r.airtimes_s.size else "no flight"
        if d.road_class is None:
            return (
                f"{_car_title(d.car)}\nthe road given, at {d.speed_kmh:g} km/h over {km:.2f} km\n"
                f"share of time off the road (exact) {r.flight_fraction:.4f}\n"
                f"lift-offs per km (exact) {r.lift_offs_per_km:.1f} ({r.lift_offs} lift-offs, {air})"
            )
        return (
            f"{_car_title(d.car)}\nISO 8608 class {d.road_class} at {d.speed_kmh:g} km/h over {km:.2f} km: "
            f"DLC = {d.dlc:.3f}\nshare of time off the road: Gaussian {d.gaussian:.4f}, exact {r.flight_fraction:.4f}\n"
            f"lift-offs per km: Rice {d.rice_per_km:.1f}, exact {r.lift_offs_per_km:.1f} ({r.lift_offs} lift-offs, {air})"
        )


_FIXED_WIDTH = FuncFormatter(lambda value, _: f"{value:g}".replace("-", "\u2212").rjust(5, "\u2007"))


def _bar(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def road_drive_figure(
    car="sedan",
    road_class: str = "D",
    speed_kmh: float = 100.0,
    length_m: float = 2000.0,
    seed: int = 0,
    window_m: float = 60.0,
    *,
    figure=None,
    figsize=(7.5, 6.0),
    response=None,
) -> RoadDriveFigure:
    """This car on this road: heights and tire force over a stretch, and the linear and exact answers.

    The exact switching response (:func:`qcsep.simulate_road`) over ``length_m`` of a random
    ISO 8608 profile gives the statistics in the title; the axes show ``window_m`` of it, right
    after the start-up transient, with the wheel's flights shaded.

    Parameters
    ----------
    car : QuarterCar or str, default "sedan"
        The car, or a preset name of :data:`qcsep.PRESETS`.
    road_class : str, default "D"
        ISO 8608 class ``"A"``-``"H"``.
    speed_kmh : float, default 100.0
        Driving speed in km/h, > 0 (at least what 5 cm road samples allow, see
        :func:`qcsep.simulate_road`).
    length_m : float, default 2000.0
        Road simulated, m.
    seed : int, default 0
        Seed of the profile.
    window_m : float, default 60.0
        Stretch drawn, m (at most ``length_m``).
    figure : matplotlib.figure.Figure, optional
    figsize : (float, float)
    response : RoadResponse, optional
        A computed :func:`qcsep.simulate_road` of this car at this speed, drawn while ``road_class``
        is None (``RoadResponse.plot()`` passes it); a class or another car or speed simulates anew.

    Returns
    -------
    RoadDriveFigure

    Examples
    --------
    >>> fig = road_drive_figure(road_class="E", speed_kmh=80.0, length_m=300.0)
    >>> fig.data.response.lift_offs > 0
    True
    >>> fig.update(road_class="B").data.response.lift_offs
    0
    """
    return RoadDriveFigure(car, road_class, speed_kmh, length_m, seed, window_m, figure=figure, figsize=figsize, response=response)
