# WORK_PRECISION, STABILITY and their jobs' requests are in common.smk.
# The decay scene's task as the studies read it (scenes.linear.TASK): a change to its alphas,
# method or figure settings reruns no study.
DECAY_TASK = scenes.TASK.of(DECAY)
# Timing studies ask for the whole machine: locally all 1000 units of machine_share, of which
# every other job holds 1 (profiles/default), so they run alone; on SLURM a node of their own
# (profiles/slurm).


JOB = job("work_precision", "alpha_{alpha}")


rule work_precision:
    """Every method swept over its accuracy setting on the decay task at one alpha, timed."""
    output:
        accuracy=f"{RESULTS}/work_precision/alpha_{{alpha}}.csv",
        timing=f"{RESULTS}/work_precision/timing/alpha_{{alpha}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(work_precision_job, "alpha"),
        machine_share=1000,
    params:
        code=JOB.code,
        alpha=lambda w: float(w.alpha),
        task=DECAY_TASK,
        methods=WORK_PRECISION["methods"],
        reference=WORK_PRECISION["reference"],
        sweep=WORK_PRECISION["sweep"],
    script:
        "../../scripts/work_precision.py"


JOB = job("collect_work_precision")


rule collect_work_precision:
    """The work-precision table of every alpha: its accuracy, and its wall times with the
    Pareto fronts marked."""
    input:
        accuracy=expand(
            f"{RESULTS}/work_precision/alpha_{{alpha}}.csv",
            alpha=[scenes.alpha_label(a) for a in WORK_PRECISION["alpha"]],
        ),
        timing=expand(
            f"{RESULTS}/work_precision/timing/alpha_{{alpha}}.csv",
            alpha=[scenes.alpha_label(a) for a in WORK_PRECISION["alpha"]],
        ),
    output:
        accuracy=f"{RESULTS}/work_precision.csv",
        timing=f"{RESULTS}/work_precision_timing.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        beta_target=WORK_PRECISION["beta_target"],
    script:
        "../../scripts/collect_work_precision.py"


JOB = job("plot_work_precision")


rule plot_work_precision:
    """Error against wall time, field and exponents, with the Pareto front."""
    input:
        accuracy=f"{RESULTS}/work_precision.csv",
        timing=f"{RESULTS}/work_precision_timing.csv",
    output:
        png=report(
            f"{RESULTS}/figures/work_precision.png",
            caption="../report/work_precision.rst",
            category="Studies",
        ),
        pdf=f"{RESULTS}/figures/work_precision.pdf",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        beta_target=WORK_PRECISION["beta_target"],
    script:
        "../../scripts/plot_work_precision.py"


JOB = job("stability_map", "alpha_{alpha}")


rule stability_map:
    """The largest stable dt of every explicit method, for every column size, at one alpha."""
    output:
        accuracy=f"{RESULTS}/stability/alpha_{{alpha}}.csv",
        timing=f"{RESULTS}/stability/timing/alpha_{{alpha}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(lambda: stability_job(STABILITY["n_grains"])),
        machine_share=1000,
    params:
        code=JOB.code,
        alpha=lambda w: float(w.alpha),
        n_grains=STABILITY["n_grains"],
        methods=STABILITY["methods"],
        test=STABILITY["test"],
    script:
        "../../scripts/stability_map.py"


JOB = job("stability_run_length")


rule stability_run_length:
    """The largest stable dt against the length of the test run, on one column."""
    output:
        accuracy=f"{RESULTS}/stability/run_length.csv",
        timing=f"{RESULTS}/stability/timing/run_length.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(
            lambda: stability_job(
                [STABILITY["run_length"]["n_grains"]],
                STABILITY["run_length"]["periods"],
            )
        ),
        machine_share=1000,
    params:
        code=JOB.code,
        scan=STABILITY["run_length"],
        methods=STABILITY["methods"],
        test=STABILITY["test"],
    script:
        "../../scripts/stability_run_length.py"


JOB = job("collect_stability")


rule collect_stability:
    """The stability map and the run-length scan in one table (column `test`), their runs'
    wall times in another."""
    input:
        maps=expand(
            f"{RESULTS}/stability/alpha_{{alpha}}.csv",
            alpha=[scenes.alpha_label(a) for a in STABILITY["alpha"]],
        ),
        map_timing=expand(
            f"{RESULTS}/stability/timing/alpha_{{alpha}}.csv",
            alpha=[scenes.alpha_label(a) for a in STABILITY["alpha"]],
        ),
        run_length=f"{RESULTS}/stability/run_length.csv",
        run_length_timing=f"{RESULTS}/stability/timing/run_length.csv",
    output:
        accuracy=f"{RESULTS}/stability.csv",
        timing=f"{RESULTS}/stability_timing.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
    script:
        "../../scripts/collect_stability.py"


JOB = job("plot_stability")


rule plot_stability:
    """omega_max * dt_max against N and against the run length, with the methods' bounds."""
    input:
        f"{RESULTS}/stability.csv",
    output:
        png=report(
            f"{RESULTS}/figures/stability.png",
            caption="../report/stability.rst",
            category="Studies",
        ),
        pdf=f"{RESULTS}/figures/stability.pdf",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        methods=STABILITY["methods"],
        test=STABILITY["test"],
        task=DECAY_TASK,
        task_alpha=WORK_PRECISION["alpha"],
    script:
        "../../scripts/plot_stability.py"
