"""Rule work_precision: every method swept over its accuracy setting at one alpha, timed."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.work_precision import split, work_precision

log = logger_to(snakemake.log[0])
p = snakemake.params
reference = {"method": p.reference["method"], **p.reference.get("options", {})}
table = work_precision(p.task, p.alpha, p.methods, p.sweep, reference_options=reference, log=log)
log.info(
    "%d points, %d unstable, %.0f s of runs",
    len(table),
    (table["status"] == "unstable").sum(),
    (table["wall_s"] * table["runs"]).sum(),
)
accuracy, timing = split(table)
write_csv(accuracy, snakemake.output.accuracy)
write_csv(timing, snakemake.output.timing)
