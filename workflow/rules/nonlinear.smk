# NONLINEAR, NL_WP, EPSILONS, NL_EPSILON, the damped runs (LOSSES, DAMPED_*) and the requests are in common.smk.
wildcard_constraints:
    epsilon=r"[0-9]+(\.[0-9]+)?",
    material="|".join(LOSSES["materials"]),


JOB = job("nonlinear_simulate", "eps_{epsilon}")


rule nonlinear_simulate:
    """The peak track of the Hertz column at one epsilon, the deepest opening contact, and
    what sensors in a few grains record (sampled in the same run)."""
    output:
        peaks=f"{RESULTS}/nonlinear/peaks/eps_{{epsilon}}.csv",
        summary=f"{RESULTS}/nonlinear/runs/eps_{{epsilon}}.csv",
        sensors=f"{RESULTS}/nonlinear/sensors/eps_{{epsilon}}.csv",
        trace=f"{RESULTS}/nonlinear/sensors/trace_eps_{{epsilon}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(nonlinear_job, "epsilon"),
    params:
        code=JOB.code,
        scene=nonlinear.RUN.of(NONLINEAR),
        epsilon=lambda w: float(NL_EPSILON[w.epsilon]),
        dt=lambda w: nonlinear_step(w.epsilon),
    script:
        "../../scripts/nonlinear_simulate.py"


JOB = job("nonlinear_damped", "{material}/eps_{epsilon}")


rule nonlinear_damped:
    """The peak track of one material's damped column at one epsilon beside its conservative
    twin, until the losses change the peak velocity by more than the tolerance."""
    output:
        f"{RESULTS}/nonlinear/damped/{{material}}/eps_{{epsilon}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(damped_job, "material", "epsilon"),
    params:
        code=JOB.code,
        name=lambda w: w.material,
        material=lambda w: bead_of(w.material),
        epsilon=lambda w: float(NL_EPSILON[w.epsilon]),
        scene=DAMPED_SCENE,
        dt=lambda w: damped_step(w.material, w.epsilon),
    script:
        "../../scripts/nonlinear_damped.py"


JOB = job("nonlinear_linear")


rule nonlinear_linear:
    """The linear prediction: the exact linear run of the same column, its peak track."""
    output:
        f"{RESULTS}/nonlinear/linear_peaks.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(
            lambda: linear_cost.simulation(
                NONLINEAR["alpha"],
                NONLINEAR["n_grains"],
                nonlinear.linear_times(NONLINEAR),
                NONLINEAR["linear"]["method"],
                NONLINEAR["linear"].get("options", {}),
            )
        ),
    params:
        code=JOB.code,
        scene=nonlinear.LINEAR_RUN.of(NONLINEAR),
    script:
        "../../scripts/nonlinear_linear.py"


JOB = job("nonlinear_validity")


rule nonlinear_validity:
    """Every epsilon against the linear prediction: validity depths, n*(epsilon); the loss
    depth of every damped run; the table for each material's beads."""
    input:
        linear=f"{RESULTS}/nonlinear/linear_peaks.csv",
        peaks=expand(f"{RESULTS}/nonlinear/peaks/eps_{{e}}.csv", e=EPSILONS),
        summaries=expand(f"{RESULTS}/nonlinear/runs/eps_{{e}}.csv", e=EPSILONS),
        damped=DAMPED_TRACKS,
    output:
        compared=f"{RESULTS}/nonlinear/compared.csv",
        validity=f"{RESULTS}/nonlinear/validity.csv",
        crossover=f"{RESULTS}/nonlinear/crossover.csv",
        losses=f"{RESULTS}/nonlinear/losses.csv",
        speeds=f"{RESULTS}/nonlinear/impact_speeds.csv",
        speeds_md=f"{RESULTS}/nonlinear/impact_speeds.md",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        epsilon=[float(e) for e in NONLINEAR["epsilon"]],
        alpha=NONLINEAR["alpha"],
        tolerances=NONLINEAR["tolerances"],
        speeds=NONLINEAR["speeds"],
        damped=[[m, float(NL_EPSILON[e])] for m, e in DAMPED_RUNS],
        materials={m: bead_of(m) for m in LOSSES["materials"]},
        restitution={m: config["restitution"][m] for m in LOSSES["materials"]},
        loss_tolerance=LOSSES["tolerance"],
    script:
        "../../scripts/nonlinear_validity.py"


JOB = job("plot_fig9")


rule plot_fig9:
    """The peak velocity against depth for every epsilon, and the collapse on n/n*."""
    input:
        compared=f"{RESULTS}/nonlinear/compared.csv",
        linear=f"{RESULTS}/nonlinear/linear_peaks.csv",
        crossover=f"{RESULTS}/nonlinear/crossover.csv",
        validity=f"{RESULTS}/nonlinear/validity.csv",
    output:
        **figure(9),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        alpha=NONLINEAR["alpha"],
        # Table I's (the paper's) beta2 at this alpha, for the guide line (None: not in Table I)
        paper_beta2=next(
            (
                float(row["beta2"])
                for row in config["table"]["paper"]
                if float(row["alpha"]) == float(NONLINEAR["alpha"])
            ),
            None,
        ),
    script:
        "../../scripts/plot_fig9.py"


JOB = job("plot_fig10")


rule plot_fig10:
    """The validity map of the conservative column: epsilon against depth, with the impact
    speed for the axis material's beads (the losses have a figure of their own)."""
    input:
        compared=f"{RESULTS}/nonlinear/compared.csv",
        validity=f"{RESULTS}/nonlinear/validity.csv",
    output:
        **figure(10),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        tolerances=NONLINEAR["tolerances"],
        axis_material=NONLINEAR["axis_material"],
        beads=bead_constants(NONLINEAR["axis_material"]),
    script:
        "../../scripts/plot_fig10.py"


JOB = job("nonlinear_sensors")


rule nonlinear_sensors:
    """Every epsilon's sensor maxima in one table, and their decay with depth beside the
    peak track's at the same depths."""
    input:
        sensors=expand(f"{RESULTS}/nonlinear/sensors/eps_{{e}}.csv", e=EPSILONS),
        peaks=expand(f"{RESULTS}/nonlinear/peaks/eps_{{e}}.csv", e=EPSILONS),
    output:
        sensors=f"{RESULTS}/nonlinear/sensors.csv",
        exponents=f"{RESULTS}/nonlinear/sensor_exponents.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
    script:
        "../../scripts/nonlinear_sensors.py"


JOB = job("plot_fig11")


rule plot_fig11:
    """What sensors record: the force against time at each sensor depth, for a few epsilon."""
    input:
        sensors=f"{RESULTS}/nonlinear/sensors.csv",
        traces=expand(
            f"{RESULTS}/nonlinear/sensors/trace_eps_{{e}}.csv",
            e=[nonlinear.epsilon_label(e) for e in NONLINEAR["figure_sensors"]],
        ),
    output:
        **figure(11),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        alpha=NONLINEAR["alpha"],
        epsilon=[float(e) for e in NONLINEAR["figure_sensors"]],
        # why a trace can end before its passage does (plotting.nonlinear.sensor_traces)
        record_end="the sensors' record stops (the pulse is past the deepest sensor)",
    script:
        "../../scripts/plot_fig11.py"


JOB = job("nonlinear_work_precision", "eps_{epsilon}")


rule nonlinear_work_precision:
    """Every method swept over its step on the nonlinear task at one epsilon, timed."""
    output:
        accuracy=f"{RESULTS}/nonlinear/work_precision/eps_{{epsilon}}.csv",
        timing=f"{RESULTS}/nonlinear/work_precision/timing/eps_{{epsilon}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(
            lambda epsilon: study_cost.nonlinear_work_precision_job(
                NONLINEAR, NL_EPSILON[epsilon], NL_WP
            ),
            "epsilon",
        ),
        machine_share=1000,
    params:
        code=JOB.code,
        epsilon=lambda w: float(NL_EPSILON[w.epsilon]),
        scene=nonlinear.WORK_PRECISION_TASK.of(NONLINEAR),
        study=NL_WP,
    script:
        "../../scripts/nonlinear_work_precision.py"


JOB = job("plot_work_precision_nonlinear")


rule plot_work_precision_nonlinear:
    """Error against wall time on the nonlinear task, with the Pareto front."""
    input:
        accuracy=expand(
            f"{RESULTS}/nonlinear/work_precision/eps_{{e}}.csv",
            e=[nonlinear.epsilon_label(e) for e in NL_WP["epsilon"]],
        ),
        timing=expand(
            f"{RESULTS}/nonlinear/work_precision/timing/eps_{{e}}.csv",
            e=[nonlinear.epsilon_label(e) for e in NL_WP["epsilon"]],
        ),
    output:
        table=f"{RESULTS}/nonlinear/work_precision.csv",
        timing=f"{RESULTS}/nonlinear/work_precision_timing.csv",
        png=report(
            f"{RESULTS}/figures/work_precision_nonlinear.png",
            caption="../report/work_precision_nonlinear.rst",
            category="Studies",
        ),
        pdf=f"{RESULTS}/figures/work_precision_nonlinear.pdf",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
    script:
        "../../scripts/plot_work_precision_nonlinear.py"
