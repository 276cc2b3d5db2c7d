"""What jobs ask a scheduler for: the work model against the solvers' own counts, and
every rule of the workflow declaring mem_mb and runtime."""

import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pandas as pd
import pytest

from conftest import ROOT, load_config
from granular_column import Column, simulate, stable_dt
from granular_column.cost import linear as resources
from granular_column.cost import studies as study_cost
from granular_column.cost.request import (
    BASELINE_MB,
    LIGHT_BASELINE_MB,
    MEM_SAFETY,
    MIN_RUNTIME,
    SAFETY,
    STARTUP_S,
    at_attempt,
    light_job,
    request,
)
from granular_column.errors import ConfigError
from granular_column.scenes import linear as scenes
from granular_column.studies import work_precision
from granular_column.studies.stability import stability_limit


def decay_times(alpha, n):
    return scenes.scene_times({"interval": 10, "stop_depth": 0.9 * n}, alpha)


@pytest.mark.parametrize("alpha, n", [(1.5, 1000), (2.0, 2000), (5.0, 2000)])
@pytest.mark.parametrize("window", [True, False])
def test_chebyshev_model_bounds_the_solvers_own_count(alpha, n, window):
    times = decay_times(alpha, n)
    done = simulate(Column(alpha, n), times, "chebyshev", window=window).work["grain_matvecs"]
    model = resources.grain_updates(alpha, n, times, "chebyshev", {"window": window})
    assert done <= model <= 2.5 * done


@pytest.mark.parametrize("method, fraction", [("verlet", 0.9), ("rkn4", 0.5), ("gear5", 0.9)])
def test_stepper_model_counts_the_grain_steps(method, fraction):
    alpha, n = 3.0, 2000
    times = decay_times(alpha, n)
    column = Column(alpha, n)
    dt = fraction * stable_dt(column, method)
    done = simulate(column, times, method, dt=dt).work["grain_steps"]
    model = resources.grain_updates(alpha, n, times, method, {"dt": dt})
    assert 0.8 * done <= model <= 1.25 * done


@pytest.mark.parametrize("rel_tol", [0.005, 0.02])
@pytest.mark.parametrize("method, options", [("verlet", {}), ("rk4", {}), ("gear5", {"corrector": "3/20"})])
def test_bisection_model_bounds_the_runs_of_a_stability_limit(method, options, rel_tol):
    test = {"periods": 50, "rel_tol": rel_tol}
    done = stability_limit(Column(3.0, 100), method, options, test)["runs"]
    assert done <= study_cost.bisection_runs(rel_tol) <= done + 4


def test_requests_grow_with_the_scene():
    times = decay_times(2.0, 10_000)
    small = resources.simulation(2.0, 10_000, times, "chebyshev")
    deep = resources.simulation(2.0, 10_000_000, times * 30, "chebyshev")
    assert deep["runtime"] > small["runtime"] >= MIN_RUNTIME
    assert deep["mem_mb"] > small["mem_mb"]
    # the fields of the deep column alone: 2 arrays of len(times) x 10^7 float64
    assert deep["mem_mb"] >= resources.fields_mb(len(times), 10_000_000)
    slow = resources.simulation(2.0, 10_000, times, "dop853")
    assert slow["runtime"] > small["runtime"]


@pytest.mark.parametrize(
    ("seconds", "arrays_mb", "options"),
    [
        (100.0, 70.0, {}),
        # 3 x (12 s start-up + 28 s) is 2 minutes and 250 + 1.5 x 100 MB is 400 MB, exactly
        (28.0, 100.0, {}),
        (28.1, 100.1, {}),
        (0.0, 0.0, {}),
        (0.0, 0.0, {"baseline_mb": 150.0}),
        # a job whose config bounds its time: no safety factor
        (228.0, 0.0, {"safety": 1.0}),
        (228.1, 0.0, {"safety": 1.0}),
    ],
)
def test_requests_are_whole_minutes_and_hundreds_of_mb(seconds, arrays_mb, options):
    """The request is the smallest whole number of minutes (at least MIN_RUNTIME) that covers
    the safety margin times the estimate, start-up included, and the smallest multiple of
    100 MB that covers the baseline and the margin times the arrays."""
    asked = request(seconds, arrays_mb, **options)
    assert set(asked) == {"mem_mb", "runtime"}
    assert all(isinstance(value, int) for value in asked.values())
    need_s = options.get("safety", SAFETY) * (STARTUP_S + seconds)
    assert asked["runtime"] >= MIN_RUNTIME and 60 * asked["runtime"] >= need_s
    assert asked["runtime"] == MIN_RUNTIME or 60 * (asked["runtime"] - 1) < need_s
    need_mb = options.get("baseline_mb", BASELINE_MB) + MEM_SAFETY * arrays_mb
    assert asked["mem_mb"] % 100 == 0 and need_mb <= asked["mem_mb"] < need_mb + 100
    # more work or larger arrays never ask for less
    more = request(2 * seconds + 1.0, 2 * arrays_mb + 1.0, **options)
    assert more["runtime"] >= asked["runtime"] and more["mem_mb"] >= asked["mem_mb"]


def test_every_family_asks_through_the_one_policy():
    times = decay_times(3.0, 5000)
    seconds = resources.simulation_seconds(3.0, 5000, times, "rk4", {"dt": 0.001})
    arrays = resources.ARRAY_COPIES * resources.fields_mb(len(times), 5000)
    assert resources.simulation(3.0, 5000, times, "rk4", {"dt": 0.001}) == request(seconds, arrays)
    # a light job asks for no more than a simulation job doing nothing, and for its baseline
    light = light_job()
    assert light == request(0.0, baseline_mb=LIGHT_BASELINE_MB)
    assert LIGHT_BASELINE_MB <= light["mem_mb"] <= request(0.0)["mem_mb"]
    assert light["runtime"] <= request(0.0)["runtime"]


@pytest.mark.parametrize(("alpha", "n"), [(2.0, 1000), (5.0, 300)])
def test_the_fields_model_is_the_size_of_the_fields_a_run_returns(alpha, n):
    times = decay_times(alpha, n)
    result = simulate(Column(alpha, n), times, "chebyshev")
    assert result.w.shape == result.v.shape == (len(times), n)
    assert resources.fields_mb(len(times), n) == pytest.approx((result.w.nbytes + result.v.nbytes) / 1e6)


CONFIG = load_config()
WORK_PRECISION = CONFIG["studies"]["work_precision"]
WORK_PRECISION_CSV = ROOT / "results" / "work_precision.csv"
WORK_PRECISION_TIMING_CSV = ROOT / "results" / "work_precision_timing.csv"
SWEEP_SETTINGS = ("repeats", "max_run_matvecs", "ratio")


def test_the_sweep_bound_grows_with_every_setting_and_names_a_setting_it_does_not_know():
    sweep = WORK_PRECISION["sweep"]
    n = len(WORK_PRECISION["methods"])
    bound = study_cost.sweep_seconds(n, sweep)
    # at least every method's runs below its cap, repeated, at the slowest stepper's rate
    run = study_cost.linear.SECONDS_PER_UPDATE["gear5"] * sweep["max_run_matvecs"]
    assert bound >= n * sweep["repeats"] * run
    assert study_cost.sweep_seconds(n + 1, sweep) > bound > study_cost.sweep_seconds(n - 1, sweep)
    for key in SWEEP_SETTINGS:
        larger = min(2 * sweep[key], 0.9) if key == "ratio" else 2 * sweep[key]
        assert study_cost.sweep_seconds(n, {**sweep, key: larger}) > bound, key
    # a setting the config leaves out is the sweep's own default
    defaults = work_precision.SweepSettings()
    for key in SWEEP_SETTINGS:
        rest = {k: v for k, v in sweep.items() if k != key}
        assert study_cost.sweep_seconds(n, rest) == study_cost.sweep_seconds(
            n, {**rest, key: getattr(defaults, key)}
        ), key
    with pytest.raises(ConfigError, match="'max_run_s'"):
        study_cost.sweep_seconds(n, {"max_run_s": 2.0})


@pytest.mark.skipif(
    not WORK_PRECISION_TIMING_CSV.exists(), reason="results/work_precision_timing.csv not made yet"
)
def test_the_sweep_bound_bounds_the_committed_sweeps():
    """Every run of the committed work-precision study (wall_s x runs, per alpha), summed,
    within the bound the job asked for; the table's methods are the config's."""
    table = pd.read_csv(WORK_PRECISION_TIMING_CSV)
    bound = study_cost.sweep_seconds(len(WORK_PRECISION["methods"]), WORK_PRECISION["sweep"])
    assert sorted(table["alpha"].unique()) == sorted(WORK_PRECISION["alpha"])
    for alpha, runs in table.groupby("alpha"):
        assert runs["method"].nunique() == len(WORK_PRECISION["methods"])
        assert (runs["wall_s"] * runs["runs"]).sum() <= bound, alpha


def test_the_work_precision_request_covers_its_bound_its_eigenvectors_and_its_fields():
    """At the config's decay task: the time of the sweeps' bound (no safety factor: the
    config bounds it) and memory above the baseline for the modal method's dense N x N
    eigenvectors and for the fields; more grains or outputs never ask for less memory, nor
    for another time."""
    n_grains = CONFIG["decay"]["n_grains"]
    sweep, n_methods = WORK_PRECISION["sweep"], len(WORK_PRECISION["methods"])
    for alpha in WORK_PRECISION["alpha"]:
        n_outputs = len(scenes.scene_times(CONFIG["decay"], alpha))
        asked = study_cost.work_precision_job(n_outputs, n_grains, n_methods, sweep)
        need_s = STARTUP_S + study_cost.sweep_seconds(n_methods, sweep)
        assert 60 * asked["runtime"] >= need_s and 60 * (asked["runtime"] - 1) < need_s
        modal = any(entry["method"] == "modal" for entry in WORK_PRECISION["methods"])
        eigenvectors_mb = 8 * n_grains**2 / 1e6 if modal else 0.0  # float64
        assert asked["mem_mb"] >= BASELINE_MB + eigenvectors_mb
        # the reference's w beside a run's w and v
        assert asked["mem_mb"] >= BASELINE_MB + 1.5 * resources.fields_mb(n_outputs, n_grains)
        for bigger in ((2 * n_outputs, n_grains), (n_outputs, 2 * n_grains)):
            larger = study_cost.work_precision_job(*bigger, n_methods, sweep)
            assert larger["mem_mb"] >= asked["mem_mb"] and larger["runtime"] == asked["runtime"]


def test_unknown_method_is_named():
    with pytest.raises(ValueError, match="'euler'"):
        resources.grain_updates(2.0, 100, [1.0, 2.0], "euler")


def test_bad_step_is_named():
    with pytest.raises(ValueError, match=r"options\['dt'\]=0"):
        resources.grain_updates(2.0, 100, [1.0, 2.0], "verlet", {"dt": 0})


def test_bad_times_are_refused():
    with pytest.raises(ValueError, match="times"):
        resources.grain_updates(2.0, 100, [2.0, 1.0], "chebyshev")


# --- every rule of the workflow -----------------------------------------------------------
def rules_of_workflow():
    """Every rule of the Snakefile, parsed by Snakemake itself: name -> (runs something,
    declared resources, has a benchmark)."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ResourceSettings

    with SnakemakeApi() as api:
        workflow = api.workflow(
            resource_settings=ResourceSettings(cores=1), snakefile=ROOT / "Snakefile", workdir=ROOT
        )._workflow
        return {
            rule.name: (not rule.norun, set(rule.resources), rule.benchmark is not None)
            for rule in workflow.rules
        }


@pytest.mark.slow
@pytest.mark.pipeline
def test_every_rule_that_runs_declares_mem_mb_and_runtime():
    """Finds every rule by itself: rules added later are checked too."""
    rules = rules_of_workflow()
    listed = subprocess.run(
        [sys.executable, "-m", "snakemake", "--list-rules"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    listed = [line.split()[0] for line in listed if line.strip() and not line[0].isspace()]
    assert set(listed) == set(rules), "the API and --list-rules disagree on the rules"
    assert len([name for name, (runs, _, _) in rules.items() if runs]) >= 20
    lacking = {
        name: sorted({"mem_mb", "runtime"} - declared)
        for name, (runs, declared, _) in rules.items()
        if runs and not {"mem_mb", "runtime"} <= declared
    }
    assert lacking == {}, f"rules without mem_mb/runtime: {lacking}"


@pytest.mark.slow
def test_every_rule_that_runs_is_benchmarked():
    """tools/fit_resources.py compares every job's benchmark with its request."""
    unbenchmarked = [
        name for name, (runs, _, benchmarked) in rules_of_workflow().items() if runs and not benchmarked
    ]
    assert unbenchmarked == []


@pytest.fixture(scope="module")
def dry_run(tmp_path_factory):
    """``dry_run(attempt)``: every job of ``snakemake -n all`` at that attempt (Snakemake's
    ``--attempt``, which the SLURM plugin passes to a resubmitted job), as rule, output and
    its printed resources; the attempts 1 to 3 planned once, side by side on the cores (each
    dry run is one process, most of it the cost models' requests)."""
    results = tmp_path_factory.mktemp("dry_run") / "results"
    runs = {}

    def plan(attempt):
        out = subprocess.run(
            [sys.executable, "-m", "snakemake", "-n", "all", "--cores", "2"]
            + ["--attempt", str(attempt), "--config", f"results_dir={results}"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        jobs = []
        for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^\[|\Z)", out, flags=re.M | re.S):
            output = re.search(r"output: (.*)", body)
            found = re.search(r"resources: (.*)", body)
            fields = dict(kv.split("=", 1) for kv in found.group(1).split(", ")) if found else {}
            jobs.append((rule, output.group(1) if output else "", fields))
        return jobs

    def at(attempt):
        if not runs:
            attempts = (1, 2, 3)
            with ThreadPoolExecutor(max_workers=max(1, min(3, os.cpu_count() or 1))) as pool:
                runs.update(zip(attempts, pool.map(plan, attempts), strict=True))
        return runs[attempt]

    return at


@pytest.mark.slow
@pytest.mark.pipeline
def test_dry_run_shows_the_resources_of_every_job(dry_run):
    jobs = dry_run(1)
    assert len(jobs) > 60
    # rules without an action (targets such as all and paper) run nothing, always locally
    targets = {name for name, (runs, _, _) in rules_of_workflow().items() if not runs}
    assert "all" in targets
    without = [
        rule
        for rule, _, fields in jobs
        if rule not in targets and not all(int(fields.get(key, 0)) > 0 for key in ("mem_mb", "runtime"))
    ]
    assert without == []


@pytest.mark.slurm
def test_a_resubmitted_job_asks_for_attempt_times_its_first_request():
    first = {"mem_mb": 300, "runtime": 2}
    assert at_attempt(first, 1) == first
    assert at_attempt(first, 2) == {"mem_mb": 600, "runtime": 4}
    assert at_attempt(first, 3) == {"mem_mb": 900, "runtime": 6}


@pytest.mark.slow
@pytest.mark.slurm
@pytest.mark.pipeline
def test_every_job_asks_for_more_at_each_attempt(dry_run):
    """Each job's mem_mb and runtime at attempts 2 and 3 (the profile's retries: 2) are 2 and
    3 times those of attempt 1: a rule whose resources ignore the attempt fails this."""
    import yaml

    assert yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())["retries"] == 2
    first = {(rule, output): fields for rule, output, fields in dry_run(1) if "runtime" in fields}
    assert len({rule for rule, _ in first}) >= 20
    for attempt in (2, 3):
        later = {(rule, output): fields for rule, output, fields in dry_run(attempt) if "runtime" in fields}
        assert later.keys() == first.keys()
        not_grown = {
            job: (key, first[job][key], later[job][key])
            for job in first
            for key in ("mem_mb", "runtime")
            if int(later[job][key]) != attempt * int(first[job][key])
        }
        assert not_grown == {}, f"attempt {attempt}: jobs whose request is not {attempt}x the first"


@pytest.mark.slow
@pytest.mark.slurm
@pytest.mark.pipeline
def test_timing_studies_are_exclusive_on_slurm_and_locked_locally(tmp_path):
    """Every rule that asks for the whole machine_share gets a node of its own on SLURM, and the whole
    workflow plans under the SLURM profile (a rule taking workflow.cores would not)."""
    import yaml

    locked = {name for name, (_, declared, _) in rules_of_workflow().items() if "machine_share" in declared}
    assert {"work_precision", "stability_map", "stability_run_length"} <= locked
    profile = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    exclusive = {
        name for name, res in profile["set-resources"].items() if "--exclusive" in res.get("slurm_extra", "")
    }
    assert locked <= exclusive, f"timing rules without --exclusive on SLURM: {sorted(locked - exclusive)}"
    default = yaml.safe_load((ROOT / "profiles/default/config.yaml").read_text())
    assert "machine_share=1000" in default["resources"] and "machine_share=1" in default["default-resources"]
    run = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "all", "--workflow-profile", "profiles/slurm"]
        + ["--config", f"results_dir={tmp_path / 'results'}"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "slurm_extra=--exclusive" in run.stdout
