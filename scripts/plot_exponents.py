"""Rule plot_exponents (Figs 5-6): beta1 or beta2 against alpha, with the analytic curves."""

import matplotlib
import pandas as pd

from granular_column.models import theory
from granular_column.pipeline.io import logger_to
from granular_column.plotting import paper, style

matplotlib.use("Agg")  # the script writes files: no display


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    beta = params.beta
    exponents = pd.read_csv(inputs.exponents)
    published = pd.read_csv(inputs.table)[["alpha", f"{beta}_paper"]]
    exponents = exponents.merge(published, on="alpha", how="left")
    label = {"beta1": r"$\beta_1$", "beta2": r"$\beta_2$"}[beta]
    log.info("%d alphas", len(exponents))
    figure = paper.exponent_against_alpha(exponents, beta, label, theory.exponent_branches(beta))
    style.save(figure, outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_exponents", fig="5")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
