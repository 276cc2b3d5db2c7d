"""Rule nonlinear_linear: the linear prediction, the exact linear run of the same column, its
peaks measured while simulating."""

from granular_column import Column
from granular_column.measure.observers import PeakTrack
from granular_column.measure.peaks import check_advancing
from granular_column.pipeline.io import logger_to, write_csv
from granular_column.scenes import nonlinear
from granular_column.solvers import observe


def main(params, output_path, log_path):
    log = logger_to(log_path)
    linear = params.scene["linear"]  # scenes.nonlinear.LINEAR_RUN
    times = nonlinear.linear_times(params.scene)
    column = Column(params.scene["alpha"], params.scene["n_grains"])
    run = observe(column, times, [PeakTrack(times)], linear["method"], **linear["options"])
    (track,) = run.results
    check_advancing(track)
    log.info(
        "%s: %d peaks to t=%g (z_v=%.1f) in %.2f s",
        linear["method"],
        len(track),
        times[-1],
        track["z_v"].iloc[-1],
        run.wall_time,
    )
    write_csv(track, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_linear")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
