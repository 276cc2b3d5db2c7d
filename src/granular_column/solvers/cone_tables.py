"""The cut rule's flows (:mod:`.step_cone`) on a column's travel tables, in numba.

A column with ``travel_table(energy)`` (the Hertz column: its ``front_reach`` is that table
read both ways, :mod:`granular_column.models.travel`) gives the rule the tables of its two
bounds, the energy bound at the run's energy and the static sound speed (energy 0). The
functions here are :class:`.step_cone.StepCone`'s ``_edge`` and :class:`.step_cone.ConeCheck`'s
carry of the fronts with the same arithmetic, query by query: the same results bit for bit
(tests/test_moving_steppers.py compares them), without numpy's per-call cost on a few values,
which was most of the rule's. Another column (the linear one: a closed form) takes
:mod:`.step_cone`'s numpy path.
"""

import numpy as np
from numba import njit

from granular_column.models.travel import reach


class Tables:
    """The travel tables of the rule's two bounds: at the run's ``energy`` and static."""

    def __init__(self, column, energy):
        self.tables = (*column.travel_table(energy), *column.travel_table(0.0))

    def edge(self, target, tau, rho, margin):
        """StepCone._edge (``rho`` None: the energy bound alone)."""
        return _edge(target, tau, -1.0 if rho is None else rho, margin, self.tables)

    def carry(self, fronts, origins, span, lookback, wake, previous, margin):
        """ConeCheck.step's fronts after ``span`` and their reaches, each front at the larger
        ratio of ``wake`` and ``previous`` (step_cone.Wake; None: the energy bound alone, or
        no previous output) from ``lookback`` behind it on; and the largest ratio used (1.0
        without a wake)."""
        now, prev = (_suffix(x) for x in (wake, previous))
        return _carry(fronts, origins, span, lookback, *now, *prev, margin, self.tables)


def _suffix(wake):
    """(suffix, lo) of a Wake; an empty suffix for None."""
    return (np.empty(0), 0) if wake is None else (wake.suffix, wake.lo)


@njit(cache=True)
def wake_ratio(suffix, lo, depth):
    """step_cone.Wake.ratio of one depth (a wake's ``suffix`` and ``lo``; also +-inf)."""
    return suffix[int(min(max(np.floor(depth) - 1 - lo, 0.0), suffix.shape[0] - 1))]


@njit(cache=True)
def _back(z, tau, rho, tables, guess):
    """StepCone.back of one depth (rho < 0: the energy bound alone); ``guess`` holds the
    brackets of the last query in each table (see travel.reach), updated."""
    travel, grains, travel_0, grains_0 = tables
    z = np.maximum(z, 1.0)
    start, guess[0] = reach(z, -tau, travel, grains, guess[0])
    if rho >= 0.0:
        static, guess[1] = reach(z, -rho * tau, travel_0, grains_0, guess[1])
        start = np.maximum(start, static)
    return start if start > 1.0 else 0.0


@njit(cache=True)
def _edge(target, tau, rho, margin, tables):
    free, cut = np.zeros(2, np.int64), np.zeros(2, np.int64)  # the brackets of the two flows
    z_b = np.inf
    for k in range(target.shape[0]):
        z_free = _back(target[k], tau[k], rho, tables, free)
        edge = target[k] - margin * np.cbrt(np.maximum(target[k] - z_free, 0.0)) - 2 * margin
        z = _back(edge, tau[k], rho, tables, cut) if edge > 1.0 else 0.0
        z_b = min(z_b, z)
    return z_b


@njit(cache=True)
def _carry(fronts, origins, span, lookback, now, lo, prev, prev_lo, margin, tables):
    travel, grains, travel_0, grains_0 = tables
    new = np.empty_like(fronts)
    reaches = np.empty_like(fronts)
    rho_max = 1.0
    j, j_0 = 0, 0
    for k in range(fronts.shape[0]):
        front, j = reach(fronts[k], span, travel, grains, j)
        if now.shape[0]:
            rho = wake_ratio(now, lo, fronts[k] - lookback)
            if prev.shape[0]:
                rho = max(rho, wake_ratio(prev, prev_lo, fronts[k] - lookback))
            rho_max = max(rho_max, rho)
            static, j_0 = reach(fronts[k], rho * span, travel_0, grains_0, j_0)
            front = np.minimum(front, static)
        new[k] = front
        reaches[k] = front + margin * np.cbrt(np.maximum(front - origins[k], 0.0)) + 2 * margin
    return new, reaches, rho_max
