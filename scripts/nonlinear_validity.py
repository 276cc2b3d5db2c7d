"""Rule nonlinear_validity: every epsilon against the linear prediction; where it holds;
the crossover depth n*(epsilon) and its exponent; the loss depth of every damped run; the
table for each material's beads."""

import pandas as pd

from granular_column.measure import losses, validity
from granular_column.models.beads import material_units, restitution_note
from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report import impact_speeds

log = logger_to(snakemake.log[0])
p = snakemake.params
linear = pd.read_csv(snakemake.input.linear)
tracks = [pd.read_csv(path) for path in snakemake.input.peaks]
openings = [pd.read_csv(path)["opening_depth"].iloc[0] for path in snakemake.input.summaries]
runs, compared = validity.compare_runs(p.epsilon, tracks, openings, linear)
table = validity.validity_table(runs, p.tolerances)
log.info("validity:\n%s", table.to_string())
fits = validity.crossover_fits(table, p.tolerances, p.alpha)
log.info("crossover n*(epsilon):\n%s", fits.to_string())

units = {name: material_units(entry) for name, entry in p.materials.items()}
damped = [
    (name, epsilon, units[name].tau, pd.read_csv(path))
    for (name, epsilon), path in zip(p.damped, snakemake.input.damped, strict=True)
]
loss_table = losses.loss_table(damped, p.loss_tolerance, p.restitution)
log.info("loss depths:\n%s", loss_table.to_string())
speeds = impact_speeds.material_table(table, loss_table, units, p.speeds, p.tolerances, p.loss_tolerance)
log.info("for each material's beads:\n%s", speeds.to_string())
headings = {
    name: impact_speeds.material_heading(name, p.materials[name], bead, p.restitution[name])
    for name, bead in units.items()
}
write_csv(compared, snakemake.output.compared)
write_csv(table, snakemake.output.validity)
write_csv(fits, snakemake.output.crossover)
write_csv(loss_table, snakemake.output.losses)
write_csv(speeds, snakemake.output.speeds)
write_text(
    impact_speeds.material_markdown(
        speeds,
        p.tolerances,
        table["deepest"].min(),
        p.loss_tolerance,
        headings,
        {name: restitution_note(entry) for name, entry in p.restitution.items()},
    ),
    snakemake.output.speeds_md,
)
