"""Numba kernels of the exact methods (the Chebyshev series, the Bessel sequence), the flush of
tiny values that every kernel shares, and the windows' tests of the rest level and copies.

The steppers' kernels are written once over a force law in
:mod:`granular_column.solvers.laws.stepping`; they use DEPTH, CHUNK and :func:`flush` from
here. No ``fastmath`` (no reassociation): every result is reproducible bit for bit.
"""

import numpy as np
from numba import njit
from numba.extending import register_jitable

# Kick-drift sweeps advanced together per pass over the column, and the chunk of grains they
# share: DEPTH sweeps of a chunk (w, v and k: 24 * CHUNK bytes) run while it sits in L1 cache.
DEPTH = 32
CHUNK = 1024
# A compute-bound law's (Hertz: the square root bounds its sweep in cache) blocked loop: only
# above COMPUTE_BLOCK_ABOVE grains, where its arrays (w, v, s, sp: 32 bytes a grain) leave the
# last-level cache, over chunks of COMPUTE_CHUNK grains (in L2: a chunk's fixed cost per sweep
# made 1024 grains slower; docs/benchmarks.md, "kernels and the arithmetic limit").
COMPUTE_CHUNK = 4096
COMPUTE_BLOCK_ABOVE = 2**19
# Values below TINY are set to zero every DEPTH sweeps (or steps) and at the end of a call.
# Ahead of the wave the fields decay to zero through subnormal numbers, whose arithmetic is
# ~100x slower on x86; without the flush they made a Verlet run of the benchmark 4x slower.
# Such values are far below anything measured (the rest level of the active window is
# 1e-13) and the flush is deterministic.
TINY = 1e-250


@register_jitable
def flush_tiny(x):
    """Set the entries of ``x`` below TINY in magnitude to zero (see TINY): inlined where it is
    called. A function that a kernel holds in a cell (laws.stepping) is pickled into the
    kernel's cache key by value, with the globals it reads: a plain function pickles by
    name, a jitted one with an id of its process, which would give every job its own key."""
    for i in range(x.shape[0]):
        x[i] = x[i] if abs(x[i]) >= TINY else 0.0


flush = njit(cache=True)(flush_tiny)  # the same, compiled once (the exact methods' kernels)


@njit(cache=True, nogil=True)
def moving_extent(w, v, rest):
    """The number of leading grains that hold every |w| or |v| above ``rest`` (at least 1)."""
    for i in range(w.shape[0] - 1, -1, -1):
        if abs(w[i]) > rest or abs(v[i]) > rest:
            return i + 1
    return 1


@njit(cache=True, nogil=True)
def padded(x, m):
    """A copy of the first ``m`` entries of ``x``, padded with zeros if it has fewer (a
    window's fields before each interval: numba's one call costs less than numpy's two)."""
    out = np.zeros(m)
    k = min(m, x.shape[0])
    out[:k] = x[:k]
    return out


@njit(cache=True, nogil=True)
def padded_pair(w, v, m):
    """(padded(w, m), padded(v, m)): a plain state's resize in one call."""
    return padded(w, m), padded(v, m)


@njit(cache=True, nogil=True)
def at_rest(w, v, start, rest):
    """Whether every |w| and |v| from grain ``start`` on is at most ``rest`` (not for nan)."""
    for i in range(start, w.shape[0]):
        if not (abs(w[i]) <= rest and abs(v[i]) <= rest):
            return False
    return True


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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
