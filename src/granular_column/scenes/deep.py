"""Peaks measured while simulating: the deep scene's runs keep the peak track and a few
snapshots, never the fields of every output (memory O(window), not O(N x outputs)).

* :func:`track_peaks` runs chebyshev (by default with ``window="moving"``) and returns a
  :class:`PeakRun`: the track (the columns of ``peak_track``), the snapshots, the
  work, the wall time and the moving window's self-check (log it; a failed check raises
  ``solvers.MovingWindowError``).
* :func:`peak_deviation` compares two tracks (max relative difference of the peaks).

The run's cost model is :mod:`granular_column.cost.moving`.
"""

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from granular_column.errors import ConfigError
from granular_column.measure.observers import PeakTrack, Snapshots
from granular_column.models.column import Column
from granular_column.models.peak import TRACK_COLUMNS
from granular_column.reads import Keys
from granular_column.solvers.run import check_times, observe

# What the deep scene's scripts read of its block (granular_column.reads): a run (track_deep)
# and the fit of its track (fit_deep)
RUN = Keys(("interval", "n_grains", "stop_depth"), {"options": {}})
FIT = Keys(("ahead", "n_grains"), parts={"fit": Keys(("lag", "models", "z_min"), {"p_bounds": None})})


@dataclass
class PeakRun:
    """What :func:`track_peaks` measured.

    ``track``: one row per output time, the columns of :func:`peak_track` (t, z_w,
    w_max, z_v, v_max), with its parabola. ``snapshots``: (t, first, w, v) for each snapshot
    time, ``w`` and ``v`` the computed grains first .. first + len(w) - 1 (0-based; depth z =
    first + 1 + index), every other grain being at rest ahead or dropped behind. ``work``
    and ``wall_time`` as in :class:`~granular_column.solvers.SimulationResult`;
    ``self_check``: what the moving window's run-time check measured (empty otherwise).
    """

    track: pd.DataFrame
    snapshots: list = field(default_factory=list)
    work: dict = field(default_factory=dict)
    wall_time: float = 0.0
    self_check: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)


def track_peaks(
    column: Column, times, *, snapshot_times=(), trail=None, method_options=None, progress=None, log=None
):
    """Run ``chebyshev`` from the paper's kick and measure the peaks at every entry of ``times``:
    one run (``solvers.run.observe``) with the observers ``PeakTrack`` and ``Snapshots``.

    ``snapshot_times``: a subset of ``times`` at which the computed fields are kept.
    ``trail``: the span behind the k=0 front z0(t) (``theory.front_position``) that each
    snapshot must hold, in grains: a number, or a function of z0 (for Fig 7's x >= -12:
    ``lambda z0: 12 * theory.pulse_length(z0, alpha)``); the moving window keeps it at the
    snapshot times only. The peaks are always kept (see :mod:`granular_column.solvers.window.linear_cone`).
    ``method_options``: chebyshev's options; the default window is ``"moving"``
    (``window=True`` gives the growing window, the reference). ``progress(t, t_end)`` is
    called after every output; ``log`` (a ``logging.Logger``) gets the run's summary and
    its self-check. Raises ``MovingWindowError`` when the self-check fails.
    """
    times = check_times(times)
    snapshot_times = np.asarray(snapshot_times, dtype=float).reshape(-1)
    missing = snapshot_times[~np.isin(snapshot_times, times)]
    if missing.size:
        raise ConfigError(f"snapshot_times must be a subset of times; not in times: {missing[:5].tolist()}")
    options = {"window": "moving", **(method_options or {})}
    if options["window"] == "moving":
        options.setdefault("trail", trail)
        options.setdefault("trail_times", snapshot_times)
    elif trail is not None:
        options.pop("trail", None)  # the growing window keeps every grain behind the front
    track, snapshots = PeakTrack(times), Snapshots(snapshot_times)
    run = observe(column, times, [track, snapshots], "chebyshev", progress=progress, **options)
    if log is not None:
        log.info(
            "track_peaks: alpha=%g N=%d, %d outputs to t=%g, window=%r: %.2f s, work %s",
            column.alpha,
            column.n_grains,
            len(times),
            times[-1],
            options["window"],
            run.wall_time,
            run.work,
        )
        if run.self_check:
            log.info("moving-window self-check: %s", run.self_check)
    return PeakRun(*run.results, run.work, run.wall_time, run.self_check, run.options)


def peak_deviation(track, reference):
    """Largest relative difference of the peaks (z and amplitude, of w and of v) of two tracks
    at the same times: max |a - b| / |b| over rows and the four columns."""
    if not np.array_equal(track["t"].to_numpy(), reference["t"].to_numpy()):
        raise ValueError("the two tracks must have the same times")
    cols = list(TRACK_COLUMNS[1:])
    a, b = track[cols].to_numpy(), reference[cols].to_numpy()
    return float(np.max(np.abs(a - b) / np.abs(b)))
