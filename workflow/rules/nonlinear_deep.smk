# The nonlinear scene followed to 10^6 grains (issue 15). NL_DEEP, DEEP_EPSILONS and the
# requests are in common.smk; the linear prediction is the deep scene's run (deep.smk).


JOB = job("nonlinear_deep_simulate", "eps_{epsilon}")


rule nonlinear_deep_simulate:
    """The peak track of the Hertz column of 10^6 grains at one epsilon, under the moving
    window, with its step check, and in the same run what the sensors record as the pulse
    passes them (sampled inside the output intervals around each passage)."""
    output:
        peaks=f"{RESULTS}/nonlinear_deep/peaks/eps_{{epsilon}}.csv",
        summary=f"{RESULTS}/nonlinear_deep/runs/eps_{{epsilon}}.csv",
        sensors=f"{RESULTS}/nonlinear_deep/sensors/eps_{{epsilon}}.csv",
        trace=f"{RESULTS}/nonlinear_deep/sensors/trace_eps_{{epsilon}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(deep_nonlinear_job, "epsilon"),
    params:
        code=JOB.code,
        scene=lambda w: deep_run(w.epsilon),
        epsilon=lambda w: float(NL_EPSILON[w.epsilon]),
        dt=lambda w: deep_step(w.epsilon),
    script:
        "../../scripts/nonlinear_deep_simulate.py"


JOB = job("nonlinear_deep_sensors", script="nonlinear_sensors")


rule nonlinear_deep_sensors:
    """Every epsilon's sensor maxima at 10^6 grains in one table, and their decay with depth
    beside the peak track's."""
    input:
        sensors=expand(
            f"{RESULTS}/nonlinear_deep/sensors/eps_{{e}}.csv", e=DEEP_EPSILONS
        ),
        peaks=expand(f"{RESULTS}/nonlinear_deep/peaks/eps_{{e}}.csv", e=DEEP_EPSILONS),
    output:
        sensors=f"{RESULTS}/nonlinear_deep/sensors.csv",
        exponents=f"{RESULTS}/nonlinear_deep/sensor_exponents.csv",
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


JOB = job("nonlinear_deep_validity")


rule nonlinear_deep_validity:
    """Every epsilon against the deep linear run: where the linear model and Table I's
    decay law hold, the crossover n*(epsilon), and the table for the axis material's beads.
    """
    input:
        linear=f"{RESULTS}/deep/peaks/alpha_{scenes.alpha_label(NL_DEEP['alpha'])}.csv",
        peaks=expand(f"{RESULTS}/nonlinear_deep/peaks/eps_{{e}}.csv", e=DEEP_EPSILONS),
        summaries=expand(f"{RESULTS}/nonlinear/runs/eps_{{e}}.csv", e=DEEP_EPSILONS),
    output:
        # every peak beside the linear one (16 MB at 10^6 grains, git-ignored): the figures' input
        compared=f"{RESULTS}/nonlinear_deep/compared.csv",
        validity=f"{RESULTS}/nonlinear_deep/validity.csv",
        crossover=f"{RESULTS}/nonlinear_deep/crossover.csv",
        speeds=f"{RESULTS}/nonlinear_deep/impact_speeds.csv",
        speeds_md=f"{RESULTS}/nonlinear_deep/impact_speeds.md",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        epsilon=[float(NL_EPSILON[e]) for e in DEEP_EPSILONS],
        alpha=NL_DEEP["alpha"],
        tolerances=NL_DEEP["tolerances"],
        speeds=NL_DEEP["speeds"],
        speed_runs=NL_DEEP["speed_runs"],
        axis_material=NL_DEEP["axis_material"],
        beads=bead_constants(NL_DEEP["axis_material"]),
    script:
        "../../scripts/nonlinear_deep_validity.py"


JOB = job("plot_fig9_deep", script="plot_fig9")


rule plot_fig9_deep:
    """Fig 9 at 10^6 grains: the peak velocity against depth, and the collapse on n/n*."""
    input:
        compared=f"{RESULTS}/nonlinear_deep/compared.csv",
        linear=f"{RESULTS}/deep/peaks/alpha_{scenes.alpha_label(NL_DEEP['alpha'])}.csv",
        crossover=f"{RESULTS}/nonlinear_deep/crossover.csv",
    output:
        **figure("9_deep"),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        alpha=NL_DEEP["alpha"],
        # Table I's (the paper's) beta2 at this alpha, for the guide line (None: not in Table I)
        paper_beta2=next(
            (
                float(row["beta2"])
                for row in config["table"]["paper"]
                if float(row["alpha"]) == float(NL_DEEP["alpha"])
            ),
            None,
        ),
    script:
        "../../scripts/plot_fig9.py"


JOB = job("plot_fig10_deep", script="plot_fig10")


rule plot_fig10_deep:
    """Fig 10 at 10^6 grains: the validity map of the conservative column, with the impact
    speed for the axis material's beads."""
    input:
        compared=f"{RESULTS}/nonlinear_deep/compared.csv",
        validity=f"{RESULTS}/nonlinear_deep/validity.csv",
    output:
        **figure("10_deep"),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        tolerances=NL_DEEP["tolerances"],
        axis_material=NL_DEEP["axis_material"],
        beads=bead_constants(NL_DEEP["axis_material"]),
    script:
        "../../scripts/plot_fig10.py"


JOB = job("plot_fig11_deep", script="plot_fig11")


rule plot_fig11_deep:
    """Fig 11 at 10^6 grains: the force and velocity at each sensor depth against time."""
    input:
        sensors=f"{RESULTS}/nonlinear_deep/sensors.csv",
        traces=expand(
            f"{RESULTS}/nonlinear_deep/sensors/trace_eps_{{e}}.csv",
            e=[nonlinear.epsilon_label(e) for e in NL_DEEP["figure_sensors"]],
        ),
    output:
        **figure("11_deep"),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        alpha=NL_DEEP["alpha"],
        epsilon=[float(e) for e in NL_DEEP["figure_sensors"]],
        # why a trace can end before its passage does (plotting.nonlinear.sensor_traces)
        record_end="the record stops (sampled only around the passage its peak track predicts)",
    script:
        "../../scripts/plot_fig11.py"
