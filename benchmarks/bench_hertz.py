"""Benchmark the nonlinear (Hertz) column: kernel cost, step bounds, orders, energy, solitary waves.

Tables (markdown), by name (``--tables``):

- ``cost``: alpha = 3/2, N = 10^4, outputs every 10 time units until a linear front would reach
   depth 9000 (theory.front_arrival_time(9000, 1.5)), active window on, every method at 0.9
   times its stable dt (dop853: rtol = 1e-8, to t = 200 only); wall time (median of 3 after a warm-up), grain
   steps, ns per grain-step (dop853: per grain and right-hand side), error against rkn4 at
   1/8 of its bound; then verlet on the same task for the HertzColumn and the linear Column
   (the ratio is the robust number on a busy machine), and each kernel alone on the full column;
- ``bounds``: omega_bound and stable_dt of each method against epsilon (N = 10^4);
- ``orders``: least-squares slope of the error against dt over nine steps 2^(-k/2) x bound,
   k = 4..12 (gear5: k = 0..8), N = 200, t = 10..40, against dop853 at rtol = 1e-13, over
   the errors above 1e-10;
- ``energy``: max |E/E_0 - 1| over t <= 4000 (N = 100, 40 wall reflections) at half the bound,
   first and second half;
- ``nesterenko``: the uncompressed chain's solitary wave speed against its peak velocity;
- ``verlet`` (part of ``cost``, or alone): verlet on the cost task, HertzColumn against the
  linear Column;
- ``window-speedup`` and ``deep-run`` (below).

Pinned to one core; each run appends a record (benchmarks/results/hertz/).

    python -m benchmarks.bench_hertz [--quick] [--tables cost,bounds,orders,energy,nesterenko]
    python -m benchmarks.bench_hertz --tables window-speedup [--n-grains N] [--epsilon E]
    python -m benchmarks.bench_hertz --tables deep-run [--n-grains N] [--epsilon E]

``deep-run``: one run at the deep nonlinear scene's settings and tolerance (config.yaml's
nonlinear_deep with the nonlinear block's method, dt_fraction, pulse_steps and peak_tol: the
moving window with window_step, without a shadow: solvers.step_check.checked_options), N = 10^6,
epsilon = 100, front to 0.9 N, then its step check by both routes of solvers.step_check (their
companions under the shadow's cut rule), one after the other on the same run: ``step_check``
the doubling route (the run again at dt / 2 and 2 pulse_steps, the check before issue 30's
section 5), ``coarse_check`` the scene's (Richardson against 1.11 dt, its order checked at
dt / 2 on the first tenth of the outputs); prints the wall times.

``window-speedup``: the moving window (window="moving", its self-check included) against
the growing window (which keeps every grain behind the pulse: the scene's run), N = 10^5,
alpha = 3/2, epsilon = 100, rkn4 at the scene's step (0.9 stable_dt), the peaks every 10 time
units until the linear front reaches 0.9 N; the moving window's median of 5 (and its ns per
computed grain-step) for rkn4 and verlet, the growing window once (rkn4), after a warm-up.
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

from functools import partial

import numpy as np

from granular_column import Column, HertzColumn, simulate, stable_dt
from granular_column.models import theory
from granular_column.solvers.steppers import STEPPER_VARIANTS

STEPPERS = STEPPER_VARIANTS
EPSILONS = [1e-2, 1.0, 1e2, 1e3]


def label(method, options):
    return method + "".join(f" {v}" for v in options.values())


def timed(column, times, method, options, repeats=3):
    timing = _common.timed(column, times, method, options, repeats)
    return timing.result, timing.median, timing


def cost_table(record, quick):
    n = 10_000
    t_end = 200.0 if quick else float(theory.front_arrival_time(9000, 1.5))
    times = np.arange(10.0, t_end + 1e-9, 10.0)
    print(f"## Cost: alpha=1.5, N={n}, {len(times)} outputs to t={times[-1]:g}, active window\n")
    print("| epsilon | method | dt | wall (s) | grain-steps | ns/grain-step | final window | error |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    for eps in EPSILONS[1:] if quick else EPSILONS:
        column = HertzColumn(1.5, n, eps)
        ref = simulate(column, times, "rkn4", dt=stable_dt(column, "rkn4") / 8)
        scale = np.abs(ref.w).max()
        cases = [(m, {**o, "dt": 0.9 * stable_dt(column, m, **o)}) for m, o in STEPPERS]
        cases.append(("dop853", {"rtol": 1e-8, "atol": 1e-12}))
        for method, options in cases:
            # dop853 takes ~200 s for the whole run: it runs the first 20 outputs (to t = 200)
            run_times = times[:20] if method == "dop853" else times
            result, wall, timing = timed(column, run_times, method, options, 1 if method == "dop853" else 3)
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
            key = f"cost/eps={eps:g}/{label(method, {k: v for k, v in options.items() if k == 'corrector'})}"
            record.time(f"{key}/wall", timing)
            record.time(f"{key}/ns_per_grain_step", np.array(timing.walls) / work * 1e9, "ns")
            record.value(f"{key}/grain_steps", work)
            record.value(f"{key}/error", error)
    verlet_table(record, quick)


def verlet_table(record, quick):
    """Verlet on the cost task for the HertzColumn and the linear Column (their ratio is the
    robust number on a busy machine), windowed and as a kernel alone on the full column."""
    n = 10_000
    t_end = 200.0 if quick else float(theory.front_arrival_time(9000, 1.5))
    times = np.arange(10.0, t_end + 1e-9, 10.0)
    print("| column | verlet, windowed task (ns/grain-step) | kernel alone, full column (ns/grain-step) |")
    print("|---|---:|---:|")
    for column in (HertzColumn(1.5, n, 1.0), Column(1.5, n)):
        dt = 0.9 * stable_dt(column, "verlet")
        result, wall, timing = timed(column, times, "verlet", {"dt": dt})
        windowed = wall / result.work["grain_steps"] * 1e9
        record.time(
            f"verlet/{type(column).__name__}/windowed", np.array(timing.walls) / wall * windowed, "ns"
        )
        _, wall, timing = timed(column, times[-1:], "verlet", {"dt": dt, "window": False})
        alone = wall / (n * int(np.ceil(times[-1] / dt * (1 - 1e-12)))) * 1e9
        record.time(
            f"verlet/{type(column).__name__}/kernel_alone", np.array(timing.walls) / wall * alone, "ns"
        )
        print(f"| {type(column).__name__} | {windowed:.3f} | {alone:.3f} |", flush=True)
    print()


def bounds_table(record):
    print("## Step bounds (N = 10^4, energy of the kick x 1.05)\n")
    print(
        "| epsilon | d_max(1) | max_n d_max | omega_bound | "
        + " | ".join(label(m, o) for m, o in STEPPERS)
        + " |"
    )
    print("|---:|---:|---:|---:|" + "---:|" * len(STEPPERS))
    for eps in [1e-3, *EPSILONS]:
        column = HertzColumn(1.5, 10_000, eps)
        d = column.max_overlap(0.525)
        bounds = [stable_dt(column, m, **o) for m, o in STEPPERS]
        dts = [f"{dt:.4f}" for dt in bounds]
        for (m, o), dt in zip(STEPPERS, bounds, strict=True):
            record.value(f"bounds/eps={eps:g}/{label(m, o)}/stable_dt", dt)
        print(
            f"| {eps:g} | {d[0]:.4g} | {d.max():.4g} | {column.omega_bound(0.525):.4f} | "
            + " | ".join(dts)
            + " |"
        )
    print()


def orders_table(record):
    print("## Measured orders (N = 200, t = 10..40, dt = 2^(-k/2) x bound, k = 4..12, gear5 k = 0..8)\n")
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
            record.value(f"orders/eps={column.epsilon:g}/{label(method, options)}/slope", slope)
        print(f"| {label(method, options)} | " + " | ".join(cells) + " |", flush=True)
    opened = [int((c.overlap(r.w) < 0).sum(axis=1).max()) for c, r in zip(columns, refs, strict=True)]
    print(f"\nopen contacts at the outputs (max): {dict(zip(EPSILONS, opened, strict=True))}\n")


def energy_table(record):
    print("## Energy error |E/E_0 - 1| (N = 100, t <= 4000, dt = half the bound)\n")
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
            record.value(f"energy/eps={eps:g}/{label(method, options)}/max_error", [first, second])
    print()


def nesterenko_table(record):
    print("## Solitary wave without gravity (N = 150, speed between grains 50 and 120)\n")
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
        record.value(f"nesterenko/alpha={alpha:g}/exponent", exponent)
        print(f"| {alpha:g} | fit | | exponent {exponent:.4f} (theory {(alpha - 1) / (alpha + 1):.4f}) | |")
    print()


def window_speedup(record, n, epsilon):
    from granular_column.measure.observers import PeakTrack
    from granular_column.solvers.run import observe

    column = HertzColumn(1.5, n, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)

    def peaks(method, dt, window):  # a new observer for each run
        return observe(column, times, [PeakTrack(times)], method, dt=dt, window=window)

    for method in ("rkn4", "verlet"):
        dt = 0.9 * stable_dt(column, method)
        observe(column, times[:2], [PeakTrack(times[:2])], method, dt=dt)  # warm-up: load the kernels
        observe(column, times[:2], [PeakTrack(times[:2])], method, dt=dt, window="moving")
        # the moving window: the median of 5 (a burst of a shared machine's load moves it less
        # than one of 3); the growing window, far slower: once, rkn4 only
        timing = _common.time_calls(partial(peaks, method, dt, "moving"), 5)
        moving, wall = timing.result, timing.median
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
        record.time(f"window-speedup/{method}/moving/wall", timing)
        record.time(
            f"window-speedup/{method}/moving/ns_per_grain_step", np.array(timing.walls) / steps * 1e9, "ns"
        )
        record.value(f"window-speedup/{method}/moving/grain_steps", steps)
        if method != "rkn4":
            continue
        grown = _common.time_calls(partial(peaks, method, dt, True), 1)
        growing = grown.result
        record.time(f"window-speedup/{method}/growing/wall", grown)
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
        record.value(f"window-speedup/{method}/moving/peak_deviation", deviation)


def deep_run(record, n, epsilon):
    """One run of the deep nonlinear scene at its tolerance (config.yaml's ``nonlinear_deep``
    completed from ``nonlinear``, scenes.nonlinear_deep.deep_scene: method, dt_fraction,
    options with the moving window and window_step, that epsilon's own options from
    epsilon_options, peak_tol), the front to 0.9 N, and its step check by both routes of
    solvers.step_check (scenes.track_check.check_step): "coarse" (Richardson against 1.11 dt,
    the scene's) and "doubling" (the run again at dt / 2, the check before it), timed one
    after the other on the same run."""
    import yaml

    from granular_column.measure.observers import PeakTrack
    from granular_column.scenes.nonlinear import scene_step
    from granular_column.scenes.nonlinear_deep import deep_scene, run_options
    from granular_column.scenes.track_check import check_step
    from granular_column.solvers.run import observe
    from granular_column.solvers.step_check import checked_options

    config = yaml.safe_load(_common.CONFIG.read_text())
    scene = deep_scene(config)
    method, peak_tol = scene["method"], scene["peak_tol"]
    options = checked_options(run_options(scene, epsilon))  # the scene's: its companions check the cuts
    column = HertzColumn(scene["alpha"], n, epsilon)
    dt = scene_step({**scene, "n_grains": n}, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, scene["alpha"])), 10.0)
    observe(column, times[:2], [PeakTrack(times[:2])], method, dt=dt, **options)  # warm-up
    # the scene stops there (a solitary wave at eps >= 1e4 outruns the linear front)
    timing = _common.time_calls(
        lambda: observe(column, times, [PeakTrack(times, 0.9 * n)], method, dt=dt, **options), 1
    )
    run = timing.result
    record.time("deep-run/run/wall", timing)
    record.value("deep-run/run/grain_steps", run.work["grain_steps"])
    record.value("deep-run/run/steps", run.work["steps"])
    work, window = run.work, run.self_check
    print(
        f"{method} {options}: N={n}, epsilon={epsilon:g}, {len(times)} outputs to t={times[-1]:g}, "
        f"dt={dt:.4g}: "
        f"run {run.wall_time:.1f} s ({work['steps']} steps, the shortest {work['dt_min']:.4g}, "
        f"{work['grain_steps']:.3e} grain-steps, window up to {window['window_max']} grains, "
        f"{window['check_outputs']} outputs self-checked: the step check's companions check the cuts)",
        flush=True,
    )
    for route, name in (("doubling", "step_check"), ("coarse", "coarse_check")):
        check = _common.time_calls(
            lambda route=route, track=run.results[0]: check_step(
                column, track, method, peak_tol, route=route, dt=dt, **options
            ),
            1,
        )
        record.time(f"deep-run/{name}/wall", check)
        record.value(f"deep-run/{name}/deviation", check.result.estimate)
        print(
            f"  step check ({check.result.route}, companion at {check.result.ratio:.4g} dt, order "
            f"{check.result.order}, fallback: {check.result.fallback}): {check.median:.1f} s, "
            f"estimate {check.result.estimate:.2g} "
            f"(peak_tol {peak_tol:g}); run with its check: {run.wall_time + check.median:.1f} s, "
            f"check / run {check.median / run.wall_time:.2f}",
            flush=True,
        )


TABLES = {
    "cost": lambda record, args: cost_table(record, args.quick),
    "verlet": lambda record, args: verlet_table(record, args.quick),
    "bounds": lambda record, args: bounds_table(record),
    "orders": lambda record, args: orders_table(record),
    "energy": lambda record, args: energy_table(record),
    "nesterenko": lambda record, args: nesterenko_table(record),
    "window-speedup": lambda record, args: window_speedup(record, args.n_grains or 100_000, args.epsilon),
    "deep-run": lambda record, args: deep_run(record, args.n_grains or 1_000_000, args.epsilon),
}


def main():
    parser = _common.parser(__doc__)
    parser.add_argument(
        "--tables", default="cost,bounds,orders,energy,nesterenko", help=f"of {', '.join(TABLES)}"
    )
    parser.add_argument("--n-grains", type=int, default=None, help="window-speedup: 10^5; deep-run: 10^6")
    parser.add_argument("--epsilon", type=float, default=100.0, help="window-speedup, deep-run: the kick")
    parser.add_argument("--quick", action="store_true", help="cost and verlet tables to t = 200 only")
    args = parser.parse_args()
    tables = args.tables.split(",")
    unknown = sorted(set(tables) - set(TABLES))
    if unknown:
        parser.error(f"unknown tables {unknown}; known: {', '.join(TABLES)}")
    record = _common.start("hertz", args)
    for name in tables:
        TABLES[name](record, args)
    _common.finish(record, args)


if __name__ == "__main__":
    main()
