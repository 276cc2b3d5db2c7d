"""Rules plot_fig5 and plot_fig6: beta1 or beta2 against alpha, with the analytic curves."""

import pandas as pd

from granular_column import plotting, theory
from granular_column.io import logger_to

log = logger_to(snakemake.log[0])
beta = snakemake.params.beta
exponents = pd.read_csv(snakemake.input.exponents)
paper = pd.read_csv(snakemake.input.table)[["alpha", f"{beta}_paper"]]
exponents = exponents.merge(paper, on="alpha", how="left")
if beta == "beta1":
    branches = [(r"$(\alpha-1)/4\alpha$", (1, 6), theory.beta1)]
    label = r"$\beta_1$"
else:
    branches = [
        (r"$(\alpha+3)/12\alpha$, $\alpha<3$", (1, 3), theory.beta2_dispersive),
        (r"$(\alpha-1)/4\alpha$, $\alpha>3$", (3, 6), theory.beta1),
    ]
    label = r"$\beta_2$"
log.info("%d alphas", len(exponents))
plotting.save(plotting.exponent_against_alpha(exponents, beta, label, branches), snakemake.output.png)
