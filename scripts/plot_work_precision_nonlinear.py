"""Rule plot_work_precision_nonlinear: the table of every epsilon (accuracy and timing files),
and its chart."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save
from granular_column.studies import nonlinear_precision

log = logger_to(snakemake.log[0])
parts = [
    nonlinear_precision.join(pd.read_csv(accuracy), pd.read_csv(timing))
    for accuracy, timing in zip(snakemake.input.accuracy, snakemake.input.timing, strict=True)
]
table = pd.concat(parts, ignore_index=True)
log.info("%d points at epsilon %s", len(table), sorted(table["epsilon"].unique()))
accuracy, timing = nonlinear_precision.split(table)
write_csv(accuracy, snakemake.output.table)
write_csv(timing, snakemake.output.timing)
save(nonlinear_plots.work_precision(table), snakemake.output.png)
