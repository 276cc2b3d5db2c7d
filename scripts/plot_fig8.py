"""Rule plot_fig8: local exponents of the deep columns against z^(-1/3), with the extrapolations."""

import pandas as pd

from granular_column import plotting
from granular_column.analysis import local_exponents
from granular_column.deep_figures import deep_exponents
from granular_column.io import logger_to

log = logger_to(snakemake.log[0])
p = snakemake.params
deep = pd.read_csv(snakemake.input.deep)
locals_by_alpha, fits = {}, {}
for alpha, peaks, fit in zip(p.alpha, snakemake.input.peaks, snakemake.input.fits, strict=True):
    track = pd.read_csv(peaks)
    locals_by_alpha[alpha] = {field: local_exponents(track, field, p.lag) for field in ("w", "v")}
    fits[alpha] = pd.read_csv(fit)
    log.info("alpha=%g: %d peaks to z=%.0f", alpha, len(track), track["z_w"].iloc[-1])
fig = deep_exponents(locals_by_alpha, deep, pd.read_csv(snakemake.input.shallow), fits, p.z_range)
plotting.save(fig, snakemake.output.png)
