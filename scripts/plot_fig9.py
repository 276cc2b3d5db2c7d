"""Rule plot_fig9: the peak velocity against depth for every epsilon, and the collapse."""

import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save

log = logger_to(snakemake.log[0])
i = snakemake.input
p = snakemake.params
crossover = pd.read_csv(i.crossover)
log.info("crossover fits:\n%s", crossover.to_string())
log.info("Table I's (the paper's) beta2 at alpha=%g: %s", p.alpha, p.paper_beta2)
fig = nonlinear_plots.peak_velocity(
    pd.read_csv(i.compared), pd.read_csv(i.linear), crossover, p.alpha, p.paper_beta2
)
save(fig, snakemake.output.png)
