"""Rule bead: one bead's answer from the maps (with verify, also from direct runs): below which
depth Table I's decay law holds, beyond which the contact losses take over."""

import pandas as pd

from granular_column.pipeline.io import logger_to, progress_logger, write_csv, write_text
from granular_column.report import bead
from granular_column.report.bead_maps import read_table


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    answer = bead.bead_answer(
        **params.bead,
        loss_map=read_table(inputs.loss_map),
        validity=read_table(inputs.validity),
        shallow_validity=read_table(inputs.shallow_validity),
        tolerance=params.tolerance,
        law=params.law,
        verify=params.verify,
        scene=params.scene if params.verify else None,
        progress=progress_logger(log, every_s=2.0),
    )
    log.info("epsilon=%.6g tau=%.6g\n%s", answer.epsilon, answer.tau, answer.summary())
    write_text(answer.markdown(), outputs.md)
    write_csv(pd.DataFrame([answer.record()]), outputs.csv)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("bead")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
