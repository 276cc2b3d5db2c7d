"""Rule collect_work_precision: every alpha in one table, Pareto fronts marked."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.pareto import fastest, mark_pareto
from granular_column.studies.work_precision import join, split

log = logger_to(snakemake.log[0])
parts = [
    join(pd.read_csv(accuracy), pd.read_csv(timing))
    for accuracy, timing in zip(snakemake.input.accuracy, snakemake.input.timing, strict=True)
]
table = mark_pareto(pd.concat(parts, ignore_index=True))
best = fastest(table, snakemake.params.beta_target)
for row in best.itertuples():
    log.info(
        "alpha=%g %s: fastest with |dbeta| <= %g at %s=%.3g in %.3f s",
        row.alpha,
        row.method,
        snakemake.params.beta_target,
        row.setting_name,
        row.setting,
        row.wall_s,
    )
accuracy, timing = split(table)
write_csv(accuracy, snakemake.output.accuracy)
write_csv(timing, snakemake.output.timing)
