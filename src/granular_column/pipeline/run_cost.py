"""What a run cost, from the benchmark records its jobs left (``results/benchmarks/``).

Every heavy rule writes a Snakemake benchmark file: one TSV per job, whose columns ``s`` (wall
seconds) and ``cpu_time`` (CPU seconds) this sums. The timing studies hold the whole machine
(``machine_share`` in ``profiles/default``), so they run one after another; the other jobs
share the cores. The estimate of the run's wall time is therefore the studies' wall time plus
the others' over the cores, and its floor the same with CPU seconds in place of wall seconds
(what the jobs cost on a machine nobody else uses; the dependencies between jobs, Snakemake's
own start and a loaded machine add to it)::

    python -m granular_column.pipeline.run_cost results/benchmarks --cores 2
"""

import argparse
import csv
from pathlib import Path

# the rules that ask for the whole machine (workflow/rules/studies.smk, nonlinear.smk)
TIMING_STUDIES = ("work_precision", "stability_map", "stability_run_length", "nonlinear_work_precision")


def records(directory) -> list[dict]:
    """One record per job: its rule (the first folder or the file's stem), wall and CPU seconds
    (the last row of its file: a job run again overwrites it)."""
    directory = Path(directory)
    found = []
    for path in sorted(directory.rglob("*.tsv")):
        with path.open() as handle:
            rows = list(csv.DictReader(handle, delimiter="\t"))
        if not rows:
            continue
        parts = path.relative_to(directory).parts
        rule = parts[0] if len(parts) > 1 else path.stem
        cpu = rows[-1].get("cpu_time", "NA")
        found.append(
            {"rule": rule, "s": float(rows[-1]["s"]), "cpu_s": float(cpu) if cpu not in ("", "NA") else 0.0}
        )
    return found


def estimate(jobs: list[dict], cores: int) -> dict:
    """Sums and the run's estimated wall time (s), with the timing studies run alone."""
    alone = [j for j in jobs if j["rule"] in TIMING_STUDIES]
    shared = [j for j in jobs if j["rule"] not in TIMING_STUDIES]
    wall = sum(j["s"] for j in alone) + sum(j["s"] for j in shared) / cores
    floor = sum(j["s"] for j in alone) + sum(j["cpu_s"] for j in shared) / cores
    return {
        "jobs": len(jobs),
        "wall_s": sum(j["s"] for j in jobs),
        "cpu_s": sum(j["cpu_s"] for j in jobs),
        "studies_s": sum(j["s"] for j in alone),
        "estimate_s": wall,
        "floor_s": floor,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory", help="a run's benchmarks folder, e.g. results/benchmarks")
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args(argv)
    jobs = records(args.directory)
    if not jobs:
        raise SystemExit(f"{args.directory}: no benchmark records")
    total = estimate(jobs, args.cores)
    print(
        f"{total['jobs']} jobs: {total['wall_s']:.0f} s wall, {total['cpu_s']:.0f} s CPU in all; "
        f"timing studies (run alone) {total['studies_s']:.0f} s\n"
        f"on {args.cores} cores: about {total['estimate_s'] / 60:.1f} min "
        f"(jobs' wall times), at least {total['floor_s'] / 60:.1f} min (their CPU times)"
    )


if __name__ == "__main__":
    main()
