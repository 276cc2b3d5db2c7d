"""Numba kernels: the force, the inner loops of every stepping method, the Chebyshev series.

The stepping kernels work in place on the leading ``m`` grains of the column, given by the
springs ``k`` (``k[i]`` is the contact below grain i, ``k[m-1]`` the wall just below the
last one, see :attr:`Column.springs`). The force per unit mass on grain i is

    a_i = f_{i-1} - f_i,   f_i = k_i (w_i - w_{i+1}),   f_{-1} = 0 (free top), w_m = 0 (wall),

which is -A w. Sweeping the grains from the top, ``f_{i-1}`` is carried over from grain
i-1, so a grain can be updated as soon as its force is known: one pass over the arrays per
force. The loops are written so that LLVM vectorises them without ``fastmath`` (no
reassociation), which keeps every result reproducible bit for bit.
"""

import numpy as np
from numba import njit

# Kick-drift sweeps advanced together per pass over the column, and the chunk of grains they
# share: DEPTH sweeps of a chunk (w, v and k: 24 * CHUNK bytes) run while it sits in L1 cache.
DEPTH = 32
CHUNK = 1024
# Values below TINY are set to zero every DEPTH sweeps (or steps) and at the end of a call.
# Ahead of the wave the fields decay to zero through subnormal numbers, whose arithmetic is
# ~100x slower on x86; without the flush they made a Verlet run of the benchmark 4x slower.
# Such values are far below anything measured (the rest level of the active window is
# 1e-13) and the flush is deterministic.
TINY = 1e-250


@njit(cache=True)
def force(x, k, out):
    """out = -A x."""
    n = x.shape[0] - 1
    f_above = 0.0
    for i in range(n):
        f = k[i] * (x[i] - x[i + 1])
        out[i] = f_above - f
        f_above = f
    out[n] = f_above - k[n] * x[n]


@njit(cache=True)
def flush(x):
    """Set the entries of ``x`` below TINY in magnitude to zero (see TINY)."""
    for i in range(x.shape[0]):
        x[i] = x[i] if abs(x[i]) >= TINY else 0.0


@njit(cache=True)
def _sweep(w, v, k, kick, drift, f_above, wall):
    """Kick (v += kick * force) then drift (w += drift * v) each grain of these views, top down.

    Grains 0..len-2 take their lower neighbour from the view; the last one is only that
    neighbour, unless ``wall``: then it rests on the wall and is updated too. ``f_above`` is
    the contact force above the first grain; the one above the view's last grain is returned.
    """
    n = w.shape[0] - 1
    for i in range(n):
        f = k[i] * (w[i] - w[i + 1])
        v[i] += kick * (f_above - f)
        w[i] += drift * v[i]
        f_above = f
    if wall:
        v[n] += kick * (f_above - k[n] * w[n])
        w[n] += drift * v[n]
    return f_above


@njit(cache=True)
def kick_drift(w, v, k, dt, n_steps, kicks, drifts):
    """``n_steps`` steps of the symmetric splitting kick(kicks[0]) drift(drifts[0]) kick(kicks[1])
    ... drift(drifts[-1]) kick(kicks[-1]), each coefficient times ``dt``.

    The closing kick of a step is merged with the opening kick of the next, so a call costs
    ``n_steps * len(drifts) + 1`` forces. Each kick followed by its drift is one sweep (see
    :func:`_sweep`). DEPTH consecutive sweeps advance together over chunks of CHUNK grains,
    sweep j trailing one grain behind sweep j-1 (it needs w[i+1] after sweep j-1), so each
    chunk comes from memory once per DEPTH sweeps; the arithmetic is exactly that of one
    sweep after another.
    """
    if n_steps == 0:
        return
    m = w.shape[0]
    stages = drifts.shape[0]
    n_sweeps = n_steps * stages + 1
    kick = np.empty(DEPTH)
    drift = np.empty(DEPTH)
    carry = np.empty(DEPTH)
    for q0 in range(0, n_sweeps, DEPTH):
        depth = min(DEPTH, n_sweeps - q0)
        for j in range(depth):
            step, stage = divmod(q0 + j, stages)
            if step == n_steps:  # the closing kick of the last step
                kick[j], drift[j] = kicks[stages] * dt, 0.0
            else:
                merged = kicks[stages] if stage == 0 and step > 0 else 0.0
                kick[j], drift[j] = (kicks[stage] + merged) * dt, drifts[stage] * dt
            carry[j] = 0.0
        for c0 in range(0, m + depth - 1, CHUNK):
            for j in range(depth):
                lo, hi = max(c0 - j, 0), c0 + CHUNK - j  # sweep j's grains: lo..hi-1
                if hi >= m:
                    if lo < m:
                        _sweep(w[lo:], v[lo:], k[lo:], kick[j], drift[j], carry[j], True)
                elif hi > lo:
                    carry[j] = _sweep(
                        w[lo : hi + 1], v[lo : hi + 1], k[lo : hi + 1], kick[j], drift[j], carry[j], False
                    )
        flush(w)
        flush(v)


@njit(cache=True)
def rk4(w, v, k, dt, n_steps):
    """Classical Runge-Kutta on the first-order system (w, v)' = (v, -A w)."""
    m = w.shape[0]
    a1 = np.empty(m)
    a2 = np.empty(m)
    a3 = np.empty(m)
    a4 = np.empty(m)
    tmp = np.empty(m)
    h2 = 0.5 * dt
    for step in range(n_steps):
        if step % DEPTH == 0:
            flush(w)
            flush(v)
        force(w, k, a1)
        for i in range(m):
            tmp[i] = w[i] + h2 * v[i]
        force(tmp, k, a2)
        for i in range(m):
            tmp[i] = w[i] + h2 * v[i] + h2 * h2 * a1[i]
        force(tmp, k, a3)
        for i in range(m):
            tmp[i] = w[i] + dt * v[i] + dt * h2 * a2[i]
        force(tmp, k, a4)
        for i in range(m):
            # k-stages of w are v + (h/2) a_{j-1}; their weighted sum, written out
            w[i] += dt * v[i] + dt * dt / 6.0 * (a1[i] + a2[i] + a3[i])
            v[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
    flush(w)
    flush(v)


@njit(cache=True)
def _pascal(r0, r1, r2, r3, r4, r5):
    """Gear's predictor: the Taylor shift of the scaled derivatives by one step."""
    return (
        r0 + r1 + r2 + r3 + r4 + r5,
        r1 + 2 * r2 + 3 * r3 + 4 * r4 + 5 * r5,
        r2 + 3 * r3 + 6 * r4 + 10 * r5,
        r3 + 4 * r4 + 10 * r5,
        r4 + 5 * r5,
        r5,
    )


@njit(cache=True)
def _gear_grain(r0, r1, r2, r3, r4, r5, i, mismatch, c, predict):
    """Correct grain i by ``c`` times ``mismatch``, then predict it for the next step."""
    x0, x1, x2, x3, x4, x5 = (
        r0[i] + c[0] * mismatch,
        r1[i] + c[1] * mismatch,
        r2[i] + c[2] * mismatch,
        r3[i] + c[3] * mismatch,
        r4[i] + c[4] * mismatch,
        r5[i] + c[5] * mismatch,
    )
    if predict:
        x0, x1, x2, x3, x4, x5 = _pascal(x0, x1, x2, x3, x4, x5)
    r0[i], r1[i], r2[i], r3[i], r4[i], r5[i] = x0, x1, x2, x3, x4, x5


@njit(cache=True)
def _gear_sweep(r0, r1, r2, r3, r4, r5, k, half_dt2, c, predict):
    """Correct every grain from the force at its predicted position (and predict it again)."""
    n = r0.shape[0] - 1
    f_above = 0.0
    for i in range(n):
        f = k[i] * (r0[i] - r0[i + 1])  # r0[i+1] is still the prediction
        _gear_grain(r0, r1, r2, r3, r4, r5, i, half_dt2 * (f_above - f) - r2[i], c, predict)
        f_above = f
    _gear_grain(r0, r1, r2, r3, r4, r5, n, half_dt2 * (f_above - k[n] * r0[n]) - r2[n], c, predict)


@njit(cache=True)
def gear5(r, k, dt, n_steps, corrector):
    """Gear predictor-corrector for x'' = -A x on the six scaled derivatives.

    ``r[j]`` holds dt^j x^(j) / j!, j = 0..5. The predictor is the Taylor (Pascal) shift;
    the corrector moves every r[j] by ``corrector[j]`` times the mismatch between the
    predicted r[2] and dt^2/2 times the force at the predicted position. One sweep per step
    corrects a grain and predicts it for the next step right away.
    """
    if n_steps == 0:
        return
    r0, r1, r2, r3, r4, r5 = r[0], r[1], r[2], r[3], r[4], r[5]
    for i in range(r.shape[1]):
        r0[i], r1[i], r2[i], r3[i], r4[i], r5[i] = _pascal(r0[i], r1[i], r2[i], r3[i], r4[i], r5[i])
    half_dt2 = 0.5 * dt * dt
    for step in range(n_steps):
        if step % DEPTH == 0:
            for j in range(6):
                flush(r[j])
        _gear_sweep(r0, r1, r2, r3, r4, r5, k, half_dt2, corrector, step < n_steps - 1)
    for j in range(6):
        flush(r[j])


@njit(cache=True)
def chebyshev(w, v, diag, off, lam_max, c_cos, c_sinc, c_sin):
    """Exact propagator from Chebyshev series in B = 2A/lam_max - 1.

    With f = cos(sqrt(A) t), g = sin(sqrt(A) t)/sqrt(A), h = sqrt(A) sin(sqrt(A) t):
    w <- f w + g v and v <- -h w + f v, each series summed by the three-term recurrence
    T_{k+1}(B) x = 2 B T_k(B) x - T_{k-1}(B) x. One pass over the grains per degree does
    the product with B, the recurrence and the accumulation for both w and v.
    Returns the new (w, v).
    """
    m = w.shape[0]
    scale = 2.0 / lam_max
    b_diag = scale * diag - 1.0
    b_off = np.zeros(m + 1)  # b_off[i] couples grains i-1 and i; zero beyond both ends
    b_off[1:m] = scale * off
    new_w = c_cos[0] * w + c_sinc[0] * v
    new_v = c_cos[0] * v - c_sin[0] * w
    # padded copies: index i + 1 holds grain i, so that every grain has two neighbours
    tw_prev, tv_prev = np.zeros(m + 2), np.zeros(m + 2)
    tw_prev[1 : m + 1], tv_prev[1 : m + 1] = w, v
    tw, tv = np.zeros(m + 2), np.zeros(m + 2)
    for i in range(m):  # T_1 = B T_0
        tw[i + 1] = b_diag[i] * w[i] + b_off[i] * tw_prev[i] + b_off[i + 1] * tw_prev[i + 2]
        tv[i + 1] = b_diag[i] * v[i] + b_off[i] * tv_prev[i] + b_off[i + 1] * tv_prev[i + 2]
    degree = c_cos.shape[0] - 1
    for k in range(1, degree + 1):
        cf, cg, ch = c_cos[k], c_sinc[k], c_sin[k]
        if k == 1:
            for i in range(m):
                new_w[i] += cf * tw[i + 1] + cg * tv[i + 1]
                new_v[i] += cf * tv[i + 1] - ch * tw[i + 1]
            continue
        for i in range(m):  # T_k = 2 B T_(k-1) - T_(k-2), written over T_(k-2)
            nw = 2.0 * (b_diag[i] * tw[i + 1] + b_off[i] * tw[i] + b_off[i + 1] * tw[i + 2]) - tw_prev[i + 1]
            nv = 2.0 * (b_diag[i] * tv[i + 1] + b_off[i] * tv[i] + b_off[i + 1] * tv[i + 2]) - tv_prev[i + 1]
            tw_prev[i + 1] = nw
            tv_prev[i + 1] = nv
            new_w[i] += cf * nw + cg * nv
            new_v[i] += cf * nv - ch * nw
        tw_prev, tw = tw, tw_prev
        tv_prev, tv = tv, tv_prev
        if k % DEPTH == 0:
            flush(tw)
            flush(tv)
    flush(new_w)
    flush(new_v)
    return new_w, new_v


@njit(cache=True)
def chebyshev_top(diag, off, lam_max, a, b, m):
    """(sum_k a_k T_k(B) e_0, sum_k b_k T_k(B) e_0) on the first ``m`` grains, B = 2A/lam_max - 1
    and e_0 the top grain: series in A applied to a force on the top grain alone. T_k(B) e_0
    reaches k grains down, so degree k costs k grains."""
    n = diag.shape[0]
    m = min(m, n)
    scale = 2.0 / lam_max
    out_a = np.zeros(m)
    out_b = np.zeros(m)
    prev = np.zeros(m + 2)  # index i + 1 holds grain i
    cur = np.zeros(m + 2)
    prev[1] = 1.0
    out_a[0] = a[0]
    out_b[0] = b[0]
    degree = a.shape[0] - 1
    if degree == 0:
        return out_a, out_b
    cur[1] = scale * diag[0] - 1.0
    if m > 1:
        cur[2] = scale * off[0]
    for i in range(min(2, m)):
        out_a[i] += a[1] * cur[i + 1]
        out_b[i] += b[1] * cur[i + 1]
    for k in range(2, degree + 1):
        reach = min(k + 1, m)
        for i in range(reach):
            left = scale * off[i - 1] * cur[i] if i > 0 else 0.0
            right = scale * off[i] * cur[i + 2] if i + 1 < n else 0.0
            x = 2.0 * ((scale * diag[i] - 1.0) * cur[i + 1] + left + right) - prev[i + 1]
            prev[i + 1] = x
            out_a[i] += a[k] * x
            out_b[i] += b[k] * x
        prev, cur = cur, prev
    return out_a, out_b


@njit(cache=True)
def bessel_sequence(a, n):
    """J_0(a) .. J_(n-1)(a) by Miller's backward recurrence J_(k-1) = (2k/a) J_k - J_(k+1),
    started far above both n and a and normalised by J_0 + 2 sum_k J_2k = 1. Values below
    1e-250 of the largest come out as 0 (they are rescaled away on the way down)."""
    start = n + int(a + 12.0 * a ** (1.0 / 3.0) + 60.0)
    start += start % 2
    out = np.zeros(n)
    above, here = 0.0, 1e-300
    norm = 0.0
    for k in range(start, 0, -1):  # here = J_k (unnormalised); compute J_(k-1)
        below = (2.0 * k / a) * here - above
        if k < n:
            out[k] = here
        if k % 2 == 0:
            norm += 2.0 * here
        above, here = here, below
        if abs(here) > 1e250:
            above *= 1e-250
            here *= 1e-250
            norm *= 1e-250
            for j in range(k, n):
                out[j] *= 1e-250
    out[0] = here
    norm += here
    for j in range(n):
        out[j] /= norm
    return out
