"""The moving-window run's work outside the kernels (issue 30): where a deep run's time goes, and
what the per-interval state operations cost.

- ``split``: one run of the deep nonlinear scene (as ``bench_hertz --tables deep-run``: config.yaml's
  ``nonlinear_deep``, rkn4, the moving window with window_step and, as the scene runs it, no shadow:
  ``step_check.checked_options``; the front to 0.9 N) with the time spent in the kernels
  (``ForceLaw.kick_drift``), in the cone check's carry of the fronts (``cone_tables.Tables.carry``)
  and in the cut rule (``Tables.back_edge``), each summed over its calls (and the live groups of
  cuts the carry takes, ``wake_cone.WakeCheck``), and the rest (the run less those three:
  the Python of the driver, the dense output, the step control and the checks). Then the same
  for its step check's coarse companion (``step_check.companion_options`` at r dt, r = min(2,
  STABLE_MARGIN stable_dt / dt): the shadow's cut rule) over the run's outputs. The timers wrap
  the three methods for these runs only.
- ``state``: a stepper's ``resize`` (before each interval) and ``drop`` (at each cut) of a run
  state on 1500 grains (the deep run's window at 10^6 grains), microseconds a call.

    python -m benchmarks.bench_overhead [--tables split,state] [--n-grains 100000]   # eps = 100
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import hashlib
import time
from contextlib import contextmanager

import numpy as np

from granular_column import HertzColumn
from granular_column.models import theory
from granular_column.solvers import METHODS, dense
from granular_column.solvers.laws import ForceLaw
from granular_column.solvers.window.cone_tables import Tables

WINDOW_GRAINS = 1500
CALLS = 2000  # calls per timing of a state operation


@contextmanager
def summed_time(spent, owner, name, sizes=None):
    """While open, ``spent[name]`` sums the wall time of every call of method ``name`` of class
    ``owner`` (restored on exit); ``sizes`` (a list), if given, gets the length of each call's
    first argument."""
    method = getattr(owner, name)
    spent[name] = 0.0

    def timed(self, *args, **kwargs):
        if sizes is not None:
            sizes.append(len(args[0]))
        start = time.perf_counter()
        try:
            return method(self, *args, **kwargs)
        finally:
            spent[name] += time.perf_counter() - start

    setattr(owner, name, timed)
    try:
        yield
    finally:
        setattr(owner, name, method)


def split(record, n=100_000, epsilon=100.0):
    import yaml

    from granular_column.scenes.nonlinear import scene_step
    from granular_column.scenes.nonlinear_deep import deep_scene, run_options
    from granular_column.solvers.run import stable_dt
    from granular_column.solvers.step_check import STABLE_MARGIN, checked_options, companion_options

    scene = deep_scene(yaml.safe_load(_common.CONFIG.read_text()))
    method, options = scene["method"], checked_options(run_options(scene, epsilon))
    column = HertzColumn(scene["alpha"], n, epsilon)
    options = {**options, "dt": scene_step({**scene, "n_grains": n}, epsilon)}
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, scene["alpha"])), 10.0)
    track = timed_run(record, "split", column, times, method, options, f"deep run N={n}, eps={epsilon:g}")
    # the step check's coarse companion (solvers.step_check: at r dt under the shadow's cut rule)
    ratio = min(2.0, STABLE_MARGIN * stable_dt(column, method, **options) / options["dt"])
    companion = companion_options(options, factor=1 / ratio)
    timed_run(
        record,
        "split/companion",
        column,
        track["t"].to_numpy(),
        method,
        companion,
        f"  its companion at {ratio:.3g} dt",
    )


def timed_run(record, key, column, times, method, options, label):
    """One run through ``times`` (its peak track to depth 0.9 N), timed with its kernels, carry
    and cut rule summed apart; recorded under ``key``, printed after ``label``. Returns the
    peak track."""
    from granular_column.measure.observers import PeakTrack
    from granular_column.solvers.run import observe

    observe(column, times[:2], [PeakTrack(times[:2])], method, **options)  # warm-up
    spent, fronts = {}, []
    with (
        summed_time(spent, ForceLaw, "kick_drift"),
        summed_time(spent, Tables, "carry", fronts),
        summed_time(spent, Tables, "back_edge"),
    ):
        start = time.perf_counter()
        run = observe(column, times, [PeakTrack(times, 0.9 * column.n_grains)], method, **options)
        wall = time.perf_counter() - start
    rest = wall - sum(spent.values())
    track = np.ascontiguousarray(run.results[0].to_numpy())  # as tools/run_fingerprint.py hashes it
    print(f"peak track sha256 {hashlib.sha256(track.tobytes()).hexdigest()[:16]}")
    grain_steps = run.work["grain_steps"]
    for name, value in (("run", wall), *spent.items(), ("rest", rest)):
        record.value(f"{key}/{name}_s", value)
    record.value(f"{key}/grain_steps", grain_steps)
    record.value(f"{key}/outputs", len(times))
    record.value(f"{key}/carried_groups", int(np.sum(fronts)))
    record.value(f"{key}/live_groups_max", int(np.max(fronts)))
    print(
        f"{label}: {wall:.2f} s, {len(times)} outputs, {grain_steps:.3e} grain-steps, window up to "
        f"{run.self_check['window_max']} grains; kernels {spent['kick_drift']:.2f} s "
        f"({spent['kick_drift'] / grain_steps * 1e9:.2f} ns a grain-step), "
        f"carry {spent['carry']:.2f} s ({len(fronts)} calls, {np.mean(fronts):.0f} live groups of cuts "
        f"on average, {np.max(fronts)} at most, {spent['carry'] / np.sum(fronts) * 1e9:.0f} ns a group), "
        f"back_edge {spent['back_edge']:.2f} s, rest {rest:.2f} s "
        f"({rest / len(times) * 1e6:.0f} us an output)",
        flush=True,
    )
    return run.results[0]


def state(record):
    column = HertzColumn(1.5, 100_000, 100.0)
    solver = METHODS["rkn4"](column, dt=0.1)
    rng = np.random.default_rng(0)
    m = WINDOW_GRAINS
    ends = (*rng.standard_normal((6, m)), 0.1)
    grid = (rng.standard_normal(m), rng.standard_normal(m))
    run_state = dense.DenseState(grid, 0.0, 0.1, 3, np.inf, np.inf, 0.25, (ends[0], ends[1]), ends)
    operations = {
        "resize": lambda: solver.resize(run_state, m + 80),  # the window grows by 80 grains
        "drop": lambda: solver.drop(run_state, 80),
    }
    for name, call in operations.items():

        def calls(call=call):
            for _ in range(CALLS):
                call()

        timing = _common.time_calls(calls, 9)
        record.time(f"state/{name}/wall_{CALLS}", timing)
        print(f"{name} on {m} grains: {min(timing.walls) / CALLS * 1e6:.2f} us a call (min of 9 x {CALLS})")


TABLES = {"split": (split, True), "state": (state, False)}


if __name__ == "__main__":
    _common.run_tables("overhead", __doc__, TABLES, "split: the column (default 10^5)")
