"""Rule nonlinear_validity: every epsilon against the linear prediction; where it holds;
the crossover depth n*(epsilon) and its exponent; the loss depth of every damped run; the
table for each material's beads."""

import pandas as pd

from granular_column.measure import losses, validity
from granular_column.models.beads import material_units
from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report import impact_speeds


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    linear = pd.read_csv(inputs.linear)
    tracks = [pd.read_csv(path) for path in inputs.peaks]
    openings = [pd.read_csv(path)["opening_depth"].iloc[0] for path in inputs.summaries]
    runs, compared = validity.compare_runs(params.epsilon, tracks, openings, linear)
    table = validity.validity_table(runs, params.tolerances)
    log.info("validity:\n%s", table.to_string())
    fits = validity.crossover_fits(table, params.tolerances, params.alpha)
    log.info("crossover n*(epsilon):\n%s", fits.to_string())

    units = {name: material_units(entry) for name, entry in params.materials.items()}
    damped = [
        (name, epsilon, units[name].tau, pd.read_csv(path))
        for (name, epsilon), path in zip(params.damped, inputs.damped, strict=True)
    ]
    loss_table = losses.loss_table(damped, params.loss_tolerance, params.restitution)
    log.info("loss depths:\n%s", loss_table.to_string())
    speeds = impact_speeds.material_table(
        table, loss_table, units, params.speeds, params.tolerances, params.loss_tolerance
    )
    log.info("for each material's beads:\n%s", speeds.to_string())
    write_csv(compared, outputs.compared)
    write_csv(table, outputs.validity)
    write_csv(fits, outputs.crossover)
    write_csv(loss_table, outputs.losses)
    write_csv(speeds, outputs.speeds)
    markdown = impact_speeds.materials_markdown(
        speeds,
        params.tolerances,
        table["deepest"].min(),
        params.loss_tolerance,
        params.materials,
        units,
        params.restitution,
    )
    write_text(markdown, outputs.speeds_md)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_validity")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
