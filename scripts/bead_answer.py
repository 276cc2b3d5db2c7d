"""Rule bead: one bead's answer from the maps (with verify, also from direct runs): below which
depth Table I's decay law holds, beyond which the contact losses take over."""

import pandas as pd

from granular_column.pipeline.io import logger_to, progress_logger, write_csv, write_text
from granular_column.report import bead
from granular_column.report.bead_maps import read_table

log = logger_to(snakemake.log[0])
p = snakemake.params
answer = bead.bead_answer(
    **p.bead,
    loss_map=read_table(snakemake.input.loss_map),
    validity=read_table(snakemake.input.validity),
    shallow_validity=read_table(snakemake.input.shallow_validity),
    tolerance=p.tolerance,
    law=p.law,
    verify=p.verify,
    scene=p.scene if p.verify else None,
    progress=progress_logger(log, every_s=2.0),
)
log.info("epsilon=%.6g tau=%.6g\n%s", answer.epsilon, answer.tau, answer.summary())
write_text(answer.markdown(), snakemake.output.md)
write_csv(pd.DataFrame([answer.record()]), snakemake.output.csv)
