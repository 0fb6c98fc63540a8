"""Tests of qcsep.road: ISO 8608 roads, linear dynamic load, exact switching response.

Reference values come from independent paths written here: the ISO 8608 table typed in, a Welch
estimate of a generated profile's PSD, a spectral integration (scipy quad) of the 2-DOF transfer
function from a complex 2x2 solve in SI units, and scipy's solve_ivp with switch events on the
linearly interpolated road.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
import scipy.stats

import qcsep
from qcsep.road import RoadProfile, dynamic_load_coefficient, iso8608_profile, iso8608_psd, lift_off_probability, lift_off_rate, simulate_road

# ISO 8608, Table 1: geometric mean of Gd(n0) per class, in 1e-6 m^3, n0 = 0.1 cycles/m.
ISO_TABLE = {"A": 16, "B": 64, "C": 256, "D": 1024, "E": 4096, "F": 16384, "G": 65536, "H": 262144}


# --------------------------------------------------------------------------- ISO 8608 roads


@pytest.mark.parametrize("waviness", [2.0, 2.5])
def test_psd_is_the_iso_law(waviness):
    n = np.array([0.011, 0.05, 0.1, 0.5, 1.0, 2.83])
    for name, gd0 in ISO_TABLE.items():
        expected = gd0 * 1e-6 * (n / 0.1) ** (-waviness)
        np.testing.assert_allclose(iso8608_psd(n, name, waviness=waviness), expected, rtol=1e-13)


def test_class_c_profile_has_the_law_psd_in_every_octave_band():
    dx = 0.05
    road = iso8608_profile("C", length_m=4000.0, dx_m=dx, seed=2024)
    assert road.length_m == pytest.approx(4000.0)
    n, psd = scipy.signal.welch(road.height_m[:-1], fs=1.0 / dx, nperseg=2**14)
    law = 256e-6 * (np.maximum(n, 1e-12) / 0.1) ** -2.0
    edges = 0.02 * 2.0 ** np.arange(8)  # 0.02, 0.04, ..., 2.56 cycles/m
    for lo, hi in zip(edges[:-1], edges[1:]):
        band = (n >= lo) & (n < hi)
        assert band.sum() >= 10
        ratio = psd[band].mean() / law[band].mean()
        assert 0.7 <= ratio <= 1.3, f"octave {lo:g}-{hi:g} cycles/m: Welch / law = {ratio:.3f}"


def test_same_seed_same_profile_and_another_seed_another():
    a = iso8608_profile("D", length_m=300.0, seed=5)
    b = iso8608_profile("D", length_m=300.0, seed=5)
    c = iso8608_profile("D", length_m=300.0, seed=6)
    np.testing.assert_array_equal(a.height_m, b.height_m)
    np.testing.assert_array_equal(a.x_m, b.x_m)
    assert np.abs(a.height_m - c.height_m).max() > 1e-3


# --------------------------------------------------------------------------- linear statistics


def _force_transfer(car: qcsep.QuarterCar, omega: float) -> complex:
    """Tire force per road height, N/m, of the in-contact 2-DOF car (complex 2x2 solve, SI)."""
    ms, mu, ks, kt, cs = car.ms, car.mu, car.ks, car.kt, car.cs
    c = 1j * omega * cs
    a = np.array([[-ms * omega**2 + c + ks, -(c + ks)], [-(c + ks), -mu * omega**2 + c + ks + kt]])
    xs, xu = np.linalg.solve(a, np.array([0.0, kt]))  # response to y = 1
    return kt * (1.0 - xu)


def _reference_moments(car, gd0, speed_kmh, waviness=2.0):
    """sigma(F) and sigma(dF/dt) in N by quad over log n, the band 0.011-2.83 cycles/m."""
    v = speed_kmh / 3.6
    # Break points at the undamped natural frequencies (generalised eigenproblem K x = w^2 M x).
    k = np.array([[car.ks, -car.ks], [-car.ks, car.ks + car.kt]])
    m = np.diag([car.ms, car.mu])
    omegas = np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real)
    pts = [math.log(w / (2 * math.pi * v)) for w in omegas if 0.011 < w / (2 * math.pi * v) < 2.83]

    def f(log_n, power):
        n = math.exp(log_n)
        omega = 2 * math.pi * v * n
        return omega**power * abs(_force_transfer(car, omega)) ** 2 * gd0 * (n / 0.1) ** (-waviness) * n

    out = []
    for power in (0, 2):
        val, _ = scipy.integrate.quad(f, math.log(0.011), math.log(2.83), args=(power,), points=pts, limit=400, epsabs=0.0, epsrel=1e-10)
        out.append(math.sqrt(val))
    return out


@pytest.mark.parametrize(
    "car_name, road_class, speed", [("sedan", "C", 100.0), ("compact", "B", 30.0), ("truck_axle", "D", 80.0), ("race_car", "A", 200.0)]
)
def test_dlc_and_gaussian_probability_match_an_independent_spectral_integration(car_name, road_class, speed):
    car = qcsep.preset(car_name)
    static = (car.ms + car.mu) * car.g
    sigma_f, sigma_fdot = _reference_moments(car, ISO_TABLE[road_class] * 1e-6, speed)
    dlc_ref = sigma_f / static
    dlc = float(dynamic_load_coefficient(car, road_class, speed_kmh=speed))
    assert dlc == pytest.approx(dlc_ref, rel=0.01)
    # The Gaussian probability follows: inside what a 1 % DLC error allows.
    p = float(lift_off_probability(car, road_class, speed_kmh=speed))
    p_lo, p_hi = scipy.stats.norm.cdf(-1.0 / (0.99 * dlc_ref)), scipy.stats.norm.cdf(-1.0 / (1.01 * dlc_ref))
    assert p_lo <= p <= p_hi
    # Rice: (sigma_F' / sigma_F) exp(-1 / (2 DLC^2)) / (2 pi), per s and per km.
    rate = lift_off_rate(car, road_class, speed_kmh=speed)
    rice = sigma_fdot / sigma_f * math.exp(-0.5 / dlc_ref**2) / (2 * math.pi)
    assert float(rate.per_s) == pytest.approx(rice, rel=0.03)
    assert float(rate.per_km) == pytest.approx(rice / (speed / 3.6) * 1000.0, rel=0.03)


def test_linear_statistics_are_vectorised_over_speeds():
    car = qcsep.preset("suv")
    speeds = np.array([[20.0, 50.0], [90.0, 140.0]])
    dlc = dynamic_load_coefficient(car, "C", speed_kmh=speeds)
    assert dlc.shape == (2, 2)
    for i in np.ndindex(speeds.shape):
        assert dlc[i] == pytest.approx(float(dynamic_load_coefficient(car, "C", speed_kmh=float(speeds[i]))), rel=1e-12)
    assert lift_off_rate(car, "C", speed_kmh=speeds).per_km.shape == (2, 2)


# --------------------------------------------------------------------------- exact switching response


def _solve_ivp_reference(car, profile, speed_kmh):
    """solve_ivp (RK45) on the linearly interpolated road, with switch events on the gap.

    The tire force kt (y - xu + delta) clipped at 0 is one continuous law for contact and
    flight (no impact), so one integration holds both; the events (both directions) locate
    every lift-off and touch-down that a step does not jump over.
    Returns (flight time in s, number of lift-offs, duration in s).
    """
    v = speed_kmh / 3.6
    t_road = (profile.x_m - profile.x_m[0]) / v
    y_road = profile.height_m
    ms, mu, ks, kt, cs, g = car.ms, car.mu, car.ks, car.kt, car.cs, car.g
    delta = (ms + mu) * g / kt

    def road(t):
        return float(np.interp(t, t_road, y_road))

    def rhs(t, z):
        xs, xu, vs, vu = z
        spring = ks * (xs - xu) + cs * (vs - vu)
        tire = max(0.0, kt * (road(t) - xu + delta))
        return [vs, vu, -spring / ms, (spring + tire - (ms + mu) * g) / mu]

    def lift_off(t, z):  # xu - y - delta rises through 0
        return z[1] - road(t) - delta

    def touch_down(t, z):
        return z[1] - road(t) - delta

    lift_off.direction, touch_down.direction = 1.0, -1.0
    z0 = [y_road[0], y_road[0], 0.0, 0.0]
    sol = scipy.integrate.solve_ivp(
        rhs, (0.0, float(t_road[-1])), z0, events=(lift_off, touch_down), rtol=1e-9, atol=1e-12, max_step=0.5 * float(np.diff(t_road).min())
    )
    assert sol.status == 0
    ups, downs = sol.t_events
    times = sorted([(t, 1) for t in ups] + [(t, -1) for t in downs])
    flight_time, since = 0.0, None
    for t, kind in times:
        if kind == 1:
            since = t
        elif since is not None:
            flight_time += t - since
            since = None
    if since is not None:
        flight_time += float(t_road[-1]) - since
    return flight_time, len(ups), float(t_road[-1])


# The heavily damped light wheel needs 3 exact sub-steps per road interval at 25 km/h.
HEAVY_DAMPER = qcsep.QuarterCar(ms=400, mu=20, ks=25_600, kt=200_000, cs=12_000)


@pytest.mark.slow
@pytest.mark.parametrize(
    "car, road_class, length_m, speed, seed",
    [(qcsep.preset("sedan"), "E", 250.0, 80.0, 11), (HEAVY_DAMPER, "F", 60.0, 25.0, 4)],
    ids=["sedan-E-80", "heavy-damper-F-25"],
)
def test_simulate_road_matches_solve_ivp_on_a_rough_road(car, road_class, length_m, speed, seed):
    profile = iso8608_profile(road_class, length_m=length_m, seed=seed)
    response = simulate_road(car, profile, speed_kmh=speed, transient_s=0.0)
    flight_ref, lift_offs_ref, duration = _solve_ivp_reference(car, profile, speed)
    assert lift_offs_ref >= 20  # a rough test: many flights of every length
    if car is HEAVY_DAMPER:  # the output holds every sub-step
        assert response.t_s.size >= 3 * (profile.x_m.size - 1)
    assert response.flight_fraction == pytest.approx(flight_ref / duration, abs=2e-3)
    assert abs(response.lift_offs - lift_offs_ref) <= 1
    assert response.tire_force_n.min() >= 0.0
    assert np.all(response.tire_force_n[~response.contact] == 0.0)
    kinds = [ev.kind for ev in response.events]
    assert kinds[::2] == ["lift-off"] * len(kinds[::2]) and kinds[1::2] == ["touch-down"] * len(kinds[1::2])


def _linear_force(car, profile, speed_kmh, refine=1):
    """(t, dynamic tire force) of the in-contact SI car by scipy.signal.lsim on the linear road."""
    ms, mu, ks, kt, cs = car.ms, car.mu, car.ks, car.kt, car.cs
    a = [[0, 0, 1, 0], [0, 0, 0, 1], [-ks / ms, ks / ms, -cs / ms, cs / ms], [ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu]]
    b = [[0], [0], [0], [kt / mu]]
    c = [[0, -kt, 0, 0]]
    t = (profile.x_m - profile.x_m[0]) / (speed_kmh / 3.6)
    fine = np.linspace(t[0], t[-1], (t.size - 1) * refine + 1)
    y = np.interp(fine, t, profile.height_m - profile.height_m[0])
    _, force, _ = scipy.signal.lsim((a, b, c, [[kt]]), y, fine, interp=True)
    return fine, force


def test_in_contact_the_exact_response_is_the_linear_filter():
    # On a smooth road the wheel stays down, and the tire force is the linear one: compare
    # with scipy.signal.lsim of the SI state-space model on the same interpolated road.
    car = qcsep.preset("sedan")
    profile = iso8608_profile("B", length_m=100.0, seed=1)
    response = simulate_road(car, profile, speed_kmh=60.0)
    assert response.events == [] and response.contact.all()
    _, force = _linear_force(car, profile, 60.0)
    static = (car.ms + car.mu) * car.g
    np.testing.assert_allclose(response.tire_force_n, static + force, atol=1e-6 * static)


def test_a_flight_far_shorter_than_a_road_interval_is_found():
    # Scale a smooth road until the linear tire force just reaches zero at its minimum (found
    # by lsim on a 100x finer grid): 1e-5 below that scale the wheel never leaves the road,
    # 1e-5 above it leaves it once, for a fraction of one sampling interval.
    car = qcsep.preset("sedan")
    base = iso8608_profile("B", length_m=100.0, seed=1)
    speed = 60.0
    t_fine, force = _linear_force(car, base, speed, refine=100)
    static = (car.ms + car.mu) * car.g
    scale = -static / force.min()
    t_min = t_fine[np.argmin(force)]
    dt = base.dx_m / (speed / 3.6)
    below = simulate_road(car, RoadProfile(base.x_m, base.height_m * scale * (1 - 1e-5)), speed_kmh=speed, transient_s=0.0)
    above = simulate_road(car, RoadProfile(base.x_m, base.height_m * scale * (1 + 1e-5)), speed_kmh=speed, transient_s=0.0)
    assert below.lift_offs == 0
    assert above.lift_offs >= 1
    first = above.events[0]
    assert first.kind == "lift-off" and abs(first.time_s - t_min) < 0.1 * dt
    assert 0.0 < above.airtimes_s[0] < 0.2 * dt


@pytest.mark.slow
def test_monte_carlo_flight_fraction_is_within_2x_of_the_gaussian_estimate_at_dlc_0_3():
    car = qcsep.preset("sedan")
    speed = 55.0
    dlc = float(dynamic_load_coefficient(car, "D", speed_kmh=speed))
    assert 0.27 <= dlc <= 0.33
    gaussian = float(lift_off_probability(car, "D", speed_kmh=speed))
    response = simulate_road(car, iso8608_profile("D", length_m=5000.0, seed=314), speed_kmh=speed)
    assert response.lift_offs >= 5
    assert 0.5 * gaussian <= response.flight_fraction <= 2.0 * gaussian


def test_no_lift_off_on_a_class_b_road_at_60_kmh():
    car = qcsep.preset("sedan")
    response = simulate_road(car, iso8608_profile("B", length_m=5000.0, seed=42), speed_kmh=60.0)
    assert response.lift_offs == 0 and response.flight_fraction == 0.0
    assert response.lift_offs_per_km == 0.0 and response.airtimes_s.size == 0
    assert response.tire_force_n.min() > 0.0


def test_an_undamped_car_simulates_but_has_no_finite_linear_dlc():
    car = qcsep.QuarterCar(ms=400, mu=50, ks=25_600, kt=200_000, cs=0.0)
    response = simulate_road(car, iso8608_profile("C", length_m=200.0, seed=1), speed_kmh=80.0)
    assert response.transient_s == 0.0 and response.tire_force_n.min() >= 0.0
    with pytest.raises(qcsep.UndampedResonanceError, match="cs = 0"):
        dynamic_load_coefficient(car, "C", speed_kmh=80.0)


# --------------------------------------------------------------------------- bad input


def test_bad_input_names_the_argument():
    car = qcsep.preset("sedan")
    road = iso8608_profile("C", length_m=50.0, seed=0)
    with pytest.raises(ValueError, match=r"road_class .*A-H"):
        iso8608_psd(0.1, "I")
    with pytest.raises(ValueError, match=r"road_class .*A-H"):
        dynamic_load_coefficient(car, "c", speed_kmh=50.0)
    with pytest.raises(ValueError, match="speed_kmh"):
        simulate_road(car, road, speed_kmh=0.0)
    with pytest.raises(ValueError, match="speed_kmh"):
        lift_off_probability(car, "C", speed_kmh=[50.0, -10.0])
    with pytest.raises(ValueError, match="length_m"):
        iso8608_profile("C", length_m=0.0)
    with pytest.raises(ValueError, match="dx_m"):
        iso8608_profile("C", length_m=100.0, dx_m=0.5)
    with pytest.raises(ValueError, match=r"profile dx = 0.05 m is too coarse for speed_kmh = 15.*wheel-hop"):
        simulate_road(car, road, speed_kmh=15.0)
    with pytest.raises(ValueError, match="x_m must be strictly increasing"):
        RoadProfile([0.0, 0.1, 0.05], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="uniformly spaced"):
        simulate_road(car, RoadProfile([0.0, 0.01, 0.03], [0.0, 0.0, 0.0]), speed_kmh=50.0)
    with pytest.raises(ValueError, match="transient_s"):
        simulate_road(car, road, speed_kmh=80.0, transient_s=10.0)
    with pytest.raises(TypeError, match="car must be a qcsep.QuarterCar"):
        simulate_road(qcsep.Suspension(6, 4, 0.4), road, speed_kmh=80.0)
