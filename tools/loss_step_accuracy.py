"""The loss depth of one material run of the nonlinear scene (rule nonlinear_damped: the
config's column, outputs and tolerance) at its step with and without the step control's
``pulse_steps``, and at half that step, against the same run at dt / 16: what the material
runs' ``losses.options`` and ``step_tol`` rest on (docs/losses.md).

    python -m tools.loss_step_accuracy steel 100 10000 1
"""

import argparse

from granular_column.measure.losses import loss_depth
from granular_column.pipeline.mock import mock_snakemake
from granular_column.scenes import losses

# (name, step divisor, pulse_steps): the runs beside the dt / 16 reference (pulse_steps 12 x 16)
RUNS = (("dt", 1, 0), ("dt/2", 2, 0), ("dt, pulse_steps 12", 1, 12), ("dt/2, pulse_steps 24", 2, 24))


def depth_at(params, dt, pulse_steps):
    """The loss depth of the run of ``params`` (a nonlinear_damped job's) at ``dt``."""
    scene, settings = params.scene, params.scene["losses"]
    track = losses.measure_losses(
        losses.damped_column(scene, params.material, params.epsilon),
        losses.loss_times(scene),
        settings["method"],
        settings["stop_change"],
        stop_depth=scene["stop_depth"],
        dt=dt,
        pulse_steps=pulse_steps,
    )
    return loss_depth(track["z_v"], track["change"], settings["tolerance"])


def main(material, epsilons):
    for epsilon in epsilons:
        job = mock_snakemake("nonlinear_damped", argv=[f"material={material}", f"epsilon={epsilon}"])
        params = job.params
        reference = depth_at(params, params.dt / 16, 16 * 12)
        head = f"{material}, epsilon {params.epsilon:g}, dt {params.dt:.4g}"
        print(f"{head}: dt/16 (pulse_steps 192) {reference:.6g}")
        for name, divisor, pulse_steps in RUNS:
            value = depth_at(params, params.dt / divisor, pulse_steps)
            print(f"  {name:22s} {value:.6g}  ({value / reference - 1:+.2e})", flush=True)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("material")
    parser.add_argument("epsilons", nargs="+", help="epsilon labels of the nonlinear scene, e.g. 100 10000")
    args = parser.parse_args()
    main(args.material, args.epsilons)
