"""The one timer of the project: the work-precision studies and the benchmarks time their runs
with it, so that their wall times are measured the same way.

:func:`time_calls` runs a call up to ``repeats`` times and keeps every wall time
(``time.perf_counter`` around the call); a first run longer than ``single_run_above_s`` is
not repeated. :func:`timed_run` is the work-precision studies' form: one method on one task.
Warm the method up first (its first call compiles or loads the kernels).
"""

import time
from dataclasses import dataclass

import numpy as np

from granular_column.errors import UnstableIntegrationError
from granular_column.solvers.run import simulate


@dataclass(frozen=True)
class Timing:
    """The wall times of a timed call: ``walls`` in seconds, one per run; ``result`` the first
    run's return value; ``error`` the message of the exception that stopped the last run."""

    result: object
    walls: tuple
    error: str = ""

    @property
    def runs(self) -> int:
        return len(self.walls)

    @property
    def median(self) -> float:
        return float(np.median(self.walls))

    @property
    def min(self) -> float:
        return float(np.min(self.walls))

    @property
    def max(self) -> float:
        return float(np.max(self.walls))


def time_calls(call, repeats=3, single_run_above_s=float("inf"), catch=()) -> Timing:
    """Time ``call()`` (no arguments) ``repeats`` times, or once if the first run takes longer
    than ``single_run_above_s``. An exception of a type in ``catch`` stops the timing: its
    run's time, up to the exception, is the last wall time and its message the error."""
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got repeats={repeats!r}")
    walls, result = [], None
    for i in range(repeats):
        start = time.perf_counter()
        try:
            out = call()
        except catch as error:
            walls.append(time.perf_counter() - start)
            return Timing(result, tuple(walls), str(error))
        walls.append(time.perf_counter() - start)
        result = out if i == 0 else result
        if walls[0] > single_run_above_s:
            break
    return Timing(result, tuple(walls))


def timed_run(column, times, method, options, repeats=3, single_run_above_s=1.0):
    """Run ``method`` and time it, the one timing of both work-precision studies: the median
    of ``repeats`` runs, or one run if the first takes longer than ``single_run_above_s``.
    Warm the method up first (:func:`~granular_column.studies.variants.warm_up`).

    Returns (result, wall_s, runs, error): ``result`` is None and ``error`` the message
    when the method went unstable; ``wall_s`` is then the time at which it was stopped.
    """
    timing = time_calls(
        lambda: simulate(column, times, method, **options),
        repeats,
        single_run_above_s,
        catch=(UnstableIntegrationError,),
    )
    if timing.error:
        return None, timing.walls[-1], timing.runs, timing.error
    return timing.result, timing.median, timing.runs, ""
