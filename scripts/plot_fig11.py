"""Rule plot_fig11: what sensors record, the force and velocity at each sensor depth against
time, for a few epsilon."""

import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import nonlinear as nonlinear_plots
from granular_column.plotting.style import save


def main(inputs, params, outputs, log_path):
    log = logger_to(log_path)
    maxima = pd.read_csv(inputs.sensors)
    traces = {e: pd.read_csv(path) for e, path in zip(params.epsilon, inputs.traces, strict=True)}
    log.info("sensor maxima:\n%s", maxima[maxima["epsilon"].isin(params.epsilon)].to_string(index=False))
    save(nonlinear_plots.sensor_traces(traces, maxima, params.alpha, params.record_end), outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_fig11")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
