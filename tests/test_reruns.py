"""What a change reruns: library code and config, on the `all` target, by dry runs.

A scratch copy of the workflow (its Snakefile, rules, scripts, config and library) is brought
to a finished state without computing anything: every output of `all` is created empty, and
`snakemake --touch --forceall` records each job's params and code as if it had run. Each
test then edits one library module or one config key, asks Snakemake for a dry run, and
asserts the jobs it would run.

The dry runs are independent: each case (``case``: the modules it edits, the config it
changes) runs in a copy of the finished workflow of its own, the cases of the selected tests
side by side on the machine's cores before the first test reads its case (``plans``).
"""

import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest
import yaml

from conftest import ROOT

pytestmark = [pytest.mark.pipeline, pytest.mark.slow]

COPIED = ("Snakefile", "config.yaml", "workflow", "scripts", "src")
PAPER_FIGURES = {"plot_profiles", "plot_local_exponents", "plot_exponents", "plot_fig7"}  # Figs 1-7
STUDY_FIGURES = {"plot_work_precision", "plot_stability"}
DEEP_FIGURES = {"plot_fig8"}
# the deep scene compares with the decay scene's exponents (Fig 8) and Table I (table1_deep)
DEEP_COMPARISONS = {"plot_fig8": 1, "make_table_deep": 1}
NONLINEAR_FIGURES = {
    "plot_fig9",
    "plot_fig10",
    "plot_fig11",
    "plot_work_precision_nonlinear",
    "plot_fig9_deep",
    "plot_fig10_deep",
    "plot_fig11_deep",
    "plot_loss_map",
}


def snakemake(workdir, *args):
    run = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", *args],
        cwd=workdir,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, (
        f"snakemake {' '.join(args)} failed:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"
    )
    return run.stdout


def scheduled(workdir, *args):
    """{rule: jobs} of a dry run of `all` (empty if nothing is to be done)."""
    out = snakemake(workdir, "-n", "all", *args)
    if "Job stats:" not in out:
        assert "Nothing to be done" in out, out[-2000:]
        return {}
    table = out.split("Job stats:")[1].split("total")[0]
    counts = {name: int(n) for name, n in re.findall(r"^(\w+)\s+(\d+)\s*$", table, flags=re.M)}
    counts.pop("all", None)
    return counts


@pytest.fixture(scope="module")
def workflow(tmp_path_factory):
    """A finished copy of the workflow: every output of `all` present and recorded."""
    workdir = tmp_path_factory.mktemp("workflow")
    for name in COPIED:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(
                source, workdir / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info")
            )
        else:
            shutil.copy(source, workdir / name)
    plan = snakemake(workdir, "-n", "all", "--forceall", "--config", "results_dir=results")
    outputs = [
        path.strip()
        for line in re.findall(r"^\s+output: (.+)$", plan, flags=re.M)
        for path in line.split(",")
    ]
    assert len(outputs) > 80
    (workdir / "outputs.txt").write_text("\n".join(outputs))  # every output of `all`
    for path in outputs:
        (workdir / path).parent.mkdir(parents=True, exist_ok=True)
        (workdir / path).touch()
    snakemake(workdir, "all", "--touch", "--forceall", "--config", "results_dir=results")
    return workdir


CASES = {}  # name: (library modules edited, config change)


def case(name, edits=(), change=None):
    """A dry run of `all` in a copy of the finished workflow, with a comment appended to each
    of ``edits`` (modules of src/granular_column) and ``change`` applied to its config."""
    assert name not in CASES, name
    CASES[name] = (tuple(edits), change)
    return name


def uses(*names):
    """The cases a test reads (``plans`` runs those of the selected tests)."""

    def mark(test):
        test.cases = names
        return test

    return mark


NOTHING = case("nothing")  # the finished workflow as it is


def plan(workflow, root, edits, change):
    """{rule: jobs} of one case, run in ``root``, a copy of ``workflow`` (mtimes and
    Snakemake's records included)."""
    shutil.copytree(workflow, root, symlinks=True)
    for module in edits:
        path = root / "src" / "granular_column" / module
        path.write_text(path.read_text() + "\n# an edit\n")
    if change is None:
        return scheduled(root, "--config", "results_dir=results")
    config = yaml.safe_load((root / "config.yaml").read_text())
    config["results_dir"] = "results"
    change(config)
    (root / "override.yaml").write_text(yaml.safe_dump(config))
    return scheduled(root, "--configfile", "override.yaml")


@pytest.fixture(scope="module")
def plans(workflow, request, tmp_path_factory):
    """{case: {rule: jobs} or the AssertionError of its dry run}, for the cases of the
    selected tests, each dry run on one core."""
    selected = {NOTHING}
    for item in request.session.items:
        selected.update(getattr(getattr(item, "function", None), "cases", ()))
    names = [name for name in CASES if name in selected]  # in the module's order
    base = tmp_path_factory.mktemp("cases")

    def run(name):
        try:
            return plan(workflow, base / name, *CASES[name])
        except AssertionError as error:
            return error

    with ThreadPoolExecutor(max_workers=max(1, min(4, os.cpu_count() or 1))) as pool:
        done = dict(zip(names, pool.map(run, names), strict=True))
    assert done[NOTHING] == {}, done[NOTHING]  # the touched workflow is finished
    return done


def planned(plans, name):
    """The jobs of case ``name`` (its dry run's failure, if it failed)."""
    result = plans[name]
    if isinstance(result, AssertionError):
        raise result
    return result


KERNEL = case("kernel", ["solvers/kernels.py"])


@uses(KERNEL)
def test_a_kernel_fix_reruns_the_simulations_and_everything_downstream(plans):
    counts = planned(plans, KERNEL)
    assert counts["simulate"] == 19  # profiles 1, decay 15, collapse 3
    assert {"extract_peaks", "fit_exponents", "make_table", "extract_pulses"} <= set(counts)
    assert PAPER_FIGURES | STUDY_FIGURES <= set(counts)
    assert {"work_precision", "stability_map", "stability_run_length"} <= set(counts)


PLOTS = (
    case("plot_paper", ["plotting/paper.py"]),
    case("plot_deep", ["plotting/paper.py", "plotting/deep.py"]),
    case("plot_style", ["plotting/paper.py", "plotting/deep.py", "plotting/style.py"]),
)


@uses(*PLOTS)
def test_a_plotting_change_reruns_the_figures_only(plans):
    paper, deep, style = (set(planned(plans, name)) for name in PLOTS)
    assert paper == PAPER_FIGURES
    assert deep == PAPER_FIGURES | DEEP_FIGURES
    assert style == PAPER_FIGURES | STUDY_FIGURES | DEEP_FIGURES | NONLINEAR_FIGURES


PEAKS = case("peaks", ["measure/peaks.py"])


@uses(PEAKS)
def test_a_peak_change_reruns_the_runs_that_measure_peaks_not_those_that_store_fields(plans):
    # the peak track (measure/peaks.py) is measurement: the linear scenes' simulate stores
    # fields and reruns nothing; the runs that track their peaks while they run do rerun
    counts = planned(plans, PEAKS)
    assert "simulate" not in counts and "stability_map" not in counts
    assert counts["extract_peaks"] == 15 and counts["fit_exponents"] == 15
    # nonlinear_simulate: the 10^4 scene's 15 epsilons and the 11 of the deep scene alone
    assert counts["track_deep"] == 6 and counts["nonlinear_simulate"] == 26


EXPONENTS = case("exponents", ["measure/exponents.py"])


@uses(EXPONENTS)
def test_a_measurement_change_reruns_the_measurements_not_the_simulations(plans):
    counts = planned(plans, EXPONENTS)
    assert "simulate" not in counts and "extract_pulses" not in counts
    assert not {"track_deep", "nonlinear_simulate", "nonlinear_deep_simulate"} & set(counts)
    assert counts["fit_exponents"] == 15
    assert {"collect_exponents", "make_table", "plot_local_exponents", "plot_exponents"} <= set(counts)
    # the work-precision study fits exponents too: its errors of beta depend on the analysis
    assert "work_precision" in counts and "stability_map" not in counts


DECAY_ALPHA = case("decay_alpha", change=lambda c: c["decay"]["alpha"].append(2.6))
FIGURE_ALPHA = case("figure_alpha", change=lambda c: c["decay"].update(figure_alpha=3.0))


@uses(DECAY_ALPHA, FIGURE_ALPHA)
def test_an_alpha_of_the_decay_scene_reruns_no_study(plans):
    assert planned(plans, DECAY_ALPHA) == {
        "simulate": 1,
        "extract_peaks": 1,
        "fit_exponents": 1,
        "collect_exponents": 1,
        "make_table": 1,
        "plot_exponents": 2,  # Figs 5-6
        **DEEP_COMPARISONS,
    }
    assert planned(plans, FIGURE_ALPHA) == {
        "plot_local_exponents": 2,  # Figs 3-4
    }


DEEP_ALPHA = case("deep_alpha", change=lambda c: c["deep"]["alpha"].append(3.5))
DEEP_Z_MIN = case("deep_z_min", change=lambda c: c["deep"]["fit"].update(z_min=[1000, 10000]))


@uses(DEEP_ALPHA, DEEP_Z_MIN)
def test_an_alpha_of_the_deep_scene_runs_only_its_chain(plans):
    counts = planned(plans, DEEP_ALPHA)
    assert counts == {"track_deep": 1, "fit_deep": 1, "collect_deep": 1, **DEEP_COMPARISONS}
    counts = planned(plans, DEEP_Z_MIN)
    assert counts == {"fit_deep": 6, "collect_deep": 1, **DEEP_COMPARISONS}


WP_ALPHA = case("wp_alpha", change=lambda c: c["studies"]["work_precision"]["alpha"].append(3.0))
STABILITY_ALPHA = case("stability_alpha", change=lambda c: c["studies"]["stability"]["alpha"].append(2.0))


@uses(WP_ALPHA, STABILITY_ALPHA)
def test_an_alpha_added_to_a_study_runs_only_that_alpha(plans):
    counts = planned(plans, WP_ALPHA)
    # plot_stability marks the length of the work-precision task at each of its alphas
    assert counts == {
        "work_precision": 1,
        "collect_work_precision": 1,
        "plot_work_precision": 1,
        "plot_stability": 1,
    }
    counts = planned(plans, STABILITY_ALPHA)
    assert counts == {"stability_map": 1, "collect_stability": 1, "plot_stability": 1}


STEEL_E = case("steel_e", change=lambda c: c["restitution"]["steel"].update(value=0.9))
NL_EPSILON = case("nl_epsilon", change=lambda c: c["nonlinear"]["epsilon"].append(20000.0))


@uses(STEEL_E, NL_EPSILON)
def test_other_beads_rerun_no_nonlinear_simulation(plans):
    # the table for each material's beads comes from `materials` and `restitution`: another
    # restitution reruns that material's damped runs (steel: 9 epsilons), then the tables (and
    # the figures that read them: the loss map draws each material at its tau); the loss map
    # itself and the restitution sweep depend on no material's e
    counts = planned(plans, STEEL_E)
    assert counts == {
        "nonlinear_damped": 9,
        "nonlinear_validity": 1,
        "plot_fig9": 1,
        "plot_fig10": 1,
        "plot_loss_map": 1,
    }
    counts = planned(plans, NL_EPSILON)
    assert counts == {
        "nonlinear_simulate": 1,
        "nonlinear_validity": 1,
        "plot_fig9": 1,
        "plot_fig10": 1,
        "nonlinear_sensors": 1,
        "plot_fig11": 1,  # reads every epsilon's maxima
    }


SENSORS = case("sensors", change=lambda c: c["nonlinear"].update(sensors=[10, 300]))
FIGURE_SENSORS = case("figure_sensors", change=lambda c: c["nonlinear"].update(figure_sensors=[1.0]))
DEEP_SENSORS = case("deep_sensors", change=lambda c: c["nonlinear_deep"].update(sensors=[10, 1000]))


@uses(SENSORS, FIGURE_SENSORS, DEEP_SENSORS)
def test_other_sensors_rerun_the_sensors_not_the_peaks_downstream(plans):
    # the sensors' run shares its rule with the peak track: every simulation reruns (its peak
    # track comes out byte-identical), and what reads the sensors; 26 runs: the scene's 15 and
    # the 10^4 runs of the deep scene's own 11 epsilons
    counts = planned(plans, SENSORS)
    assert (
        counts["nonlinear_simulate"] == 26 and counts["nonlinear_sensors"] == 1 and counts["plot_fig11"] == 1
    )
    assert planned(plans, FIGURE_SENSORS) == {"plot_fig11": 1, "plot_fig11_deep": 1}
    # the deep scene's sensors are recorded in its one run of each epsilon: every deep run
    # reruns, and what reads it (DEEP_CHAIN)
    counts = planned(plans, DEEP_SENSORS)
    assert counts == {**DEEP_CHAIN, "nonlinear_deep_simulate": 26}


# One epsilon's chain in the deep scene: its 10^6 run (peaks and sensors), the deep tables and figures,
# and what reads the deep decay-law depths beside the losses (the loss map's figure, the
# restitution table)
DEEP_CHAIN = {
    "nonlinear_deep_simulate": 1,
    "nonlinear_deep_sensors": 1,
    "nonlinear_deep_validity": 1,
    "plot_fig9_deep": 1,
    "plot_fig10_deep": 1,
    "plot_fig11_deep": 1,
    "plot_loss_map": 1,
    "restitution_table": 1,
}


def deep_entry(c, epsilon):
    """The epsilon_options entry of ``epsilon`` in config ``c``."""
    return next(e for e in c["nonlinear_deep"]["epsilon_options"] if e.get("epsilon") == epsilon)


def lag_safety(c):
    deep_entry(c, 30.0)["options"]["lag_safety"] = 4.0


def step_route(c):
    deep_entry(c, 30.0)["step_route"] = "doubling"


DEEP_OPTIONS = case("deep_options", change=lag_safety)
DEEP_ROUTE = case("deep_route", change=step_route)


@uses(DEEP_OPTIONS, DEEP_ROUTE)
def test_a_deep_runs_own_options_and_step_route_rerun_its_chain_alone(plans):
    assert planned(plans, DEEP_OPTIONS) == DEEP_CHAIN
    assert planned(plans, DEEP_ROUTE) == DEEP_CHAIN


DEEP_EPSILON = case("deep_epsilon", change=lambda c: c["nonlinear_deep"]["epsilon"].append(150.0))


@uses(DEEP_EPSILON)
def test_a_deep_epsilon_runs_its_chain_and_its_opening_run_alone(plans):
    # an epsilon of the deep scene alone: its 10^6 run (with its sensors), the 10^4 run that gives its
    # opening contacts, and the deep tables and figures; the 10^4 scene's stay as they are
    assert planned(plans, DEEP_EPSILON) == {"nonlinear_simulate": 1, **DEEP_CHAIN}


SPEED_RUN = case("speed_run", change=lambda c: c["nonlinear_deep"]["speed_runs"].append(0.1))


@uses(SPEED_RUN)
def test_a_speed_run_runs_its_chain_and_its_opening_run_alone(plans):
    # an impact speed run at its own epsilon (0.1 m/s on steel: epsilon = 147.964) is an
    # epsilon of the deep scene alone
    assert planned(plans, SPEED_RUN) == {"nonlinear_simulate": 1, **DEEP_CHAIN}


AXIS_MATERIAL = case("axis_material", change=lambda c: c["nonlinear"].update(axis_material="glass"))


@uses(AXIS_MATERIAL)
def test_another_axis_material_reruns_only_the_speed_runs(plans):
    # axis_material gives Fig 10's speed axis and the material of the deep scene's speed runs:
    # glass at 3 mm/s, 1 and 3 cm/s is three new epsilons (4.47, 14.9, 44.7), each a chain of
    # its own (DEEP_CHAIN) with its 10^4 opening run; the grid's runs stay as they are
    counts = planned(plans, AXIS_MATERIAL)
    runs = {"nonlinear_simulate": 3, "nonlinear_deep_simulate": 3}
    # and the restitution sweep of the new axis material at each of the 8 impact speeds
    sweep = {"restitution_sweep": 8, "restitution_table": 1}
    assert counts == {"plot_fig10": 1, **DEEP_CHAIN, **runs, **sweep}


LOSS_MAP_EPSILON = case(
    "loss_map_epsilon", change=lambda c: c["nonlinear"]["loss_map"]["epsilon"].insert(0, 3.0e-4)
)


@uses(LOSS_MAP_EPSILON)
def test_a_loss_map_epsilon_runs_its_cells_alone(plans):
    # one epsilon more on the loss map: its cells (every tau, one job), the map and its figure
    assert planned(plans, LOSS_MAP_EPSILON) == {"loss_map_cells": 1, "loss_map": 1, "plot_loss_map": 1}


def test_the_first_command_regenerates_every_committed_result(workflow):
    # a fresh clone cannot trust results/ (no .snakemake/ records, no intermediates, git's
    # mtimes): the README's first command reruns every job on purpose, and that covers every
    # committed file; what it makes beyond them is ignored by git (the intermediates)
    readme = (ROOT / "README.md").read_text()
    first = next(line for line in readme.splitlines() if "pip install" in line and "snakemake all" in line)
    assert first.split("&&")[-1].split() == ["snakemake", "all", "--cores", "2", "--forceall"]
    outputs = set((workflow / "outputs.txt").read_text().split("\n"))

    def git(*args):
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.split()

    committed = set(git("ls-files", "results"))
    assert len(committed) > 300 and committed <= outputs, sorted(committed - outputs)
    assert sorted(outputs - committed) == sorted(git("check-ignore", *(outputs - committed)))
