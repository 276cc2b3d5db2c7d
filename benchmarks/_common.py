"""What every benchmark shares: one thread per process, one pinned core, the machine, the timer.

Import this module before anything that loads numba or a BLAS: importing it sets their thread
counts to 1 (which they read when they load). The timer is the library's
(:mod:`granular_column.solvers.timing`), the one the work-precision studies use.
"""

import os

THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
for _var in THREAD_VARIABLES:
    os.environ[_var] = "1"

import argparse  # noqa: E402
import platform  # noqa: E402
import re  # noqa: E402
import subprocess  # noqa: E402
from pathlib import Path  # noqa: E402

from benchmarks.records import Record  # noqa: E402
from granular_column.solvers import simulate  # noqa: E402
from granular_column.solvers.timing import Timing, time_calls  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config.yaml"

__all__ = ["CONFIG", "ROOT", "Timing", "commit", "machine", "parser", "pin", "time_calls", "timed"]


def parser(doc: str) -> argparse.ArgumentParser:
    """An argument parser with the options every benchmark has: ``--cpu`` and ``--no-record``."""
    parser = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
    parser.add_argument("--cpu", type=int, default=None, help="core to pin to (default: the first allowed)")
    parser.add_argument("--no-record", action="store_true", help="print only: write no record")
    return parser


def pin(cpu: int | None = None, last: bool = False) -> int | None:
    """Pin this process (and the children it starts) to core ``cpu``, by default the first (or
    ``last``) core it may run on. Returns the core, or None where the system cannot pin."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    allowed = os.sched_getaffinity(0)
    cpu = cpu if cpu is not None else (max(allowed) if last else min(allowed))
    os.sched_setaffinity(0, {cpu})
    return cpu


def _cpu_model() -> str:
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        lines = lscpu.splitlines()
        return next(line.split(":", 1)[1].strip() for line in lines if line.startswith("Model name"))
    except (OSError, subprocess.CalledProcessError, StopIteration):
        return platform.processor() or "unknown"


def machine() -> dict:
    """The machine a benchmark runs on: ``id`` (the CPU model, ``-avx512`` where the CPU has
    AVX-512, and the count, or $BENCH_MACHINE: the name of its records' file), the CPU model and
    count, whether it has AVX-512, the cores this process may use, the
    load average now (1, 5, 15 min), the Python, numpy and numba versions."""
    import numba
    import numpy
    from numpy._core._multiarray_umath import __cpu_features__  # what the CPU has (not numpy's hold)

    model, count = _cpu_model(), os.cpu_count()
    slug = re.sub(r"[^a-z0-9]+", "-", model.lower()).strip("-") or "unknown"
    # a CPU with AVX-512 runs other numpy code and kernels than one of the same model name without
    avx512 = bool(__cpu_features__.get("AVX512F"))
    slug += "-avx512" if avx512 else ""
    affinity = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    return {
        "id": os.environ.get("BENCH_MACHINE") or f"{slug}-{count}cpu",
        "cpu_model": model,
        "cpu_count": count,
        "avx512": avx512,
        "affinity": affinity,
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
        "threads": {var: os.environ.get(var) for var in THREAD_VARIABLES},
    }


def commit() -> dict:
    """The repository's commit and whether the work tree differs from it."""

    def git(*args):
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout

    try:
        return {"hash": git("rev-parse", "HEAD").strip(), "dirty": bool(git("status", "--porcelain", "src"))}
    except (OSError, subprocess.CalledProcessError):
        return {"hash": None, "dirty": None}


def timed(column, times, method, options, repeats=3, single_run_above_s=float("inf")) -> Timing:
    """``simulate(column, times, method, **options)`` timed by the library's timer after a
    warm-up run to the first output (which compiles or loads the kernels)."""
    simulate(column, times[:1], method, **options)
    return time_calls(lambda: simulate(column, times, method, **options), repeats, single_run_above_s)


def start(name: str, args: argparse.Namespace) -> Record:
    """Pin to ``args.cpu`` and open the record of benchmark ``name``: its settings are the
    arguments (the core and ``--no-record`` aside)."""
    pin(args.cpu)
    settings = {k: v for k, v in vars(args).items() if k not in ("cpu", "no_record")}
    info = machine()
    print(
        f"# {name}: {info['cpu_model']}, core {info['affinity']}, NUMBA_NUM_THREADS=1, "
        f"load average {info['load_average'][0]:.2f} at start; settings {settings}\n",
        flush=True,
    )
    return Record(name, settings, info, commit())


def finish(record, args: argparse.Namespace) -> None:
    """Write the record (unless ``--no-record``) and say where."""
    if args.no_record:
        return
    path = record.save()
    print(f"\nrecord: {path.relative_to(ROOT)} ({len(record.data['figures'])} figures)")


def run_tables(name: str, doc: str, tables: dict, n_help: str) -> None:
    """The command line of a benchmark made of named tables (``tables``: name -> (function,
    whether it takes ``n``)): ``--tables`` picks them (default: all), ``--n-grains`` their N;
    each table writes its figures into the one record of benchmark ``name``."""
    parser_ = parser(doc)
    parser_.add_argument("--tables", default=",".join(tables), help="of " + ", ".join(tables))
    parser_.add_argument("--n-grains", type=int, default=None, help=n_help)
    args = parser_.parse_args()
    chosen = args.tables.split(",")
    unknown = sorted(set(chosen) - set(tables))
    if unknown:
        parser_.error(f"unknown tables {unknown}; known: {', '.join(tables)}")
    record = start(name, args)
    for table_name in chosen:
        table, takes_n = tables[table_name]
        table(record, **({"n": args.n_grains} if args.n_grains and takes_n else {}))
    finish(record, args)
