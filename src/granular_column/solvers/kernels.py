"""Numba kernels: tridiagonal products and the inner loops of every stepping method.

Every kernel works in place on the leading ``m`` grains given by ``diag`` and ``off``
(the diagonal and off-diagonal of A, see :meth:`Column.tridiagonal`). ``accel`` computes
-A x, the force per unit mass.
"""

import numpy as np
from numba import njit


@njit(cache=True)
def accel(x, diag, off, out):
    m = x.shape[0]
    out[0] = -diag[0] * x[0]
    for i in range(1, m):
        out[i] = -diag[i] * x[i] - off[i - 1] * x[i - 1]
    for i in range(m - 1):
        out[i] -= off[i] * x[i + 1]


@njit(cache=True)
def verlet(w, v, a, diag, off, dt, n_steps):
    """Velocity Verlet; ``a`` holds -A w on entry and on exit."""
    half = 0.5 * dt
    for _ in range(n_steps):
        for i in range(w.shape[0]):
            v[i] += half * a[i]
            w[i] += dt * v[i]
        accel(w, diag, off, a)
        for i in range(w.shape[0]):
            v[i] += half * a[i]


@njit(cache=True)
def splitting(w, v, a, diag, off, dt, n_steps, kicks, drifts):
    """Symmetric kick-drift splitting: kick k0, drift d0, kick k1, ..., ending on a kick.

    ``a`` holds -A w on entry and on exit, so the closing kick of one step is fused with
    the opening kick of the next (first same as last).
    """
    n_drifts = drifts.shape[0]
    for _ in range(n_steps):
        for s in range(n_drifts):
            kick = kicks[s] * dt
            drift = drifts[s] * dt
            for i in range(w.shape[0]):
                v[i] += kick * a[i]
                w[i] += drift * v[i]
            accel(w, diag, off, a)
        kick = kicks[n_drifts] * dt
        for i in range(w.shape[0]):
            v[i] += kick * a[i]


@njit(cache=True)
def rk4(w, v, diag, off, dt, n_steps):
    """Classical Runge-Kutta on the first-order system (w, v)' = (v, -A w)."""
    m = w.shape[0]
    a1 = np.empty(m)
    a2 = np.empty(m)
    a3 = np.empty(m)
    a4 = np.empty(m)
    tmp = np.empty(m)
    h2 = 0.5 * dt
    for _ in range(n_steps):
        accel(w, diag, off, a1)
        for i in range(m):
            tmp[i] = w[i] + h2 * v[i]
        accel(tmp, diag, off, a2)
        for i in range(m):
            tmp[i] = w[i] + h2 * v[i] + h2 * h2 * a1[i]
        accel(tmp, diag, off, a3)
        for i in range(m):
            tmp[i] = w[i] + dt * v[i] + dt * h2 * a2[i]
        accel(tmp, diag, off, a4)
        for i in range(m):
            # k-stages of w are v + (h/2) a_{j-1}; their weighted sum, written out
            w[i] += dt * v[i] + dt * dt / 6.0 * (a1[i] + a2[i] + a3[i])
            v[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])


@njit(cache=True)
def gear5(r, diag, off, dt, n_steps, corrector):
    """Gear predictor-corrector for x'' = -A x on the six scaled derivatives.

    ``r[k]`` holds dt^k x^(k) / k!, k = 0..5. The predictor is the Taylor (Pascal)
    shift; the corrector moves every r[k] by ``corrector[k]`` times the mismatch between
    the predicted r[2] and dt^2/2 times the force at the predicted position.
    """
    m = r.shape[1]
    a = np.empty(m)
    half_dt2 = 0.5 * dt * dt
    for _ in range(n_steps):
        for i in range(m):
            r0, r1, r2, r3, r4, r5 = r[0, i], r[1, i], r[2, i], r[3, i], r[4, i], r[5, i]
            r[0, i] = r0 + r1 + r2 + r3 + r4 + r5
            r[1, i] = r1 + 2 * r2 + 3 * r3 + 4 * r4 + 5 * r5
            r[2, i] = r2 + 3 * r3 + 6 * r4 + 10 * r5
            r[3, i] = r3 + 4 * r4 + 10 * r5
            r[4, i] = r4 + 5 * r5
        accel(r[0], diag, off, a)
        for i in range(m):
            mismatch = half_dt2 * a[i] - r[2, i]
            for k in range(6):
                r[k, i] += corrector[k] * mismatch


@njit(cache=True)
def chebyshev(w, v, diag, off, lam_max, c_cos, c_sinc, c_sin):
    """Exact propagator from Chebyshev series in B = 2A/lam_max - 1.

    With f = cos(sqrt(A) t), g = sin(sqrt(A) t)/sqrt(A), h = sqrt(A) sin(sqrt(A) t):
    w <- f w + g v and v <- -h w + f v, each series summed by the three-term recurrence
    T_{k+1}(B) x = 2 B T_k(B) x - T_{k-1}(B) x. Returns the new (w, v).
    """
    m = w.shape[0]
    scale = 2.0 / lam_max
    b_diag = scale * diag - 1.0
    b_off = scale * off
    new_w = c_cos[0] * w + c_sinc[0] * v
    new_v = c_cos[0] * v - c_sin[0] * w
    tw_prev, tv_prev = w.copy(), v.copy()
    tw, tv = np.empty(m), np.empty(m)
    tw_next, tv_next = np.empty(m), np.empty(m)
    _apply(w, b_diag, b_off, tw)
    _apply(v, b_diag, b_off, tv)
    degree = c_cos.shape[0] - 1
    for k in range(1, degree + 1):
        cf, cg, ch = c_cos[k], c_sinc[k], c_sin[k]
        for i in range(m):
            new_w[i] += cf * tw[i] + cg * tv[i]
            new_v[i] += cf * tv[i] - ch * tw[i]
        if k == degree:
            break
        _apply(tw, b_diag, b_off, tw_next)
        _apply(tv, b_diag, b_off, tv_next)
        for i in range(m):
            tw_next[i] = 2.0 * tw_next[i] - tw_prev[i]
            tv_next[i] = 2.0 * tv_next[i] - tv_prev[i]
        tw_prev, tw, tw_next = tw, tw_next, tw_prev
        tv_prev, tv, tv_next = tv, tv_next, tv_prev
    return new_w, new_v


@njit(cache=True)
def _apply(x, diag, off, out):
    """out = M x for the symmetric tridiagonal M given by ``diag`` and ``off``."""
    m = x.shape[0]
    for i in range(m):
        out[i] = diag[i] * x[i]
    for i in range(m - 1):
        out[i] += off[i] * x[i + 1]
        out[i + 1] += off[i] * x[i]
