"""Numerics at the edges: qcsep.linear against mpmath at 50 digits, far outside Table 1.

The references here use neither qcsep nor its sympy derivation: |Xt/Y0| is a complex 2x2 solve of
eqs. (1)-(2) by Cramer's rule, the separation points are the roots (mpmath.polyroots) of
y0^2 * eq. (5) - 1 built from the paper's printed Z1, Z2 and numerator, and the boundary is the
printed closed form (y0 = 1) or the quadratic in alpha^2 of the printed eq. (5) (other y0).
Each input is the exact binary value qcsep receives.

Tolerance: 1e-9 relative (the target), widened only by the problem's own condition
number kappa (how much the answer moves when the inputs move by one rounding, computed in
mpmath), so a result is accepted when it is as good as the inputs allow: near an undamped
resonance or at a near-tangency no double-precision method can do better than kappa * 1e-16.
"""

from __future__ import annotations

import math
import os
import warnings

import mpmath as mp
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

import qcsep
from qcsep import Suspension, _validate

mp.mp.dps = 50
RTOL = 1e-9
ULP = 2.0**-52


def log_uniform(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: float(10.0**e))


alphas = log_uniform(1e-3, 1e3)
epss = log_uniform(1e-3, 1e3)
xis = st.one_of(st.just(0.0), st.floats(0.0, 10.0), log_uniform(1e-12, 10.0))
y0s = st.one_of(st.just(1.0), log_uniform(1e-6, 1e3))
rs = st.one_of(st.just(0.0), st.floats(0.0, 20.0), log_uniform(1e-6, 1e12))


# --- mpmath references -------------------------------------------------------------------


def amplitude_mp(r, alpha, eps, xi):
    """|Xt/Y0| of eqs. (1)-(2) under Y = exp(i r tau), by Cramer's rule at 50 digits.

    Xt = Xu - 1 loses about 2 |log10 r| digits as r -> 0 (Xu -> 1), so that many are added.
    """
    extra = int(-2 * math.log10(r)) + 10 if 0 < r < 1 else 0
    with mp.workdps(mp.mp.dps + extra):
        r, a, e, x = (mp.mpf(v) for v in (r, alpha, eps, xi))
        d = 1 + 2j * x * r
        m00, m01, m10, m11 = d - r * r, -d, -e * d, e * d + a * a - r * r
        det = m00 * m11 - m01 * m10
        if det == 0:
            return mp.inf
        zu = m00 * a * a / det
        return +abs(zu - 1)


def _polymul(p, q):
    out = [mp.mpf(0)] * (len(p) + len(q) - 1)
    for i, pi in enumerate(p):
        for j, qj in enumerate(q):
            out[i + j] += pi * qj
    return out


def _polyadd(*ps):
    n = max(len(p) for p in ps)
    out = [mp.mpf(0)] * n
    for p in ps:
        for i, c in enumerate(p):
            out[i] += c
    return out


def _scale(p, k):
    return [k * c for c in p]


def separation_polynomial_mp(alpha, eps, xi, y0):
    """Coefficients (lowest power first) in s = r^2 of y0^2 |N|^2 - |D|^2 from the printed eq. (5)."""
    a2, e, x, y = (mp.mpf(v) ** p for v, p in ((alpha, 2), (eps, 1), (xi, 1), (y0, 1)))
    # printed numerator: r^4 (4 xi^2 r^2 (1 + eps)^2 + (r^2 - 1)^2 + eps^2 - 2 eps (r^2 - 1))
    top = _polyadd([e * e + 1 + 2 * e, 4 * x * x * (1 + e) ** 2 - 2 - 2 * e, 1])
    num = _polymul([0, 0, 1], top)
    z1 = [a2, -a2 - (1 + e), 1]  # r^2 (r^2 - alpha^2) + (alpha^2 - (1 + eps) r^2)
    z2sq = _polymul([0, 4 * x * x], _polymul([a2, -(1 + e)], [a2, -(1 + e)]))  # Z2^2 = 4 xi^2 s (...)^2
    den = _polyadd(_polymul(z1, z1), z2sq)
    return _polyadd(_scale(num, y * y), _scale(den, -1))


def separation_points_mp(alpha, eps, xi, y0):
    """Real positive roots r of y0 |Xt/Y0| = 1 (mpmath.polyroots at 50 digits), with their kappa."""
    params = [mp.mpf(v) for v in (alpha, eps, xi, y0)]
    coeffs = separation_polynomial_mp(*params)
    while coeffs and coeffs[-1] == 0:
        coeffs.pop()
    roots = mp.polyroots(coeffs[::-1], maxsteps=500, extraprec=400)

    def p_at(s, *args):
        return sum(c * s**k for k, c in enumerate(separation_polynomial_mp(*args)))

    found = []
    for root in roots:
        if abs(mp.im(root)) <= mp.mpf(10) ** -30 * abs(root) and mp.re(root) > 0:
            s = mp.re(root)
            # Relative condition of r with respect to the inputs: dr/dp = -(dP/dp) / (2 r dP/ds).
            slope = sum(k * c * s ** (k - 1) for k, c in enumerate(coeffs) if k)
            kappa = mp.mpf(0)
            for i, p in enumerate(params):
                if p == 0:
                    continue
                h = p * mp.mpf(10) ** -20
                up, down = list(params), list(params)
                up[i], down[i] = p + h, p - h
                kappa += abs((p_at(s, *up) - p_at(s, *down)) / (2 * h) * p / (2 * s * slope))
            found.append((float(mp.sqrt(s)), float(kappa)))
    return sorted(found)


def boundary_mp(r, eps, xi, y0):
    """Upper root alpha_b of y0^2 * eq. (5) = 1 as a quadratic in alpha^2 (NaN: no separation), mpf.

    The coefficients come from values at alpha^2 = 0, 1, 2, whose terms differ by powers of s:
    4 |log10 s| digits more keep 50 significant ones.
    """
    extra = int(8 * abs(math.log10(r))) + 10 if r > 0 else 0
    extra += int(-4 * math.log10(xi)) if 0 < xi < 1 else 0  # at r = 1 only the xi^2 terms survive
    with mp.workdps(mp.mp.dps + extra):
        return +_boundary_mp(r, eps, xi, y0)


def _boundary_mp(r, eps, xi, y0):
    r, e, x, y = (mp.mpf(v) for v in (r, eps, xi, y0))
    s = r * r

    def f(a2):  # y0^2 |N|^2 - |D|^2, printed forms
        top = 4 * x * x * s * (1 + e) ** 2 + (s - 1) ** 2 + e * e - 2 * e * (s - 1)
        z1 = s * (s - a2) + (a2 - (1 + e) * s)
        z2 = 2 * r * x * (a2 - (1 + e) * s)
        return y * y * top * s * s - (z1 * z1 + z2 * z2)

    f0, f1, f2 = f(0), f(1), f(2)
    c2, c1, c0 = (f2 - 2 * f1 + f0) / 2, (4 * f1 - 3 * f0 - f2) / 2, f0
    if y == 1:
        c0 = mp.mpf(0)  # |Xt/Y0| = 1 at alpha = 0 for every r: exactly, not to 50 digits
    if c2 == 0:
        return mp.inf if c1 == 0 and c0 > 0 else mp.nan
    disc = c1 * c1 - 4 * c2 * c0
    if disc < 0:
        return mp.nan
    high = max((-c1 + mp.sqrt(disc)) / (2 * c2), (-c1 - mp.sqrt(disc)) / (2 * c2))
    return mp.sqrt(high) if high > 0 else mp.nan


def kappa_of(fn, args):
    """Relative condition number sum_k |p_k df/dp_k / f| of an mpmath function (finite differences)."""
    value = fn(*args)
    if not mp.isfinite(value) or value == 0:
        return math.inf
    total = mp.mpf(0)
    for k, p in enumerate(args):
        if p == 0:
            continue
        h = mp.mpf(p) * mp.mpf(10) ** -20
        up = list(args)
        down = list(args)
        up[k] = mp.mpf(p) + h
        down[k] = mp.mpf(p) - h
        total += abs((fn(*up) - fn(*down)) / (2 * h) * p / value)
    return float(total)


def assert_close(got, want, kappa, what):
    tol = max(RTOL, 64 * ULP * kappa)
    assert abs(got - want) <= tol * abs(want), f"{what}: got {got!r}, mpmath {want!r}, kappa {kappa:.3g}, tol {tol:.3g}"


# --- hypothesis: the extended ranges --------------------------------------------------


@settings(max_examples=400, deadline=None)
@given(r=rs, alpha=alphas, eps=epss, xi=xis)
def test_relative_amplitude_equals_mpmath(r, alpha, eps, xi):
    want = amplitude_mp(r, alpha, eps, xi)
    got = float(qcsep.relative_amplitude(Suspension(alpha, eps, xi), r))
    if not mp.isfinite(want):
        assert got == math.inf
        return
    if abs(want) < 1e-300:  # r in the subnormals: the double answer underflows, as it must
        assert 0.0 <= got < 1e-300
        return
    assert_close(got, float(want), kappa_of(amplitude_mp, (r, alpha, eps, xi)), "relative_amplitude")


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(alpha=alphas, eps=epss, xi=xis, y0=y0s)
def test_separation_points_equal_mpmath(alpha, eps, xi, y0):
    want = separation_points_mp(alpha, eps, xi, y0)
    got = qcsep.separation_points(Suspension(alpha, eps, xi, y0))
    assert got.size == len(want), (got, want)
    for value, (root, kappa) in zip(got, want):
        assert_close(float(value), root, kappa, "separation point")


@settings(max_examples=400, deadline=None)
@given(r=rs, eps=epss, xi=xis, y0=y0s)
@example(r=1.0, eps=1.0, xi=5e-324, y0=10.0)  # alpha_b ~ 1e162 although alpha_b^2 overflows
def test_separation_boundary_equals_mpmath(r, eps, xi, y0):
    want = boundary_mp(r, eps, xi, y0)
    got = float(qcsep.separation_boundary(r, eps, xi=xi, y0=y0))
    if mp.isnan(want) or mp.isinf(want):
        # NaN/inf decided by a sign that is exact only in exact arithmetic: allow the
        # neighbouring answer where the decision is within rounding (checked at a nudged r).
        assert (math.isnan(got) and mp.isnan(want)) or (got == math.inf and mp.isinf(want)) or _undecidable(r, eps, xi, y0)
        return
    if math.isnan(got):
        assert _undecidable(r, eps, xi, y0), (got, want)
        return
    assert_close(got, float(want), kappa_of(lambda *a: boundary_mp(*a), (r, eps, xi, y0)), "separation_boundary")


def _undecidable(r, eps, xi, y0):
    """Whether moving r by a few ulps changes the boundary's existence (so no method can decide)."""
    states = {mp.isnan(boundary_mp(r * (1 + k * 4 * ULP), eps, xi, y0)) for k in (-1, 0, 1)}
    return len(states) > 1


# --- reproducers of past bugs, one test each ---------------------------------------------------

TANGENT = (4.1154798477861325, 3.5690771553483867, 0.1352003826226521)


def test_double_root_at_a_tangency_is_not_pushed_off():
    # The clipped Newton polish gave [0.91493, 0.91493, 3.46774]; the tangent pair is at 0.916072.
    got = qcsep.separation_points(Suspension(*TANGENT))
    want = separation_points_mp(*TANGENT, 1.0)
    assert got.size == len(want) == 3
    np.testing.assert_allclose(got[:2], 0.916072, rtol=1e-6)
    for value, (root, kappa) in zip(got, want):
        assert_close(float(value), root, kappa, "tangent pair")


@pytest.mark.parametrize("nudge", [-1e-6, -1e-8, 1e-8, 1e-6, 1e-4])
def test_no_spurious_pair_just_past_a_tangency(nudge):
    # Moving xi across the tangency opens the pair into a complex one (more damping) or
    # separates it (less): the count must follow mpmath's on both sides.
    alpha, eps, xi = TANGENT
    car = (alpha, eps, xi * (1 + nudge), 1.0)
    want = separation_points_mp(*car)
    got = qcsep.separation_points(Suspension(*car))
    assert got.size == len(want), (got, want)
    for value, (root, kappa) in zip(got, want):
        assert_close(float(value), root, kappa, "near the tangency")


@pytest.mark.parametrize(
    "alpha, eps, xi",
    [  # 1e-13 (relative, in xi) past a tangency found by bisection on xi in mpmath: one root
        (3.706757407324264, 3.094448833245009, 0.15079893955743814),
        (4.518604693339689, 3.1558598716194384, 0.09315283174434015),
        (4.48878187209734, 2.3333099180637937, 0.06819879239072679),
        (3.8299822693487093, 2.0215943045629157, 0.08559226159231359),
    ],
)
def test_no_spurious_pair_1e13_past_a_tangency(alpha, eps, xi):
    # The old eigenvalue test (imaginary part < 1e-7 |root|) reported a close real pair here.
    want = separation_points_mp(alpha, eps, xi, 1.0)
    got = qcsep.separation_points(Suspension(alpha, eps, xi))
    assert len(want) == 1 and got.size == 1, (got, want)
    assert_close(float(got[0]), *want[0], "the one root")


@pytest.mark.parametrize("eps", [1e-6, 1e-8, 1e-12, 1e-3, 4.0, 1e3])
def test_critical_damping_without_cancellation(eps):
    want = (1 - 1 / mp.sqrt(1 + mp.mpf(eps))) / 2  # the design notes' form, at 50 digits
    got = float(qcsep.critical_damping(eps))
    assert abs(got - want) <= 4 * ULP * want


@pytest.mark.parametrize("xi", [1e-4, 1e-8, 1e-12, 1e-150])
def test_boundary_at_r_1_tends_to_sqrt_2_1_plus_eps(xi):
    # At r = 1, alpha_b^2 = 8 (1 + eps) xi^2 / (4 xi^2) = 2 (1 + eps) for every xi > 0 (sqrt(10) at eps = 4).
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = float(qcsep.separation_boundary(1.0, 4, xi=xi))
    assert got == pytest.approx(math.sqrt(10), rel=1e-12)
    assert got == pytest.approx(float(boundary_mp(1.0, 4, xi, 1.0)), rel=1e-12)


def test_separated_at_every_high_frequency_beyond_the_separation_point():
    # (6, 4, 0.4) separates for every r > 4.39574 (Fig. 2); |Xt/Y0| -> 1 from above.
    r = np.concatenate([np.geomspace(4.4, 1e12, 200), [1e9, 1e100, 1e200, 1e300, 1.7e308]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert bool(qcsep.is_separated(1e9, 6, eps=4, xi=0.4))
        assert qcsep.is_separated(r, 6, eps=4, xi=0.4).all()
        assert not qcsep.is_separated(np.geomspace(1e-300, 4.39, 200), 6, eps=4, xi=0.4).any()
    margins = [amplitude_mp(v, 6, 4, 0.4) - 1 for v in r[:200]]
    assert all(m > 0 for m in margins)  # the reference agrees


def test_separation_points_at_a_tiny_road_amplitude():
    # y0 = 1e-9, undamped: two pairs of roots 1e-10 apart around the two resonances (the old
    # eigenvalues merged each pair and were off in the 3rd digit).
    got = qcsep.separation_points(Suspension(6, 4, 0, 1e-9))
    want = separation_points_mp(6, 4, 0, 1e-9)
    assert got.size == len(want) == 4
    for value, (root, _kappa) in zip(got, want):
        assert abs(value - root) <= RTOL * root, (got, want)


def test_high_frequency_limit_is_one_exactly_and_without_warning():
    car = Suspension(6, 4, 0.4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        huge = qcsep.relative_amplitude(car, np.array([1e100, 1e200, 1e300, 1.7e308]))
        boundary = qcsep.separation_boundary(np.array([1e100, 1e300]), 4, xi=0.4)
        band = qcsep.separation_band(1e300, 4, xi=0.4, y0=1.5)[1]
    assert huge.tolist() == [1.0, 1.0, 1.0, 1.0]
    np.testing.assert_allclose(boundary, math.sqrt(2) * np.array([1e100, 1e300]), rtol=1e-12)
    # y0 = 1.5: alpha_b / r tends to a constant too (the mpmath quadratic at r = 1e300)
    assert float(band) == pytest.approx(float(boundary_mp(1e300, 4, 0.4, 1.5)), rel=1e-12)
    assert float(qcsep.relative_amplitude(car, 1e12)) == pytest.approx(float(amplitude_mp(1e12, 6, 4, 0.4)), rel=1e-14)


def test_suspension_with_an_integer_beyond_float_range_is_a_value_error():
    # Fixed in qcsep._validate on main; checked here with the other edges.
    with pytest.raises(ValueError, match=r"alpha must be a finite real number in \(0, 1e\+06\].*too large"):
        Suspension(10**400, 4, 0.4)


# --- wrong object types: a TypeError that names the expected type (and how to convert) -------


def test_separation_speeds_of_a_suspension_says_how_to_build_a_quarter_car():
    with pytest.raises(TypeError, match=r"car must be a qcsep\.QuarterCar.*QuarterCar\.from_nondimensional"):
        qcsep.separation_speeds(Suspension(6, 4, 0.4), wavelength_m=2.0, amplitude_mm=10.0)


@pytest.mark.parametrize(
    "call",
    [
        lambda car: qcsep.separation_points(car),
        lambda car: qcsep.relative_amplitude(car, 1.0),
        lambda car: qcsep.contact_intervals(car, 4.0),
        lambda car: qcsep.steady_state_amplitudes(car, 1.0),
    ],
    ids=["separation_points", "relative_amplitude", "contact_intervals", "steady_state_amplitudes"],
)
def test_a_quarter_car_where_a_suspension_is_wanted_says_nondimensional(call):
    with pytest.raises(TypeError, match=r"suspension must be a qcsep\.Suspension.*car\.nondimensional\(\)"):
        call(qcsep.preset("sedan"))
    with pytest.raises(TypeError, match=r"suspension must be a qcsep\.Suspension; got None"):
        call(None)


@pytest.mark.parametrize("fn", [qcsep.frequency_ratio, qcsep.road_speed_kmh])
def test_scales_of_the_wrong_type(fn):
    with pytest.raises(TypeError, match=r"scales must be a qcsep\.Scales; got None"):
        fn(50.0, 2.0, scales=None)
    with pytest.raises(TypeError, match=r"scales must be a qcsep\.Scales.*pass car\.scales"):
        fn(50.0, 2.0, scales=qcsep.preset("sedan"))


def test_from_nondimensional_checks_its_arguments():
    with pytest.raises(TypeError, match=r"scales must be a qcsep\.Scales"):
        qcsep.QuarterCar.from_nondimensional(Suspension(6, 9, 0.15), None)
    with pytest.raises(TypeError, match=r"suspension must be a qcsep\.Suspension"):
        qcsep.QuarterCar.from_nondimensional(qcsep.preset("sedan"), qcsep.preset("sedan").scales)


def test_contact_intervals_names_r_max():
    with pytest.raises(ValueError, match=r"^r_max must be a finite real number > 0; got -1\.0"):
        qcsep.contact_intervals(Suspension(6, 4, 0.4), -1)


# --- resources ------------------------------------------------------------------------------

MEMORY_SCRIPT = """
import resource
import numpy as np
import qcsep
rng = np.random.default_rng(1)
n = 1_000_000
alpha, eps, xi = rng.uniform(1, 10, n), rng.uniform(2, 20, n), rng.uniform(0, 2, n)
out = qcsep.separation_points_many(alpha, eps, xi=xi)
assert out.shape == (n, 4) and np.isfinite(out[:, 0]).mean() > 0.5
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)  # KiB on Linux
"""


@pytest.mark.slow
def test_separation_points_many_memory_is_bounded():
    # Unchunked, 10^7 cars peaked at 3.4-4.3 GB (10^6 at about 430 MB). In chunks, 10^6 cars
    # stay under 300 MB peak RSS for the whole process, imports (numpy, scipy, sympy) included.
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    # Linux keeps ru_maxrss across fork + exec: a child of this (large) pytest process would report
    # at least pytest's own peak. So a small Python process starts the measured one: that grandchild
    # inherits only the small process's few MB.
    launcher = "import subprocess, sys; sys.exit(subprocess.run([sys.executable, '-c', sys.argv[1]]).returncode)"
    result = subprocess.run(
        [sys.executable, "-c", launcher, MEMORY_SCRIPT], capture_output=True, text=True, timeout=600, env={**os.environ, "PYTHONPATH": str(root)}
    )
    assert result.returncode == 0, result.stderr
    peak_mb = int(result.stdout.split()[-1]) / 1024
    assert peak_mb < 300, f"peak RSS {peak_mb:.0f} MB"


@settings(max_examples=300, deadline=None)
@given(r=rs, alpha=alphas, eps=epss, xi=xis, y0=y0s)
def test_is_separated_equals_mpmath(r, alpha, eps, xi, y0):
    amplitude = amplitude_mp(r, alpha, eps, xi)
    margin = y0 * amplitude - 1 if mp.isfinite(amplitude) else mp.inf
    # Decidable in double precision only where the margin exceeds the rounding the inputs carry.
    assume(abs(margin) > 1e-9 * max(1, kappa_of(amplitude_mp, (r, alpha, eps, xi))))
    assert bool(qcsep.is_separated(r, alpha, eps=eps, xi=xi, y0=y0)) == (margin > 0)


@pytest.mark.parametrize("eps, xi", [(8.0, 0.3), (4.0, 0.2), (20.0, 0.3), (2.0, 0.05)])
def test_gap_edges_are_sharp(eps, xi):
    # At y0 = 1 the gap between the branches (Fig. 5) is where R = (s - 1)(s - c) + 4 xi^2 c s < 0,
    # c = 1 + eps: its edges are the roots of s^2 - (1 + c - 4 xi^2 c) s + c (mpmath). A discriminant
    # formed as a difference of O(1) terms would blur them by 1e-8; they must hold to 1e-9.
    c, x = mp.mpf(1 + eps), mp.mpf(xi)
    b = 1 + c - 4 * x * x * c
    edges = [float(mp.sqrt((b + sign * mp.sqrt(b * b - 4 * c)) / 2)) for sign in (-1, 1)]
    just = np.array([edges[0] * (1 - 1e-9), edges[0] * (1 + 1e-9), edges[1] * (1 - 1e-9), edges[1] * (1 + 1e-9)])
    for values in (qcsep.separation_boundary(just, eps, xi=xi), qcsep.separation_band(just, eps, xi=xi, y0=1.0)[1]):
        assert np.isnan(values).tolist() == [False, True, True, False], values


# --- hygiene: warnings are errors, except ipympl's one (pyproject.toml) -----------------------


IPYMPL_SCRIPT = """
import sys, tomllib, warnings
ignore = [f for f in tomllib.load(open(sys.argv[1], "rb"))["tool"]["pytest"]["ini_options"]["filterwarnings"]
          if f.startswith("ignore:")]
assert len(ignore) == 1, ignore
_, message, category = ignore[0].split(":")
from ipympl.backend_nbagg import new_figure_manager
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    new_figure_manager(1)
print([(w.category.__name__, str(w.message).splitlines()[0]) for w in caught])
warnings.simplefilter("error")
warnings.filterwarnings("ignore", message=message, category=getattr(__builtins__, category))
new_figure_manager(2)  # under the project's filters: ignored, not an error
print("ok")
"""


def test_ipympl_canvas_warns_exactly_the_filtered_deprecation():
    # What a notebook's kernel does on every figure (%matplotlib widget): only this one warning, matched
    # by the single ignore in pyproject.toml (https://github.com/matplotlib/ipympl/issues/611). In a
    # subprocess: ipympl's figure managers would leak into this process's figures and backend.
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    result = subprocess.run(
        [sys.executable, "-c", IPYMPL_SCRIPT, str(root / "pyproject.toml")],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONPATH": str(root)},
    )
    assert result.returncode == 0, result.stderr
    caught, ok = result.stdout.splitlines()[-2:]
    assert caught == repr([("DeprecationWarning", "Passing unrecognized arguments to super(Toolbar).__init__().")])
    assert ok == "ok"


# --- parameters far beyond any car: a clear range error, never an overflow warning ----------

BIG_R = np.array([0.0, 0.5, 1.0, 3.0, 1e3, 1e12])


@pytest.mark.parametrize("name", ["alpha", "eps", "xi", "y0"])
def test_a_parameter_beyond_its_range_is_a_value_error_naming_it(name):
    values = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    values[name] = 1e100  # once: overflow RuntimeWarnings (or an OverflowError) before
    with pytest.raises(ValueError, match=rf"{name} must be a finite real number in .*1e\+06\]; got 1e\+100"):
        Suspension(**values)
    with pytest.raises(ValueError, match=rf"{name} must be"):
        qcsep.is_separated(BIG_R, **values)


@pytest.mark.parametrize("name", ["alpha", "eps", "xi", "y0"])
def test_the_linear_api_is_warning_free_up_to_the_largest_allowed_parameter(name):
    # Every warning is an error in this suite (pyproject.toml); the largest value must still work.
    values = dict(alpha=6.0, eps=4.0, xi=0.4, y0=1.0)
    values[name] = _validate.PARAMETER_MAX
    car = Suspension(**values)
    amplitude = qcsep.relative_amplitude(car, BIG_R)
    assert np.all(np.isfinite(amplitude)) and amplitude[0] == 0.0
    assert amplitude[-1] == pytest.approx(1.0, rel=1e-9)  # the r -> infinity limit (eq. 5)
    points = qcsep.separation_points(car)
    assert np.all(np.isfinite(points))
    qcsep.separation_boundary(BIG_R, values["eps"], xi=values["xi"], y0=values["y0"])
    qcsep.separation_band(BIG_R, values["eps"], xi=values["xi"], y0=values["y0"])
    qcsep.contact_intervals(car, 10.0)
    assert np.isfinite(qcsep.critical_damping(values["eps"]))
