"""Rule nonlinear_deep_validity: every epsilon of the 10^6-grain runs against the deep linear
run; where the linear model and Table I's decay law hold; the crossover n*(epsilon); the
table for the axis material's beads (the conservative column: the losses are the 10^4-grain
scene's)."""

import pandas as pd

from granular_column.measure import validity
from granular_column.models.beads import bead_units
from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report import impact_speeds


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    linear = pd.read_csv(inputs.linear)
    tracks = [pd.read_csv(path) for path in inputs.peaks]
    # the opening contacts: the 10^4-grain runs' (they open within the top ten grains)
    openings = [pd.read_csv(path)["opening_depth"].iloc[0] for path in inputs.summaries]
    runs, compared = validity.compare_runs(params.epsilon, tracks, openings, linear)
    table = validity.validity_table(runs, params.tolerances)
    log.info("validity:\n%s", table.to_string())
    fits = validity.crossover_fits(table, params.tolerances, params.alpha)
    log.info("crossover n*(epsilon):\n%s", fits.to_string())
    units = bead_units(**params.beads)
    speeds = impact_speeds.speed_table(table, units.velocity, params.speeds, params.tolerances)
    log.info("%s beads:\n%s", params.axis_material, speeds.to_string())
    write_csv(compared, outputs.compared)
    write_csv(table, outputs.validity)
    write_csv(fits, outputs.crossover)
    write_csv(speeds, outputs.speeds)
    markdown = impact_speeds.deep_markdown(
        speeds,
        params.tolerances,
        table["deepest"].min(),
        params.axis_material,
        params.beads,
        units,
        params.speed_runs,
    )
    write_text(markdown, outputs.speeds_md)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_deep_validity")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
