"""Rule collect_work_precision: every alpha in one table, Pareto fronts marked."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.pareto import fastest, mark_pareto
from granular_column.studies.work_precision import join, split


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    parts = [
        join(pd.read_csv(accuracy), pd.read_csv(timing))
        for accuracy, timing in zip(inputs.accuracy, inputs.timing, strict=True)
    ]
    table = mark_pareto(pd.concat(parts, ignore_index=True))
    best = fastest(table, params.beta_target)
    for row in best.itertuples():
        log.info(
            "alpha=%g %s: fastest with |dbeta| <= %g at %s=%.3g in %.3f s",
            row.alpha,
            row.method,
            params.beta_target,
            row.setting_name,
            row.setting,
            row.wall_s,
        )
    accuracy, timing = split(table)
    write_csv(accuracy, output.accuracy)
    write_csv(timing, output.timing)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("collect_work_precision")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
