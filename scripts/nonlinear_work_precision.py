"""Rule nonlinear_work_precision: every method swept over its step at one epsilon, timed."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies import nonlinear_precision

log = logger_to(snakemake.log[0])
p = snakemake.params
table = nonlinear_precision.work_precision(p.scene, p.epsilon, p.study, log=log)
log.info("%d points, %.0f s of runs", len(table), (table["wall_s"] * table["runs"]).sum())
accuracy, timing = nonlinear_precision.split(table)
write_csv(accuracy, snakemake.output.accuracy)
write_csv(timing, snakemake.output.timing)
