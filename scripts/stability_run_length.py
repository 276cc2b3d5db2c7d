"""Rule stability_run_length: the largest stable dt against the length of the test run."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import run_length_scan, split

log = logger_to(snakemake.log[0])
p = snakemake.params
scan = p.scan
table = run_length_scan(p.methods, scan["alpha"], scan["n_grains"], scan["periods"], p.test, log=log)
log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
accuracy, timing = split(table.assign(test="run_length"))
write_csv(accuracy, snakemake.output.accuracy)
write_csv(timing, snakemake.output.timing)
