"""Rule plot_work_precision_nonlinear: the table of every epsilon (accuracy and timing files),
and its chart."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save
from granular_column.studies import nonlinear_precision


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    parts = [
        nonlinear_precision.join(pd.read_csv(accuracy), pd.read_csv(timing))
        for accuracy, timing in zip(inputs.accuracy, inputs.timing, strict=True)
    ]
    table = pd.concat(parts, ignore_index=True)
    log.info("%d points at epsilon %s", len(table), sorted(table["epsilon"].unique()))
    accuracy, timing = nonlinear_precision.split(table)
    write_csv(accuracy, output.table)
    write_csv(timing, output.timing)
    save(nonlinear_plots.work_precision(table), output.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_work_precision_nonlinear")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
