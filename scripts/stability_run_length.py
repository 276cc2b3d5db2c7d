"""Rule stability_run_length: the largest stable dt against the length of the test run."""

from granular_column import studies
from granular_column.io import logger_to, write_csv

log = logger_to(snakemake.log[0])
p = snakemake.params
test = {k: v for k, v in p.test.items() if k != "periods"}
table = studies.run_length_scan(
    p.methods, p.scan["alpha"], p.scan["n_grains"], p.scan["periods"], log=log, **test
)
log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
write_csv(table.assign(test="run_length"), snakemake.output[0])
