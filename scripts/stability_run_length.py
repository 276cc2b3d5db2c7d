"""Rule stability_run_length: the largest stable dt against the length of the test run."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import run_length_scan


def main(params, output_path, log_path):
    log = logger_to(log_path)
    scan = params.scan
    table = run_length_scan(
        params.methods, scan["alpha"], scan["n_grains"], scan["periods"], params.test, log=log
    )
    log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
    write_csv(table.assign(test="run_length"), output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("stability_run_length")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
