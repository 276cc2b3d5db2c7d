"""Rule plot_work_precision: field and exponent errors (the accuracy file) against wall time
(the timing file)."""

import matplotlib
import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import studies as study_figures
from granular_column.plotting import style
from granular_column.studies.work_precision import join

matplotlib.use("Agg")  # the script writes files: no display
log = logger_to(snakemake.log[0])
read = {"keep_default_na": False, "na_values": [""]}
table = join(pd.read_csv(snakemake.input.accuracy, **read), pd.read_csv(snakemake.input.timing, **read))
log.info("%d points for alpha %s", len(table), sorted(table["alpha"].unique()))
style.save(study_figures.work_precision(table, snakemake.params.beta_target), snakemake.output.png)
