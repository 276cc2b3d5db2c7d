"""Rule plot_fig10: the validity map of the conservative column, with the impact speed for
the beads of one material (nonlinear.axis_material). The contact losses have a figure of
their own."""

import pandas as pd

from granular_column.models.beads import bead_units
from granular_column.pipeline.io import logger_to
from granular_column.plotting import validity as validity_plots
from granular_column.plotting.style import save

log = logger_to(snakemake.log[0])
p = snakemake.params
units = bead_units(**p.beads)
log.info("velocity unit %.4g m/s (Delta_1 = %.3g m, T = %.3g s)", units.velocity, units.overlap, units.time)
fig = validity_plots.validity_map(
    pd.read_csv(snakemake.input.compared),
    pd.read_csv(snakemake.input.validity),
    p.tolerances,
    units.velocity,
    beads=f"{1000 * p.beads['diameter']:g} mm {p.axis_material} beads",
)
save(fig, snakemake.output.png)
