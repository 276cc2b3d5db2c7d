"""Rule collect_stability: the stability map and the run-length scan in one table."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import STABILITY_COLUMNS


def main(inputs, output_path, log_path):
    log = logger_to(log_path)
    table = pd.concat([pd.read_csv(path) for path in [*inputs.maps, inputs.run_length]], ignore_index=True)[
        STABILITY_COLUMNS
    ]
    for row in table[table["test"] == "map"].itertuples():
        log.info(
            "%s alpha=%g N=%d: omega_max*dt_max=%.4f (bound %.4f)",
            row.method,
            row.alpha,
            row.n_grains,
            row.h_max,
            row.h_bound,
        )
    write_csv(table, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("collect_stability")
    main(snakemake.input, snakemake.output[0], snakemake.log[0])
