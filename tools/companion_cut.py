"""A step check's companions under a tighter cut rule than the shadow's: a route tried to make
the check cheaper, and rejected (docs/solvers.md "Step check").

The companions of a moving-window run cut as its self-check shadow would (the run's cut rule
stretched SHADOW_STRETCH = 2 times: its margin, lag and speed safety), so that their difference
from the run holds the cuts' error. That makes the coarse companion 1.25 times the run's
grain-steps at 0.9 times its steps. A companion that cut *more* tightly than the run would be
cheaper, and its own larger cut error would still show in its difference from the run. Two
tables, with ``solvers.step_check.SHADOW_STRETCH`` (the companions' stretch) set in turn:

- ``cost``: the deep scene's run (config.yaml ``nonlinear_deep``, its options at eps = 100),
  N = 10^5, the front to 0.9 N: the coarse check's estimate and each companion's grain-steps
  over the run's, at stretch 2 (today's), 1, 0.5 and 0.25;
- ``cuts``: the case where the cuts' error dominates (``tests/test_moving_steppers.py``'s
  ``bounds_the_cuts``): N = 10^4, eps = 1, 0.2 stable_dt, back_margin 10^-3, peaks to depth
  3000: the cuts' error (the run against the full column, w_max and v_max) and the check's
  estimate at each stretch, and with only the margin of the companions made smaller (stretch
  1, back_margin times 0.5 and 0.25).

    python -m tools.companion_cut [--tables cost,cuts]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import sys

import numpy as np
import yaml

from granular_column.measure.observers import PeakTrack
from granular_column.measure.peaks import MAX_TIES, tie_jumps, track_deviation
from granular_column.models import theory
from granular_column.models.hertz import HertzColumn
from granular_column.scenes.grid import interval_times
from granular_column.scenes.nonlinear import measure_peaks, scene_step
from granular_column.scenes.nonlinear_deep import deep_scene, run_options
from granular_column.solvers import step_check
from granular_column.solvers.run import observe, stable_dt
from granular_column.solvers.step_control import refined_options

COLUMNS = ["z_w", "w_max", "z_v", "v_max"]
STRETCHES = (2.0, 1.0, 0.5, 0.25)


def cost_table(n=100_000, epsilon=100.0):
    scene = deep_scene(yaml.safe_load(_common.CONFIG.read_text()))
    column = HertzColumn(scene["alpha"], n, epsilon)
    depth = int(0.9 * n)
    times = interval_times(scene["interval"], depth, scene["alpha"])
    options = step_check.checked_options(run_options(scene, epsilon))
    options["dt"] = scene_step({**scene, "n_grains": n}, epsilon)
    stable = stable_dt(column, scene["method"], **run_options(scene, epsilon))
    work = []

    def run(opts, count=None):
        head = times if count is None else times[:count]
        result = observe(column, head, [PeakTrack(head, depth, ties=True)], scene["method"], **opts)
        work.append(result.work["grain_steps"])
        return result.results[0]

    track = run(options)
    own = work.pop()
    print(f"## The deep scene's run, eps = {epsilon:g}, N = {n}: {own:.4g} grain-steps\n")
    print("| companions' stretch | estimate | coarse companion / run | order check / run |")
    print("|---:|---:|---:|---:|")
    for stretch in STRETCHES:
        step_check.SHADOW_STRETCH = stretch
        check = step_check.estimate_step_error(
            run, track, options, COLUMNS, method=scene["method"], stable_dt=stable,
            compare=track_deviation(scene["alpha"]), max_ties=MAX_TIES, jumps=tie_jumps,
        )  # fmt: skip
        half, coarse = work  # the order check runs first
        estimate = f"{check.estimate:.3g} ({check.route})"
        print(f"| {stretch:g} | {estimate} | {coarse / own:.2f} | {half / own:.2f} |", flush=True)
        work.clear()
    step_check.SHADOW_STRETCH = 2.0
    print()


def cuts_table(n=10_000, epsilon=1.0, margin=1e-3):
    column = HertzColumn(1.5, n, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(3000, 1.5)), 10.0)
    dt = 0.2 * stable_dt(column, "rkn4")
    full = observe(column, times, [PeakTrack(times)], "rkn4", dt=dt).results[0]
    options = dict(dt=dt, window="moving", back_margin=margin)
    alone = measure_peaks(column, times, "rkn4", **{**options, "check_fraction": 0.0})[0]
    rows = len(alone)
    true = np.abs(alone[["w_max", "v_max"]].to_numpy() / full[["w_max", "v_max"]].to_numpy()[:rows] - 1).max()
    print(f"## The cuts' error: N = {n}, eps = {epsilon:g}, 0.2 stable_dt, back_margin {margin:g}\n")
    print(f"The run against the full column: {true:.3g} (w_max, v_max)\n")
    print("| companions | estimate |\n|---|---:|")
    kept = step_check.companion_options

    def margin_only(share):
        def companion(opts, factor=2):
            return {**refined_options(opts, factor, shadow=False), "back_margin": share * opts["back_margin"]}

        return companion

    variants = [(f"stretch {s:g}", s, kept) for s in STRETCHES]
    variants += [(f"stretch 1, back_margin x {share:g}", 1.0, margin_only(share)) for share in (0.5, 0.25)]
    for name, stretch, companion in variants:
        step_check.SHADOW_STRETCH, step_check.companion_options = stretch, companion
        try:
            checked = measure_peaks(column, times, "rkn4", peak_tol=1.0, **options)[0]
            estimate = f"{checked.attrs['step_check']:.3g}"
        except Exception as error:  # noqa: BLE001  (a companion's own check refused its cuts)
            estimate = f"{type(error).__name__}: {str(error).split(' (the')[0]}"
        print(f"| {name} | {estimate} |", flush=True)
    step_check.SHADOW_STRETCH, step_check.companion_options = 2.0, kept
    print()


TABLES = {"cost": cost_table, "cuts": cuts_table}

if __name__ == "__main__":
    chosen = sys.argv[sys.argv.index("--tables") + 1].split(",") if "--tables" in sys.argv else list(TABLES)
    for name in chosen:
        TABLES[name]()
