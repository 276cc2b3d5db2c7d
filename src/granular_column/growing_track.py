"""STAND-IN for ``granular_column.tracking`` (branch deep-solver) until it lands: peak tracks
from today's growing window, :func:`simulate` in chunks of outputs plus
:func:`analysis.peak_track`. Same interface as ``tracking.track_peaks``; it costs O(N^2)
and is only for small columns. To be removed when the moving window is merged.
"""

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from granular_column.analysis import peak_track
from granular_column.solvers import simulate

CHUNK_BYTES = 64e6  # fields held at once


@dataclass
class PeakRun:
    track: pd.DataFrame  # t, z_w, w_max, z_v, v_max
    snapshots: list = field(default_factory=list)  # (t, first_grain, w_window, v_window)
    work: dict = field(default_factory=dict)
    wall_time: float = 0.0
    self_check: dict = field(default_factory=dict)


def track_peaks(
    column, times, *, snapshot_times=(), trail=None, method_options=None, progress=None, log=None
):
    """The peaks of w and v at ``times`` (the growing window: every grain the wave reached)."""
    times = np.asarray(times, dtype=float)
    options = dict(method_options or {})
    options.pop("window", None)  # the stand-in has only the growing window
    rows = max(1, int(CHUNK_BYTES // (16 * column.n_grains)))
    w, v = column.initial_state()
    t_now, tracks, snapshots, work = 0.0, [], [], {"grain_matvecs": 0}
    start = time.perf_counter()
    for first in range(0, len(times), rows):
        chunk = times[first : first + rows]
        result = simulate(column, chunk - t_now, "chebyshev", w0=w, v0=v, **options)
        tracks.append(peak_track(chunk, result.w, result.v))
        work["grain_matvecs"] += result.work["grain_matvecs"]
        for t in snapshot_times:
            hit = np.flatnonzero(np.isclose(chunk, t))
            if hit.size:
                snapshots.append((float(t), 1, result.w[hit[0]].copy(), result.v[hit[0]].copy()))
        w, v, t_now = result.w[-1].copy(), result.v[-1].copy(), float(chunk[-1])
        if progress is not None:
            progress(t_now, float(times[-1]))
    wall = time.perf_counter() - start
    return PeakRun(pd.concat(tracks, ignore_index=True), snapshots, work, wall, {"stand_in": True})


NS_PER_GRAIN_MATVEC = 4.0  # measured: N = 2e4, alpha = 2 (2.2 s for 5.7e8 grain-matvecs)


def estimate_resources(column, times, **_):
    """mem_mb and runtime (minutes) of :func:`track_peaks`: the growing window holds every
    grain the front reached, and each interval costs about sqrt(lambda_max) * interval
    products with A on it."""
    times = np.asarray(times, dtype=float)
    from granular_column import theory

    front = np.minimum(theory.front_position(times, column.alpha), column.n_grains)
    spans = np.diff(times, prepend=0.0)
    degree = 2 * np.sqrt(4 * front**column.gamma) * spans / 2 + 30
    grain_matvecs = float(np.sum(front * 2 * degree))
    runtime = grain_matvecs * NS_PER_GRAIN_MATVEC * 1e-9 / 60
    mem_mb = 200 + CHUNK_BYTES * 3 / 1e6
    return {"mem_mb": int(np.ceil(mem_mb)), "runtime": max(1, int(np.ceil(2 * runtime)))}
