"""Measure the constants of granular_column.cost (linear, request) and check a run's jobs against them.

1. Seconds per grain update of every method: each runs (after a warm-up; best of 3) on two
   tasks at alpha = 2, the decay task to t = 200 on N = 10^4 and the decay task of
   .test/config.yaml (N = 2000, every 10 until the front is at 1800, the reflection
   included); the constant is the larger of the two ratios wall / grain_updates. ``--write``
   puts them into granular_column/cost/constants.json (section ``linear``), which
   granular_column.cost.linear reads.
2. For a finished run (``--results DIR`` with the ``--configfile`` it used): every job's
   benchmark (``DIR/benchmarks/**.tsv``: wall s, max_rss MB) beside what the job asked for
   (``snakemake -n --forceall`` of the same target); the start-up time is the smallest
   simulate job's wall time, the baselines the largest max_rss of the small jobs.

3. ``--requests``: what the jobs of ``--target`` ask for, per rule, as a markdown table
   (from ``snakemake -n --forceall``; the README's "On a cluster" table).

    python -m tools.fit_resources [--write]                 # 1 only
    python -m tools.fit_resources --skip-methods --results scratch/measure --configfile config.yaml
    python -m tools.fit_resources --skip-methods --requests --target all --configfile config.yaml

(from the repository root). The other constants of constants.json and the commands that
measure them: docs/benchmarks.md.
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from granular_column import Column, stable_dt
from granular_column.cost import constants
from granular_column.cost import linear as resources
from granular_column.scenes import linear as scenes

CONSTANTS = Path(constants.__file__).with_name(constants.FILE)

CASES = [
    ("chebyshev", {}),
    ("modal", {}),
    ("dop853", {}),
    ("verlet", {"dt": None}),
    ("rkn4", {"dt": None}),
    ("rk4", {"dt": None}),
    ("gear5", {"dt": None}),
]


def per_update():
    print("| method | N | wall (s) | grain updates (model) | s per update |")
    print("|---|---:|---:|---:|---:|")
    worst = {}
    for method, options in CASES:
        for n in (10_000, 2_000):
            column = Column(2.0, n)
            if n == 10_000:
                times = np.arange(10.0, 200.0 + 1e-9, 10.0)
            else:
                times = scenes.scene_times({"interval": 10, "stop_depth": 1800}, 2.0)
            opts = dict(options)
            if "dt" in opts:
                opts["dt"] = 0.9 * stable_dt(column, method)
            wall = _common.timed(column, times, method, opts).min  # best of 3, after a warm-up
            updates = resources.grain_updates(2.0, n, times, method, opts)
            ratio = wall / updates
            worst[method] = max(worst.get(method, 0.0), ratio)
            print(f"| {method} | {n} | {wall:.4f} | {updates:.3e} | {ratio:.2e} |", flush=True)
    fitted = {m: float(f"{r:.1e}") for m, r in worst.items()}
    print(f"\nseconds_per_update = {fitted}")
    return fitted


def write_constants(seconds_per_update, path=CONSTANTS):
    """Put the fitted seconds per update into constants.json's ``linear`` section, the rest as
    it was, in the file's format (JSON, one-space indent)."""
    data = json.loads(Path(path).read_text())
    data["linear"]["seconds_per_update"] = seconds_per_update
    Path(path).write_text(json.dumps(data, indent=1) + "\n")


def dry_run(target, configfile, results):
    return subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--forceall", target, "--cores", "2"]
        + ["--configfile", configfile, "--config", f"results_dir={results}"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout


def requested(target, configfile, results):
    """benchmark path -> (rule, mem_mb, runtime) from a forced dry run."""
    asks = {}
    for block in dry_run(target, configfile, results).split("\nrule ")[1:]:
        rule = block.split(":", 1)[0]
        bench = re.search(r"benchmark: (\S+)", block)
        res = re.search(r"resources: (.*)", block)
        if bench and res:
            fields = dict(kv.split("=", 1) for kv in res.group(1).split(", ") if "=" in kv)
            asks[Path(bench.group(1)).resolve()] = (rule, int(fields["mem_mb"]), int(fields["runtime"]))
    return asks


def requests_table(target, configfile):
    """Per rule: jobs, mem_mb and runtime (ranges) of a forced dry run, as markdown."""
    rows = {}
    for block in dry_run(target, configfile, "scratch/requests").split("\nrule ")[1:]:
        rule = block.split(":", 1)[0]
        res = re.search(r"resources: (.*)", block)
        fields = dict(kv.split("=", 1) for kv in res.group(1).split(", ") if "=" in kv) if res else {}
        if fields.get("mem_mb", "").isdigit():  # targets (all, paper) ask for nothing: <TBD>
            rows.setdefault(rule, []).append((int(fields["mem_mb"]), int(fields["runtime"])))

    def span(values):
        lo, hi = min(values), max(values)
        return f"{lo}" if lo == hi else f"{lo}–{hi}"

    print(f"| rule | jobs | mem_mb | runtime (min) |  ({configfile}, target {target})")
    print("|---|---:|---:|---:|")
    for rule, jobs in rows.items():
        mems, minutes = zip(*jobs, strict=True)
        print(f"| `{rule}` | {len(jobs)} | {span(mems)} | {span(minutes)} |")


def check_run(results, configfile, target):
    asks = requested(target, configfile, results)
    rows = []
    for tsv in sorted(Path(results, "benchmarks").rglob("*.tsv")):
        bench = pd.read_csv(tsv, sep="\t")
        rule, mem_mb, runtime = asks.get(tsv.resolve(), ("?", np.nan, np.nan))
        rows.append(
            {
                "job": tsv.relative_to(Path(results, "benchmarks")).with_suffix("").as_posix(),
                "rule": rule,
                "wall_s": float(bench["s"].max()),
                "max_rss_mb": float(bench["max_rss"].max()),
                "asked_runtime_s": 60 * runtime,
                "asked_mem_mb": mem_mb,
            }
        )
    table = pd.DataFrame(rows)
    table["time_margin"] = table["asked_runtime_s"] / table["wall_s"]
    table["mem_margin"] = table["asked_mem_mb"] / table["max_rss_mb"]
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(table.round(2).to_string(index=False))
    sims = table[table["rule"] == "simulate"]
    lo, hi = sims["wall_s"].min(), sims["wall_s"].max()
    print(f"\nsimulate: wall {lo:.2f} s (the smallest: start-up) to {hi:.2f} s")
    for rule, group in table.groupby("rule"):
        print(
            f"{rule}: max_rss {group['max_rss_mb'].max():.0f} MB, wall max {group['wall_s'].max():.2f} s, "
            f"smallest margins: time {group['time_margin'].min():.1f}x, "
            f"memory {group['mem_margin'].min():.2f}x"
        )
    bad = table[(table["time_margin"] < 1) | (table["mem_margin"] < 1)]
    if len(bad):
        print("\nJOBS THAT USED MORE THAN THEY ASKED FOR:\n" + bad.to_string(index=False))
        return 1
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", help="a finished run's results directory")
    parser.add_argument("--configfile", default="config.yaml")
    parser.add_argument("--target", default="paper")
    parser.add_argument("--skip-methods", action="store_true", help="do not time the methods")
    parser.add_argument("--requests", action="store_true", help="print what each rule's jobs ask for")
    parser.add_argument("--write", action="store_true", help="write the fitted constants to constants.json")
    args = parser.parse_args()
    if not args.skip_methods:
        fitted = per_update()
        if args.write:
            write_constants(fitted)
            print(f"written to {CONSTANTS}")
    if args.requests:
        requests_table(args.target, args.configfile)
    if args.results:
        return check_run(args.results, args.configfile, args.target)
    return 0


if __name__ == "__main__":
    sys.exit(main())
