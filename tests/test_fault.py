"""A fault, survived: the workflow killed partway through, then rerun.

At CI size (``.test/config.yaml``, the paper's rules at N = 2000) the paper is made once
undisturbed (run A) and once (run B) with two faults on the way:

1. SIGKILL to Snakemake's process group (Snakemake and the jobs it runs: a killed terminal,
   a killed login session) while a job is running;
2. in the rerun, SIGKILL to one job's process alone: Snakemake sees the job fail, removes
   its outputs and stops.

After each fault the next run must run exactly the jobs that had not finished, leave the
finished jobs' files as they are (same inode, same mtime), and the final B must hold the same
files as A, byte for byte (the simulated fields, intermediates, but for the wall time
that their record holds). A job whose outputs are written one by one (Figs 1-2 as PNG and
PDF) and is killed in between leaves some outputs complete (each is written atomically by
``granular_column.pipeline.io``) but its job unfinished: ``rerun-incomplete`` in
``profiles/default`` reruns it instead of stopping on it. Snakemake's lock outlives a SIGKILL,
hence the ``--unlock`` before the rerun (tests/test_pipeline.py checks that it says so).
"""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import psutil  # a dependency of Snakemake
import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake", "paper", "--cores", "2", "--configfile", ".test/config.yaml"]
# what is not an output: the jobs' logs and benchmarks (timings), and the temporary file of a
# write that a SIGKILL interrupted (a hidden .<name>.<hex>.tmp beside its output, never an output)
NOT_OUTPUTS = re.compile(r"^(logs|benchmarks)/|(^|/)\.[^/]+\.[0-9a-f]{8}\.tmp$")

pytestmark = [pytest.mark.slow, pytest.mark.pipeline]


def command(results):
    return [*SNAKEMAKE, "--config", f"results_dir={results}"]


def start(results, log):
    """Snakemake in a process group of its own, its output (the job list) into ``log``."""
    with open(log, "w") as out:
        return subprocess.Popen(
            command(results), cwd=ROOT, start_new_session=True, stdout=out, stderr=subprocess.STDOUT
        )


def jobs(log, results):
    """{jobid: outputs (relative to ``results``)} of every job that a run started, and the
    jobids it finished."""
    text = Path(log).read_text()
    started = {}
    for block in re.split(r"\n(?=\S)", text):
        ids = re.search(r"^\s+jobid: (\d+)$", block, flags=re.M)
        outputs = re.search(r"^\s+output: (.+)$", block, flags=re.M)
        if block.startswith(("rule ", "localrule ")) and ids and outputs:
            paths = (Path(p.strip()).relative_to(results).as_posix() for p in outputs.group(1).split(","))
            started[int(ids.group(1))] = frozenset(paths)
    finished = {int(i) for i in re.findall(r"^Finished jobid: (\d+)", text, flags=re.M)}
    return started, finished & started.keys()  # the target rule `paper` has no outputs


def finished_outputs(log, results):
    started, finished = jobs(log, results)
    return {outputs for jobid, outputs in started.items() if jobid in finished}


def files(results):
    """{relative path: (inode, mtime_ns)} of every output file under ``results``."""
    found = {}
    for path in results.rglob("*"):
        relative = path.relative_to(results).as_posix()
        if path.is_file() and not NOT_OUTPUTS.search(relative):
            found[relative] = (path.stat().st_ino, path.stat().st_mtime_ns)
    return found


def same(path, other):
    """Byte for byte; a simulated field (.npz, an intermediate) but for the wall time in its
    record, which is a timing."""
    if path.suffix != ".npz":
        return path.read_bytes() == other.read_bytes()
    with np.load(path) as mine, np.load(other) as theirs:
        if mine.files != theirs.files:
            return False
        for key in mine.files:
            if key == "meta":
                records = [json.loads(str(f["meta"])) for f in (mine, theirs)]
                assert all(r.pop("wall_time") >= 0 for r in records)
                if records[0] != records[1]:
                    return False
            elif mine[key].dtype != theirs[key].dtype or mine[key].tobytes() != theirs[key].tobytes():
                return False
    return True


def wait_for(run, log, results, condition, what, timeout=300):
    deadline = time.monotonic() + timeout
    while not condition(*jobs(log, results)):
        assert run.poll() is None, f"snakemake ended before {what}:\n{Path(log).read_text()[-3000:]}"
        assert time.monotonic() < deadline, f"no {what} within {timeout} s"
        time.sleep(0.02)


def running_job(run):
    """The process of a running job: a script that Snakemake runs for a rule, below ``run``."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            for child in psutil.Process(run.pid).children(recursive=True):
                cmdline = child.cmdline()
                # the script's own interpreter, not the shell that started it
                script = any(".snakemake/scripts/" in a for a in cmdline)
                if script and Path(cmdline[0]).name.startswith("python"):
                    return child
        except psutil.NoSuchProcess:
            pass
        assert run.poll() is None, "snakemake ended before a job could be killed"
        time.sleep(0.02)
    raise AssertionError("no job process seen")


def test_a_killed_run_reruns_only_what_is_unfinished_and_ends_byte_identical(tmp_path):
    # A: undisturbed
    undisturbed = tmp_path / "a" / "results"
    log_a = tmp_path / "a.log"
    run = start(undisturbed, log_a)
    assert run.wait() == 0, log_a.read_text()[-3000:]
    every_job = set(jobs(log_a, undisturbed)[0].values())
    assert len(every_job) >= 15

    # B, fault 1: SIGKILL to Snakemake and its jobs once two jobs have finished and one is running
    results = tmp_path / "b" / "results"
    logs = [tmp_path / f"b{i}.log" for i in range(3)]
    run = start(results, logs[0])
    wait_for(
        run,
        logs[0],
        results,
        lambda started, finished: len(finished) >= 2 and set(started) - finished,
        "two finished jobs and one running",
    )
    os.killpg(run.pid, signal.SIGKILL)
    run.wait()
    done = finished_outputs(logs[0], results)
    first = files(results)
    assert 2 <= len(done) < len(every_job)
    subprocess.run([*command(results), "--unlock"], cwd=ROOT, check=True, capture_output=True)

    # B, fault 2: the rerun; SIGKILL to one running job alone (not the first: it may be
    # the job that fault 1 interrupted)
    run = start(results, logs[1])
    wait_for(run, logs[1], results, lambda started, finished: len(finished) >= 1, "a finished job")
    while True:
        try:
            running_job(run).kill()
            break
        except psutil.NoSuchProcess:  # it ended before the kill: the next one
            continue
    assert run.wait() != 0, "a killed job went unnoticed"
    started, finished = jobs(logs[1], results)
    assert set(started.values()).isdisjoint(done), "a job finished before the fault ran again"
    assert every_job - done >= set(started.values())
    assert len(finished) < len(started), "the killed job was not one of this run's"
    second = files(results)
    for outputs in done:  # what fault 1's run finished, the rerun left alone
        for path in outputs:
            assert second[path] == first[path], path
    done |= finished_outputs(logs[1], results)

    # B, the rerun that finishes: exactly the jobs not finished so far
    run = start(results, logs[2])
    assert run.wait() == 0, logs[2].read_text()[-3000:]
    started, finished = jobs(logs[2], results)
    assert set(started.values()) == every_job - done
    assert finished == set(started)

    # the finished jobs' files are the ones they wrote: not rewritten by a rerun
    after = files(results)
    for outputs in done:
        for path in outputs:
            assert after[path] == second[path], path
    # and B holds what A holds, byte for byte
    assert sorted(after) == sorted(files(undisturbed))
    changed = [p for p in after if not same(results / p, undisturbed / p)]
    assert changed == []
