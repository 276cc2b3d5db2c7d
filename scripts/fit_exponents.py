"""Rule fit_exponents: beta1 (displacement) and beta2 (velocity) at one alpha."""

import pandas as pd

from granular_column.measure.exponents import fit_exponent
from granular_column.measure.peaks import check_inside
from granular_column.models import theory
from granular_column.pipeline.io import logger_to, write_csv


def main(input_path, params, outputs, log_path):
    log = logger_to(log_path)
    scene = params.scene  # scenes.linear.FIT
    track = pd.read_csv(input_path)
    check_inside(track, scene["n_grains"], params.alpha)
    summary = {"alpha": params.alpha}
    fits = []
    for field, beta in (("w", "beta1"), ("v", "beta2")):
        value, error, family = fit_exponent(track, field, scene["fit"]["lags"], scene["fit"]["z_min"])
        summary[beta], summary[f"{beta}_err"] = value, error
        fits.append(family.assign(field=field))
        log.info("%s = %.4f +- %.4f over %d fit choices", beta, value, error, len(family))
    summary["beta1_theory"] = float(theory.beta1(params.alpha))
    summary["beta2_theory"] = float(theory.beta2(params.alpha))
    write_csv(pd.DataFrame([summary]), outputs.summary)
    write_csv(pd.concat(fits, ignore_index=True), outputs.fits)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("fit_exponents", alpha="2")
    main(snakemake.input[0], snakemake.params, snakemake.output, snakemake.log[0])
