"""Rule plot_loss_map: the loss map's (epsilon, tau) plane, Table I's decay-law depths beside
it, and each material's beads drawn as their line (with the restitution it rests on)."""

import pandas as pd

from granular_column.models.beads import material_units, restitution_note
from granular_column.pipeline.io import logger_to
from granular_column.plotting.loss_map import loss_map_figure
from granular_column.plotting.style import save


def main(table_path, validity_path, params, png, log_path):
    log = logger_to(log_path)
    materials = []
    for name, bead in params.beads.items():
        units = material_units(bead)
        materials.append(
            (
                f"{name} ({restitution_note(params.restitution[name])}): τ = {units.tau:.3g}",
                units.tau,
                units.epsilon(params.speeds),
            )
        )
        log.info("%s: tau %.4g, epsilon %s", name, units.tau, units.epsilon(params.speeds))
    fig = loss_map_figure(
        pd.read_csv(table_path),
        pd.read_csv(validity_path),
        materials,
        params.tolerance,
        params.decay_tolerances,
    )
    save(fig, png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_loss_map")
    i = snakemake.input
    main(i.table, i.validity, snakemake.params, snakemake.output.png, snakemake.log[0])
