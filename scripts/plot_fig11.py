"""Rule plot_fig11: what sensors record, the force and velocity at each sensor depth against
time, for a few epsilon."""

import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save

log = logger_to(snakemake.log[0])
p = snakemake.params
maxima = pd.read_csv(snakemake.input.sensors)
traces = {e: pd.read_csv(path) for e, path in zip(p.epsilon, snakemake.input.traces, strict=True)}
log.info("sensor maxima:\n%s", maxima[maxima["epsilon"].isin(p.epsilon)].to_string(index=False))
save(nonlinear_plots.sensor_traces(traces, maxima, p.alpha, p.record_end), snakemake.output.png)
