"""Rule plot_local_exponents (Figs 3-4): local exponents against z^(-1/3) and their extrapolation."""

import matplotlib
import pandas as pd

from granular_column.measure.exponents import local_exponents
from granular_column.pipeline.io import logger_to
from granular_column.plotting import paper, style

matplotlib.use("Agg")  # the script writes files: no display


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    field = params.field
    fits = pd.read_csv(inputs.fits)
    central = fits[fits["field"] == field].iloc[0]  # the first lag and z_min: the quoted value
    local = local_exponents(pd.read_csv(inputs.peaks), field, central["lag"])
    label = {"w": r"$\beta_1$", "v": r"$\beta_2$"}[field]
    log.info(
        "%s: intercept %.4f from lag %g, z >= %g", field, central["beta"], central["lag"], central["z_min"]
    )
    style.save(paper.local_exponents(local, central, label, central["z_min"]), outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_local_exponents", fig="3")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
