# Figs 1-6 come in pairs, one rule each: the figure number picks what it shows.
PROFILE_FIELD = {"1": "w", "2": "v"}  # Figs 1-2: displacement, velocity profiles
LOCAL_EXPONENT_FIELD = {"3": "w", "4": "v"}  # Figs 3-4: local exponents of w_max, v_max
EXPONENT_BETA = {"5": "beta1", "6": "beta2"}  # Figs 5-6: beta1, beta2 against alpha


JOB = job("plot_profiles", stem="plot/fig{fig}")


rule plot_profiles:
    """Figs 1-2: the displacement or velocity profiles at the profiles scene's times."""
    input:
        PROFILE_FIELDS,
    output:
        **figure("{fig}", caption="../report/profiles.rst"),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    wildcard_constraints:
        fig="|".join(PROFILE_FIELD),
    resources:
        **per_job(
            lambda: linear_cost.fields_job(
                len(PROFILES["times"]), PROFILES["n_grains"]
            )
        ),
    params:
        code=JOB.code,
        field=lambda w: PROFILE_FIELD[w.fig],
        reflection_time=reflection_time(PROFILES),
    script:
        "../../scripts/plot_profiles.py"


JOB = job("plot_local_exponents", stem="plot/fig{fig}")


rule plot_local_exponents:
    """Figs 3-4: local exponents of w_max or v_max against z^(-1/3), with the extrapolation."""
    input:
        peaks=f"{RESULTS}/peaks/alpha_{FIGURE_ALPHA}.csv",
        fits=f"{RESULTS}/exponents/alpha_{FIGURE_ALPHA}_fits.csv",
    output:
        **figure("{fig}", caption="../report/local_exponents.rst"),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    wildcard_constraints:
        fig="|".join(LOCAL_EXPONENT_FIELD),
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        field=lambda w: LOCAL_EXPONENT_FIELD[w.fig],
    script:
        "../../scripts/plot_local_exponents.py"


JOB = job("plot_exponents", stem="plot/fig{fig}")


rule plot_exponents:
    """Figs 5-6: beta1 or beta2 against alpha, with the paper's values and the theory."""
    input:
        exponents=f"{RESULTS}/exponents.csv",
        table=f"{RESULTS}/table1.csv",
    output:
        **figure("{fig}", caption="../report/exponents.rst"),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    wildcard_constraints:
        fig="|".join(EXPONENT_BETA),
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        beta=lambda w: EXPONENT_BETA[w.fig],
    script:
        "../../scripts/plot_exponents.py"


JOB = job("plot_fig7", script="plot_collapse")


rule plot_fig7:
    input:
        expand(f"{RESULTS}/pulses/alpha_{{alpha}}.csv", alpha=labels(COLLAPSE)),
    output:
        **figure(7),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
    script:
        "../../scripts/plot_collapse.py"
