"""The workflow's plumbing: each rule's log, benchmark, code hash and script from its one Job
(common.smk), the config keys a script reads from their declaration in the library
(granular_column.reads), and a script run alone, outside Snakemake (pipeline.mock)."""

import filecmp
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from granular_column.pipeline.mock import build_workflow, job_of, mock_snakemake
from granular_column.pipeline.provenance import library_closure
from granular_column.reads import Keys
from granular_column.report import impact_speeds
from granular_column.scenes import nonlinear

pytestmark = [pytest.mark.pipeline, pytest.mark.slow]  # the workflow built, a script run alone

ROOT = Path(__file__).resolve().parents[1]


def plain(pattern):
    """A rule's file pattern without the wildcard constraints Snakemake writes into it."""
    from snakemake.io import strip_wildcard_constraints

    return strip_wildcard_constraints(str(pattern))


@pytest.fixture(scope="module")
def workflow():
    return build_workflow()


def test_every_rule_takes_its_plumbing_from_its_own_job(workflow):
    jobs = workflow.globals["JOBS"]
    scripted = [rule for rule in workflow.rules if rule.script]
    assert len(scripted) > 40
    for rule in scripted:
        job = jobs[rule.name]  # a rule with a script has a Job of its name
        assert [plain(path) for path in rule.log] == [job.log], rule.name
        assert plain(rule.benchmark) == job.benchmark, rule.name
        assert rule.script == job.script, rule.name
        # the hash of the script that runs, not of another one
        assert rule.params.code == job.code, rule.name
        assert job.log.startswith(f"{workflow.config['results_dir']}/logs/")
    assert set(jobs) == {rule.name for rule in scripted}  # and no Job without its rule


def test_every_script_directive_is_a_literal_path():
    # Snakemake evaluates a rule's script: directive again in the job's run function, where a
    # global such as JOB is whatever the last rule file bound it to: a run would start the
    # last rule's script (rule.script, read with the rule, would still look right)
    for path in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        text = path.read_text()
        scripts = re.findall(r"^    script:\n        (.+)$", text, flags=re.M)
        assert all(re.fullmatch(r'"\.\./\.\./scripts/\w+\.py"', s) for s in scripts), (path.name, scripts)


def test_the_job_stems_are_the_rule_names(workflow):
    jobs = workflow.globals["JOBS"]
    results = workflow.config["results_dir"]
    assert jobs["simulate"].log == f"{results}/logs/simulate/{{scene}}/alpha_{{alpha}}.log"
    assert jobs["plot_fig8"].benchmark == f"{results}/benchmarks/plot/fig8.tsv"
    assert jobs["collect_deep"].script == "../../scripts/collect_exponents.py"


def test_a_declaration_reads_its_keys_and_no_other():
    block = {"b": 2, "a": 1, "c": {"x": 1, "y": 2}, "d": 4}
    keys = Keys(("b", "a"), {"e": None}, parts={"c": Keys(("y",))})
    assert keys.of(block) == {"a": 1, "b": 2, "c": {"y": 2}, "e": None}
    assert list(keys.of(block)) == ["b", "a", "e", "c"]  # as declared: the same text each time
    assert keys.declared() == ["a", "b", "c.y", "e"]
    assert keys.plus("d").of(block)["d"] == 4
    assert "b" not in keys.minus("b").of(block)
    assert Keys(without=("d",)).of(block) == {"a": 1, "b": 2, "c": {"x": 1, "y": 2}}
    assert Keys(("a",), parts={"z": Keys(("q",))}).of(block) == {"a": 1, "z": {}}
    with pytest.raises(KeyError):
        Keys(("missing",)).of(block)


def linear_run_params(config=None):
    """The params of the nonlinear_linear job, as Snakemake's params trigger compares them
    (the sorted reprs of their values, persistence._params), without the code hash."""
    job = job_of(build_workflow(config), "nonlinear_linear", {})
    return sorted(repr(value) for name, value in job.params.items() if name != "code")


def test_a_key_a_script_reads_reruns_it_when_it_changes(monkeypatch):
    samples = build_workflow().config["nonlinear"]["samples"]
    other = {"nonlinear": {"samples": samples + 1}}
    # the linear run does not read the scene's samples: a change to them reruns it not
    assert "samples" not in nonlinear.LINEAR_RUN.declared()
    assert linear_run_params(other) == linear_run_params()
    # once its declaration says it reads them, their change is a change of its params
    monkeypatch.setattr(nonlinear, "LINEAR_RUN", nonlinear.LINEAR_RUN.plus("samples"))
    assert linear_run_params(other) != linear_run_params()
    assert f"'samples': {samples + 1}" in "".join(linear_run_params(other))


def test_the_stand_in_is_left_out_of_the_code_hash():
    closure = library_closure(ROOT / "scripts" / "make_table.py")
    assert closure and not any(path.name == "mock.py" for path in closure)


def test_a_script_runs_alone_and_writes_what_the_workflow_wrote(tmp_path):
    # make_table outside Snakemake, on the committed exponents, into a scratch results_dir
    results = tmp_path / "results"
    results.mkdir()
    shutil.copy(ROOT / "results" / "exponents.csv", results / "exponents.csv")
    run = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "make_table.py"), f"results_dir={results}"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    for name in ("table1.csv", "table1.md", "table1.html"):
        assert filecmp.cmp(results / name, ROOT / "results" / name, shallow=False), name
    assert "alpha=2 beta1=" in (results / "logs" / "make_table.log").read_text()


def test_a_script_run_alone_names_the_wildcards_it_lacks():
    with pytest.raises(
        SystemExit, match=r"rule simulate has the wildcards \['alpha', 'scene'\], given \['alpha'\]"
    ):
        mock_snakemake("simulate", argv=["alpha=2"])


# --- logic that the scripts handed to the library ---


def test_a_runs_summary_counts_the_contacts_that_opened():
    track = pd.DataFrame({"t": [10.0, 20.0, 30.0]})
    track.attrs.update(steps=1200, dt_min=0.01, step_check=2e-5, step_route="coarse")
    min_overlap = np.array([-0.1, 0.5, -0.2, 1.0])
    (row,) = nonlinear.run_summary(track, min_overlap, 30.0, "rkn4", 0.02, 1e-4).to_dict("records")
    assert row["opening_depth"] == 3  # the deepest contact that opened, counted from the top
    assert row["opened_contacts"] == 2
    assert row["min_overlap_top"] == -0.1
    assert (row["t_end"], row["steps"], row["step_check"], row["peak_tol"]) == (30.0, 1200, 2e-5, 1e-4)
    assert row["step_route"] == "coarse"


def test_the_deep_table_says_how_deep_the_column_went_and_which_speeds_ran():
    speeds = pd.DataFrame(
        {"speed_m_s": [0.001], "epsilon": [1.5], "decay_depth_0.1": [0.0], "depth_0.1": [1.0]}
    )
    units = SimpleNamespace(velocity=6.8e-4)
    bead = {"diameter": 0.01}
    text = impact_speeds.deep_markdown(speeds, [0.1], 899000.0, "steel", bead, units, [0.1, 1.0])
    heading, table = text.split("\n\n")
    assert heading.startswith("**steel** (10 mm beads; Δ₁/T = 0.68 mm/s): the conservative column")
    assert "followed to depth 899000 (runs at their own ε: 0.1, 1 m/s; the other speeds" in heading
    assert table == impact_speeds.speed_markdown(speeds, [0.1], 899000.0)
    alone = impact_speeds.deep_markdown(speeds, [0.1], 899000.0, "steel", bead, units, [])
    assert "runs at their own" not in alone and "(the other speeds" in alone
