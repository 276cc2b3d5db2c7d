"""Which route decided the nonlinear scene's step checks, and why.

Reruns the scene's runs (config.yaml ``nonlinear``, as scripts/nonlinear_simulate.py calls
``scenes.nonlinear.measure_scene``) at the given epsilons and prints each run's
``solvers.step_check.StepCheck``: the route that decided, its estimate and why the coarse
route did not (its ``fallback``: the coarse estimate above peak_tol, the observed order, ...).

    python -m tools.step_routes [EPSILON ...]   (default: the scene's epsilons)
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import sys

import yaml

from granular_column.models.hertz import HertzColumn
from granular_column.scenes import nonlinear
from granular_column.scenes.grid import interval_times
from granular_column.solvers import step_check


def scene_check(scene, epsilon):
    """The StepCheck of the scene's run at ``epsilon`` (the check that measure_scene made)."""
    checks, generic = [], step_check.check_step

    def kept(*args, **kwargs):
        checks.append(generic(*args, **kwargs))
        return checks[-1]

    column = HertzColumn(scene["alpha"], scene["n_grains"], epsilon)
    times = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])
    step_check.check_step = kept
    try:
        nonlinear.measure_scene(
            column,
            times,
            scene["method"],
            stop_depth=scene["stop_depth"],
            samples=scene["samples"],
            peak_tol=scene["peak_tol"],
            sensors=(scene["sensors"], scene["interval"], scene["sensor_interval"]),
            dt=nonlinear.scene_step(scene, epsilon),
            **scene["options"],
        )
    finally:
        step_check.check_step = generic
    return checks[-1]


def main(epsilons=None):
    scene = yaml.safe_load(_common.CONFIG.read_text())["nonlinear"]
    print("| epsilon | route | estimate | why not the coarse route |\n|---:|---|---:|---|")
    for epsilon in map(float, epsilons or scene["epsilon"]):
        check = scene_check(scene, epsilon)
        print(f"| {epsilon:g} | {check.route} | {check.estimate:.3g} | {check.fallback or '-'} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
