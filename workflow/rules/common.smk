from functools import cache
from pathlib import Path

from granular_column.scenes import losses as loss_scene
from granular_column.cost import hertz as hertz_cost
from granular_column.cost import linear as linear_cost
from granular_column.cost import studies as study_cost
from granular_column.measure import pulses
from granular_column.models import beads
from granular_column.report import bead as bead_report
from granular_column.cost.request import request as job_request
from granular_column.models.column import Column
from granular_column.pipeline.provenance import code_hash
from granular_column.scenes import linear as scenes
from granular_column.scenes import nonlinear, nonlinear_deep


def key_sorted(value):
    """``value`` with the keys of every dict in it sorted."""
    if isinstance(value, dict):
        return {key: key_sorted(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [key_sorted(item) for item in value]
    return value


# Params are compared as text: with sorted keys, reordering a config block reruns nothing.
for block in list(config):
    config[block] = key_sorted(config[block])

RESULTS = config["results_dir"]
DECAY = config["decay"]
COLLAPSE = config["collapse"]
PROFILES = config["profiles"]
PROFILE_FIELDS = (
    f"{RESULTS}/fields/profiles/alpha_{scenes.alpha_label(PROFILES['alpha'])}.npz"
)
FIGURE_ALPHA = scenes.alpha_label(DECAY["figure_alpha"])
DEEP = config["deep"]
DEEP_FIT = DEEP["fit"]
WORK_PRECISION = config["studies"]["work_precision"]
STABILITY = config["studies"]["stability"]
NONLINEAR = config["nonlinear"]
NL_WP = NONLINEAR["work_precision"]
EPSILONS = [nonlinear.epsilon_label(e) for e in NONLINEAR["epsilon"]]
# the nonlinear scene followed to 10^6 grains (rules in nonlinear_deep.smk), left out of `all`
# where the deep scene does not run its column (its linear prediction)
NL_DEEP = nonlinear_deep.deep_scene(config)
# every epsilon by its label: the 10^4 scene's and the deep scene's (a deep-only epsilon's
# 10^4 run gives it its opening contacts; the 10^4 scene's tables and figures keep theirs)
NL_EPSILON = {
    nonlinear.epsilon_label(e): e for e in [*NONLINEAR["epsilon"], *NL_DEEP["epsilon"]]
}
NL_DEEP_LINKED = nonlinear_deep.linked(config)
if not NL_DEEP_LINKED:
    logger.warning(f"nonlinear_deep left out: {nonlinear_deep.unlinked_reason(config)}")
DEEP_EPSILONS = [nonlinear.epsilon_label(e) for e in NL_DEEP["epsilon"]]
# what a deep run (its peaks and sensors) reads of the scene (its options: deep_run)
DEEP_RUN = nonlinear_deep.RUN.of(NL_DEEP)


wildcard_constraints:
    scene="|".join(scenes.scene_names(config)),
    alpha=r"[0-9]+(\.[0-9]+)?|inf",


def labels(scene):
    """The alpha labels of a scene, as they appear in file names."""
    return [scenes.alpha_label(a) for a in scenes.alphas(scene)]


@cache
def scene_times(scene_name, alpha):
    """The output times of a scene at one alpha (label), computed once per job."""
    return scenes.scene_times(config[scene_name], float(alpha))


def times_of(wildcards):
    return scene_times(wildcards.scene, wildcards.alpha).tolist()


def reflection_time(scene):
    """When the front reaches the bottom of a scene's column (theory's z0(t) = N)."""
    column = Column(scenes.alphas(scene)[0], scene["n_grains"])
    return round(pulses.reflection_time(column), 1)


def figure(number, caption=None):
    """Both files of one figure (``number`` may be a wildcard, "{fig}"); the PNG goes into the
    report with its caption (by default ../report/fig<number>.rst)."""
    png = f"{RESULTS}/figures/fig{number}.png"
    caption = caption or f"../report/fig{number}.rst"
    return {
        "png": report(png, caption=caption, category="Figures"),
        "pdf": f"{RESULTS}/figures/fig{number}.pdf",
    }


def library_code(script):
    """Content hash of scripts/<script>.py and of the modules of this workflow's library
    (src/granular_column) that it imports: as a param, it makes a change to that code rerun
    the rule (see granular_column.pipeline.provenance).
    """
    root = Path(workflow.basedir)
    return code_hash(
        root / "scripts" / f"{script}.py", root / "src" / "granular_column"
    )


class Job:
    """The plumbing of one rule, given its name once -- its ``log`` and ``benchmark``
    (RESULTS/logs/<stem>.log, RESULTS/benchmarks/<stem>.tsv), the ``code`` param
    (``library_code`` of its script) and its ``script`` (scripts/<script>.py, as the rule
    files in workflow/rules/ reach it). The script: directive writes that path as a literal:
    Snakemake evaluates the directive again when the job runs, by when JOB is the last rule's
    (tests/test_workflow.py checks that each rule's script is its Job's)."""

    def __init__(self, name, stem, script):
        self.name = name
        self.log = f"{RESULTS}/logs/{stem}.log"
        self.benchmark = f"{RESULTS}/benchmarks/{stem}.tsv"
        self.code = library_code(script)
        self.script = f"../../scripts/{script}.py"


# The params of a rule: code=JOB.code; what a run reads of its scene's config block, as one
# dict (scene=, task= for the studies) from the script's declaration in the library
# (granular_column.reads); each value of the job (a wildcard's, its step) and each of the few
# values a table or a figure takes from several blocks, by its own name. Its resources:
# **per_job(request, wildcards...) or **LIGHT (requests.smk).
# every Job by the name of its rule (tests/test_workflow.py checks that each rule uses its own)
JOBS = {}


def job(name, wildcards="", *, script=None, stem=None):
    """The Job of the rule ``name``, whose script is scripts/<name>.py unless ``script`` names
    another, and whose stem is ``name`` (plot/<figure> for plot_<figure>) unless ``stem`` is
    given, with ``wildcards`` (a path pattern such as "alpha_{alpha}") below it. A rule file
    binds ``JOB = job(...)`` just before the rule that takes its log, benchmark and code from
    it (JOB.log, JOB.benchmark, code=JOB.code)."""
    if stem is None:
        stem = f"plot/{name[5:]}" if name.startswith("plot_") else name
    if wildcards:
        stem = f"{stem}/{wildcards}"
    JOBS[name] = Job(name, stem, script or name)
    return JOBS[name]


# --- what each job asks for: per_job(request) and LIGHT, and the requests of the rules ---
include: "requests.smk"


def simulation_job(scene_name, alpha):
    """A simulate job, from its scene's N, times and method."""
    scene = config[scene_name]
    return linear_cost.simulation(
        float(alpha),
        scene["n_grains"],
        scene_times(scene_name, alpha),
        scene["method"],
        scene.get("options", {}),
    )


def fields_job(scene_name):
    """A job that loads the fields of a scene at one alpha."""

    def of_alpha(alpha):
        n_outputs = len(scene_times(scene_name, alpha))
        return linear_cost.fields_job(n_outputs, config[scene_name]["n_grains"])

    return of_alpha


def work_precision_job(alpha):
    """A work_precision job at one alpha: its config bounds its time."""
    return study_cost.work_precision_job(
        len(scene_times("decay", alpha)),
        DECAY["n_grains"],
        len(WORK_PRECISION["methods"]),
        WORK_PRECISION["sweep"],
    )


def stability_job(sizes, periods=None):
    """A stability job: every method's bisection on columns of ``sizes``, runs of ``periods``
    (default: the test's)."""
    return study_cost.stability_job(
        sizes, STABILITY["methods"], STABILITY["test"], periods
    )


@cache
def nonlinear_step(epsilon):
    """The scene's time step at one epsilon (label): the run's and its request's."""
    return nonlinear.scene_step(NONLINEAR, NL_EPSILON[epsilon])


def nonlinear_job(epsilon):
    """A nonlinear_simulate job: the Hertz work model at the scene's step."""
    return hertz_cost.scene_job(NONLINEAR, NL_EPSILON[epsilon], nonlinear_step(epsilon))


def bead_constants(name):
    """The elastic constants and size of a material's beads (beads.CONSTANTS)."""
    return beads.CONSTANTS.of(config["materials"][name])


@cache
def deep_step(epsilon):
    """The deep nonlinear scene's step at one epsilon (label): the run's and its request's."""
    return nonlinear.scene_step(NL_DEEP, NL_EPSILON[epsilon])


def deep_run(epsilon):
    """What the deep run at one epsilon (label) depends on: DEEP_RUN with its options and
    its step check's route."""
    return {
        **DEEP_RUN,
        "options": nonlinear_deep.run_options(NL_DEEP, NL_EPSILON[epsilon]),
        "step_route": nonlinear_deep.run_route(NL_DEEP, NL_EPSILON[epsilon]),
    }


@cache
def deep_nonlinear_job(epsilon):
    """A nonlinear_deep_simulate job: the replayed moving window at the scene's step, and
    the sensors' samples inside its intervals."""
    return hertz_cost.deep_job(
        deep_run(epsilon), NL_EPSILON[epsilon], deep_step(epsilon)
    )


# --- the damped runs of the nonlinear scene (rules in nonlinear.smk) ---
LOSSES = NONLINEAR["losses"]
# what a damped run reads of the scene (losses.DAMPED_RUN)
DAMPED_SCENE = loss_scene.DAMPED_RUN.of(NONLINEAR)
DAMPED_RUNS = [
    (material, nonlinear.epsilon_label(e))
    for material, e in loss_scene.loss_runs(
        NONLINEAR, config["materials"], config["restitution"]
    )
]


def bead_of(name):
    """A material's beads as the library takes them: its constants and its restitution."""
    return beads.bead(config["materials"][name], config["restitution"][name])


DAMPED_TRACKS = [f"{RESULTS}/nonlinear/damped/{m}/eps_{e}.csv" for m, e in DAMPED_RUNS]


@cache
def damped_step(material, epsilon):
    """The step of a damped run (material, epsilon label) and of its twin."""
    column = loss_scene.damped_column(
        DAMPED_SCENE, bead_of(material), NL_EPSILON[epsilon]
    )
    return loss_scene.loss_step(DAMPED_SCENE, column)


def damped_job(material, epsilon):
    """A nonlinear_damped job: the Hertz work model of both runs at their step."""
    return hertz_cost.damped_job(
        DAMPED_SCENE, NL_EPSILON[epsilon], damped_step(material, epsilon)
    )


# --- one bead's answer (rule in bead.smk) ---

BEAD = bead_report.bead_config(config["bead"]) if config.get("bead") else None
# the conservative decay-law depths: the 10^6-grain column's where it runs, else the 10^4 one's
BEAD_VALIDITY = (
    f"{RESULTS}/nonlinear_deep/validity.csv"
    if NL_DEEP_LINKED
    else f"{RESULTS}/nonlinear/validity.csv"
)
# a direct run (verify) of a bead between 1 mm/s and 3 m/s takes under a minute (docs/beads.md)
BEAD_VERIFY_S = 60.0


def bead_block(key):
    """A param of the bead rule: ``key`` of the checked bead block, which must be given."""

    def get(wildcards):
        if BEAD is None:
            raise ValueError(
                "the bead rule needs the bead block (snakemake bead --config "
                "'bead={youngs_modulus: ..., poisson_ratio: ..., density: ..., diameter: ..., "
                "restitution: ..., restitution_speed: ..., impact_speed: ...}', docs/beads.md)"
            )
        return BEAD[key]

    return get
