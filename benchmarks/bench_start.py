"""What a workflow start costs: the dry run, and the two parts of it that issue 30 made cheaper.

Tables (markdown), by name (``--tables``, default all):

- ``replay``: the energy bound of the deep scene's window replay (``cost.hertz.ReplayColumn``,
  interpolated from REPLAY_GRAINS depths) against the exact one (``HertzColumn.max_overlap``,
  a root for every contact) at N grains (default 10^6), epsilon = 1e-3, 1, 100, 1e5, at the
  kick's bound: the largest relative difference and the wall time of each (one call, a fresh
  column: the bound is cached on it);
- ``intervals``: ``steppers._stability_interval`` of rkn4 and rk4 (undamped, as every
  nonlinear job asks once) and of rk4 at damping mu = 4 (as the loss map asks 17 per cell), its
  cache cleared, median of 5;
- ``dry-run``: ``snakemake -n all --forceall --cores 1`` in the project's root, wall time,
  median of 3 (every job of ``all`` planned, with its resources).

Pinned to one core (the dry run's Snakemake too); each run appends a record
(benchmarks/results/start/).

    python -m benchmarks.bench_start [--tables replay,intervals,dry-run] [--n-grains N]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import subprocess
import sys

import numpy as np

from granular_column.cost.hertz import KICK_BOUND, ReplayColumn
from granular_column.models.hertz import HertzColumn
from granular_column.solvers import steppers

EPSILONS = (1e-3, 1.0, 100.0, 1e5)


def replay_table(record, n=1_000_000):
    print(f"## The replay's energy bound against the exact one (N = {n})\n")
    print("| epsilon | largest relative difference | exact (s) | replay (s) |\n|---:|---:|---:|---:|")
    for epsilon in EPSILONS:
        exact, replay = (
            _common.time_calls(lambda kind=kind: kind(1.5, n, epsilon).max_overlap(KICK_BOUND), 1)  # noqa: B023
            for kind in (HertzColumn, ReplayColumn)
        )
        difference = float(np.max(np.abs(replay.result / exact.result - 1)))
        record.value(f"replay/eps={epsilon:g}/difference", difference)
        record.time(f"replay/eps={epsilon:g}/exact", exact.walls)
        record.time(f"replay/eps={epsilon:g}/replay", replay.walls)
        print(f"| {epsilon:g} | {difference:.2g} | {exact.median:.3f} | {replay.median:.3f} |", flush=True)
    print()


def intervals_table(record):
    print("## Stability intervals (median of 5, the cache cleared)\n")
    print("| method | damping | interval | s |\n|---|---:|---:|---:|")
    for cls, damping in ((steppers.RKN4, 0.0), (steppers.RK4, 0.0), (steppers.RK4, 4.0)):
        shape = (("damping", damping),) if damping else ()

        def interval(cls=cls, shape=shape):
            steppers._stability_interval.cache_clear()
            return steppers._stability_interval(cls, shape)

        timing = _common.time_calls(interval, 5)
        record.time(f"intervals/{cls.name}/mu={damping:g}", timing.walls)
        print(f"| {cls.name} | {damping:g} | {timing.result:.6g} | {timing.median:.4f} |", flush=True)
    print()


def dry_run_table(record):
    command = [sys.executable, "-m", "snakemake", "-n", "all", "--forceall", "--cores", "1"]
    timing = _common.time_calls(
        lambda: subprocess.run(command, cwd=_common.ROOT, capture_output=True, check=True), 3
    )
    record.time("dry-run/forced", timing.walls)
    each = ", ".join(f"{s:.1f}" for s in timing.walls)
    print(f"## Forced dry run of all: {each} s (median {timing.median:.1f})")


TABLES = {
    "replay": (replay_table, True),
    "intervals": (intervals_table, False),
    "dry-run": (dry_run_table, False),
}

if __name__ == "__main__":
    _common.run_tables("start", __doc__, TABLES, "replay: 10^6")
