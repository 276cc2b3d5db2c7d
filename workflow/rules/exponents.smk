JOB = job("fit_exponents", "alpha_{alpha}")


rule fit_exponents:
    """beta1 and beta2 at one alpha, extrapolated in z^(-1/3), with their error bars."""
    input:
        f"{RESULTS}/peaks/alpha_{{alpha}}.csv",
    output:
        summary=f"{RESULTS}/exponents/alpha_{{alpha}}.csv",
        fits=f"{RESULTS}/exponents/alpha_{{alpha}}_fits.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        scene=scenes.FIT.of(DECAY),
        alpha=lambda w: float(w.alpha),
    script:
        "../../scripts/fit_exponents.py"


JOB = job("collect_exponents")


rule collect_exponents:
    """Every alpha of the decay scene in one table."""
    input:
        expand(f"{RESULTS}/exponents/alpha_{{alpha}}.csv", alpha=labels(DECAY)),
    output:
        f"{RESULTS}/exponents.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
    script:
        "../../scripts/collect_exponents.py"
