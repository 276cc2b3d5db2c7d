"""``python -m benchmarks compare``: the latest record of each benchmark against the previous one
on the same machine with the same settings, as ratios; a time slower than its noise is flagged
and makes the exit status 1 (CI runs it as a report that does not fail the build).

``python -m benchmarks against REV BENCH [ARGS...]``: benchmark BENCH at git revision REV and
today, in turn (:mod:`benchmarks.against`)."""

import argparse
import sys

from benchmarks.against import main as against_revision
from benchmarks.records import RESULTS, compare_latest


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    compare = commands.add_parser("compare", help="the latest record against the previous one")
    compare.add_argument("--results", default=str(RESULTS), help="the records' folder")
    compare.add_argument("--benchmark", default=None, help="only this benchmark")
    compare.add_argument("--machine", default=None, help="only this machine id")
    compare.add_argument("--all", action="store_true", help="every figure, not only the times and changes")
    against = commands.add_parser("against", help="a benchmark at a git revision against today's, in turn")
    against.add_argument("rev", help="the git revision")
    against.add_argument("bench", help="the benchmark's module, e.g. bench_deep")
    against.add_argument("--rounds", type=int, default=3, help="runs each, in turn (default 3)")
    args, rest = parser.parse_known_args(argv)
    if args.command == "against":
        against_revision(args.rev, args.bench, rest, args.rounds)
        return 0
    if rest:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    text, slower = compare_latest(args.results, args.benchmark, args.machine, args.all)
    print(text)
    return 1 if slower else 0


if __name__ == "__main__":
    sys.exit(main())
