"""The workflow end to end: the CI figure diff, determinism, partial reruns, faults.

The whole paper is regenerated into a scratch results directory (config ``results_dir``)
and compared with the committed ``results/`` by ``granular_column.pipeline.compare``.
"""

import copy
import os
import re
import signal
import subprocess
import sys
import time

import pytest
import yaml

from conftest import ROOT, shell_env
from granular_column.pipeline import io
from granular_column.pipeline.compare import compare_dirs

pytestmark = [pytest.mark.pipeline, pytest.mark.slow]

SNAKEMAKE = [sys.executable, "-m", "snakemake", "--cores", "2"]
# The timing studies are not in `paper`: their accuracy files (work_precision.csv, stability.csv)
# are diffed at CI size by tests/test_deep_pipeline.py, their timing files and the
# work-precision chart (wall times, which differ from run to run) nowhere. Their per-alpha parts
# (results/work_precision/, results/stability/) are kept but not committed.
TIMING_OUTPUTS = (
    "work_precision.csv",
    "work_precision_timing.csv",
    "stability_timing.csv",
    "figures/work_precision.png",
    "work_precision/*",
    "stability/*",
)
# The deep scene (snakemake all, N = 10^6) is too slow for CI: tests/test_deep_pipeline.py
# diffs the same rules at N = 10^5 against tests/baselines/deep_small.
DEEP_OUTPUTS = ("deep/*", "figures/fig8.png", "table1_deep.csv")
# The nonlinear scene is in `snakemake all`, not in `paper`; tests/test_nonlinear_pipeline.py diffs it.
NONLINEAR_OUTPUTS = (
    "nonlinear/*",
    "nonlinear_deep/*",
    "figures/fig9_deep.png",
    "figures/fig10_deep.png",
    "figures/fig11_deep.png",
    "figures/fig9.png",
    "figures/fig10.png",
    "figures/fig11.png",
    "figures/work_precision_nonlinear.png",
    "figures/loss_map.png",
)


def snakemake(*args, check=True, **kwargs):
    kwargs.setdefault("env", shell_env())  # numpy's dispatch as the shell has it: the Snakefile holds it
    run = subprocess.run([*SNAKEMAKE, *args], cwd=ROOT, capture_output=True, text=True, **kwargs)
    if check and run.returncode != 0:
        raise AssertionError(
            f"snakemake {' '.join(args)} failed:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"
        )
    return run


def dry_run_counts(*args):
    """Jobs per rule that a dry run would execute."""
    out = snakemake("-n", *args).stdout
    table = out.split("Job stats:")[1].split("total")[0]
    return {name: int(n) for name, n in re.findall(r"^(\w+)\s+(\d+)\s*$", table, flags=re.M)}


@pytest.fixture(scope="session")
def paper_run(tmp_path_factory):
    results = tmp_path_factory.mktemp("run_a") / "results"
    snakemake("paper", "--config", f"results_dir={results}")
    return results


def test_pipeline_reproduces_the_committed_baselines(paper_run):
    differences = compare_dirs(
        ROOT / "results",
        paper_run,
        diff_dir=ROOT / "compare-diff",  # old | new | diff panels, uploaded by CI on failure
        ignore=TIMING_OUTPUTS + DEEP_OUTPUTS + NONLINEAR_OUTPUTS + ("stability.csv", "figures/stability.png"),
    )
    assert differences == [], "\n".join(map(str, differences))


def test_table_one_reproduces_the_paper(paper_run):
    import pandas as pd

    table = pd.read_csv(paper_run / "table1.csv")
    assert list(table["alpha"]) == [1.5, 2.0, 3.0, 4.0, 5.0]
    assert (table["beta1"] - table["beta1_paper"]).abs().max() <= 0.001
    assert (table["beta2"] - table["beta2_paper"]).abs().max() <= 0.002


def test_two_runs_give_identical_bytes(paper_run, tmp_path):
    second = tmp_path / "results"
    snakemake("paper", "--config", f"results_dir={second}")
    files = sorted(p.relative_to(paper_run) for p in paper_run.rglob("*") if p.suffix in (".csv", ".png"))
    assert len(files) > 40
    changed = [str(f) for f in files if (paper_run / f).read_bytes() != (second / f).read_bytes()]
    assert changed == []


def test_reflection_is_named_in_log_and_caption(paper_run, tmp_path):
    log = (paper_run / "logs/plot/fig1.log").read_text()
    assert "t ≈ 237.1" in log and "t = 250, 350 include the reflected wave" in log
    report = tmp_path / "report.html"
    snakemake("paper", "--config", f"results_dir={paper_run}", "--report", str(report))
    html = report.read_text()
    assert "237.1" in html and "Table I" in html


def test_noop_rerun_does_nothing(paper_run):
    out = snakemake("paper", "-n", "--config", f"results_dir={paper_run}").stdout
    assert "Nothing to be done" in out


def override(tmp_path, results, **scenes):
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    config["results_dir"] = str(results)
    for name, changes in scenes.items():
        config[name] = {**copy.deepcopy(config[name]), **changes}
    path = tmp_path / "override.yaml"
    path.write_text(yaml.safe_dump(config))
    return ["--configfile", str(path)]


def test_changing_the_profiles_column_reruns_only_figs_1_and_2(paper_run, tmp_path):
    counts = dry_run_counts("paper", *override(tmp_path, paper_run, profiles={"n_grains": 1200}))
    assert counts == {"simulate": 1, "plot_profiles": 2, "paper": 1}


def test_bad_config_stops_before_anything_runs(tmp_path):
    run = snakemake(
        "-n", "paper", *override(tmp_path, tmp_path / "r", decay={"stop_depth": 20000}), check=False
    )
    assert run.returncode != 0
    assert "['stop_depth']=20000 must be < n_grains=10000" in run.stdout + run.stderr


def test_killed_simulation_is_redone_not_trusted(tmp_path):
    results = tmp_path / "results"
    target = results / "fields/decay/alpha_1.5.npz"
    # a slow method, so that the job is surely still running when it is killed
    slow = override(tmp_path, results, decay={"method": "dop853", "options": {"rtol": 1e-11, "atol": 1e-14}})
    job = subprocess.Popen(
        [*SNAKEMAKE, str(target), *slow],
        cwd=ROOT,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    log = results / "logs/simulate/decay/alpha_1.5.log"
    deadline = time.monotonic() + 120
    while not (log.exists() and "progress" in log.read_text()):
        assert time.monotonic() < deadline and job.poll() is None, "the simulation never got going"
        time.sleep(0.05)
    os.killpg(job.pid, signal.SIGKILL)
    job.wait()
    assert not target.exists(), "a killed job left its output behind"
    # Snakemake's lock survives a SIGKILL: the rerun says how to clear it ...
    locked = snakemake(str(target), *slow, check=False)
    assert locked.returncode != 0 and "--unlock" in locked.stdout + locked.stderr
    snakemake("--unlock", *slow)
    # ... and then redoes the job (with the default method, to be quick).
    snakemake(str(target), *override(tmp_path, results))
    times, w, v, meta = io.load_fields(target)
    assert meta["method"] == "chebyshev" and w.shape == (len(times), 10000)


def test_damaged_intermediate_is_named(paper_run, tmp_path):
    results = tmp_path / "results"
    fields = results / "fields/decay/alpha_2.npz"
    snakemake(str(fields), "--config", f"results_dir={results}")
    fields.write_bytes(fields.read_bytes()[:1000])
    run = snakemake(str(results / "peaks/alpha_2.csv"), "--config", f"results_dir={results}", check=False)
    assert run.returncode != 0
    log = (results / "logs/extract_peaks/alpha_2.log").read_text() + run.stderr + run.stdout
    assert "alpha_2.npz: cannot be read" in log and "rerun" in log
