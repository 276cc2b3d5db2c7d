"""Rule plot_work_precision: field and exponent errors (the accuracy file) against wall time
(the timing file)."""

import matplotlib
import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import studies as study_figures
from granular_column.plotting import style
from granular_column.studies.work_precision import join

matplotlib.use("Agg")  # the script writes files: no display


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    read = {"keep_default_na": False, "na_values": [""]}
    table = join(pd.read_csv(inputs.accuracy, **read), pd.read_csv(inputs.timing, **read))
    log.info("%d points for alpha %s", len(table), sorted(table["alpha"].unique()))
    style.save(study_figures.work_precision(table, params.beta_target), output.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_work_precision")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
