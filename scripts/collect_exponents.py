"""Rule collect_exponents: one table of beta1 and beta2 for every alpha of the decay scene."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv


def main(input_paths, output_path, log_path):
    log = logger_to(log_path)
    table = pd.concat([pd.read_csv(path) for path in input_paths], ignore_index=True)
    table = table.sort_values("alpha", ignore_index=True)
    log.info("%d alphas", len(table))
    write_csv(table, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("collect_exponents")
    main(list(snakemake.input), snakemake.output[0], snakemake.log[0])
