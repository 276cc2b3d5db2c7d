"""Rule plot_fig9: the peak velocity against depth for every epsilon, and the collapse."""

import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    i = inputs
    crossover = pd.read_csv(i.crossover)
    log.info("crossover fits:\n%s", crossover.to_string())
    log.info("Table I's (the paper's) beta2 at alpha=%g: %s", params.alpha, params.paper_beta2)
    fig = nonlinear_plots.peak_velocity(
        pd.read_csv(i.compared), pd.read_csv(i.linear), crossover, params.alpha, params.paper_beta2
    )
    save(fig, outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_fig9")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
