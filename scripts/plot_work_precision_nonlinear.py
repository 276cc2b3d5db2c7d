"""Rule plot_work_precision_nonlinear: the table of every epsilon, and its chart."""

import pandas as pd

from granular_column import nonlinear_plots, plotting
from granular_column.io import logger_to, write_csv

log = logger_to(snakemake.log[0])
table = pd.concat([pd.read_csv(f) for f in snakemake.input], ignore_index=True)
log.info("%d points at epsilon %s", len(table), sorted(table["epsilon"].unique()))
write_csv(table, snakemake.output.table)
plotting.save(nonlinear_plots.work_precision(table), snakemake.output.png)
