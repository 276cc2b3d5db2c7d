"""Rule plot_stability: omega_max * dt_max against N and against the run length."""

import pandas as pd

from granular_column import plotting, studies
from granular_column.io import logger_to

log = logger_to(snakemake.log[0])
p = snakemake.params
table = pd.read_csv(snakemake.input[0])
theory = studies.stability_theory(p.methods, p.test.get("energy_growth", 10.0))
task = studies.decay_periods(p.decay, p.decay_alpha)
log.info("decay task lengths in periods of omega_max: %s", task)
plotting.save(plotting.stability(table, theory, p.test.get("periods", 200), task), snakemake.output.png)
