# The deep scene (Fig 8): does the decay reach the long-wave theory? snakemake all only.
# DEEP and DEEP_FIT are in common.smk.
from granular_column.cost.moving import deep_job
from granular_column.scenes import deep as deep_scene

JOB = job("track_deep", "alpha_{alpha}")


rule track_deep:
    """The peak track of one alpha at N = 10^6, measured while simulating: t, z_w, w_max, z_v, v_max."""
    output:
        f"{RESULTS}/deep/peaks/alpha_{{alpha}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(
            lambda alpha: deep_job(
                float(alpha), DEEP["n_grains"], DEEP["stop_depth"], DEEP["interval"]
            ),
            "alpha",
        ),
    params:
        code=JOB.code,
        scene=deep_scene.RUN.of(DEEP),
        alpha=lambda w: float(w.alpha),
    script:
        "../../scripts/track_deep.py"


JOB = job("fit_deep", "alpha_{alpha}")


rule fit_deep:
    """beta1 and beta2 at one alpha, extrapolated with beta_inf + c z^-p for every model and z_min."""
    input:
        f"{RESULTS}/deep/peaks/alpha_{{alpha}}.csv",
    output:
        summary=f"{RESULTS}/deep/exponents/alpha_{{alpha}}.csv",
        fits=f"{RESULTS}/deep/exponents/alpha_{{alpha}}_fits.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        scene=deep_scene.FIT.of(DEEP),
        alpha=lambda w: float(w.alpha),
    script:
        "../../scripts/fit_deep.py"


JOB = job("collect_deep", script="collect_exponents")


rule collect_deep:
    """Every alpha of the deep scene in one table."""
    input:
        expand(f"{RESULTS}/deep/exponents/alpha_{{alpha}}.csv", alpha=labels(DEEP)),
    output:
        f"{RESULTS}/deep/exponents.csv",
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


JOB = job("plot_fig8")


rule plot_fig8:
    """Local exponents against z^(-1/3) down to 10^6, with the extrapolations and the theory."""
    input:
        peaks=expand(f"{RESULTS}/deep/peaks/alpha_{{alpha}}.csv", alpha=labels(DEEP)),
        fits=expand(
            f"{RESULTS}/deep/exponents/alpha_{{alpha}}_fits.csv", alpha=labels(DEEP)
        ),
        deep=f"{RESULTS}/deep/exponents.csv",
        shallow=f"{RESULTS}/exponents.csv",
    output:
        **figure(8),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        alpha=scenes.alphas(DEEP),
        lag=DEEP_FIT["lag"],
        z_range=DEEP["figure"]["z_range"],
    script:
        "../../scripts/plot_fig8.py"


JOB = job("make_table_deep")


rule make_table_deep:
    """Table I with the deep extrapolation beside it, and the N = 10^4 error it measures."""
    input:
        table=f"{RESULTS}/table1.csv",
        deep=f"{RESULTS}/deep/exponents.csv",
    output:
        csv=report(
            f"{RESULTS}/table1_deep.csv",
            caption="../report/table1_deep.rst",
            category="Table I",
        ),
        md=f"{RESULTS}/table1_deep.md",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        n_shallow=DECAY["n_grains"],
        n_deep=DEEP["n_grains"],
    script:
        "../../scripts/make_table_deep.py"
