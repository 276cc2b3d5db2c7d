"""The windows of the solvers: the active window's size and guard (this module: how many grains
an output interval computes, the solvers' and the cost models' one copy), and the moving
window, one subsystem for every method that has it:

* :mod:`.driver`: the one driver loop (``WindowRun``) over a propagator (the solver: chebyshev
  or a stepper, :class:`.driver.Propagator`) and a cut rule (:class:`.driver.CutRule`);
* the two cut rules: :mod:`.linear_cone` (the linear column's long-wave cone, chebyshev's) and
  :mod:`.wake_cone` (the energy bound and the measured wake, the steppers'), with the wake
  cone's numba flows in :mod:`.cone_tables`;
* :mod:`.check`: the self-check (the shadow window) and its report, ``self_check``;
* :mod:`.options`: the options of ``window="moving"``, declared once.
"""

import math

import numpy as np

from granular_column.models.column import NUMBER

# Grains at the window's end that must stay at rest over an interval (else it is redone on a
# larger window).
WINDOW_GUARD = 16
# The growing window's margin ahead of the long-wave reach: a quarter of the depth reached.
REACH_MARGIN = 1.25
# Grains the measurement needs beside the peak grain: the parabola's two neighbours and one
# more, so that a shift of the argmax by one grain is still inside (the moving window keeps them).
PEAK_SPAN = 3
# The later outputs at which a cut rule is evaluated, counted from the next one: all of the next
# 32, then geometrically spaced (the bound is smooth in t), plus the last and every snapshot.
LATER_OFFSETS = np.unique(np.concatenate([np.arange(32), np.geomspace(32, 1e8, 160).astype(np.int64)]))


def window_size(column, edge, span, energy=None, airy=None, widen=1.0):
    """Grains (from the top, at most ``n_grains``) to compute over an interval of ``span``
    when grain ``edge`` (1-based) is the last one above the rest level: where a long wave
    from there can travel (``column.front_reach``, at ``energy`` for a nonlinear column;
    None: the column's default), plus a margin for the dispersive front ahead of it, plus
    2 WINDOW_GUARD grains that must stay at rest.

    The margin is ``REACH_MARGIN`` times the reach (the growing window), or, with ``airy``,
    ``airy`` grains per cube root of the reach (the moving window's Airy tail), the span
    ahead of ``edge`` then stretched by ``widen`` (a retry). ``edge`` and ``span`` may be
    arrays (the cost models); the result is a float (array) of whole grains.
    """
    reach = column.front_reach(edge, span) if energy is None else column.front_reach(edge, span, energy)
    if isinstance(reach, NUMBER) and isinstance(edge, NUMBER) and math.isfinite(reach):  # one query:
        if airy is None:  # the same arithmetic without numpy's per-call cost
            size = math.ceil(REACH_MARGIN * reach) + 2 * WINDOW_GUARD
        else:
            size = math.ceil(edge + widen * (reach - edge + airy * math.cbrt(reach) + 2 * WINDOW_GUARD))
        return float(min(column.n_grains, size))
    if airy is None:
        size = np.ceil(REACH_MARGIN * reach) + 2 * WINDOW_GUARD
    else:
        size = np.ceil(edge + widen * (reach - edge + airy * np.cbrt(reach) + 2 * WINDOW_GUARD))
    return np.minimum(column.n_grains, size)
