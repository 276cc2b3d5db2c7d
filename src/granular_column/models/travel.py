"""Travel tables: the depth a wave reaches at a sound speed given per contact.

A table is the travel time from grain 1 to each grain n (``travel``, increasing) and the
grains themselves (``grains``: 1 .. n, then one point far beyond the last grain, reached at
its speed); the reach of a wave from depth z after time t is the table read both ways,
np.interp(np.interp(z, grains, travel) + t, travel, grains). ``HertzColumn.front_reach``
reads its tables here (``HertzColumn.travel_table``), and so does the moving window's cut
rule (:mod:`granular_column.solvers.window.wake_cone`), in numba, one query at a time: numpy's
per-call cost on a few values is most of a query's.
"""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def travel_reach(z, t, travel, grains):
    """:func:`reach` of each z and t, elementwise (a single z or t broadcast)."""
    size = max(z.shape[0], t.shape[0])
    out = np.empty(size)
    j = 0
    for k in range(size):
        out[k], j = reach(z[k if z.shape[0] > 1 else 0], t[k if t.shape[0] > 1 else 0], travel, grains, j)
    return out


@njit(cache=True, nogil=True)
def reach(x, dt, travel, grains, j):
    """np.interp(np.interp(x, grains, travel) + dt, travel, grains) for one depth ``x`` and
    time ``dt``: the same arithmetic (the grains are unit-spaced up to n, so the first lookup
    needs no search). ``j`` is a guess of the bracket of the second lookup (the last query's:
    queries that follow each other closely cost a few steps); returns (depth, bracket)."""
    n = grains.shape[0] - 1
    if x != x or dt != dt:
        return np.nan, j
    if x <= 1.0:
        tau = travel[0]
    elif x < n:
        i = int(x) - 1
        tau = (travel[i + 1] - travel[i]) * (x - (i + 1.0)) + travel[i]  # grains[i] = i + 1
    elif x < grains[n]:
        slope = (travel[n] - travel[n - 1]) / (grains[n] - grains[n - 1])
        tau = slope * (x - grains[n - 1]) + travel[n - 1]
    else:
        tau = travel[n]
    tau += dt
    if tau <= travel[0]:
        return grains[0], j
    if tau >= travel[n]:
        return grains[n], j
    j = min(max(j, 0), n - 1)  # the guess, moved at the speed of its bracket
    ahead = (tau - travel[j]) / (travel[j + 1] - travel[j])
    j = _bracket(travel, tau, j + int(max(min(ahead, n), -n)))
    if j < n - 1:  # unit-spaced: grains[j + 1] - grains[j] = 1 (no load of the grains)
        return 1.0 / (travel[j + 1] - travel[j]) * (tau - travel[j]) + (j + 1.0), j
    return (grains[j + 1] - grains[j]) / (travel[j + 1] - travel[j]) * (tau - travel[j]) + grains[j], j


@njit(cache=True, nogil=True)
def _bracket(x, value, j):
    """The j with x[j] <= value < x[j + 1] (x increasing, x[0] <= value < x[-1]), searched from
    the guess ``j`` outwards (doubling the stride) and then by bisection."""
    last = x.shape[0] - 1
    lo, hi, stride = min(max(j, 0), last - 1), 0, 1
    if x[lo] <= value:
        hi = lo + 1
        while hi < last and x[hi] <= value:
            lo, hi, stride = hi, min(hi + stride, last), 2 * stride
    else:
        hi = lo
        lo = max(hi - stride, 0)
        while lo > 0 and x[lo] > value:
            hi, lo, stride = lo, max(lo - 2 * stride, 0), 2 * stride
    while hi - lo > 1:  # x[lo] <= value < x[hi]
        mid = (lo + hi) // 2
        if x[mid] <= value:
            lo = mid
        else:
            hi = mid
    return lo
