"""Rule work_precision: every method swept over its accuracy setting at one alpha, timed."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.work_precision import split, work_precision


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    p = params
    reference = {"method": p.reference["method"], **p.reference.get("options", {})}
    table = work_precision(p.task, p.alpha, p.methods, p.sweep, reference_options=reference, log=log)
    log.info(
        "%d points, %d unstable, %.0f s of runs",
        len(table),
        (table["status"] == "unstable").sum(),
        (table["wall_s"] * table["runs"]).sum(),
    )
    accuracy, timing = split(table)
    write_csv(accuracy, output.accuracy)
    write_csv(timing, output.timing)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("work_precision", alpha="2")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
