"""Rule collect_stability: the stability map and the run-length scan in one table (and the
wall times of their runs in another)."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import join, split


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    i = inputs
    parts = [
        join(pd.read_csv(accuracy), pd.read_csv(timing))
        for accuracy, timing in zip(
            [*i.maps, i.run_length], [*i.map_timing, i.run_length_timing], strict=True
        )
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
    write_csv(accuracy, output.accuracy)
    write_csv(timing, output.timing)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("collect_stability")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
