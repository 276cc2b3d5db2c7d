# WORK_PRECISION, STABILITY and their jobs' requests are in common.smk.
# The decay scene's task as the studies read it: its column, output times and fit, not its
# alphas, method or figure settings (a change to those reruns no study).
DECAY_TASK = {key: DECAY[key] for key in ("n_grains", "interval", "stop_depth", "fit")}
# Timing studies ask for the whole machine: locally all 1000 units of machine_share, of which
# every other job holds 1 (profiles/default), so they run alone; on SLURM a node of their own
# (profiles/slurm).


rule work_precision:
    """Every method swept over its accuracy setting on the decay task at one alpha, timed."""
    output:
        accuracy=f"{RESULTS}/work_precision/alpha_{{alpha}}.csv",
        timing=f"{RESULTS}/work_precision/timing/alpha_{{alpha}}.csv",
    log:
        f"{RESULTS}/logs/work_precision/alpha_{{alpha}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/work_precision/alpha_{{alpha}}.tsv"
    resources:
        **per_job(work_precision_job, "alpha"),
        machine_share=1000,
    params:
        code=library_code("work_precision"),
        alpha=lambda w: float(w.alpha),
        task=DECAY_TASK,
        methods=WORK_PRECISION["methods"],
        reference=WORK_PRECISION["reference"],
        sweep=WORK_PRECISION["sweep"],
    script:
        "../../scripts/work_precision.py"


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
        f"{RESULTS}/logs/collect_work_precision.log",
    benchmark:
        f"{RESULTS}/benchmarks/collect_work_precision.tsv"
    resources:
        **LIGHT,
    params:
        code=library_code("collect_work_precision"),
        beta_target=WORK_PRECISION["beta_target"],
    script:
        "../../scripts/collect_work_precision.py"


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
        f"{RESULTS}/logs/plot/work_precision.log",
    benchmark:
        f"{RESULTS}/benchmarks/plot/work_precision.tsv"
    resources:
        **LIGHT,
    params:
        code=library_code("plot_work_precision"),
        beta_target=WORK_PRECISION["beta_target"],
    script:
        "../../scripts/plot_work_precision.py"


rule stability_map:
    """The largest stable dt of every explicit method, for every column size, at one alpha."""
    output:
        accuracy=f"{RESULTS}/stability/alpha_{{alpha}}.csv",
        timing=f"{RESULTS}/stability/timing/alpha_{{alpha}}.csv",
    log:
        f"{RESULTS}/logs/stability_map/alpha_{{alpha}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/stability_map/alpha_{{alpha}}.tsv"
    resources:
        **per_job(lambda: stability_job(STABILITY["n_grains"])),
        machine_share=1000,
    params:
        code=library_code("stability_map"),
        alpha=lambda w: float(w.alpha),
        n_grains=STABILITY["n_grains"],
        methods=STABILITY["methods"],
        test=STABILITY["test"],
    script:
        "../../scripts/stability_map.py"


rule stability_run_length:
    """The largest stable dt against the length of the test run, on one column."""
    output:
        accuracy=f"{RESULTS}/stability/run_length.csv",
        timing=f"{RESULTS}/stability/timing/run_length.csv",
    log:
        f"{RESULTS}/logs/stability_run_length.log",
    benchmark:
        f"{RESULTS}/benchmarks/stability_run_length.tsv"
    resources:
        **per_job(
            lambda: stability_job(
                [STABILITY["run_length"]["n_grains"]],
                STABILITY["run_length"]["periods"],
            )
        ),
        machine_share=1000,
    params:
        code=library_code("stability_run_length"),
        scan=STABILITY["run_length"],
        methods=STABILITY["methods"],
        test=STABILITY["test"],
    script:
        "../../scripts/stability_run_length.py"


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
        f"{RESULTS}/logs/collect_stability.log",
    benchmark:
        f"{RESULTS}/benchmarks/collect_stability.tsv"
    resources:
        **LIGHT,
    params:
        code=library_code("collect_stability"),
    script:
        "../../scripts/collect_stability.py"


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
        f"{RESULTS}/logs/plot/stability.log",
    benchmark:
        f"{RESULTS}/benchmarks/plot/stability.tsv"
    resources:
        **LIGHT,
    params:
        code=library_code("plot_stability"),
        methods=STABILITY["methods"],
        test=STABILITY["test"],
        task=DECAY_TASK,
        task_alpha=WORK_PRECISION["alpha"],
    script:
        "../../scripts/plot_stability.py"
