"""What a run measures while it goes: observers for :func:`granular_column.solvers.observe`.

Each has ``times`` (the run's times it looks at; None: all of them), ``observe(t, first, w,
v)`` (the fields of the computed grains first .. first + len(w) - 1, 0-based; every other
grain at rest or dropped behind; True: stop the run) and ``result()``:

* :class:`PeakTrack`: the peak track (``models.peak.TRACK_COLUMNS``), optionally stopping the run
  once the velocity peak passes a depth;
* :class:`Snapshots`: copies of the computed fields at a few times;
* :class:`MinOverlap`: the smallest overlap each contact of a ``HertzColumn`` reached;
* :class:`BottomAtRest`: raises ``PulseAtBottomError`` once the last grains move.
"""

import numpy as np
import pandas as pd

from granular_column.errors import PulseAtBottomError
from granular_column.models.peak import TIE_COLUMNS, TRACK_COLUMNS, field_peaks, field_tie_peaks

# Grains at the bottom of the column that a measured run keeps clear of the pulse (BottomAtRest,
# scenes.nonlinear.max_stop_depth).
BOTTOM_GUARD = 16


class PeakTrack:
    """The peaks of w and v (:func:`models.peak.peaks`) at each of ``times``; with ``stop_depth``,
    the run stops at the first of them at which the velocity peak lies deeper.
    ``result()``: the track as a table, one row per time seen; with ``ties``, beside it the
    peaks read across the nearest grain midpoint (``models.peak.TIE_COLUMNS``: a step check's
    companion, ``measure.peaks.tie_jumps``; a measured track keeps TRACK_COLUMNS alone)."""

    def __init__(self, times, stop_depth=None, ties=False):
        self.times = np.asarray(times, dtype=float).reshape(-1)
        self.stop_depth = stop_depth
        self.ties = ties
        columns = len(TRACK_COLUMNS) + (len(TIE_COLUMNS) if ties else 0)
        self.rows = np.empty((len(self.times), columns))
        self.count = 0

    def observe(self, t, first, w, v):
        z_w, w_max, z_v, v_max = field_peaks(w, v)
        self.rows[self.count, : len(TRACK_COLUMNS)] = (t, z_w + first, w_max, z_v + first, v_max)
        if self.ties:
            tz_w, tw_max, tz_v, tv_max = field_tie_peaks(w, v)
            self.rows[self.count, len(TRACK_COLUMNS) :] = (tz_w + first, tw_max, tz_v + first, tv_max)
        self.count += 1
        return self.stop_depth is not None and bool(z_v + first > self.stop_depth)

    def recent(self, k):
        """The last ``k`` rows seen (fewer at the start), as an array of TRACK_COLUMNS."""
        return self.rows[max(0, self.count - k) : self.count]

    def result(self):
        columns = list(TRACK_COLUMNS) + (list(TIE_COLUMNS) if self.ties else [])
        return pd.DataFrame(self.rows[: self.count], columns=columns)


class Snapshots:
    """Copies of the computed fields at ``times``: ``result()`` is a list of (t, first, w, v)."""

    def __init__(self, times):
        self.times = np.asarray(times, dtype=float).reshape(-1)
        self.kept = []

    def observe(self, t, first, w, v):
        self.kept.append((float(t), int(first), w.copy(), v.copy()))

    def result(self):
        return self.kept


class MinOverlap:
    """The smallest overlap d_n (``HertzColumn.overlap``) each contact of ``column`` reached
    at ``times`` (None: every time of the run) while it was computed, its static overlap at
    the start. Behind a moving window a dropped contact keeps the smallest it reached before
    the window left it (the pulse and its wake up to the cut): the window keeps every grain
    whose motion can still change a measured peak, not the late wake's every wiggle."""

    def __init__(self, column, times=None):
        self.column = column
        self.times = times
        self.smallest = column.overlap(np.zeros(column.n_grains))

    def observe(self, t, first, w, v):
        # contacts first .. first + len(w) - 1; the grain below the window is at rest (w = 0)
        computed = slice(first, first + len(w))
        overlap = self.column.static_overlap[computed] + self.column.overlap_change(w)
        np.minimum(self.smallest[computed], overlap, out=self.smallest[computed])

    def result(self):
        return self.smallest


class BottomAtRest:
    """Raises ``PulseAtBottomError`` at the first of ``times`` (None: every time of the run)
    at which a velocity among the last ``guard`` grains of ``column`` exceeds ``rest`` times
    the largest: the pulse has reached the wall, and what is measured would include its
    reflection."""

    def __init__(self, column, rest=1e-8, guard=BOTTOM_GUARD, times=None):
        self.n_grains = column.n_grains
        self.rest = rest
        self.guard = guard
        self.times = times

    def observe(self, t, first, w, v):
        bottom = self.n_grains - self.guard - first  # index in v of the first guarded grain
        if bottom >= len(v):  # the window ends above them: they are at rest
            return
        if np.abs(v[max(bottom, 0) :]).max() > self.rest * np.abs(v).max():
            raise PulseAtBottomError(
                f"the pulse reached the bottom of the column (n_grains={self.n_grains}) by t={t:g}: "
                f"the last {self.guard} grains move faster than {self.rest:g} times the fastest; "
                "stop the run earlier (stop_depth) or lengthen the column"
            )

    def result(self):
        return None
