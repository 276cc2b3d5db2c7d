"""Rule work_precision: every method swept over its accuracy setting at one alpha, timed."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.work_precision import work_precision


def main(params, output_path, log_path):
    log = logger_to(log_path)
    reference = {"method": params.reference["method"], **params.reference.get("options", {})}
    table = work_precision(
        params.task, params.alpha, params.methods, reference_options=reference, log=log, **params.sweep
    )
    log.info(
        "%d points, %d unstable, %.0f s of runs",
        len(table),
        (table["status"] == "unstable").sum(),
        (table["wall_s"] * table["runs"]).sum(),
    )
    write_csv(table, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("work_precision", alpha="2")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
