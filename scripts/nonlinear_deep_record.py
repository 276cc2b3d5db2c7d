"""Rule nonlinear_deep_record: what sensors record as the pulse passes them in the Hertz column
of 10^6 grains at one epsilon, from a second run sampled finely around the passages that the
first run's peak track predicts."""

import time

import pandas as pd

from granular_column.models.hertz import HertzColumn
from granular_column.pipeline.io import logger_to, progress_logger, write_csv
from granular_column.scenes.nonlinear_deep import measure_passages


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    scene = params.scene
    column = HertzColumn(scene["alpha"], scene["n_grains"], params.epsilon)
    log.info(
        "alpha=%g n_grains=%d epsilon=%g method=%s %s dt=%.5g, sensors at %s every %g",
        scene["alpha"],
        scene["n_grains"],
        params.epsilon,
        scene["method"],
        scene["options"],
        params.dt,
        scene["sensors"],
        scene["sensor_interval"],
    )
    start = time.perf_counter()
    maxima, trace = measure_passages(
        column,
        scene["sensors"],
        pd.read_csv(inputs.peaks),
        scene["interval"],
        scene["sensor_interval"],
        scene["method"],
        progress=progress_logger(log, every_s=10.0),
        dt=params.dt,
        **scene["options"],
    )
    log.info("done in %.1f s:\n%s", time.perf_counter() - start, maxima.to_string(index=False))
    write_csv(maxima.assign(epsilon=params.epsilon)[["epsilon", *maxima.columns]], outputs.sensors)
    write_csv(trace, outputs.trace)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_deep_record", epsilon="1")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
