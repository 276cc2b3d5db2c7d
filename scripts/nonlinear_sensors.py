"""Rule nonlinear_sensors: every epsilon's sensor maxima in one table, and the decay exponents
of the sensor maxima with depth beside those of the peak track (the snapshot maxima) at the
same depths."""

import pandas as pd

from granular_column.measure.sensors import sensor_exponents
from granular_column.pipeline.io import logger_to, write_csv


def main(inputs, outputs, log_path):
    log = logger_to(log_path)
    tables, exponents = [], []
    for sensors, peaks in zip(inputs.sensors, inputs.peaks, strict=True):
        maxima = pd.read_csv(sensors)
        epsilon = float(maxima["epsilon"].iloc[0])
        tables.append(maxima)
        exponents.append(sensor_exponents(maxima, pd.read_csv(peaks)).assign(epsilon=epsilon))
    table = pd.concat(tables, ignore_index=True)
    decay = pd.concat(exponents, ignore_index=True)
    decay = decay[["epsilon", *decay.columns.drop("epsilon")]]
    log.info("sensor maxima:\n%s", table.to_string(index=False))
    log.info("decay exponents with depth:\n%s", decay.to_string(index=False))
    write_csv(table, outputs.sensors)
    write_csv(decay, outputs.exponents)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_sensors")
    main(snakemake.input, snakemake.output, snakemake.log[0])
