"""Rule simulate: the fields of one scene at one alpha."""

from granular_column import Column, simulate
from granular_column.pipeline.io import logger_to, progress_logger, save_fields


def main(params, output_path, log_path):
    """``params``: the scene's run (scenes.linear.RUN), alpha and the output times."""
    log = logger_to(log_path)
    scene = params.scene
    column = Column(params.alpha, scene["n_grains"])
    log.info(
        "alpha=%g n_grains=%d method=%s options=%s, %d outputs to t=%g",
        params.alpha,
        scene["n_grains"],
        scene["method"],
        dict(scene["options"]),
        len(params.times),
        params.times[-1],
    )

    result = simulate(
        column, params.times, scene["method"], progress=progress_logger(log, every_s=2.0), **scene["options"]
    )
    log.info(
        "done in %.2f s, work %s, active grains at the end %d",
        result.wall_time,
        result.work,
        result.active[-1],
    )
    save_fields(output_path, result, alpha=params.alpha, n_grains=scene["n_grains"])


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("simulate", scene="decay", alpha="2")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
