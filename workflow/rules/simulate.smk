JOB = job("simulate", "{scene}/alpha_{alpha}")


rule simulate:
    """The fields of one scene at one alpha, at the scene's times."""
    output:
        f"{RESULTS}/fields/{{scene}}/alpha_{{alpha}}.npz",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(simulation_job, "scene", "alpha"),
    params:
        code=JOB.code,
        scene=lambda w: scenes.RUN.of(config[w.scene]),
        alpha=lambda w: float(w.alpha),
        times=times_of,
    script:
        "../../scripts/simulate.py"
