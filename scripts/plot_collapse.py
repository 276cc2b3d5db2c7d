"""Rule plot_fig7: the rescaled pulses of every alpha of the collapse scene, overlaid."""

import matplotlib
import pandas as pd

from granular_column.pipeline.io import logger_to
from granular_column.plotting import paper, style

matplotlib.use("Agg")  # the script writes files: no display


def main(input_paths, outputs, log_path):
    log = logger_to(log_path)
    pulses = pd.concat([pd.read_csv(path) for path in input_paths], ignore_index=True)
    log.info("alphas %s", sorted(pulses["alpha"].unique()))
    style.save(paper.collapse(pulses), outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_fig7")
    main(list(snakemake.input), snakemake.output, snakemake.log[0])
