"""Rule plot_work_precision: field and exponent errors against wall time."""

import matplotlib
import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import studies as study_figures
from granular_column.plotting import style

matplotlib.use("Agg")  # the script writes files: no display


def main(input_path, params, outputs, log_path):
    log = logger_to(log_path)
    table = pd.read_csv(input_path, keep_default_na=False, na_values=[""])
    log.info("%d points for alpha %s", len(table), sorted(table["alpha"].unique()))
    style.save(study_figures.work_precision(table, params.beta_target), outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_work_precision")
    main(snakemake.input[0], snakemake.params, snakemake.output, snakemake.log[0])
