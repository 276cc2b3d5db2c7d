"""Rule make_table_deep: Table I beside the deep extrapolation to infinite depth."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report.table_one import table_one_deep, table_one_deep_markdown


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    table = table_one_deep(pd.read_csv(inputs.table), pd.read_csv(inputs.deep))
    write_csv(table, outputs.csv)
    write_text(table_one_deep_markdown(table, params.n_shallow, params.n_deep), outputs.md)
    for r in table.itertuples():
        log.info(
            "alpha=%g beta1: N=1e4 %.4f +- %.4f, deep %.4f +- %.4f; "
            "beta2: N=1e4 %.4f +- %.4f, deep %.4f +- %.4f",
            r.alpha,
            r.beta1,
            r.beta1_total_err,
            r.beta1_deep,
            r.beta1_deep_err,
            r.beta2,
            r.beta2_total_err,
            r.beta2_deep,
            r.beta2_deep_err,
        )


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("make_table_deep")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
