"""Rule stability_map: the largest stable dt of each explicit method at one alpha."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import split, stability_map

log = logger_to(snakemake.log[0])
p = snakemake.params
table = stability_map(p.methods, [p.alpha], p.n_grains, p.test, log=log)
log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
accuracy, timing = split(table.assign(test="map"))
write_csv(accuracy, snakemake.output.accuracy)
write_csv(timing, snakemake.output.timing)
