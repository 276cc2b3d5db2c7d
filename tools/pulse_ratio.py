"""A coarse companion at twice the run's step where the pulse sets every step: a route tried
for the deep scene's step check, and rejected (docs/solvers.md "Step check").

At large epsilon the deep scene's steps are the pulse's passage over pulse_steps, far below
the stable step; the coarse route's ratio comes from the stable step alone (1.11 at 0.9 of
it). This reruns the deep scene's run (config.yaml ``nonlinear_deep``, its options at
epsilon, the front to 0.9 N) and checks it twice with ``solvers.step_check.estimate_step_error``
as ``scenes.track_check.check_step`` does (the ties' jumps, MAX_TIES): by today's coarse route,
by the same at its ratio rounded down to whole passage levels of the step control
(``step_control.PASSAGE_LEVELS``: a passage step over K / r is then r times the run's), and by
a companion with half the steps per passage (pulse_steps and forming_steps over 2) and its
step capped at STABLE_MARGIN of the stable step, Richardson at ratio 2. Each line gives the
observed order, the estimate (ties' jumps included) and the true error against the run at a
quarter of the step (4 pulse_steps), per quantity,.

    python -m tools.pulse_ratio [EPSILON [N_GRAINS]]   (default 1e5, 200000)
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import math
import sys
import time

import numpy as np
import yaml

from granular_column.measure.observers import PeakTrack
from granular_column.measure.peaks import MAX_TIES, tie_jumps, track_deviation
from granular_column.models.hertz import HertzColumn
from granular_column.scenes.grid import interval_times
from granular_column.scenes.nonlinear import scene_step
from granular_column.scenes.nonlinear_deep import deep_scene, run_options
from granular_column.solvers import step_check
from granular_column.solvers.run import observe, stable_dt
from granular_column.solvers.step_control import PASSAGE_LEVELS, refined_options

COLUMNS = ["z_w", "w_max", "z_v", "v_max"]


def main(epsilon=1e5, n_grains=200_000):
    scene = deep_scene(yaml.safe_load(_common.CONFIG.read_text()))
    column = HertzColumn(scene["alpha"], n_grains, epsilon)
    depth = int(0.9 * n_grains)
    times = interval_times(scene["interval"], depth, scene["alpha"])
    options = {**step_check.checked_options(run_options(scene, epsilon))}
    options["dt"] = scene_step({**scene, "n_grains": n_grains}, epsilon)
    stable = stable_dt(column, scene["method"], **run_options(scene, epsilon))

    def run(opts, count=None, capped=False):
        if capped:  # the pulse route: the step itself stays stable
            opts = {**opts, "dt": min(opts["dt"], step_check.STABLE_MARGIN * stable)}
        head = times if count is None else times[:count]
        result = observe(column, head, [PeakTrack(head, depth, ties=True)], scene["method"], **opts)
        return result.results[0], result.work

    start = time.perf_counter()
    track, work = run(options)
    mean = track["t"].iloc[-1] / work["steps"] / options["dt"]
    print(
        f"epsilon={epsilon:g} N={n_grains}: run {time.perf_counter() - start:.1f} s, {work['steps']} steps "
        f"(their mean {mean:.3g} dt: the pulse's passage sets them where it is far below 1)"
    )
    reference = run(refined_options(options, 4))[0]
    n = min(len(track), len(reference))
    compare = track_deviation(scene["alpha"])
    true = np.nanmax(compare(track[COLUMNS].to_numpy()[:n], reference[COLUMNS].to_numpy()[:n]), axis=0)
    errors = " ".join(f"{q} {e:.3g}" for q, e in zip(COLUMNS, true, strict=True))
    print(f"true error (against dt / 4): {errors}")
    today = min(2.0, step_check.STABLE_MARGIN * stable / options["dt"])
    levels = 2.0 ** (math.floor(PASSAGE_LEVELS * math.log2(today)) / PASSAGE_LEVELS)
    given = options["dt"] / step_check.STABLE_MARGIN  # a stable step that gives the check ratio 1
    routes = {  # (the stable step that gives the check its ratio, the step capped)
        "coarse (today's ratio)": (stable, False),
        f"coarse at whole passage levels ({levels:.4g})": (levels * given, True),
        "pulse (ratio 2, step capped)": (2 * given, True),
    }
    for label, (stable_given, capped) in routes.items():
        start = time.perf_counter()
        check = step_check.estimate_step_error(
            lambda opts, count, capped=capped: run(opts, count, capped)[0],
            track,
            options,
            COLUMNS,
            method=scene["method"],
            stable_dt=stable_given,
            compare=compare,
            max_ties=MAX_TIES,
            jumps=tie_jumps,
        )
        jumps = "" if check.jumps is None else f", ties' jumps at {len(check.ties)} rows"
        verdict = "above" if check.estimate > scene["peak_tol"] else "within"
        print(
            f"{label}: {time.perf_counter() - start:.1f} s, ratio {check.ratio:.4g}, order {check.order}, "
            f"route {check.route} ({check.fallback or 'taken'}){jumps}; estimate "
            + " ".join(f"{q} {check.by_quantity[q]:.3g}" for q in COLUMNS)
            + f": {verdict} peak_tol {scene['peak_tol']:g}",
            flush=True,
        )


if __name__ == "__main__":
    main(*(float(a) for a in sys.argv[1:2]), *(int(float(a)) for a in sys.argv[2:3]))
