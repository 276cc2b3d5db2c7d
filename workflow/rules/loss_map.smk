# The loss map (issue 29): the loss depth on a grid of (epsilon, tau), one job per epsilon;
# the map, its fitted law and its figure; the axis material's loss depths as a function of e.
from granular_column.scenes import loss_map as loss_map_scene

LOSS_MAP = NONLINEAR.get("loss_map")
MAP_EPSILON = (
    {nonlinear.epsilon_label(e): float(e) for e in LOSS_MAP["epsilon"]}
    if LOSS_MAP
    else {}
)
# what a cell reads of the scene (scenes.loss_map.CELLS)
MAP_SCENE = loss_map_scene.CELLS.of(NONLINEAR)
SWEEP = LOSSES.get("restitution_sweep")
AXIS = NONLINEAR["axis_material"]
# the axis material's beads at each e of the sweep: their tau, from the tabulated inverse (the
# jobs' cost only: each job computes its dampings exactly), and each impact speed's epsilon
SWEEP_TAUS = (
    loss_scene.restitution_dampings(
        config["materials"][AXIS], SWEEP["values"], SWEEP["speed"], exact=False
    )
    if SWEEP
    else {}
)
SWEEP_SPEED = {
    f"{s:g}": beads.elastic_units(config["materials"][AXIS]).epsilon(s)
    for s in NONLINEAR["speeds"]
}
# the conservative decay-law depths beside the losses: the 10^6-grain column's where it runs
CONSERVATIVE = f"{RESULTS}/nonlinear_deep" if NL_DEEP_LINKED else f"{RESULTS}/nonlinear"


wildcard_constraints:
    map_epsilon="|".join(MAP_EPSILON) or "none",
    speed=r"[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?",


JOB = job("loss_map_cells", "eps_{map_epsilon}")


rule loss_map_cells:
    """The loss depth of every tau of the map at one epsilon, each checked at half the step."""
    output:
        f"{RESULTS}/nonlinear/loss_map/eps_{{map_epsilon}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(
            lambda e: hertz_cost.loss_map_job(MAP_SCENE, MAP_EPSILON[e]), "map_epsilon"
        ),
    params:
        code=JOB.code,
        epsilon=lambda w: MAP_EPSILON[w.map_epsilon],
        scene=MAP_SCENE,
    script:
        "../../scripts/loss_map_cells.py"


JOB = job("loss_map")


rule loss_map:
    """Every epsilon's cells in one map, the fitted law loss depth = C tau^-p, and the tables."""
    input:
        expand(f"{RESULTS}/nonlinear/loss_map/eps_{{e}}.csv", e=MAP_EPSILON),
    output:
        table=f"{RESULTS}/nonlinear/loss_map.csv",
        fit=f"{RESULTS}/nonlinear/loss_map_fit.csv",
        markdown=f"{RESULTS}/nonlinear/loss_map.md",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
    script:
        "../../scripts/loss_map.py"


JOB = job("plot_loss_map")


rule plot_loss_map:
    """The (epsilon, tau) plane with contours of the loss depth, Table I's decay-law depths on
    the epsilon axis beside it, and each material's beads as their line."""
    input:
        table=f"{RESULTS}/nonlinear/loss_map.csv",
        validity=f"{CONSERVATIVE}/validity.csv",
    output:
        png=report(
            f"{RESULTS}/figures/loss_map.png",
            caption="../report/loss_map.rst",
            category="Figures",
        ),
        pdf=f"{RESULTS}/figures/loss_map.pdf",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        beads={m: bead_of(m) for m in LOSSES["materials"]},
        restitution={m: config["restitution"][m] for m in LOSSES["materials"]},
        speeds=NONLINEAR["speeds"],
        tolerance=LOSSES["tolerance"],
        decay_tolerances=NONLINEAR["tolerances"],
    script:
        "../../scripts/plot_loss_map.py"


JOB = job("restitution_sweep", "speed_{speed}")


rule restitution_sweep:
    """The axis material's loss depths at one impact speed for every e of the sweep, with
    Kuwabara-Kono's losses and with a dashpot's of the same e at the sweep's speed."""
    output:
        f"{RESULTS}/nonlinear/restitution_sweep/speed_{{speed}}.csv",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **per_job(
            lambda s: hertz_cost.loss_map_job(
                {
                    **MAP_SCENE,
                    "loss_map": {
                        **MAP_SCENE["loss_map"],
                        "tau": sorted(SWEEP_TAUS.values()),
                    },
                },
                SWEEP_SPEED[s],
            ),
            "speed",
        ),
    params:
        code=JOB.code,
        speed=lambda w: float(w.speed),
        epsilon=lambda w: SWEEP_SPEED[w.speed],
        material=config["materials"][AXIS],
        sweep=SWEEP,
        scene=MAP_SCENE,
    script:
        "../../scripts/restitution_sweep.py"


JOB = job("restitution_table")


rule restitution_table:
    """The axis material's loss depths as a function of e beside the decay-law depths."""
    input:
        sweep=expand(
            f"{RESULTS}/nonlinear/restitution_sweep/speed_{{s}}.csv", s=SWEEP_SPEED
        ),
        speeds=f"{CONSERVATIVE}/impact_speeds.csv",
        validity=f"{CONSERVATIVE}/validity.csv",
    output:
        table=f"{RESULTS}/nonlinear/restitution_sweep.csv",
        markdown=f"{RESULTS}/nonlinear/restitution_sweep.md",
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        material=AXIS,
        constants=config["materials"][AXIS],
        speed=SWEEP["speed"] if SWEEP else None,
        tolerance=LOSSES["tolerance"],
        decay_tolerances=NONLINEAR["tolerances"],
    script:
        "../../scripts/restitution_table.py"
