"""Rule work_precision: every method swept over its accuracy setting at one alpha, timed."""

from granular_column import studies
from granular_column.io import logger_to, write_csv

log = logger_to(snakemake.log[0])
p = snakemake.params
reference = {"method": p.reference["method"], **p.reference.get("options", {})}
table = studies.work_precision(p.decay, p.alpha, p.methods, reference_options=reference, log=log, **p.sweep)
log.info(
    "%d points, %d unstable, %.0f s of runs",
    len(table),
    (table["status"] == "unstable").sum(),
    (table["wall_s"] * table["runs"]).sum(),
)
write_csv(table, snakemake.output[0])
