"""The cut rule's flows (:mod:`.wake_cone`) on a column's travel tables, in numba.

A column with ``travel_table(energy)`` (the Hertz column: its ``front_reach`` is that table
read both ways, :mod:`granular_column.models.travel`) gives the rule the tables of its two
bounds, the energy bound at the run's energy and the static sound speed (energy 0). The
functions here are :class:`.wake_cone.WakeCone`'s ``back_edge`` (with its ``protected`` and
``_edge``) and :class:`.wake_cone.WakeCheck`'s carry of the fronts, each in one call, with the
same arithmetic, query by query: the same results bit for bit
(tests/test_moving_steppers.py compares them), without numpy's per-call cost on a few values,
which was most of the rule's. Another column (the linear one: a closed form) takes
:mod:`.wake_cone`'s numpy path.
"""

import numpy as np
from numba import njit

from granular_column.models.peak import LOBE_JUMP
from granular_column.models.travel import reach
from granular_column.solvers.window import PEAK_SPAN

# The edges WakeCone.back_edge tries before it takes the window's largest ratio
EDGE_TRIES = 3
# Relative margin below the least ratio of the two bounds' speeds under which the wake's flow
# alone is taken (Tables.speed_floor): far above the tables' rounding (~1e-16 relative)
FLOOR_MARGIN = 1e-6


class Tables:
    """The travel tables of the rule's two bounds: at the run's ``energy`` and static."""

    def __init__(self, column, energy):
        self.tables = (*column.travel_table(energy), *column.travel_table(0.0))
        # The least ratio, over the tables' segments (every contact, and beyond the last), of
        # the energy bound's speed to the static one, less FLOOR_MARGIN. A wake ratio rho below
        # it moves a front slower than the energy bound on every contact, so the wake's flow is
        # the nearer of the two (the farther back, backwards), and the energy bound's lookup
        # can be skipped: the same result. (1.00026 at eps = 100, N = 1e6, where rho is
        # 1.00001-1.00002 behind the pulse; 1 + 2.6e-9 at eps = 1e-3.)
        travel, _, travel_0, _ = self.tables
        ratio = np.diff(travel_0) / np.diff(travel)
        self.speed_floor = float(ratio.min()) / (1 + FLOOR_MARGIN)

    def carry(self, backs, fronts, origins, span, lookback, wake, previous, margin, first, width):
        """WakeCheck.step's carry of its groups of cuts (nearest front ``backs``, farthest
        ``fronts``, shallowest ``origins``) after ``span``, at the larger ratio of ``wake`` and
        ``previous`` (wake_cone.Wake; None: the energy bound alone, or no previous output) from
        ``lookback`` behind each front on. Returns the groups whose reach is ``first`` or deeper
        (the live ones; merged where their fronts span no more than ``width``,
        :func:`merge_groups`), the farthest reach of all (NaN propagates) and the largest ratio
        used (1.0 without a wake)."""
        now, prev = (_suffix(x) for x in (wake, previous))
        return _carry(
            backs, fronts, origins, span, lookback, *now, *prev, margin, first, width, self.tables,
            self.speed_floor,
        )  # fmt: skip

    def back_edge(self, i, t_c, offsets, span_ends, protected, edge):
        """WakeCone.back_edge in one call. ``protected``: (z0, length, protect, times, seen,
        peak, t_peak, stretch, lag_safety, lag_ratio), WakeCone.protected's arguments (``seen``:
        a peak was seen, at depth ``peak`` and time ``t_peak``); ``edge``: (margin, wake,
        speed_safety, fastest), the margin, the Wake of now (None: the energy bound alone), and
        the factors of WakeCone.predicted and WakeCone.lookback."""
        margin, wake, speed_safety, fastest = edge
        suffix, lo = _suffix(wake)
        return _back_edge(
            i, t_c, offsets, span_ends, *protected, margin, suffix, lo, speed_safety, fastest, self.tables,
            self.speed_floor,
        )  # fmt: skip


def _suffix(wake):
    """(suffix, lo) of a Wake; an empty suffix for None."""
    return (np.empty(0), 0) if wake is None else (wake.suffix, wake.lo)


@njit(cache=True, nogil=True)
def wake_ratio(suffix, lo, depth):
    """wake_cone.Wake.ratio of one depth (a wake's ``suffix`` and ``lo``; also +-inf)."""
    return suffix[int(min(max(np.floor(depth) - 1 - lo, 0.0), suffix.shape[0] - 1))]


@njit(cache=True, nogil=True)
def suffix_max(ratio, count):
    """wake_cone.Wake's suffix: the largest of max(ratio, 1) from each of the first ``count``
    contacts on (NaN propagates, as in numpy); [1.0] if count is 0."""
    if count == 0:
        return np.ones(1)
    out = np.empty(count)
    out[count - 1] = np.maximum(ratio[count - 1], 1.0)
    for k in range(count - 2, -1, -1):
        out[k] = np.maximum(out[k + 1], np.maximum(ratio[k], 1.0))
    return out


@njit(cache=True, nogil=True)
def later_outputs(i, n_out, offsets, span_ends):
    """The outputs the rule protects from output i on (WakeCone.back_edge): i + offsets below
    n_out, then, if any protected span ends from i on or the last output is not among them, the
    last output and those ends (an output listed twice gives the same edge twice)."""
    count = np.searchsorted(offsets, n_out - i)
    ends = span_ends[span_ends >= i]
    idx = i + offsets[:count]
    if ends.shape[0] or idx[-1] != n_out - 1:
        out = np.empty(count + 1 + ends.shape[0], np.int64)
        out[:count] = idx
        out[count] = n_out - 1
        out[count + 1 :] = ends
        return out
    return idx


@njit(cache=True, nogil=True)
def _protected(idx, z0, length, protect, times, seen, peak, t_peak, stretch, lag_safety, lag_ratio, tables):
    travel_0, grains_0 = tables[2], tables[3]
    out = np.empty(idx.shape[0])
    j = 0
    for k in range(idx.shape[0]):
        n = idx[k]
        lag = stretch * (lag_safety * lag_ratio * length[n] + PEAK_SPAN)
        ahead = z0[n]
        if seen:  # the peak of now may be a lobe that one behind overtakes
            travel, j = reach(peak, times[n] - t_peak, travel_0, grains_0, j)
            ahead = np.maximum(ahead, travel - stretch * LOBE_JUMP * length[n])
        out[k] = np.minimum(ahead - lag, protect[n])
    return out


@njit(cache=True, nogil=True)
def _back(z, tau, rho, tables, guess, floor):
    """WakeCone.back of one depth (rho < 0: the energy bound alone); ``guess`` holds the
    brackets of the last query in each table (see travel.reach), updated. Below ``floor``
    (Tables.speed_floor) the wake's flow is the deeper start: the energy bound's is skipped."""
    travel, grains, travel_0, grains_0 = tables
    z = np.maximum(z, 1.0)
    if rho >= 0.0:
        start, guess[1] = reach(z, -rho * tau, travel_0, grains_0, guess[1])
        if not rho < floor:
            energy, guess[0] = reach(z, -tau, travel, grains, guess[0])
            start = np.maximum(energy, start)
    else:
        start, guess[0] = reach(z, -tau, travel, grains, guess[0])
    return start if start > 1.0 else 0.0


@njit(cache=True, nogil=True)
def _edge(target, tau, rho, margin, tables, floor):
    free, cut = np.zeros(2, np.int64), np.zeros(2, np.int64)  # the brackets of the two flows
    z_b = np.inf
    for k in range(target.shape[0]):
        z_free = _back(target[k], tau[k], rho, tables, free, floor)
        edge = target[k] - margin * np.cbrt(np.maximum(target[k] - z_free, 0.0)) - 2 * margin
        z = _back(edge, tau[k], rho, tables, cut, floor) if edge > 1.0 else 0.0
        z_b = min(z_b, z)
    return z_b


@njit(cache=True, nogil=True)
def _back_edge(
    i, t_c, offsets, span_ends, z0, length, protect, times, seen, peak, t_peak, stretch, lag_safety,
    lag_ratio, margin, suffix, lo, speed_safety, fastest, tables, floor,
):  # fmt: skip
    idx = later_outputs(i, times.shape[0], offsets, span_ends)
    tau = times[idx] - t_c
    args = (z0, length, protect, times, seen, peak, t_peak, stretch, lag_safety, lag_ratio)
    target = _protected(idx, *args, tables)
    if not suffix.shape[0]:
        return _edge(target, tau, -1.0, margin, tables, floor)
    back = fastest * (times[i] - t_c)  # WakeCone.lookback of the span to output i
    rho = wake_ratio(suffix, lo, np.inf)
    for _ in range(EDGE_TRIES):
        z_b = _edge(target, tau, 1.0 + speed_safety * (rho - 1.0), margin, tables, floor)
        measured = wake_ratio(suffix, lo, z_b - back)
        if measured <= rho:
            return z_b
        rho = measured
    largest = 1.0 + speed_safety * (wake_ratio(suffix, lo, -np.inf) - 1.0)
    return _edge(target, tau, largest, margin, tables, floor)


@njit(cache=True, nogil=True)
def _carry(
    backs, fronts, origins, span, lookback, now, lo, prev, prev_lo, margin, first, width, tables, floor
):
    new_backs, new_fronts = np.empty_like(backs), np.empty_like(fronts)
    kept = np.empty_like(origins)
    rho_max, farthest = 1.0, -np.inf
    j, j_0, live = 0, 0, 0  # the brackets of the two tables' last lookups (travel.reach)
    for k in range(fronts.shape[0]):
        # the farthest front at the largest ratio any member meets (from the nearest on), the
        # nearest at the smallest (from the farthest on): one flow where they coincide
        front, rho, j, j_0 = _carried(
            fronts[k], backs[k], span, lookback, now, lo, prev, prev_lo, tables, floor, j, j_0
        )
        rho_max = max(rho_max, rho)
        back = front
        if backs[k] != fronts[k]:
            back, _, j, j_0 = _carried(
                backs[k], fronts[k], span, lookback, now, lo, prev, prev_lo, tables, floor, j, j_0
            )
        reached = front + margin * np.cbrt(np.maximum(front - origins[k], 0.0)) + 2 * margin
        farthest = np.maximum(farthest, reached)
        if reached >= first:
            new_backs[live], new_fronts[live], kept[live] = back, front, origins[k]
            live += 1
    backs, fronts, origins = merge_groups(new_backs[:live], new_fronts[:live], kept[:live], width)
    return backs, fronts, origins, farthest, rho_max


@njit(cache=True, nogil=True, inline="always")
def _carried(front, at, span, lookback, now, lo, prev, prev_lo, tables, floor, j, j_0):
    """A front after ``span``, at the larger ratio of the two wakes (``now``, ``prev``: their
    suffixes; empty: the energy bound alone, or no previous output) from ``lookback`` behind
    depth ``at`` on, and that ratio (1.0 without a wake); ``j``, ``j_0``: the brackets of the
    two tables (travel.reach), returned updated."""
    travel, grains, travel_0, grains_0 = tables
    if not now.shape[0]:
        reached, j = reach(front, span, travel, grains, j)
        return reached, 1.0, j, j_0
    rho = wake_ratio(now, lo, at - lookback)
    if prev.shape[0]:
        rho = max(rho, wake_ratio(prev, prev_lo, at - lookback))
    reached, j_0 = reach(front, rho * span, travel_0, grains_0, j_0)
    if not rho < floor:  # else the wake's flow is the nearer: the energy bound's is skipped
        energy, j = reach(front, span, travel, grains, j)
        reached = np.minimum(energy, reached)
    return reached, rho, j, j_0


@njit(cache=True, nogil=True)
def merge_groups(backs, fronts, origins, width):
    """Neighbouring groups of cuts (in the order given) whose fronts together span no more than
    ``width`` grains, merged: the nearest front, the farthest and the shallowest origin of each
    merged group (wake_cone.WakeCheck). Returns (backs, fronts, origins)."""
    count = 0
    for k in range(fronts.shape[0]):
        if count and max(fronts[k], fronts[count - 1]) - min(backs[k], backs[count - 1]) <= width:
            backs[count - 1] = min(backs[k], backs[count - 1])
            fronts[count - 1] = max(fronts[k], fronts[count - 1])
            origins[count - 1] = min(origins[k], origins[count - 1])
        else:
            backs[count], fronts[count], origins[count] = backs[k], fronts[k], origins[k]
            count += 1
    return backs[:count], fronts[:count], origins[:count]
