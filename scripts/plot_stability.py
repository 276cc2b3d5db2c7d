"""Rule plot_stability: omega_max * dt_max against N and against the run length."""

import matplotlib
import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import studies as study_figures
from granular_column.plotting import style
from granular_column.studies.stability import StabilityTest
from granular_column.studies.step_matrix import stability_theory
from granular_column.studies.work_precision import decay_periods

matplotlib.use("Agg")  # the script writes files: no display


def main(input_path, params, outputs, log_path):
    log = logger_to(log_path)
    test = StabilityTest.of(params.test)
    table = pd.read_csv(input_path)
    theory = stability_theory(params.methods, test.energy_growth)
    task = decay_periods(params.task, params.task_alpha)
    log.info("decay task lengths in periods of omega_max: %s", task)
    style.save(study_figures.stability(table, theory, test.periods, task), outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_stability")
    main(snakemake.input[0], snakemake.params, snakemake.output, snakemake.log[0])
