"""What a regeneration moved: every file of OLD (those git tracks there, if any) against NEW,
byte for byte, and for each CSV that moved the largest relative change of its numeric columns
(rows matched by position; a changed row count is said so), printed as a Markdown table.

    python -m tools.results_change OLD NEW [--ignore GLOB ...]
"""

import argparse
import filecmp
import fnmatch
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd

# Files no regeneration reproduces: wall times, the logs and Snakemake's records
IGNORED = ("logs/*", "benchmarks/*", "*timing*", "*.log", "*.tsv")


def csv_change(old, new, skip=()):
    """(column, largest |new / old - 1| over matching finite cells, where) of the column that
    moved most, or a sentence where the tables do not line up."""
    a, b = pd.read_csv(old), pd.read_csv(new)
    if list(a.columns) != list(b.columns):
        return None, f"columns differ: {list(a.columns)} / {list(b.columns)}", ""
    if len(a) != len(b):
        return None, f"{len(a)} rows against {len(b)}", ""
    worst = (None, 0.0, "")
    for column in a.columns:
        if any(fnmatch.fnmatch(column, g) for g in skip):
            continue
        x = pd.to_numeric(a[column], errors="coerce").to_numpy(dtype=float)
        y = pd.to_numeric(b[column], errors="coerce").to_numpy(dtype=float)
        both = np.isfinite(x) & np.isfinite(y)
        if not both.any():
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.abs(y[both] - x[both]) / np.maximum(np.abs(x[both]), 1e-300)
        rel[(x[both] == y[both])] = 0.0
        i = int(np.argmax(rel))
        if rel[i] > worst[1]:
            worst = (column, float(rel[i]), f"{x[both][i]:.6g} -> {y[both][i]:.6g}")
    return worst


def main(old, new, ignore, skip=()):
    old, new = Path(old), Path(new)
    tracked = subprocess.run(["git", "ls-files", "."], cwd=old, capture_output=True, text=True).stdout.split()
    files = sorted(Path(f) for f in tracked) or sorted(
        p.relative_to(old) for p in old.rglob("*") if p.is_file()
    )
    files = [f for f in files if not any(fnmatch.fnmatch(str(f), g) for g in (*IGNORED, *ignore))]
    same, rows, missing = 0, [], []
    for f in files:
        if not (new / f).exists():
            missing.append(str(f))
        elif filecmp.cmp(old / f, new / f, shallow=False):
            same += 1
        elif f.suffix == ".csv":
            column, change, where = csv_change(old / f, new / f, skip)
            rows.append(
                f"| {f} | {column} | {change if isinstance(change, str) else f'{change:.2e}'} | {where} |"
            )
        else:
            rows.append(f"| {f} | (bytes) | | |")
    print(f"{same} of {len(files)} files byte for byte; {len(rows)} moved; {len(missing)} missing in {new}")
    print("\n| file | column that moved most | largest relative change | old -> new |")
    print("| --- | --- | --- | --- |")
    print("\n".join(rows))
    for f in missing:
        print(f"missing: {f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--ignore", action="append", default=[], help="a glob of files to leave out")
    parser.add_argument("--skip", action="append", default=[], help="a glob of CSV columns to leave out")
    args = parser.parse_args()
    main(args.old, args.new, args.ignore, args.skip)
