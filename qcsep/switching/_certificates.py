"""Compiled certificates of "the motion reaches this orbit" (private; the rule is
:func:`qcsep.switching._shooting_kernels.reaches`): a deviation small enough that the motion provably
converges to the orbit, so that the rule need not watch it close in.

* :func:`contact_gain`, for an orbit that never leaves the road: a small enough deviation stays in
  contact, where the motion is linear.
* :func:`hopping_radius`, for an orbit that leaves it: a ball, in a norm adapted to the monodromy,
  where the period map provably contracts (its remainder bounded from the orbit's distance to the
  switching surface and its slope there).

Both are exact-arithmetic bounds with a share left for rounding; both walk the orbit once with the
propagator's own step stacks (:mod:`qcsep.switching._propagation_kernels`).
"""

from __future__ import annotations

import math

import numpy as np

from qcsep.switching._propagation_kernels import OK, _jit, expm_taylor, matvec, partial_step

#: A deviation is certified to stay in contact when its bound on the change of Xt is at most this share
#: of the orbit's own distance from Xt = 1 (the other half is slack for rounding).
CONTACT_SHARE = 0.5
#: Periods of the orbit over which the powers of its monodromy are looked at for a bound (see
#: :func:`contact_gain`); an orbit that needs more is not certified (the motion is followed instead).
GAIN_POWERS = 512


@_jit
def _norm_inf(a, rows):
    """The max-row-sum norm of the leading ``rows`` x ``rows`` block of ``a``."""
    big = 0.0
    for i in range(rows):
        acc = 0.0
        for j in range(rows):
            acc += abs(a[i, j])
        big = max(big, acc)
    return big


@_jit
def contact_gain(S, z, jac, n, scale, v_start, steps):
    """Q: a deviation ``e`` of the motion from an in-contact orbit with ``Q max|e| <= CONTACT_SHARE`` stays in contact.

    In contact the motion is linear (eq. 2), so a deviation ``e`` (balanced coordinates, at phase 0) of
    the motion from an orbit that never leaves the road evolves exactly as ``J^p e`` after p orbit periods
    (``J``: the orbit's monodromy), and between the samples as the contact flow of the mechanical block
    ``A``; it changes Xt - 1 on step j by at most ``rs ||expm(A t_j) e||`` (``rs``: the sum of the 1-norms
    of the Taylor rows of Xt - 1 on the mechanical coordinates, t_j the step's midpoint). The orbit's own
    Xt - 1 on the step is at most ``c0 + sum |c_k|`` of its Taylor coefficients, i.e. at least
    ``margin_j`` below 0. With ``K = sup_p ||J^p||`` (finite: the powers are followed until one has norm
    <= 1), the motion stays in contact for ever, hence converges to the orbit at the rate of ``J``, if
    ``K max_j (rs ||expm(A t_j)|| / margin_j) max|e| < 1``. Returns that constant (max norms, balanced),
    or inf: the orbit leaves the road or comes too close to Xt = 1 on some step (no step proves
    ``margin_j > 0``), or no power of J up to GAIN_POWERS has norm <= 1.
    """
    ES, R, E = S[0], S[3], S[4]
    rows = R[0]  # the contact mode's Taylor rows of Xt - 1 (25, 7)
    rs = 0.0
    for k in range(rows.shape[0]):
        for i in range(4):
            rs += abs(rows[k, i])
    w = v_start.copy()
    for i in range(4):
        w[i] = z[i] / scale[i]
    mid = np.empty(7)
    c = np.empty(rows.shape[0])
    flow = E[0].copy()  # expm(M h/2): to the first step's midpoint (the forcing block never mixes in)
    nxt = np.empty((7, 7))
    worst = 0.0
    for p in range(n):
        for j in range(steps):
            if j == 0:
                for i in range(7):
                    acc = 0.0
                    for k in range(7):
                        acc += E[0, i, k] * w[k]
                    mid[i] = acc
            else:
                mid[:] = matvec(ES[0], mid)
                _flow_step(ES[0], flow, nxt)
            spread = 0.0
            for k in range(c.size):
                acc = 0.0
                for i in range(7):
                    acc += rows[k, i] * mid[i]
                c[k] = acc
                if k:
                    spread += abs(acc)
            margin = -(c[0] + spread)
            if not margin > 0.0:
                return math.inf
            worst = max(worst, rs * _norm_inf(flow, 4) / margin)
        # the next period starts from the end of this one's last step, the forcing states reset
        mid[:] = matvec(E[0], mid)
        for i in range(4):
            w[i] = mid[i]
        for i in range(4, 7):
            w[i] = v_start[i]
        if p + 1 < n:
            _flow_step(ES[0], flow, nxt)
    # The powers last: a hopping orbit has already failed the walk (its first step in flight has no margin).
    jb = np.empty((4, 4))  # the monodromy in balanced coordinates
    for i in range(4):
        for j in range(4):
            jb[i, j] = jac[i, j] * scale[j] / scale[i]
    power = np.eye(4)
    nxt4 = np.empty((4, 4))
    bound = 1.0  # sup over the powers seen (J^0 = I)
    for _ in range(GAIN_POWERS):
        _mul4(jb, power, nxt4)
        power[:, :] = nxt4
        size = _norm_inf(power, 4)
        if size <= 1.0:
            break
        bound = max(bound, size)
    else:
        return math.inf
    return bound * worst


@_jit
def _flow_step(step, flow, scratch):
    """flow = step @ flow on the mechanical 4 x 4 blocks (in place; ``scratch`` at least 4 x 4)."""
    _mul4(step, flow, scratch)
    for i in range(4):
        for k in range(4):
            flow[i, k] = scratch[i, k]


@_jit
def _balanced_deviation(w, scale, z):
    d = 0.0
    for i in range(4):
        d = max(d, abs(w[i] - z[i] / scale[i]))
    return d


#: The hopping certificate (:func:`hopping_radius`): sub-steps per step where the orbit may come within
#: the largest gap of Xt = 1 (the fine grid of its bounds).
CERT_SUBSTEPS = 8
#: The certificate's bounds hold while the deviation changes Xt by at most this (the steps where the
#: orbit keeps this far from Xt = 1 are not refined).
CERT_GAP = 0.1
#: The slack ``eta`` of the bound ``sup |delta| <= (1 + eta) G |e0|``: each is tried, the largest ball kept.
CERT_ETAS = (0.03, 0.1, 0.3, 1.0)
#: The rates ``lam = mmax + share (1 - mmax)`` tried for the adapted norm (a slower rate costs contraction,
#: a faster one a larger K); the one that certifies the largest ball is kept.
CERT_RATES = (0.1, 0.25, 0.5, 0.75)
#: The share of the adapted norm's contraction ``1 - lam`` that the period map's remainder may take at the
#: ball's edge: there ``|e1|_* <= (lam + share (1 - lam)) |e0|_*``, a contraction for any share below 1,
#: and the remainder's share falls with the deviation (``I(eps) / eps`` falls with eps), so the rate
#: tends to ``lam``. The radius grows in proportion to the share where this bound is the one that binds
#: (most orbits); 0.9 leaves a tenth of ``1 - lam`` for rounding, far above the bounds' relative error.
CERT_REMAINDER_SHARE = 0.9
#: A deviation is accepted when its adapted norm is at most this share of the certified radius: the
#: bounds are exact-arithmetic ones computed in floating point from the orbit's point (relative errors
#: ~1e-12, and ~|z - x*| / CERT_GAP from walking z instead of the orbit), so a tenth is ample slack
#: (the orbit point's own error is added separately, see reaches).
CERT_SHARE = 0.9
#: Cells (steps and sub-steps) of an orbit above which no certificate is sized (the motion is followed).
CERT_MAX_CELLS = 4096


@_jit
def _mul4(a, b, out):
    """out = a @ b for 4x4 matrices (out not aliasing a or b): numba's @ calls BLAS, slow at this size."""
    for i in range(4):
        for j in range(4):
            acc = 0.0
            for k in range(4):
                acc += a[i, k] * b[k, j]
            out[i, j] = acc


@_jit
def _remainder_integral(eps, marg, slope, fine, count, length):
    """A bound of ``int (eps - |g*|)_+`` over the sub-steps (cell: ``|g*| >= marg``, ``|g*'| >= slope``).

    Per sub-step the smaller of ``eps^2 / slope`` (g* monotone with slope >= s there:
    ``int (eps - s |t - t0|)_+ dt = eps^2 / s``) and ``length (eps - marg)_+``; divided by ``eps`` it
    does not decrease with ``eps``.
    """
    total = 0.0
    for k in range(count):
        if fine[k]:
            part = length * max(eps - max(marg[k], 0.0), 0.0)
            if slope[k] > 0.0:
                part = min(part, eps * eps / slope[k])
            total += part
    return total


@_jit
def _fits(rho, eta, big_g, big_h, big_b, gain, lam, hj, gj, marg, slope, fine, count, length):
    """The conditions of :func:`hopping_radius` at ``|e0| <= rho`` with ``sup |delta| <= (1 + eta) G rho``."""
    eps = (1.0 + eta) * big_g * rho
    integral = _remainder_integral(eps, marg, slope, fine, count, length)
    if not big_h * integral <= 0.99 * eta * big_g * rho:
        return False
    if not gain * big_b * integral <= CERT_REMAINDER_SHARE * (1.0 - lam) * rho:
        return False
    for k in range(count):
        if not fine[k] and not gj[k] * rho + hj[k] * integral <= 0.99 * marg[k]:
            return False
    return True


@_jit
def _adapted(powers, p0, lam, e):
    """The adapted norm ``max_{p < p0} |J^p e| / lam^p`` (``powers[p] = J^p``; max norms)."""
    big, f = 0.0, 1.0
    for p in range(p0):
        for i in range(4):
            acc = 0.0
            for j in range(4):
                acc += powers[p, i, j] * e[j]
            big = max(big, abs(acc) / f)
        f *= lam
    return big


@_jit
def hopping_radius(S, z, n, mmax, scale, v_start, steps, period, h, hh, rec, powers):
    """(radius, p0, lam, K): the motion converges to the orbit through ``z`` from any deviation ``e`` with
    ``|e|_* <= radius`` (the adapted norm :func:`_adapted` of ``powers[:p0]`` and ``lam``; K bounds it,
    ``|e| <= |e|_* <= K |e|``); radius 0: no certificate (the motion is followed instead).

    Balanced coordinates, max norms; ``g = Xt - 1 = row . v``. The modes' matrices differ by rank one,
    ``M_contact - M_flight = d row`` (the tire force), so exactly, for the deviation ``e`` from the orbit
    ``x*`` and ``delta = row e``: ``e' = M_{mode*(t)} e + d rho``, ``rho = min(g* + delta, 0) - min(g*, 0)
    - [g* < 0] delta``, ``|rho| <= (|delta| - |g*|)_+``. The remainder of the linearised period map acts
    only where the orbit is closer to Xt = 1 than the deviation moves it.

    The orbit is walked once (``n`` periods): a step where its polynomial proves ``|g*| >= CERT_GAP``
    whole; every other step in ``CERT_SUBSTEPS`` sub-steps of length ``L``, each with rigorous bounds
    ``|g*| >= m`` and ``|g*'| >= s`` (Taylor in time about the sub-step's start, the third derivative
    bounded by the modes' ``|row M^3|_1`` and the state's growth ``e^{|M| L}``; ``g*'`` and ``g*''`` are
    continuous across a switch since ``row d = 0`` and ``g* = 0`` there). So ``int |rho| <= I(eps)``
    (:func:`_remainder_integral`) while ``|delta| <= eps`` on the sub-steps and rho vanishes on the
    steps (``|delta|`` below their margin). From the walk's transition matrices (exact between cell
    boundaries; within a cell ``|Q - I| <= e^{|M_4| L} - 1``, ``e^{|M_4| h} - 1`` in a step):
    ``G = sup |row Phi(t, 0)|_1`` over the sub-steps (``G_j`` in step j), ``H = sup |row Phi(t, sigma) d|``
    over sigma in a sub-step with ``m < CERT_GAP`` and t >= sigma in a sub-step (``H_j`` in step j),
    ``B = sup |Phi(nT, sigma) d|``. Variation of constants, and continuity in t: if ``|e0| <= rho``,
    ``eps = (1 + eta) G rho <= CERT_GAP``, ``H I(eps) < eta G rho`` and ``G_j rho + H_j I(eps) <
    margin_j`` on every step, then ``sup |delta| <= eps`` all period and the period map's remainder is
    ``|R| <= B I(eps)``. In the adapted norm ``|J e|_* <= lam |e|_*`` (``mmax < lam < 1``, :data:`CERT_RATES`;
    the powers of J are followed until ``|J^p| <= lam^p``), so with also ``K B I(eps) <= c (1 - lam) rho``
    (:func:`_fits`, c = :data:`CERT_REMAINDER_SHARE` < 1): ``|e1|_* <= (lam + c (1 - lam)) |e0|_*``. ``I(eps) / eps`` does not decrease with eps, so
    the conditions at rho hold at every smaller deviation: the ball ``|e|_* <= radius`` is invariant and
    the deviation shrinks geometrically in it, i.e. the motion converges to the orbit. The largest such
    rho (bisection, for each ``eta`` of :data:`CERT_ETAS`) is returned. Exact arithmetic; rounding and
    the orbit point's own error are left to the callers' share (:data:`CERT_SHARE`).
    """
    if not mmax < 1.0:
        return 0.0, 0, 1.0, 1.0
    q = CERT_SUBSTEPS
    cap = n * steps * q
    if cap > CERT_MAX_CELLS:
        return 0.0, 0, 1.0, 1.0
    ES, T, R, E = S[0], S[2], S[3], S[4]
    row = R[0][0].copy()
    mats = np.empty((2, 7, 7))
    for m in range(2):
        for i in range(7):
            for j in range(7):
                mats[m, i, j] = T[m][1, i, j] / hh
    jr = 0
    for i in range(4):
        if abs(row[i]) > abs(row[jr]):
            jr = i
    d = np.empty(4)
    for i in range(4):
        d[i] = (mats[0, i, jr] - mats[1, i, jr]) / row[jr]
    r1 = np.empty((2, 7))
    r2 = np.empty((2, 7))
    r3n = 0.0
    n7, n4 = 0.0, 0.0
    for m in range(2):
        for j in range(7):
            acc = 0.0
            for k in range(7):
                acc += row[k] * mats[m, k, j]
            r1[m, j] = acc
        for j in range(7):
            acc = 0.0
            for k in range(7):
                acc += r1[m, k] * mats[m, k, j]
            r2[m, j] = acc
        s3 = 0.0
        for j in range(7):
            acc = 0.0
            for k in range(7):
                acc += r2[m, k] * mats[m, k, j]
            s3 += abs(acc)
        r3n = max(r3n, s3)
        n7 = max(n7, _norm_inf(mats[m], 7))
        n4 = max(n4, _norm_inf(mats[m], 4))
    length = h / q
    dsub = math.expm1(n4 * length)
    dstep = math.expm1(n4 * h)
    grow = math.exp(n7 * length)
    sub = np.empty((2, 7, 7))
    for m in range(2):
        sub[m] = expm_taylor(T[m], length / hh)
    rowsum = abs(row[0]) + abs(row[1]) + abs(row[2]) + abs(row[3])
    dn = max(max(abs(d[0]), abs(d[1])), max(abs(d[2]), abs(d[3])))
    A = np.empty((cap, 4, 4))
    fine = np.zeros(cap, dtype=np.bool_)
    marg = np.empty(cap)
    slope = np.empty(cap)
    v = v_start.copy()
    for i in range(4):
        v[i] = z[i] / scale[i]
    acc = 0.0
    for i in range(7):
        acc += row[i] * v[i]
    mode = 0 if acc < 0.0 else 1
    phi4 = np.empty((4, 4))  # a sub-step's monodromy (mechanical block)
    count = 0
    for p in range(n):
        for j in range(steps):
            sign = -1.0 if mode == 0 else 1.0
            mid = matvec(E[mode], v)
            c = matvec(R[mode], mid)
            spread = 0.0
            for k in range(1, c.size):
                spread += abs(c[k])
            margin = sign * c[0] - spread
            if margin >= CERT_GAP:
                A[count] = ES[mode][:4, :4]
                marg[count] = margin
                count += 1
                v[:] = matvec(ES[mode], v)
                continue
            for i in range(q):
                vn = 0.0
                for k in range(7):
                    vn = max(vn, abs(v[k]))
                gv, g1, g2 = 0.0, 0.0, 0.0
                for k in range(7):
                    gv += row[k] * v[k]
                    g1 += r1[mode, k] * v[k]
                    g2 += r2[mode, k] * v[k]
                third = 0.5 * r3n * grow * vn * length * length
                b = g1 + g2 * length
                low = 0.0 if g1 * b <= 0.0 else min(abs(g1), abs(b))
                slope[count] = low - third
                m_low = abs(gv) - length * (abs(g1) + abs(g2) * length + third)
                marg[count] = m_low
                fine[count] = True
                if m_low > 0.0 and sign * gv > 0.0:  # no root of g* in the sub-step: no switch
                    A[count] = sub[mode][:4, :4]
                    v[:] = matvec(sub[mode], v)
                else:
                    phi4[:, :] = 0.0
                    for k in range(4):
                        phi4[k, k] = 1.0
                    mode, status = partial_step(S, v, mode, p * period + (j * q + i) * length, length, phi4, True, rec, 0, h, hh)
                    if status != OK:
                        return 0.0, 0, 1.0, 1.0
                    A[count] = phi4
                    sign = -1.0 if mode == 0 else 1.0
                count += 1
        for i in range(4, 7):
            v[i] = v_start[i]
    # G (sub-steps) and G_j (steps), from Phi(t_k) at the cell boundaries
    big_g = 0.0
    gj = np.zeros(count)
    ph = np.eye(4)
    nxt = np.empty((4, 4))
    for k in range(count + 1):
        rp = 0.0
        for j in range(4):
            acc = 0.0
            for i in range(4):
                acc += row[i] * ph[i, j]
            rp += abs(acc)
        if k == count or fine[k]:
            big_g = max(big_g, rp + dsub * rowsum * _norm_inf(ph, 4))
        else:
            gj[k] = rp + dstep * rowsum * _norm_inf(ph, 4)
        if k < count:
            _mul4(A[k], ph, nxt)
            ph[:, :] = nxt
    jb = ph  # the monodromy of the walk
    # H, H_j and B: from every cell where rho may act (a sub-step with |g*| possibly below the largest gap)
    big_h, big_b = 0.0, 0.0
    hj = np.zeros(count)
    box = np.empty(4)
    for i in range(4):
        box[i] = abs(d[i]) + dsub * dn  # Phi(t_{i+1}, sigma) d, sigma in the cell
    bn = dn * (1.0 + dsub)
    for a in range(count):
        if not (fine[a] and marg[a] < CERT_GAP):
            continue
        big_h = max(big_h, rowsum * dsub * dn)  # t in the same cell: row d = 0
        x = np.eye(4)
        for k in range(a + 1, count + 1):
            if k == count:
                for i in range(4):
                    acc = 0.0
                    for j in range(4):
                        acc += abs(x[i, j]) * box[j]
                    big_b = max(big_b, acc)
                break
            val = 0.0
            for j in range(4):
                acc = 0.0
                for i in range(4):
                    acc += row[i] * x[i, j]
                val += abs(acc) * box[j]
            if fine[k]:
                big_h = max(big_h, val + rowsum * dsub * _norm_inf(x, 4) * bn)
            else:
                hj[k] = max(hj[k], val + rowsum * dstep * _norm_inf(x, 4) * bn)
            _mul4(A[k], x, nxt)
            x[:, :] = nxt
    # For each rate lam between mmax and 1: K from the powers of J up to the first with |J^p| <= lam^p,
    # then the largest radius; the rate (and its powers) that certify the largest ball are kept.
    best, best_p0, best_lam, best_gain = 0.0, 0, 1.0, 1.0
    trial = np.empty_like(powers)  # J^p, computed once for all rates (the slowest rate needs the most)
    trial[0] = np.eye(4)
    have = 1
    for share in CERT_RATES:
        lam = mmax + share * (1.0 - mmax)
        gain, p0, f = 1.0, 0, 1.0
        for p in range(1, trial.shape[0]):
            if p == have:
                _mul4(jb, trial[p - 1], trial[p])
                have += 1
            f *= lam
            size = _norm_inf(trial[p], 4) / f
            if size <= 1.0:
                p0 = p
                break
            gain = max(gain, size)
        if p0 == 0:
            continue
        radius = _largest_radius(big_g, big_h, big_b, gain, lam, hj, gj, marg, slope, fine, count, length)
        if radius > best:
            best, best_p0, best_lam, best_gain = radius, p0, lam, gain
            powers[:p0] = trial[:p0]
    return best, best_p0, best_lam, best_gain


@_jit
def _largest_radius(big_g, big_h, big_b, gain, lam, hj, gj, marg, slope, fine, count, length):
    """The largest rho that :func:`_fits` (bisection in log rho, for each eta of :data:`CERT_ETAS`); 0: none."""
    best = 0.0
    for eta in CERT_ETAS:
        top = CERT_GAP / ((1.0 + eta) * big_g)
        if _fits(top, eta, big_g, big_h, big_b, gain, lam, hj, gj, marg, slope, fine, count, length):
            best = max(best, top)
            continue
        lo, hi = 1e-6 * top, top
        if not _fits(lo, eta, big_g, big_h, big_b, gain, lam, hj, gj, marg, slope, fine, count, length):
            continue
        for _ in range(16):
            mid_r = math.sqrt(lo * hi)
            if _fits(mid_r, eta, big_g, big_h, big_b, gain, lam, hj, gj, marg, slope, fine, count, length):
                lo = mid_r
            else:
                hi = mid_r
        best = max(best, lo)
    return best


@_jit
def _certified(radius, powers, p0, lam, slack, w, scale, z):
    """Is the deviation of ``w`` from ``z`` inside the certified ball (:func:`hopping_radius`), with ``slack``?"""
    if not radius > 0.0:
        return False
    e = np.empty(4)
    size = 0.0
    for i in range(4):
        e[i] = w[i] - z[i] / scale[i]
        size = max(size, abs(e[i]))
    # The adapted norm is at least max |e| (its p = 0 term, powers[0] = I exactly), so a deviation
    # that fails already there fails: the same answer without the p0 products (most periods of a
    # follow, far outside the ball).
    if not size + slack <= CERT_SHARE * radius:
        return False
    return _adapted(powers, p0, lam, e) + slack <= CERT_SHARE * radius
