"""The deep scene's step check before and after solvers.step_check, timed interleaved on one run.

The check before is scenes.nonlinear.check_step as of commit ba73120 (read with git show and
run in a namespace of its own, on this tree's library). It is timed against this tree's
scenes.track_check.check_step by the doubling route (the scenes' route) and by the coarse
route. The run: the deep scene's settings (config.yaml nonlinear_deep) at eps = 100, N grains,
the front to 0.9 N; 3 rounds of the three checks, the medians. The old check and the doubling
route must agree bit for bit (their estimates are printed with repr).

    python -m tools.step_check_before_after [N]   (default 200000)
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import subprocess
import sys
import time

import numpy as np
import yaml

from granular_column import HertzColumn
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.scenes.nonlinear import scene_step
from granular_column.scenes.track_check import check_step
from granular_column.scenes.nonlinear_deep import deep_scene, run_options
from granular_column.solvers.run import observe

BEFORE = "ba73120"


def old_check_step():
    """check_step of scenes/nonlinear.py at BEFORE."""
    source = subprocess.run(
        ["git", "show", f"{BEFORE}:src/granular_column/scenes/nonlinear.py"],
        capture_output=True,
        text=True,
        check=True,
        cwd=_common.ROOT,
    ).stdout
    namespace = {}
    exec(compile(source, f"nonlinear.py@{BEFORE}", "exec"), namespace)  # noqa: S102
    return namespace["check_step"]


def main(n=200_000, epsilon=100.0, rounds=3):
    _common.pin()
    old = old_check_step()
    scene = deep_scene(yaml.safe_load(_common.CONFIG.read_text()))
    options = run_options(scene, epsilon)
    column = HertzColumn(scene["alpha"], n, epsilon)
    dt = scene_step({**scene, "n_grains": n}, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, scene["alpha"])), 10.0)
    observe(column, times[:2], [PeakTrack(times[:2])], scene["method"], dt=dt, **options)  # warm-up
    start = time.perf_counter()
    run = observe(column, times, [PeakTrack(times, 0.9 * n)], scene["method"], dt=dt, **options)
    run_s = time.perf_counter() - start
    track = run.results[0]
    checks = {
        "before": lambda: old(column, track, None, scene["method"], scene["peak_tol"], dt=dt, **options),
        "doubling": lambda: (
            check_step(
                column, track, scene["method"], scene["peak_tol"], route="doubling", dt=dt, **options
            ).estimate
        ),
        "coarse": lambda: (
            check_step(
                column, track, scene["method"], scene["peak_tol"], route="coarse", dt=dt, **options
            ).estimate
        ),
    }
    seconds = {name: [] for name in checks}
    for round_ in range(rounds):
        for name, check in checks.items():
            start = time.perf_counter()
            estimate = check()
            seconds[name].append(time.perf_counter() - start)
            print(f"round {round_}: {name} {seconds[name][-1]:.2f} s, estimate {estimate!r}", flush=True)
    median = {name: float(np.median(s)) for name, s in seconds.items()}
    print(f"N={n}, eps={epsilon:g}: run {run_s:.2f} s; medians of {rounds} interleaved:")
    for name, value in median.items():
        ratio = value / median["before"]
        print(f"  {name}: {value:.2f} s, {ratio:.3f} of before, {value / run_s:.2f} of the run")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200_000)
