"""Rule collect_stability: the stability map and the run-length scan in one table (and the
wall times of their runs in another)."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import join, split

log = logger_to(snakemake.log[0])
i = snakemake.input
parts = [
    join(pd.read_csv(accuracy), pd.read_csv(timing))
    for accuracy, timing in zip([*i.maps, i.run_length], [*i.map_timing, i.run_length_timing], strict=True)
]
table = pd.concat(parts, ignore_index=True)
for row in table[table["test"] == "map"].itertuples():
    log.info(
        "%s alpha=%g N=%d: omega_max*dt_max=%.4f (bound %.4f)",
        row.method,
        row.alpha,
        row.n_grains,
        row.h_max,
        row.h_bound,
    )
accuracy, timing = split(table)
write_csv(accuracy, snakemake.output.accuracy)
write_csv(timing, snakemake.output.timing)
