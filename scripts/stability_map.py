"""Rule stability_map: the largest stable dt of each explicit method at one alpha."""

from granular_column import studies
from granular_column.io import logger_to, write_csv

log = logger_to(snakemake.log[0])
p = snakemake.params
table = studies.stability_map(p.methods, [p.alpha], p.n_grains, log=log, **p.test)
log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
write_csv(table.assign(test="map"), snakemake.output[0])
