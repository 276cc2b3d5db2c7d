"""Rule plot_work_precision_nonlinear: the table of every epsilon, and its chart."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save


def main(input_paths, outputs, log_path):
    log = logger_to(log_path)
    table = pd.concat([pd.read_csv(f) for f in input_paths], ignore_index=True)
    log.info("%d points at epsilon %s", len(table), sorted(table["epsilon"].unique()))
    write_csv(table, outputs.table)
    save(nonlinear_plots.work_precision(table), outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_work_precision_nonlinear")
    main(list(snakemake.input), snakemake.output, snakemake.log[0])
