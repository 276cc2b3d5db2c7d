"""Rule track_deep: the peak track of one alpha of the deep scene, measured while simulating."""

from granular_column import Column
from granular_column.measure.peaks import check_advancing
from granular_column.pipeline.io import logger_to, progress_logger, write_csv
from granular_column.scenes.deep import track_peaks
from granular_column.scenes.grid import interval_times


def main(params, output_path, log_path):
    log = logger_to(log_path)
    scene = params.scene  # scenes.deep.RUN
    column = Column(params.alpha, scene["n_grains"])
    times = interval_times(scene["interval"], scene["stop_depth"], params.alpha)
    log.info(
        "alpha=%g n_grains=%d options=%s: peaks every %g to t=%g (front at %g)",
        params.alpha,
        scene["n_grains"],
        dict(scene["options"]),
        scene["interval"],
        times[-1],
        scene["stop_depth"],
    )

    run = track_peaks(
        column,
        times,
        method_options=dict(scene["options"]),
        progress=progress_logger(log, every_s=5.0),
        log=log,
    )
    log.info("done in %.1f s, work %s", run.wall_time, run.work)
    check_advancing(run.track, params.alpha)
    write_csv(run.track, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("track_deep", alpha="2")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
