"""Rule plot_fig10: the validity map of the conservative column, with the impact speed for
the beads of one material (nonlinear.axis_material). The contact losses have a figure of
their own."""

import pandas as pd

from granular_column.models.beads import bead_units
from granular_column.pipeline.io import logger_to
from granular_column.plotting import validity as validity_plots
from granular_column.plotting.style import save


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    units = bead_units(**params.beads)
    log.info(
        "velocity unit %.4g m/s (Delta_1 = %.3g m, T = %.3g s)", units.velocity, units.overlap, units.time
    )
    fig = validity_plots.validity_map(
        pd.read_csv(inputs.compared),
        pd.read_csv(inputs.validity),
        params.tolerances,
        units.velocity,
        beads=f"{1000 * params.beads['diameter']:g} mm {params.axis_material} beads",
    )
    save(fig, outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_fig10")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
