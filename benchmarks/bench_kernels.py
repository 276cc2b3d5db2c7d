"""The steppers' kick-drift kernels against this CPU's arithmetic limit.

Tables (markdown), by name (``--tables``):

- ``limit``: the bare arithmetic of one contact, vectorised over 2048 contacts in L1 cache,
  repeated (elastic Hertz d sqrt(d) - sp with d = max(s + eps x, 0); the damped law's
  sqrt(d) max(d + rate dv, 0) - sp; the square root alone; the elastic force without it; the
  linear spring k x; d^1.5 from a float32 root and two Newton steps, tried against the
  double root), and a streaming pass over the arrays a Hertz sweep touches (reads s, sp,
  w, v; writes w, v) at 10^4 and 10^6 grains. A sweep can go no faster than the slower of
  its arithmetic and its stream: that, times the sweeps a step takes (verlet 1, rkn4 6), is
  the limit per grain-step.
- ``kernels``: each law's kick_drift (linear, hertz, hertz_damped at epsilon = 1000) for
  verlet and rkn4 on the whole column of 10^4 and 10^6 grains (a small random state: every
  contact closed), ns per grain-step and its ratio to the limit (the arithmetic's) and to
  the bound of a loop that streams the column once per sweep;
- ``paths``: the Hertz sweep's two loops (plain; blocked over chunks of 1024 and 4096
  grains) against N: where kernels.COMPUTE_BLOCK_ABOVE comes from; and the plain loop with
  d^2 for d^1.5 (no square root: what the rest of the sweep costs);
- ``against`` (with ``--against REV``): each law's kick_drift as ``laws/stepping.py`` of
  git revision REV compiles it (today's contact functions) against today's, interleaved in
  this process: the before and after of a change to the kernels.

Times: the wall time (the library's timer) and the thread's CPU time of each call, both
recorded; the tables print the CPU time's least and median of ``--repeats`` calls, every
case of a table interleaved with the others in each round (the machine is shared: CPU time
leaves out the time the process waited). Pinned to one core; each run appends a record
(benchmarks/results/kernels/).

    python -m benchmarks.bench_kernels [--tables limit,kernels,paths] [--repeats 7]
    python -m benchmarks.bench_kernels --tables against --against ba73120
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import importlib.util
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from benchmarks.bench_lammps import STEEL, STEEL_DAMPING
from granular_column import Column, HertzColumn, stable_dt
from granular_column.solvers.laws import force_law, hertz, hertz_damped, linear
from granular_column.solvers.laws.stepping import make_kernels
from granular_column.solvers.steppers import SRKN6B_DRIFTS, SRKN6B_KICKS, VERLET_DRIFTS, VERLET_KICKS

METHODS = {"verlet": (VERLET_KICKS, VERLET_DRIFTS), "rkn4": (SRKN6B_KICKS, SRKN6B_DRIFTS)}
SIZES = (10_000, 1_000_000)
IN_CACHE = 2048  # contacts of the arithmetic table: 5 arrays of 16 KiB, in L1 with room
EPSILON = 1000.0
WORK = 2e8  # grain-sweeps a call (about 0.2 s)


@njit
def elastic(s, sp, x, eps, g, reps):
    for _ in range(reps):
        for i in range(x.shape[0]):
            d = max(s[i] + eps * x[i], 0.0)
            g[i] = d * np.sqrt(d) - sp[i]


@njit
def damped(s, sp, x, eps, g, reps):
    for _ in range(reps):
        for i in range(x.shape[0]):
            d = max(s[i] + eps * x[i], 0.0)
            g[i] = np.sqrt(d) * max(d + 0.01 * sp[i] * x[i], 0.0) - sp[i]


@njit
def square_root(s, sp, x, eps, g, reps):
    for _ in range(reps):
        for i in range(x.shape[0]):
            g[i] = np.sqrt(s[i])


@njit
def no_root(s, sp, x, eps, g, reps):
    for _ in range(reps):
        for i in range(x.shape[0]):
            d = max(s[i] + eps * x[i], 0.0)
            g[i] = d * d - sp[i]


@njit
def float_root(s, sp, x, eps, g, reps):
    """d^1.5 from a float32 square root and two Newton steps (a division in float32): tried
    against the double root (vsqrtpd); not its value bit for bit."""
    for _ in range(reps):
        for i in range(x.shape[0]):
            d = max(s[i] + eps * x[i], 0.0)
            y0 = np.float64(np.sqrt(np.float32(d)))
            q = np.float64(np.float32(0.5) / max(np.float32(y0), np.float32(1e-30)))
            y1 = y0 + (d - y0 * y0) * q
            g[i] = d * (y1 + (d - y1 * y1) * q) - sp[i]


@njit
def spring(s, sp, x, eps, g, reps):
    for _ in range(reps):
        for i in range(x.shape[0]):
            g[i] = s[i] * x[i]


@njit
def stream(s, sp, w, v, reps):
    """The memory traffic of a Hertz sweep (reads s, sp, w, v; writes w, v), no square root."""
    for _ in range(reps):
        for i in range(w.shape[0]):
            v[i] += 1e-9 * (s[i] - sp[i])
            w[i] += 1e-9 * v[i]


ARITHMETIC = {
    "hertz (d sqrt d - sp)": elastic,
    "hertz_damped (sqrt d max(d + r dv, 0) - sp)": damped,
    "sqrt alone": square_root,
    "hertz without the sqrt (d d - sp)": no_root,
    "hertz, float32 root + 2 Newton steps": float_root,
    "linear (k x)": spring,
}


def cpu_timed(call, repeats):
    """Wall and thread CPU times of ``repeats`` calls (lists, seconds)."""
    walls, cpus = [], []
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.thread_time()
        call()
        cpus.append(time.thread_time() - cpu)
        walls.append(time.perf_counter() - wall)
    return walls, cpus


def interleaved(cases, repeats):
    """{name: (walls, cpus)} of ``cases`` ({name: (call, work)}), per unit of work, in
    rounds: each round calls every case once (after one warm-up call each)."""
    for call, _ in cases.values():
        call()
    out = {name: ([], []) for name in cases}
    for _ in range(repeats):
        for name, (call, work) in cases.items():
            walls, cpus = cpu_timed(call, 1)
            out[name][0].append(walls[0] / work)
            out[name][1].append(cpus[0] / work)
    return out


def record_ns(record, key, walls, cpus):
    record.time(f"{key}/cpu_ns", 1e9 * np.array(cpus), "ns")
    record.time(f"{key}/wall_ns", 1e9 * np.array(walls), "ns")
    return 1e9 * min(cpus), 1e9 * float(np.median(cpus))


def limit_table(record, repeats):
    rng = np.random.default_rng(0)
    s = 1.0 + rng.random(IN_CACHE)
    sp, x, g = s * np.sqrt(s), 1e-4 * rng.standard_normal(IN_CACHE), np.empty(IN_CACHE)
    reps = int(WORK / 4 / IN_CACHE)
    cases = {
        name: ((lambda f=f, r=reps: f(s, sp, x, EPSILON, g, r)), reps * IN_CACHE)
        for name, f in ARITHMETIC.items()
    }
    for n in SIZES:
        arrays = [1.0 + rng.random(n), rng.random(n), np.zeros(n), np.zeros(n)]
        r = max(1, int(WORK / 4 / n))
        cases[f"stream, N={n}"] = ((lambda a=arrays, r=r: stream(*a, r)), r * n)
    print(f"## The arithmetic limit: ns per contact (CPU time, least and median of {repeats})\n")
    print("| loop | least | median |")
    print("|---|---:|---:|")
    limit = {}
    for name, (walls, cpus) in interleaved(cases, repeats).items():
        best, median = record_ns(record, f"limit/{name}", walls, cpus)
        limit[name] = best
        print(f"| {name} | {best:.3f} | {median:.3f} |")
    print()
    return limit


def column_of(law, n):
    if law == "linear":
        return Column(1.5, n)
    return HertzColumn(1.5, n, EPSILON, damping=STEEL_DAMPING / STEEL.time if law == "hertz_damped" else 0.0)


def kick_drift_case(kernel, law, n, method):
    """(call, grain-steps) of ``n_steps`` steps of ``method`` by ``kernel`` from a fresh copy
    of a small random state (every contact closed), at half the stable step."""
    column = column_of(law, n)
    bound = force_law(column)
    arguments = bound.arguments(n)
    kicks, drifts = METHODS[method]
    dt = 0.5 * stable_dt(column, method)
    rng = np.random.default_rng(1)
    w0, v0 = 1e-4 * rng.standard_normal(n) / EPSILON, 1e-4 * rng.standard_normal(n)
    steps = max(1, int(WORK / 4 / n / len(drifts)))

    def call():
        w, v = w0.copy(), v0.copy()
        kernel(w, v, arguments, dt, steps, kicks, drifts)
        if not np.isfinite(w).all():
            raise RuntimeError(f"{law} {method} N={n}: the state went non-finite")

    return call, n * steps


def kernels_table(record, repeats, limit):
    cases = {
        (law, n, method): kick_drift_case(force_law(column_of(law, 2)).kernels.kick_drift, law, n, method)
        for law in ("linear", "hertz", "hertz_damped")
        for n in SIZES
        for method in METHODS
    }
    arithmetic = {
        "linear": limit["linear (k x)"],
        "hertz": limit["hertz (d sqrt d - sp)"],
        "hertz_damped": limit["hertz_damped (sqrt d max(d + r dv, 0) - sp)"],
    }
    print(f"## The kernels: kick_drift on the whole column, ns per grain-step (CPU time, of {repeats})\n")
    print(
        "| law | N | method | least | median | per sweep | limit: arithmetic | least / limit "
        "| a stream each sweep | least / it |"
    )
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    for (law, n, method), (walls, cpus) in interleaved(cases, repeats).items():
        best, median = record_ns(record, f"kernels/{law}/N={n}/{method}", walls, cpus)
        sweeps = len(METHODS[method][1])
        # the arithmetic bounds every loop; a loop that reads the column once per sweep is
        # also bound by the stream (the blocked loop reads it once per DEPTH sweeps)
        bound = sweeps * arithmetic[law]
        streamed = sweeps * max(arithmetic[law], limit[f"stream, N={n}"])
        record.time(f"kernels/{law}/N={n}/{method}/limit_ns", [bound], "ns")
        print(
            f"| {law} | {n} | {method} | {best:.3f} | {median:.3f} | {best / sweeps:.3f} | "
            f"{bound:.3f} | {best / bound:.2f} | {streamed:.3f} | {best / streamed:.2f} |"
        )
    print()


def contact_no_root(law, i, upper, lower):
    """The Hertz contact with d^2 for d^1.5: what the plain sweep costs without its root."""
    s, sp, eps, _ = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    return d * d - sp[i]


def paths_table(record, repeats):
    """The Hertz sweep's loops against N: plain, and blocked over two chunk sizes; and the
    plain loop without its square root."""
    variants = {"plain": make_kernels("bench_hertz_plain", hertz.contact_three_halves, hertz.scale, False)}
    for chunk in (1024, 4096):
        variants[f"blocked {chunk}"] = make_kernels(
            f"bench_hertz_blocked{chunk}", hertz.contact_three_halves, hertz.scale, chunk=chunk
        )
    variants["plain, d d - sp (no root)"] = make_kernels(
        "bench_hertz_no_root", contact_no_root, hertz.scale, False
    )
    print(f"## The Hertz sweep's loops: rkn4, ns per grain-sweep (CPU time, least of {repeats})\n")
    print("| N | " + " | ".join(variants) + " |")
    print("|---:|" + "---:|" * len(variants))
    for n in (10_000, 100_000, 300_000, 1_000_000):
        cases = {name: kick_drift_case(k.kick_drift, "hertz", n, "rkn4") for name, k in variants.items()}
        cells = []
        for name, (walls, cpus) in interleaved(cases, repeats).items():
            best, _ = record_ns(record, f"paths/N={n}/{name}", walls, cpus)
            cells.append(f"{best / 6:.3f}")
        print(f"| {n} | " + " | ".join(cells) + " |", flush=True)
    print()


def stepping_at(rev, folder):
    """``laws/stepping.py`` of git revision ``rev``, imported as a module of its own."""
    path = Path(folder) / f"stepping_{rev}.py"
    source = "src/granular_column/solvers/laws/stepping.py"
    path.write_text(subprocess.run(["git", "show", f"{rev}:{source}"], cwd=_common.ROOT, **GIT).stdout)
    spec = importlib.util.spec_from_file_location(f"stepping_{rev}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


GIT = {"capture_output": True, "text": True, "check": True}


def against_table(record, repeats, rev):
    """Each law's kick_drift at ``rev`` against today's, interleaved (CPU time)."""
    laws = {
        "linear": (linear.contact, linear.scale, {}),
        "hertz": (hertz.contact_three_halves, hertz.scale, {"blocked": False}),
        "hertz_damped": (hertz_damped.contact_three_halves, hertz_damped.scale, {"blocked": False}),
    }
    print(
        f"## kick_drift at {rev} against today's: ns per grain-step (CPU time, least / median of {repeats})\n"
    )
    print(f"| law | N | method | {rev} | today | today / {rev}, medians |")
    print("|---|---:|---|---:|---:|---:|")
    with tempfile.TemporaryDirectory(prefix="bench_kernels_") as folder:
        old = stepping_at(rev, folder)
        for law, (contact, scale, options) in laws.items():
            velocity = {"velocity": True} if law == "hertz_damped" else {}
            then = old.make_kernels(f"{law}_at_{rev}", contact, scale, **options, **velocity).kick_drift
            today = force_law(column_of(law, 2)).kernels.kick_drift
            for n in SIZES:
                for method in METHODS:
                    cases = {
                        rev: kick_drift_case(then, law, n, method),
                        "today": kick_drift_case(today, law, n, method),
                    }
                    times = interleaved(cases, repeats)
                    cells = []
                    for name in cases:
                        cells.append(record_ns(record, f"against/{law}/N={n}/{method}/{name}", *times[name]))
                    ratio = cells[1][1] / cells[0][1]
                    print(
                        f"| {law} | {n} | {method} | {cells[0][0]:.3f} / {cells[0][1]:.3f} | "
                        f"{cells[1][0]:.3f} / {cells[1][1]:.3f} | {ratio:.3f} |",
                        flush=True,
                    )
    print()


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--tables", default="limit,kernels,paths", help="of limit, kernels, paths")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--against", default=None, help="the against table's git revision")
    args = parser.parse_args()
    tables = args.tables.split(",")
    unknown = sorted(set(tables) - {"limit", "kernels", "paths", "against"})
    if unknown:
        parser.error(f"unknown tables {unknown}; known: limit, kernels, paths, against")
    if ("against" in tables) != bool(args.against):
        parser.error("the against table takes --against REV, and --against only goes with it")
    record = _common.start("kernels", args)
    if "limit" in tables or "kernels" in tables:
        limit = limit_table(record, args.repeats)
        if "kernels" in tables:
            kernels_table(record, args.repeats, limit)
    if "paths" in tables:
        paths_table(record, args.repeats)
    if "against" in tables:
        against_table(record, args.repeats, args.against)
    _common.finish(record, args)


if __name__ == "__main__":
    main()
