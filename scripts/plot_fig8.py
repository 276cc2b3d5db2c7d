"""Rule plot_fig8: local exponents of the deep columns against z^(-1/3), with the extrapolations."""

import matplotlib
import pandas as pd

from granular_column.measure.exponents import local_exponents
from granular_column.pipeline.io import logger_to
from granular_column.plotting import deep as deep_figures
from granular_column.plotting import style

matplotlib.use("Agg")  # the script writes files: no display


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    deep = pd.read_csv(inputs.deep)
    locals_by_alpha, fits = {}, {}
    for alpha, peaks, fit in zip(params.alpha, inputs.peaks, inputs.fits, strict=True):
        track = pd.read_csv(peaks)
        locals_by_alpha[alpha] = {field: local_exponents(track, field, params.lag) for field in ("w", "v")}
        fits[alpha] = pd.read_csv(fit)
        log.info("alpha=%g: %d peaks to z=%.0f", alpha, len(track), track["z_w"].iloc[-1])
    fig = deep_figures.deep_exponents(
        locals_by_alpha, deep, pd.read_csv(inputs.shallow), fits, params.z_range
    )
    style.save(fig, outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_fig8")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
