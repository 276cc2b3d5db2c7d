"""``python -m benchmarks compare``: the latest record of each benchmark against the previous one
on the same machine with the same settings, as ratios; a time slower than its noise is flagged
and makes the exit status 1 (CI runs it as a report that does not fail the build)."""

import argparse
import sys

from benchmarks.records import RESULTS, compare_latest


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    compare = commands.add_parser("compare", help="the latest record against the previous one")
    compare.add_argument("--results", default=str(RESULTS), help="the records' folder")
    compare.add_argument("--benchmark", default=None, help="only this benchmark")
    compare.add_argument("--machine", default=None, help="only this machine id")
    compare.add_argument("--all", action="store_true", help="every figure, not only the times and changes")
    args = parser.parse_args(argv)
    text, slower = compare_latest(args.results, args.benchmark, args.machine, args.all)
    print(text)
    return 1 if slower else 0


if __name__ == "__main__":
    sys.exit(main())
