"""The redraw-path checks that used to sit at the end of notebooks 02-07, 09 and 10.

Each test builds the same panel as its notebook (same factory, same arguments), moves its sliders in
code as a user would drag them, and checks the artists against the *printed* eq. (5) solved
independently (:mod:`qcsep.paper`: a scan and ``brentq``) or against numbers computed by hand here.
The notebooks themselves no longer move sliders from code, so a browser's Run All ends in the state
the notebook sets up.
"""

import math

import numpy as np
import pytest

import qcsep
from qcsep import widgets
from qcsep.paper import printed_eq5, printed_eq5_roots

# Integration checks (each notebook's panel driven through its redraw path): `make test` runs them, the fast inner loop does not.
pytestmark = pytest.mark.slow


def test_02_frequency_response_redraw_path():
    car = qcsep.Suspension(alpha=6, eps=4, xi=0.4)
    panel = widgets.frequency_response_panel(car)
    fig = panel.figures[0]
    before = fig.separation_points().copy()
    panel.set(alpha=4.0, xi=0.3, y0=1.2)
    after = fig.separation_points()
    assert not np.array_equal(before, after)
    assert np.allclose(after, printed_eq5_roots(4.0, 4.0, 0.3, 1.2, r_max=10.0), atol=1e-7)
    r, y = fig.artists["linear"].get_data()
    assert np.allclose(y, 1.2 * np.sqrt(printed_eq5(r, 4.0, 4.0, 0.3)), rtol=1e-9)
    panel.set(alpha=6.0, xi=0.4, y0=1.0)  # back to the paper's car
    assert np.allclose(fig.separation_points(), [4.39574], atol=5e-6)


def test_03_stiffness_ratio_redraw_path():
    panel = widgets.stiffness_ratio_panel()
    fig = panel.figures[0]
    panel.set(alpha=5.0, alpha_ref=8.0, xi=0.5)
    assert np.allclose(fig.separation_points(), printed_eq5_roots(5.0, 4.0, 0.5, r_max=10.0), atol=1e-7)
    assert np.allclose(fig.separation_points_ref(), printed_eq5_roots(8.0, 4.0, 0.5, r_max=10.0), atol=1e-7)
    assert fig.separation_points()[0] < fig.separation_points_ref()[0]  # softer separates first


def test_04_separation_boundary_redraw_path():
    panel = widgets.separation_boundary_panel()
    plane, response = panel.figures
    panel.set(r=5.0, alpha=7.5, xi=0.3)
    xt, separated = plane.verdict()
    assert np.isclose(xt, np.sqrt(printed_eq5(5.0, 7.5, 4.0, 0.3)), rtol=1e-10)
    assert separated == (xt > 1) and response.params["r"] == 5.0
    r, a = (np.asarray(v, dtype=float) for v in plane.artists["boundary"].get_data())
    on = np.isfinite(a) & (a > 0.05) & (a < plane.alpha_max)
    assert np.allclose(printed_eq5(r[on], a[on], 4.0, 0.3), 1.0, atol=1e-6)
    panel.set(r=3.0, alpha=2.0, xi=0.4)
    assert plane.verdict()[1]  # P(3, 2) is separated


def test_05_two_branches_redraw_path():
    panel = widgets.two_branches_panel()
    plane = panel.figures[0]
    panel.set(alpha=3.0, xi=0.15)
    assert np.allclose(plane.intersections(), printed_eq5_roots(3.0, 4.0, 0.15, r_max=plane.r_max), atol=1e-7)
    assert len(plane.artists["boundary_high"].get_xdata()) > 0  # still two branches
    panel.set(xi=0.35)  # above xi_c(4): one curve
    assert len(plane.artists["boundary_high"].get_xdata()) == 0
    assert np.allclose(plane.intersections(), printed_eq5_roots(3.0, 4.0, 0.35, r_max=plane.r_max), atol=1e-7)
    panel.set(alpha=2.0, xi=0.2)
    assert np.allclose(plane.intersections(), [0.55108, 1.07009, 2.39817], atol=5e-6)


def test_06_mass_ratio_series_redraw_path():
    panel = widgets.mass_ratio_series_panel()
    series, response = panel.figures
    panel.set(xi=0.2, eps=12.0, alpha=4.0)
    assert np.allclose(series.artists["intersections"].get_xdata(), printed_eq5_roots(4.0, 12.0, 0.2, r_max=series.r_max), atol=1e-7)
    assert np.allclose(response.separation_points(), printed_eq5_roots(4.0, 12.0, 0.2, r_max=response.r_max), atol=1e-7)
    for line, eps in zip(series.artists["boundaries"], series.eps_values):
        a = np.asarray(line.get_ydata(), dtype=float)
        runs = np.count_nonzero(np.diff(np.isfinite(a).astype(int)) == 1) + int(np.isfinite(a[0]))
        assert (runs == 2) == (0.2 < (1 - 1 / np.sqrt(1 + eps)) / 2), eps


def test_07_time_response_redraw_path_and_animation_gap():
    car = qcsep.Suspension(alpha=6, eps=4, xi=0.4)
    panel = widgets.time_response_panel(car, r=6.0)
    fig, anim = panel.figures
    panel.set(r=4.2)
    assert fig.flight_intervals() == [] and "in contact" in panel.readout.value
    panel.set(r=6.5)
    state = qcsep.steady_state(car, 6.5).state
    events = qcsep.simulate(car, 6.5, periods=4, initial=state).events
    pairs = [(a.time, b.time) for a, b in zip(events[::2], events[1::2])]
    assert [a.kind for a in events[::2]] == ["lift-off"] * len(pairs) and len(pairs) == 4
    assert np.allclose(fig.flight_intervals(), pairs, rtol=0, atol=1e-9)
    assert np.allclose(fig.artists["lift_off"].get_xdata(), [a for a, _ in pairs], rtol=0, atol=1e-9)
    flying = next(k for k in range(anim.n_frames) if anim.state_at(k)["xt"] > 1.2)
    panel.player.frame.value = flying
    gap = anim.artists["car"]["tire"].get_ydata().min() - (anim.scale * anim.state_at(flying)["y"] + 0.03)
    assert np.isclose(gap, anim.scale * (anim.state_at(flying)["xt"] - 1)) and gap > 0


def _expected_verdict(alpha, eps, xi, y0, r):
    edges = [0.0, *printed_eq5_roots(alpha, eps, xi, y0), np.inf]
    sep = [y0**2 * printed_eq5(min(0.5 * (a + b), a + 1), alpha, eps, xi) > 1 for a, b in zip(edges[:-1], edges[1:])]
    parts = [f"[{a:.5f}, " + ("∞)" if np.isinf(b) else f"{b:.5f}]") for (a, b), s in zip(zip(edges[:-1], edges[1:]), sep) if s]
    head = "separates for r in " + " and ".join(parts) if parts else "in contact for every r"
    flying = y0**2 * printed_eq5(r, alpha, eps, xi) > 1  # the switching model flies exactly where the linear wheel would pull
    return head + (f"; at r = {r:.2f} the wheel is in flight" if flying else f"; at r = {r:.2f} the wheel stays on the road"), flying


def _artist_data(panel):
    f, m, t = panel.figures
    return [
        (f.artists["linear"].get_ydata().copy(), np.array(f.artists["design_line"].get_xdata(), float)),
        (m.artists["separation_zone"].get_paths()[0].vertices.copy(), m.artists["design_point"].get_xydata().copy()),
        (t.artists["xt"].get_ydata().copy(), t.artists["xs"].get_ydata().copy()),
    ]


@pytest.mark.slow
def test_09_explorer_redraw_path():
    panel = widgets.explorer_panel()  # as notebook 09 builds it
    assert panel.verdict().startswith(_expected_verdict(6, 4, 0.4, 1, 6.0)[0])
    for values in [dict(alpha=2.0, xi=0.2, r=1.5), dict(alpha=2.0, xi=0.2, r=2.8), dict(alpha=4.0, xi=0.4, y0=0.8, r=3.0)]:
        before = _artist_data(panel)
        panel.set(**values)
        p = {**panel.values(), **values}
        text, flying = _expected_verdict(p["alpha"], p["eps"], p["xi"], p["y0"], p["r"])
        assert panel.verdict().startswith(text), (panel.verdict(), text)
        assert panel.in_flight() == flying and (panel.time_response.flight_intervals() != []) == flying
        after = _artist_data(panel)
        assert [any(a.shape != b.shape or not np.array_equal(a, b) for a, b in zip(x, y)) for x, y in zip(before, after)] == [True] * 3
        f, m, t = panel.figures
        r, y = f.artists["linear"].get_data()
        assert np.allclose(y, p["y0"] * np.sqrt(printed_eq5(r, p["alpha"], p["eps"], p["xi"])), rtol=1e-9)
        roots = np.array(printed_eq5_roots(p["alpha"], p["eps"], p["xi"], p["y0"]))
        assert np.allclose(f.separation_points(), roots[roots <= 10], atol=1e-8)
        assert list(m.artists["design_point"].get_xydata()[0]) == [p["r"], p["alpha"]]
        assert f.artists["design_line"].get_xdata()[0] == p["r"] and t.params["r"] == p["r"]
        assert ", ".join(f"{x:.5f}" for x in roots) in panel.readout.value


def test_10_real_car_truck_preset_redraw_path():
    panel = widgets.real_car_panel("sedan", amplitude_mm=20.0, wavelength_m=1.0, speed_kmh=60.0)
    fig = panel.figure
    before = fig.artists["car"].get_xdata().copy()
    panel.choose("truck_axle", amplitude_mm=30.0, wavelength_m=10.0, speed_kmh=52.0)
    ms, mu, ks, kt, cs = 4500.0, 500.0, 450e3, 1800e3, 13500.0  # the truck axle in SI units, by hand
    eps, omega_s = ms / mu, math.sqrt(ks / ms)
    alpha, xi = math.sqrt(eps * kt / ks), cs / (2 * math.sqrt(ks * ms))
    y0 = 30.0 / (1e3 * (ms + mu) * 9.81 / kt)
    expected = printed_eq5_roots(alpha, eps, xi, y0, r_max=40.0) * omega_s * 10.0 / (2 * math.pi) * 3.6
    assert np.allclose(panel.separation_speeds(), expected, rtol=1e-9)
    assert all(f"{v:.1f}" in panel.readout.value for v in expected)  # the printed answer
    assert np.allclose(fig.artists["speed_points"].get_xdata(), expected[expected <= fig.speed_max], rtol=1e-9)
    car_r = fig.artists["car"].get_xdata()[0]
    assert not np.array_equal(before, fig.artists["car"].get_xdata())
    assert math.isclose(car_r, 52.0 / 3.6 * 2 * math.pi / (10.0 * omega_s), rel_tol=1e-12)
    checks = panel.cross_check()
    assert checks[0].flight_fraction == 0.0 < checks[1].flight_fraction  # contact just below, flight just above v1
    assert all((c.flight_fraction > 0) == c.linear_separated for c in checks)
    # Every slider shows the truck (the browser once ended on a 4,500 kg body on a sedan's tire).
    values = panel.values()
    assert (values["ms_kg"], values["mu_kg"], values["ks_n_per_mm"], values["kt_n_per_mm"], values["cs_n_s_per_m"]) == (
        4500.0,
        500.0,
        450.0,
        1800.0,
        13500.0,
    )
