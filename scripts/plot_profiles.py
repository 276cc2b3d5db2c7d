"""Rule plot_profiles (Figs 1-2): displacement or velocity profiles at the scene's times."""

import matplotlib
import numpy as np

from granular_column.pipeline.io import load_fields, logger_to
from granular_column.plotting import paper, style

matplotlib.use("Agg")  # the script writes files: no display


def main(input_path, params, outputs, log_path):
    log = logger_to(log_path)
    times, w, v, meta = load_fields(input_path)
    field = {"w": w, "v": v}[params.field]
    reflected = [t for t in times if t > params.reflection_time]
    note = None
    if reflected:
        note = (
            f"The front reaches the bottom (n = {meta['n_grains']}) at t ≈ {params.reflection_time:g}: "
            f"the profiles at t = {', '.join(f'{t:g}' for t in reflected)} include the reflected wave."
        )
        log.warning(note)
    fig = paper.profiles(
        np.arange(1, field.shape[1] + 1),
        dict(zip(times, field, strict=True)),
        {"w": "displacement $w_n$", "v": "velocity $w_n'$"}[params.field],
        note,
    )
    style.save(fig, outputs.png)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("plot_profiles", fig="1")
    main(snakemake.input[0], snakemake.params, snakemake.output, snakemake.log[0])
