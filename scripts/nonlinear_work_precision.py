"""Rule nonlinear_work_precision: every method swept over its step at one epsilon, timed."""

from granular_column import nonlinear_precision
from granular_column.io import logger_to, write_csv

log = logger_to(snakemake.log[0])
p = snakemake.params
table = nonlinear_precision.work_precision(p.scene, p.epsilon, p.study, log=log)
log.info("%d points, %.0f s of runs", len(table), (table["wall_s"] * table["runs"]).sum())
write_csv(table, snakemake.output[0])
