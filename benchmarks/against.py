"""A benchmark at another git revision against today's, interleaved on this machine.

``python -m benchmarks against REV [--rounds R] BENCH [ARGS...]`` checks out REV into a
temporary git worktree and runs ``python -m benchmarks.BENCH ARGS`` there (REV's library and
benchmark first on the path), then in this checkout, R times in turn (default 3). Each run
writes its record as usual; REV's records are appended to this checkout's file as well, in the
order they ran, each with its own commit. It prints every round's comparison
(:func:`.records.report`: REV's run as the previous, today's as the latest) and then, for
each time, the median over the rounds of today's median over REV's, with the two runs' own
medians beside it. A machine's stretches move both sides alike within a round, so the
median of the rounds' ratios is the figure to quote.

    python -m benchmarks against ba73120 bench_deep --n-grains 1000000 --moving-only
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from benchmarks._common import machine
from benchmarks.records import RESULTS, append, compare_figures, load, report

ROOT = Path(__file__).resolve().parents[1]


def record_lengths(results: Path) -> dict:
    """How many runs each record file under ``results`` holds."""
    return {path.relative_to(results): len(load(path)) for path in results.glob("*/*.json")}


def new_runs(results: Path, before: dict) -> list:
    """The runs appended under ``results`` since ``before`` (record_lengths), by file."""
    return [
        (name, run)
        for name, count in record_lengths(results).items()
        for run in load(results / name)[before.get(name, 0) :]
    ]


def run_in(tree: Path, bench: str, args: list, machine_id: str) -> tuple:
    """``python -m benchmarks.<bench> args`` in ``tree`` (its library first on the path), its
    records under ``machine_id`` ($BENCH_MACHINE: an older revision may name machines
    otherwise); the record it wrote: (its file relative to the results folder, the run)."""
    results = tree / "benchmarks" / "results"
    before = record_lengths(results)
    path = os.pathsep.join([str(tree / "src"), str(tree)])
    env = {**os.environ, "PYTHONPATH": path, "BENCH_MACHINE": machine_id}
    subprocess.run([sys.executable, "-m", f"benchmarks.{bench}", *args], cwd=tree, env=env, check=True)
    runs = new_runs(results, before)
    if len(runs) != 1:
        raise RuntimeError(f"benchmarks.{bench} wrote {len(runs)} records, not one (did it get --no-record?)")
    return runs[0]


def summary(rounds: list) -> str:
    """Markdown: each time's median over the rounds of (today's median / REV's), and the two
    medians' medians; ``rounds``: [(REV's run, today's run)]."""
    ratios = {}
    for old, new in rounds:
        for key, a, b, ratio, _noise, _verdict in compare_figures(old, new):
            if new["figures"][key]["kind"] == "time":
                ratios.setdefault(key, []).append((a, b, ratio))
    lines = [
        f"## today ({rounds[0][1]['commit']['hash'][:10]}) against {rounds[0][0]['commit']['hash'][:10]}, "
        f"{len(rounds)} rounds: medians over the rounds",
        "",
        "| time | REV | today | today / REV |",
        "|---|---:|---:|---:|",
    ]
    for key, rows in ratios.items():
        a, b, ratio = (float(np.median(column)) for column in zip(*rows, strict=True))
        lines.append(f"| {key} | {a:.4g} | {b:.4g} | {ratio:.3f} |")
    return "\n".join(lines)


def main(rev: str, bench: str, args: list, rounds: int = 3) -> str:
    if "--no-record" in args:
        raise ValueError("against compares the runs' records: drop --no-record")
    machine_id = machine()["id"]  # today's name of this machine, for both sides' records
    rounds_run = []
    with tempfile.TemporaryDirectory(prefix="against-") as tmp:
        tree = Path(tmp) / "tree"
        subprocess.run(["git", "worktree", "add", "--detach", str(tree), rev], cwd=ROOT, check=True)
        try:
            for _ in range(rounds):
                name, old = run_in(tree, bench, args, machine_id)
                append(RESULTS / name, old)
                _, new = run_in(ROOT, bench, args, machine_id)
                rounds_run.append((old, new))
                print(report(old, new)[0], flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT, check=True)
    text = summary(rounds_run)
    print(text)
    return text
