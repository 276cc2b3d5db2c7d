"""Rule stability_run_length: the largest stable dt against the length of the test run."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import run_length_scan, split


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    p = params
    scan = p.scan
    table = run_length_scan(p.methods, scan["alpha"], scan["n_grains"], scan["periods"], p.test, log=log)
    log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
    accuracy, timing = split(table.assign(test="run_length"))
    write_csv(accuracy, output.accuracy)
    write_csv(timing, output.timing)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("stability_run_length")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
