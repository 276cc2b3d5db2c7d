"""Rule fit_deep: beta1 and beta2 at one alpha of the deep scene, extrapolated to infinite
depth with every correction model and lower fit depth."""

import pandas as pd

from granular_column.measure.extrapolation import P_BOUNDS, deep_exponents
from granular_column.measure.peaks import check_inside
from granular_column.models import theory
from granular_column.pipeline.io import logger_to, write_csv


def main(input_path, params, outputs, log_path):
    log = logger_to(log_path)
    scene, fit = params.scene, params.scene["fit"]  # scenes.deep.FIT
    track = pd.read_csv(input_path)
    check_inside(track, scene["n_grains"], params.alpha, scene["ahead"])
    bounds = P_BOUNDS if fit["p_bounds"] is None else tuple(fit["p_bounds"])  # None: the fit's own
    summary, fits = deep_exponents(track, fit["lag"], fit["models"], fit["z_min"], bounds=bounds)
    summary = {"alpha": params.alpha, **summary}
    summary["beta1_theory"] = float(theory.beta1(params.alpha))
    summary["beta2_theory"] = float(theory.beta2(params.alpha))
    for beta in ("beta1", "beta2"):
        log.info(
            "%s = %.4f +- %.4f (theory %.4f)",
            beta,
            summary[beta],
            summary[f"{beta}_err"],
            summary[f"{beta}_theory"],
        )
    for row in fits.itertuples():
        log.info(
            "%s %s z>=%g: beta_inf=%.5f p=%.3f c=%.4g rms=%.2g",
            row.field,
            row.model,
            row.z_min,
            row.beta_inf,
            row.p,
            row.c,
            row.rms,
        )
    write_csv(pd.DataFrame([summary]), outputs.summary)
    write_csv(fits, outputs.fits)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("fit_deep", alpha="2")
    main(snakemake.input[0], snakemake.params, snakemake.output, snakemake.log[0])
