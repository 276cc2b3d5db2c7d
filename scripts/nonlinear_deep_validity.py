"""Rule nonlinear_deep_validity: every epsilon of the 10^6-grain runs against the deep linear
run; where the linear model and Table I's decay law hold; the crossover n*(epsilon); the
table for the axis material's beads (the conservative column: the losses are the 10^4-grain
scene's)."""

import pandas as pd

from granular_column.measure import validity
from granular_column.models.beads import bead_units
from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report import impact_speeds

log = logger_to(snakemake.log[0])
p = snakemake.params
linear = pd.read_csv(snakemake.input.linear)
tracks = [pd.read_csv(path) for path in snakemake.input.peaks]
# the opening contacts: the 10^4-grain runs' (they open within the top ten grains)
openings = [pd.read_csv(path)["opening_depth"].iloc[0] for path in snakemake.input.summaries]
runs, compared = validity.compare_runs(p.epsilon, tracks, openings, linear)
table = validity.validity_table(runs, p.tolerances)
log.info("validity:\n%s", table.to_string())
fits = validity.crossover_fits(table, p.tolerances, p.alpha)
log.info("crossover n*(epsilon):\n%s", fits.to_string())
units = bead_units(**p.beads)
speeds = impact_speeds.speed_table(table, units.velocity, p.speeds, p.tolerances)
log.info("%s beads:\n%s", p.axis_material, speeds.to_string())
own = f"runs at their own ε: {', '.join(f'{s:g}' for s in p.speed_runs)} m/s; " if p.speed_runs else ""
heading = (
    f"**{p.axis_material}** ({1000 * p.beads['diameter']:g} mm beads; Δ₁/T = {1000 * units.velocity:.3g} "
    f"mm/s): the conservative column followed to depth {table['deepest'].min():.0f} ({own}the other "
    "speeds interpolated between the runs at the ε around them; where the decay law does not hold "
    "within the column, by how much it misses over the deepest decade. The contact losses, near the "
    "top: results/nonlinear/impact_speeds.md)\n\n"
)
write_csv(compared, snakemake.output.compared)
write_csv(table, snakemake.output.validity)
write_csv(fits, snakemake.output.crossover)
write_csv(speeds, snakemake.output.speeds)
markdown = impact_speeds.speed_markdown(speeds, p.tolerances, table["deepest"].min())
write_text(heading + markdown, snakemake.output.speeds_md)
