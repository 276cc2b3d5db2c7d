"""Rule nonlinear_work_precision: every method swept over its step at one epsilon, timed."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies import nonlinear_precision


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    p = params
    table = nonlinear_precision.work_precision(p.scene, p.epsilon, p.study, log=log)
    log.info("%d points, %.0f s of runs", len(table), (table["wall_s"] * table["runs"]).sum())
    accuracy, timing = nonlinear_precision.split(table)
    write_csv(accuracy, output.accuracy)
    write_csv(timing, output.timing)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_work_precision", epsilon="1")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
