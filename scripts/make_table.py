"""Rule make_table: Table I, as CSV, Markdown and HTML, with the paper's values beside ours."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report.table_one import table_one, table_one_markdown


def main(input_path, params, outputs, log_path):
    log = logger_to(log_path)
    table = table_one(pd.read_csv(input_path), pd.DataFrame(params.paper))
    write_csv(table, outputs.csv)
    write_text(table_one_markdown(table), outputs.md)
    write_text(table.to_html(index=False, float_format="%.4f") + "\n", outputs.html)
    for row in table.itertuples():
        log.info(
            "alpha=%g beta1=%.4f (paper %.3f) beta2=%.4f (paper %.3f)",
            row.alpha,
            row.beta1,
            row.beta1_paper,
            row.beta2,
            row.beta2_paper,
        )


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("make_table")
    main(snakemake.input[0], snakemake.params, snakemake.output, snakemake.log[0])
