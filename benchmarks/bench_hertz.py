"""Benchmark the nonlinear (Hertz) column: kernel cost, step bounds, orders, energy, solitary waves.

Tables (markdown):
1. cost: alpha = 3/2, N = 10^4, outputs every 10 time units until a linear front would reach
   depth 9000 (theory.front_arrival_time(9000, 1.5)), active window on, every method at 0.9
   times its stable dt (dop853: rtol = 1e-8, to t = 200 only); wall time (median of 3 after a warm-up), grain
   steps, ns per grain-step (dop853: per grain and right-hand side), error against rkn4 at
   1/8 of its bound; then verlet on the same task for the HertzColumn and the linear Column
   (the ratio is the robust number on a busy machine), and each kernel alone on the full column;
2. step bounds: omega_bound and stable_dt of each method against epsilon (N = 10^4);
3. orders: least-squares slope of the error against dt over nine steps 2^(-k/2) x bound,
   k = 4..12 (gear5: k = 0..8), N = 200, t = 10..40, against dop853 at rtol = 1e-13, over
   the errors above 1e-10;
4. energy: max |E/E_0 - 1| over t <= 4000 (N = 100, 40 wall reflections) at half the bound,
   first and second half;
5. Nesterenko: the uncompressed chain's solitary wave speed against its peak velocity;
6. (part of 1, or alone) verlet on the cost task, HertzColumn against the linear Column.
Everything is pinned to one core.

    python benchmarks/bench_hertz.py [--quick] [--tables 1,2,3,4,5]   # --tables 6: verlet only
    python benchmarks/bench_hertz.py --window-speedup [--n-grains N] [--epsilon E]
    python benchmarks/bench_hertz.py --deep-run [--n-grains N] [--epsilon E]
    python benchmarks/bench_hertz.py --step-control   # pulse_steps 0, 8, 12, 16 at eps = 1e3 .. 1e5

``--deep-run``: one run at the deep nonlinear scene's settings and tolerance (config.yaml's
nonlinear_deep with the nonlinear block's method, dt_fraction, pulse_steps and peak_tol: the
moving window with window_step), N = 10^6, epsilon = 100, front to 0.9 N, then its step check
(the run again at dt / 2 and 2 pulse_steps); prints both wall times.

``--window-speedup``: the moving window (window="moving", its self-check included) against
the growing window (which keeps every grain behind the pulse: the scene's run), N = 10^5,
alpha = 3/2, epsilon = 100, rkn4 at the scene's step (0.9 stable_dt), the peaks every 10 time
units until the linear front reaches 0.9 N; the moving window's median of 5 (and its ns per
computed grain-step) for rkn4 and verlet, the growing window once (rkn4), after a warm-up.
"""

import os

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import statistics  # noqa: E402

import numpy as np  # noqa: E402

from granular_column import Column, HertzColumn, simulate, stable_dt  # noqa: E402
from granular_column.models import theory  # noqa: E402
from granular_column.solvers.steppers import STEPPER_VARIANTS  # noqa: E402

STEPPERS = STEPPER_VARIANTS
EPSILONS = [1e-2, 1.0, 1e2, 1e3]


def label(method, options):
    return method + "".join(f" {v}" for v in options.values())


def timed(column, times, method, options, repeats=3):
    simulate(column, times[:1], method, **options)  # warm-up: compile or load the kernels
    runs = [simulate(column, times, method, **options) for _ in range(repeats)]
    return runs[-1], statistics.median(r.wall_time for r in runs)


def cost_table(quick):
    n = 10_000
    t_end = 200.0 if quick else float(theory.front_arrival_time(9000, 1.5))
    times = np.arange(10.0, t_end + 1e-9, 10.0)
    print(f"## 1. Cost: alpha=1.5, N={n}, {len(times)} outputs to t={times[-1]:g}, active window\n")
    print("| epsilon | method | dt | wall (s) | grain-steps | ns/grain-step | final window | error |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    rows = []
    for eps in EPSILONS[1:] if quick else EPSILONS:
        column = HertzColumn(1.5, n, eps)
        ref = simulate(column, times, "rkn4", dt=stable_dt(column, "rkn4") / 8)
        scale = np.abs(ref.w).max()
        cases = [(m, {**o, "dt": 0.9 * stable_dt(column, m, **o)}) for m, o in STEPPERS]
        cases.append(("dop853", {"rtol": 1e-8, "atol": 1e-12}))
        for method, options in cases:
            # dop853 takes ~200 s for the whole run: it runs the first 20 outputs (to t = 200)
            run_times = times[:20] if method == "dop853" else times
            result, wall = timed(column, run_times, method, options, repeats=1 if method == "dop853" else 3)
            work = result.work.get("grain_steps") or result.work["grain_matvecs"]
            error = np.abs(result.w - ref.w[: len(run_times)]).max() / scale
            if method == "dop853":
                rhs_rate = result.work["rhs_evaluations"] / run_times[-1]
                print(f"<!-- dop853: {rhs_rate:.0f} right-hand sides per time unit -->")
            dt = options.get("dt")
            print(
                f"| {eps:g} | {label(method, {k: v for k, v in options.items() if k == 'corrector'})} | "
                f"{f'{dt:.4f}' if dt else 'rtol=1e-8'} | {wall:.3f} | {work:.3e} | {wall / work * 1e9:.2f} | "
                f"{result.active[-1]} | {error:.1e} |",
                flush=True,
            )
            rows.append((eps, method, options, wall, work))
    verlet_table(quick)
    return rows


def verlet_table(quick):
    """Verlet on the cost task for the HertzColumn and the linear Column (their ratio is the
    robust number on a busy machine), windowed and as a kernel alone on the full column."""
    n = 10_000
    t_end = 200.0 if quick else float(theory.front_arrival_time(9000, 1.5))
    times = np.arange(10.0, t_end + 1e-9, 10.0)
    print("| column | verlet, windowed task (ns/grain-step) | kernel alone, full column (ns/grain-step) |")
    print("|---|---:|---:|")
    for column in (HertzColumn(1.5, n, 1.0), Column(1.5, n)):
        dt = 0.9 * stable_dt(column, "verlet")
        result, wall = timed(column, times, "verlet", {"dt": dt})
        windowed = wall / result.work["grain_steps"] * 1e9
        _, wall = timed(column, times[-1:], "verlet", {"dt": dt, "window": False})
        alone = wall / (n * int(np.ceil(times[-1] / dt * (1 - 1e-12)))) * 1e9
        print(f"| {type(column).__name__} | {windowed:.3f} | {alone:.3f} |", flush=True)
    print()


def bounds_table():
    print("## 2. Step bounds (N = 10^4, energy of the kick x 1.05)\n")
    print(
        "| epsilon | d_max(1) | max_n d_max | omega_bound | "
        + " | ".join(label(m, o) for m, o in STEPPERS)
        + " |"
    )
    print("|---:|---:|---:|---:|" + "---:|" * len(STEPPERS))
    for eps in [1e-3, *EPSILONS]:
        column = HertzColumn(1.5, 10_000, eps)
        d = column.max_overlap(0.525)
        dts = [f"{stable_dt(column, m, **o):.4f}" for m, o in STEPPERS]
        print(
            f"| {eps:g} | {d[0]:.4g} | {d.max():.4g} | {column.omega_bound(0.525):.4f} | "
            + " | ".join(dts)
            + " |"
        )
    print()


def orders_table():
    print("## 3. Measured orders (N = 200, t = 10..40, dt = 2^(-k/2) x bound, k = 4..12, gear5 k = 0..8)\n")
    print("| method | " + " | ".join(f"eps={e:g}" for e in EPSILONS) + " |")
    print("|---|" + "---:|" * len(EPSILONS))
    times = np.array([10.0, 20.0, 30.0, 40.0])
    columns = [HertzColumn(1.5, 200, eps) for eps in EPSILONS]
    refs = [simulate(c, times, "dop853", rtol=1e-13, atol=1e-15) for c in columns]
    for method, options in STEPPERS:
        # gear5's error is ~1e-9 at its bound: finer steps sink into the reference's error
        fractions = 2.0 ** (-np.arange(0, 9) / 2 if method == "gear5" else -np.arange(4, 13) / 2)
        cells = []
        for column, ref in zip(columns, refs, strict=True):
            dts = stable_dt(column, method, **options) * fractions
            errors = (
                np.array(
                    [np.abs(simulate(column, times, method, dt=dt, **options).w - ref.w).max() for dt in dts]
                )
                / np.abs(ref.w).max()
            )
            keep = errors > 1e-10  # well above the reference's accuracy
            slope = np.polyfit(np.log(dts[keep]), np.log(errors[keep]), 1)[0] if keep.sum() >= 3 else np.nan
            cells.append(f"{slope:.2f} ({keep.sum()} dt)")
        print(f"| {label(method, options)} | " + " | ".join(cells) + " |", flush=True)
    opened = [int((c.overlap(r.w) < 0).sum(axis=1).max()) for c, r in zip(columns, refs, strict=True)]
    print(f"\nopen contacts at the outputs (max): {dict(zip(EPSILONS, opened, strict=True))}\n")


def energy_table():
    print("## 4. Energy error |E/E_0 - 1| (N = 100, t <= 4000, dt = half the bound)\n")
    print("| epsilon | method | max, first half | max, second half |")
    print("|---:|---|---:|---:|")
    times = np.arange(10.0, 4001.0, 10.0)
    for eps in EPSILONS:
        column = HertzColumn(1.5, 100, eps)
        for method, options in STEPPERS:
            result = simulate(column, times, method, dt=0.5 * stable_dt(column, method, **options), **options)
            deviation = np.abs(column.energy(result.w, result.v) / 0.5 - 1)
            first, second = deviation[:200].max(), deviation[200:].max()
            print(f"| {eps:g} | {label(method, options)} | {first:.2e} | {second:.2e} |")
    print()


def nesterenko_table():
    print("## 5. Solitary wave without gravity (N = 150, speed between grains 50 and 120)\n")
    print("| alpha | epsilon | peak velocity | speed | width (contacts > 1e-3 of peak) |")
    print("|---:|---:|---:|---:|---:|")
    for alpha in (1.5, 2.0):
        rows = []
        for eps in (0.1, 1.0, 10.0):
            column = HertzColumn(alpha, 150, eps, gravity=False)
            spacing = 0.05
            times = np.arange(spacing, 250.0 / (eps * 0.68) ** ((alpha - 1) / (alpha + 1)), spacing)
            result = simulate(column, times, "rkn4", dt=min(0.25 * stable_dt(column, "rkn4"), spacing))
            u = eps * result.v
            peaks = []
            for grain in (50, 120):
                i = int(np.argmax(u[:, grain]))
                y0, y1, y2 = u[i - 1 : i + 2, grain]
                peaks.append((times[i] + 0.5 * spacing * (y0 - y2) / (y0 - 2 * y1 + y2), y1))
            (t_a, v_a), (t_b, v_b) = peaks
            x = column.overlap(result.w[(times > t_a) & (times < t_b)])
            width = np.median(np.sum(x > 1e-3 * x.max(axis=1, keepdims=True), axis=1))
            rows.append((0.5 * (v_a + v_b), 70.0 / (t_b - t_a)))
            print(f"| {alpha:g} | {eps:g} | {rows[-1][0]:.4f} | {rows[-1][1]:.4f} | {width:g} |")
        exponent = np.polyfit(*np.log(np.array(rows)).T, 1)[0]
        print(f"| {alpha:g} | fit | | exponent {exponent:.4f} (theory {(alpha - 1) / (alpha + 1):.4f}) | |")
    print()


def window_speedup(n, epsilon):
    from granular_column.measure.observers import PeakTrack
    from granular_column.solvers.base import observe

    column = HertzColumn(1.5, n, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    for method in ("rkn4", "verlet"):
        dt = 0.9 * stable_dt(column, method)
        observe(column, times[:2], [PeakTrack(times[:2])], method, dt=dt)  # warm-up: load the kernels
        observe(column, times[:2], [PeakTrack(times[:2])], method, dt=dt, window="moving")
        # the moving window (about a second a run): the median of 5, which a burst of the shared
        # machine's load moves less than one of 3; the growing window (~25 s for rkn4): once, rkn4 only
        movings = [
            observe(column, times, [PeakTrack(times)], method, dt=dt, window="moving") for _ in range(5)
        ]
        moving = movings[0]
        wall = statistics.median(r.wall_time for r in movings)
        steps = moving.work["grain_steps"]
        check = moving.self_check
        print(
            f"{method}: N={n}, epsilon={epsilon:g}, {len(times)} outputs to t={times[-1]:g}, dt={dt:.4g}: "
            f"moving {wall:.2f} s (median of 5), {steps:.3e} grain-steps (self-check and its shadow "
            f"included), {wall / steps * 1e9:.2f} ns per computed grain-step; window at the end "
            f"{check['window_at_end']} grains from grain {check['first_grain_at_end'] + 1}, self-check "
            f"{check['check_max_dev']:.2g}",
            flush=True,
        )
        if method != "rkn4":
            continue
        growing = observe(column, times, [PeakTrack(times)], method, dt=dt, window=True)
        full, track = (r.results[0].to_numpy()[:, 1:] for r in (growing, moving))
        deviation = float(np.max(np.abs(track - full) / np.abs(full)))
        print(
            f"{method}: growing {growing.wall_time:.2f} s ({growing.work['grain_steps']:.3e} grain-steps, "
            f"{growing.wall_time / growing.work['grain_steps'] * 1e9:.2f} ns per grain-step); "
            f"grain-steps growing/moving = {growing.work['grain_steps'] / steps:.1f}"
        )
        print(
            f"speedup windowed/full = {growing.wall_time / wall:.1f}x, max peak deviation = {deviation:.2g}",
            flush=True,
        )


def deep_run(n, epsilon):
    """One run of the deep nonlinear scene at its tolerance (config.yaml's ``nonlinear_deep``
    completed from ``nonlinear``, scenes.nonlinear_deep.deep_scene: method, dt_fraction,
    options with the moving window and window_step, that epsilon's own options from
    epsilon_options, peak_tol), the front to 0.9 N, and its step check (the run again at
    dt / 2, scenes.nonlinear.check_step)."""
    import time

    import yaml

    from granular_column.measure.observers import PeakTrack
    from granular_column.scenes.nonlinear import check_step, scene_step
    from granular_column.scenes.nonlinear_deep import deep_scene, run_options
    from granular_column.solvers.base import observe

    config = yaml.safe_load(open(os.path.join(os.path.dirname(__file__), "..", "config.yaml")))
    scene = deep_scene(config)
    method, options, peak_tol = scene["method"], run_options(scene, epsilon), scene["peak_tol"]
    column = HertzColumn(scene["alpha"], n, epsilon)
    dt = scene_step({**scene, "n_grains": n}, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, scene["alpha"])), 10.0)
    observe(column, times[:2], [PeakTrack(times[:2])], method, dt=dt, **options)  # warm-up
    # the scene stops there (a solitary wave at eps >= 1e4 outruns the linear front)
    run = observe(column, times, [PeakTrack(times, 0.9 * n)], method, dt=dt, **options)
    start = time.perf_counter()
    deviation = check_step(column, run.results[0], None, method, peak_tol, dt=dt, **options)
    check_s = time.perf_counter() - start
    work, window = run.work, run.self_check
    print(
        f"{method} {options}: N={n}, epsilon={epsilon:g}, {len(times)} outputs to t={times[-1]:g}, "
        f"dt={dt:.4g}: "
        f"run {run.wall_time:.1f} s ({work['steps']} steps, the shortest {work['dt_min']:.4g}, "
        f"{work['grain_steps']:.3e} grain-steps, window up to {window['window_max']} grains, "
        f"self-check {window['check_max_dev']:.2g}); step check {check_s:.1f} s, deviation "
        f"{deviation:.2g} (peak_tol {peak_tol:g}); run with its step check: {run.wall_time + check_s:.1f} s",
        flush=True,
    )


def step_control_table():
    """The peak track's largest relative error against dt/10 (and 10 K) for the step that
    follows the pulse (solvers.step_control), rkn4 at 0.9 stable_dt, N = 3000, to depth 2000."""
    from granular_column.measure.observers import PeakTrack
    from granular_column.solvers.base import observe

    print("## Step control: rkn4 at 0.9 stable_dt, N=3000, peaks to depth 2000, error against dt/10\n")
    print("| epsilon | pulse_steps | steps | error |")
    print("|---:|---:|---:|---:|")
    for eps in (1e3, 1e4, 1e5):
        column = HertzColumn(1.5, 3000, eps)
        dt = 0.9 * stable_dt(column, "rkn4")
        times = np.arange(10.0, float(theory.front_arrival_time(2000, 1.5)), 10.0)
        for k in (0, 8, 12, 16):
            runs = [
                observe(column, times, [PeakTrack(times)], "rkn4", dt=dt / f, pulse_steps=k * f)
                for f in (1, 10)
            ]
            run, fine = (r.results[0].to_numpy()[:, 1:] for r in runs)
            m = min(len(run), len(fine))
            error = float(np.max(np.abs(run[:m] - fine[:m]) / np.abs(fine[:m])))
            print(f"| {eps:g} | {k} | {runs[0].work['steps']} | {error:.2g} |", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--window-speedup", action="store_true", help="moving against growing window only")
    parser.add_argument("--deep-run", action="store_true", help="one windowed run at the scene's tolerance")
    parser.add_argument("--step-control", action="store_true", help="the step control's error table only")
    parser.add_argument("--n-grains", type=int, default=None, help="the column (10^5; --deep-run: 10^6)")
    parser.add_argument("--epsilon", type=float, default=100.0, help="--window-speedup, --deep-run: the kick")
    parser.add_argument("--quick", action="store_true", help="cost table to t = 200 only")
    parser.add_argument("--tables", default="1,2,3,4,5", help="comma-separated table numbers")
    parser.add_argument("--cpu", type=int, default=None, help="core to pin to (default: the first allowed)")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        cpu = args.cpu if args.cpu is not None else min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
    print(f"# Hertz column benchmark; load average {os.getloadavg()[0]:.2f} at start\n")
    if args.window_speedup:
        window_speedup(args.n_grains or 100_000, args.epsilon)
        return
    if args.deep_run:
        deep_run(args.n_grains or 1_000_000, args.epsilon)
        return
    if args.step_control:
        step_control_table()
        return
    tables = {int(t) for t in args.tables.split(",")}
    if 1 in tables:
        cost_table(args.quick)
    if 6 in tables and 1 not in tables:
        verlet_table(args.quick)
    if 2 in tables:
        bounds_table()
    if 3 in tables:
        orders_table()
    if 4 in tables:
        energy_table()
    if 5 in tables:
        nesterenko_table()
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
