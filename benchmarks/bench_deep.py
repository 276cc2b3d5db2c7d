"""Benchmark the moving window against the growing window on the deep decay task.

The task: the paper's kick on a column of N grains, the peaks (``scenes.deep.track_peaks``)
every 10 time units from t = 10 until the k=0 front reaches 0.9 N. It runs twice, with the
growing window (every grain behind the front is computed) and with ``window="moving"``,
and ends with the line

    speedup moving/growing = X.Xx, max peak deviation = Y

(the deviation: max over outputs of the relative difference of z and amplitude of the peaks
of w and v). ``--moving-only`` skips the growing run (N = 10^6, 10^7). Wall times: the
kernels are compiled by a small run first; every run pays its own Bessel evaluations (the
series are cached per run only). The moving run is repeated ``--repeats`` times (median)
when it takes under 10 s. Pinned to one core; each run appends a record (benchmarks/results/deep/).

    python -m benchmarks.bench_deep --n-grains 100000 --alpha 2
    python -m benchmarks.bench_deep --n-grains 1000000 --alpha 2 --moving-only
    python -m benchmarks.bench_deep --n-grains 20000 --alpha 2 --scan   # back edge: bc x margin

``--scan``: the growing run once, then the moving window for every back-edge boundary
condition and margin (self-check off), each with its peak deviation from the growing run.

``--defaults``: the growing run once, then the moving window with the linear cone's two
constants that the wake cone has other values of (``LONG_WAVE_LEAD`` 8 against the wake cone's
lead 0, ``LINEAR_FIRST_LAG`` 2 against its first lag 1): each run's peak deviation from the
growing run and from the defaults' run, its grain-matvecs against the defaults', its largest
window, the cone check's worst gap and the lag ratio at the end.

    python -m benchmarks.bench_deep --n-grains 20000 --alpha 1.5 --defaults
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import resource
import time

import numpy as np

from granular_column import Column
from granular_column.models import theory
from granular_column.scenes.deep import peak_deviation, track_peaks
from granular_column.errors import MovingWindowError
from granular_column.solvers.exact import BACK_BCS


def scan(column, times):
    """The reflected error of each boundary condition at the back edge, against the margin."""
    growing = track_peaks(column, times, method_options={"window": True})
    print(f"growing: {growing.wall_time:.2f} s\n")
    print("| back_bc | back_margin | max peak deviation | window max | wall (s) |")
    print("|---|---:|---:|---:|---:|")
    for bc in BACK_BCS:
        for margin in (0.25, 0.5, 1.0, 2.0, 4.0, 8.0):
            options = {"back_bc": bc, "back_margin": margin, "check_fraction": 0}
            try:
                run = track_peaks(column, times, method_options=options)
            except MovingWindowError as error:
                print(f"| {bc} | {margin:g} | failed: {str(error)[:60]}... | | |", flush=True)
                continue
            deviation = peak_deviation(run.track, growing.track)
            window = run.self_check["window_max"]
            print(f"| {bc} | {margin:g} | {deviation:.2e} | {window} | {run.wall_time:.2f} |", flush=True)


def defaults(column, times, record):
    """The linear cone's lead and first lag at the wake cone's values (module docstring)."""
    from granular_column.solvers.window import linear_cone

    growing = track_peaks(column, times, method_options={"window": True})
    print("| lead | first lag | deviation (growing) | deviation (defaults) | grain-matvecs | window max "
          "| cone gap | lag ratio at end |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    kept = linear_cone.LONG_WAVE_LEAD, linear_cone.LINEAR_FIRST_LAG
    base = None
    try:
        for lead, lag in ((8.0, 2.0), (0.0, 2.0), (8.0, 1.0)):
            linear_cone.LONG_WAVE_LEAD, linear_cone.LINEAR_FIRST_LAG = lead, lag
            run = track_peaks(column, times)
            base = base or run
            check, work = run.self_check, run.work["grain_matvecs"] / base.work["grain_matvecs"]
            cells = (peak_deviation(run.track, growing.track), peak_deviation(run.track, base.track))
            gap, ratio = check["cone_worst_gap"], check["lag_ratio"]
            print(
                f"| {lead:g} | {lag:g} | {cells[0]:.2e} | {cells[1]:.2e} | {work:.4f} | "
                f"{check['window_max']} | {gap:.1f} | {ratio:.3f} |",
                flush=True,
            )
            key = f"defaults/alpha={column.alpha:g}/lead={lead:g}/lag={lag:g}"
            record.value(f"{key}/deviation", cells[0])
            record.value(f"{key}/grain_matvecs", run.work["grain_matvecs"])
            record.value(f"{key}/lag_ratio", check["lag_ratio"])
    finally:
        linear_cone.LONG_WAVE_LEAD, linear_cone.LINEAR_FIRST_LAG = kept


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--n-grains", type=int, default=100_000)
    parser.add_argument("--alpha", type=float, default=2.0)
    parser.add_argument("--depth", type=float, default=0.9, help="last front depth, a fraction of N")
    parser.add_argument("--interval", type=float, default=10.0)
    parser.add_argument("--moving-only", action="store_true", help="skip the growing-window run")
    parser.add_argument("--repeats", type=int, default=3, help="moving runs (median) when under 10 s")
    parser.add_argument("--scan", action="store_true", help="deviation for each back_bc and back_margin")
    parser.add_argument("--defaults", action="store_true", help="the linear cone's lead and first lag")
    args = parser.parse_args()
    record = _common.start("deep", args)

    column = Column(args.alpha, args.n_grains)
    depth = args.depth * args.n_grains
    t_end = float(theory.front_arrival_time(depth, args.alpha))
    times = np.arange(args.interval, t_end + 1e-9, args.interval)
    warm = np.arange(10.0, float(theory.front_arrival_time(1000, args.alpha)), 10.0)
    track_peaks(Column(args.alpha, 2000), warm)  # compile the kernels
    print(
        f"Deep decay task: alpha={args.alpha:g}, N={args.n_grains}, {len(times)} outputs every "
        f"{args.interval:g} to t={times[-1]:g} (front at {depth:.0f})"
    )
    if args.scan:
        scan(column, times)
        return
    if args.defaults:
        defaults(column, times, record)
        _common.finish(record, args)
        return
    cpu0 = time.process_time()
    timing = _common.time_calls(lambda: track_peaks(column, times), args.repeats, single_run_above_s=10.0)
    cpu_moving = (time.process_time() - cpu0) / timing.runs
    moving = timing.result
    check = moving.self_check
    print(
        f"moving:  {timing.median:8.2f} s (median of {timing.runs}; {cpu_moving:.2f} s of CPU a run), "
        f"window max {check['window_max']} grains, "
        f"at the end {check['window_at_end']} (grains {check['first_grain_at_end'] + 1}..), "
        f"grain-matvecs {moving.work['grain_matvecs']:.3e}, degree max {moving.work['degree_max']}"
    )
    gap = "none" if check["cone_worst_gap"] is None else format(check["cone_worst_gap"], ".1f")
    print(
        f"         self-check: rerun with twice the trail from t={check['check_from_t']}: peak deviation "
        f"{check['check_max_dev']:.2e} (tol {check['check_tol']:g}); "
        f"cone gap {gap} grains"
    )
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"         peak memory (max RSS) so far {rss:.0f} MB")
    record.time("moving/wall", timing)
    record.time("moving/cpu", cpu_moving)
    record.value("moving/grain_matvecs", moving.work["grain_matvecs"])
    record.value("moving/window_max", check["window_max"])
    record.value("moving/self_check_deviation", check["check_max_dev"])
    record.memory("max_rss", rss)
    if not args.moving_only:
        cpu0 = time.process_time()
        growing = _common.time_calls(lambda: track_peaks(column, times, method_options={"window": True}), 1)
        cpu_growing = time.process_time() - cpu0
        print(
            f"growing: {growing.median:8.2f} s (one run; {cpu_growing:.2f} s of CPU), "
            f"grain-matvecs {growing.result.work['grain_matvecs']:.3e}, "
            f"degree max {growing.result.work['degree_max']}"
        )
        deviation = peak_deviation(moving.track, growing.result.track)
        print(f"CPU-time ratio growing/moving = {cpu_growing / cpu_moving:.1f}")
        print(
            f"speedup moving/growing = {growing.median / timing.median:.1f}x, "
            f"max peak deviation = {deviation:.2e}"
        )
        record.time("growing/wall", growing)
        record.time("growing/cpu", cpu_growing)
        record.value("growing/grain_matvecs", growing.result.work["grain_matvecs"])
        record.value("moving/peak_deviation_from_growing", deviation)
    _common.finish(record, args)


if __name__ == "__main__":
    main()
