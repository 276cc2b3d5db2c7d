JOB = job("extract_peaks", "alpha_{alpha}")


rule extract_peaks:
    """The peak track of the decay scene: t, z_w, w_max, z_v, v_max."""
    input:
        f"{RESULTS}/fields/decay/alpha_{{alpha}}.npz",
    output:
        f"{RESULTS}/peaks/alpha_{{alpha}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(fields_job("decay"), "alpha"),
    params:
        code=JOB.code,
    script:
        "../../scripts/extract_peaks.py"


JOB = job("extract_pulses", "alpha_{alpha}")


rule extract_pulses:
    """The collapse scene's pulses in the self-similar variables of Section IV."""
    input:
        f"{RESULTS}/fields/collapse/alpha_{{alpha}}.npz",
    output:
        f"{RESULTS}/pulses/alpha_{{alpha}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(fields_job("collapse"), "alpha"),
    params:
        code=JOB.code,
        scene=scenes.PULSES.of(COLLAPSE),
        alpha=lambda w: float(w.alpha),
    script:
        "../../scripts/extract_pulses.py"
