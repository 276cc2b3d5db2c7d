"""What jobs ask a scheduler for: the work model against the solvers' own counts, and
every rule of the workflow declaring mem_mb and runtime."""

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from granular_column import Column, simulate, stable_dt
from granular_column.cost import linear as resources
from granular_column.cost import studies as study_cost
from granular_column.cost.request import MIN_RUNTIME, STARTUP_S, at_attempt, light_job, request
from granular_column.errors import ConfigError
from granular_column.scenes import linear as scenes
from granular_column.studies.stability import stability_limit

ROOT = Path(__file__).resolve().parents[1]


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
    ("seconds", "arrays_mb", "options", "expected"),
    [
        # 3 x (12 s start-up + 100 s) = 5.6 min -> 6; 250 MB + 1.5 x 70 MB = 355 MB -> 400
        (100.0, 70.0, {}, {"mem_mb": 400, "runtime": 6}),
        # 3 x 40 s = 2.0 min exactly; 250 + 1.5 x 100 = 400 MB exactly: no rounding up
        (28.0, 100.0, {}, {"mem_mb": 400, "runtime": 2}),
        (28.1, 100.1, {}, {"mem_mb": 500, "runtime": 3}),
        (0.0, 0.0, {}, {"mem_mb": 300, "runtime": 2}),  # at least 2 minutes
        (0.0, 0.0, {"baseline_mb": 150.0}, {"mem_mb": 200, "runtime": 2}),
        # a job whose config bounds its time: no safety factor
        (228.0, 0.0, {"safety": 1.0}, {"mem_mb": 300, "runtime": 4}),
        (228.1, 0.0, {"safety": 1.0}, {"mem_mb": 300, "runtime": 5}),
    ],
)
def test_requests_are_whole_minutes_and_hundreds_of_mb(seconds, arrays_mb, options, expected):
    assert request(seconds, arrays_mb, **options) == expected


def test_every_family_asks_through_the_one_policy():
    times = decay_times(3.0, 5000)
    seconds = resources.simulation_seconds(3.0, 5000, times, "rk4", {"dt": 0.001})
    arrays = resources.ARRAY_COPIES * resources.fields_mb(len(times), 5000)
    assert resources.simulation(3.0, 5000, times, "rk4", {"dt": 0.001}) == request(seconds, arrays)
    assert resources.fields_mb(100, 1000) == pytest.approx(1.6)  # 2 fields x 100 x 1000 doubles
    assert light_job() == {"mem_mb": 200, "runtime": 2}
    sweep = {"repeats": 3, "max_run_matvecs": 1e9, "ratio": 0.5}
    # a run of 1e9 grain matvecs at gear5's rate for the reference, then 8 methods x (3 repeats
    # x (2 runs' work below the bound + the probe) + the warm-up): 8 x 10 + 1 = 81 runs
    run = study_cost.linear.SECONDS_PER_UPDATE["gear5"] * 1e9
    assert study_cost.sweep_seconds(8, sweep) == pytest.approx(81 * run)
    minutes = math.ceil((81 * run + STARTUP_S) / 60)
    assert study_cost.work_precision_job(124, 10_000, 8, sweep) == {"mem_mb": 1500, "runtime": minutes}
    with pytest.raises(ConfigError, match="'max_run_s'"):
        study_cost.sweep_seconds(8, {"max_run_s": 2.0})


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


def test_every_rule_that_runs_is_benchmarked():
    """benchmarks/fit_resources.py compares every job's benchmark with its request."""
    unbenchmarked = [
        name for name, (runs, _, benchmarked) in rules_of_workflow().items() if runs and not benchmarked
    ]
    assert unbenchmarked == []


@pytest.fixture(scope="module")
def dry_run(tmp_path_factory):
    """``dry_run(attempt)``: every job of ``snakemake -n all`` at that attempt (Snakemake's
    ``--attempt``, which the SLURM plugin passes to a resubmitted job), as rule, output and
    its printed resources; each attempt planned once."""
    results = tmp_path_factory.mktemp("dry_run") / "results"
    runs = {}

    def at(attempt):
        if attempt not in runs:
            out = subprocess.run(
                [sys.executable, "-m", "snakemake", "-n", "all", "--cores", "2"]
                + ["--attempt", str(attempt), "--config", f"results_dir={results}"],
                cwd=ROOT,
                capture_output=True,
                text=True,
                check=True,
            ).stdout
            runs[attempt] = []
            for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^\[|\Z)", out, flags=re.M | re.S):
                output = re.search(r"output: (.*)", body)
                found = re.search(r"resources: (.*)", body)
                fields = dict(kv.split("=", 1) for kv in found.group(1).split(", ")) if found else {}
                runs[attempt].append((rule, output.group(1) if output else "", fields))
        return runs[attempt]

    return at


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


def test_a_resubmitted_job_asks_for_attempt_times_its_first_request():
    first = {"mem_mb": 300, "runtime": 2}
    assert at_attempt(first, 1) == first
    assert at_attempt(first, 2) == {"mem_mb": 600, "runtime": 4}
    assert at_attempt(first, 3) == {"mem_mb": 900, "runtime": 6}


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
