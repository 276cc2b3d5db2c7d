"""The step check's routes (solvers/step_check.py) against the true step error: named tables
(markdown), the nonlinear scene's column (config.yaml ``nonlinear``: alpha, epsilons,
pulse_steps), N = 10^4 (``--n-grains``), the peaks every 10 time units to depth 0.3 N:

- ``reliability``: for each method (rkn4, the scene's; verlet), step (0.9 and 0.45 stable_dt,
  where the coarse step is 1.11 and 2 dt), pulse_steps (the scene's 20, and 8) and epsilon,
  the estimate of the coarse route (Richardson against r dt, its order checked at dt / 2 on
  the first tenth) and of the doubling route (dt / 2), each per quantity (z_w, w_max, z_v,
  v_max) over the true error (against the run at dt / 8 and 8 times the steps per passage);
  the least ratio is what the safety factor must cover; the checks' cost over the run's; the
  coarse route's depth bound over the depth's true error, row by row (what
  ``measure.peaks.tie_jumps`` takes as a peak's distance to a tie), and the rows that took a
  tie's jump;
- ``deep``: the deep scene's runs at N = 10^5 (eps = 1e-3, 1, 100, 1e4), both routes, their
  cost over the run's and the coarse route's tie rows (about 2 min per epsilon on one core);
- ``deep-checks``: the deep scene's runs at its N = 10^6 (``--n-grains``), both routes'
  estimates, the coarse route's tie rows and their largest jump, no true error (about 1.5 min
  per epsilon on one core);
- ``linear``: the coarse route on the linear column (N = 600) against chebyshev, rkn4 and rk4;
- ``embedded``: a lower-order solution carried along (verlet at rkn4's steps), its difference
  to rkn4 over rkn4's true error;
- ``higher-order``: gear5 (3/16, fifth order) at 0.9 of its bound against rkn4's: the wall
  time of the run and its true error.

Pinned to one core; each run appends a record (benchmarks/results/step_check/).

    python -m benchmarks.bench_step_check [--tables reliability,deep,deep-checks,linear,embedded,higher-order]
        [--n-grains N]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import time

import numpy as np
import yaml

from granular_column import HertzColumn, stable_dt
from granular_column.errors import StepTooCoarseError
from granular_column.measure.observers import PeakTrack
from granular_column.measure.peaks import track_deviation
from granular_column.solvers import step_check
from granular_column.solvers.run import observe
from granular_column.solvers.step_control import refined_options
from benchmarks.step_check_cases import ORDER, QUANTITIES, REFINE, Case, depth_cover, scene, tie_rows


def reliability_table(record, n=10_000):
    config = scene()
    print(f"## The step check's estimate over the true error, N={n}, peaks to depth {int(0.3 * n)}\n")
    print(
        "| method | dt / stable | K | epsilon | true (max) | coarse / true (min over z_w, w_max, z_v, v_max) "
        "| order | route | doubling / true (min) | coarse cost | doubling cost | unchecked / true (min) "
        "| depth bound / true (own, running, window, whole run) | tie rows |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|")
    ratios = {"coarse": [], "doubling": []}
    costs = {"coarse": [], "doubling": []}
    covers = []
    for method in ("rkn4", "verlet"):
        Case(method, 0.9, 8, 1.0, n, config["alpha"])  # warm-up: the kernels compile or load
        for fraction in (0.9, 0.45):
            for k in (config["options"]["pulse_steps"], 8):
                for eps in map(float, config["epsilon"]):
                    case = Case(method, fraction, k, eps, n, config["alpha"])
                    true, reference = case.true_error()
                    try:
                        coarse, coarse_cost = case.estimate("coarse")
                        double, double_cost = case.estimate("doubling")
                    except StepTooCoarseError as error:  # lobe ties beyond MAX_TIES
                        print(f"| {method} | {fraction:g} | {k} | {eps:g} | {true.max():.2e} | {error} |")
                        continue
                    # Richardson at the method's order, no order check (what the order check adds)
                    ratio = min(2.0, step_check.STABLE_MARGIN / fraction)
                    coarse_track = case.run(refined_options(case.options, factor=1 / ratio, shadow=False))
                    m = min(len(coarse_track), len(case.track))
                    raw = track_deviation(case.column.alpha)(
                        coarse_track[QUANTITIES].to_numpy()[:m], case.track[QUANTITIES].to_numpy()[:m]
                    )
                    raw = np.nan_to_num(raw, nan=0.0).max(axis=0) / (ratio ** ORDER[method] - 1)
                    # per quantity, where the true error is above rounding
                    seen = true > 1e-12
                    rc = np.array([coarse.by_quantity[q] for q in QUANTITIES])[seen] / true[seen]
                    rd = np.array([double.by_quantity[q] for q in QUANTITIES])[seen] / true[seen]
                    key = f"reliability/{method}/{fraction:g}/K={k}/eps={eps:g}"
                    record.value(f"{key}/true", float(true.max()))
                    record.value(f"{key}/unchecked_ratio", float((raw[seen] / true[seen]).min()))
                    cover = (np.nan,) * 4
                    if coarse.route == "coarse":
                        cover = depth_cover(coarse, case.track, reference, case.column.alpha)
                        covers.append(cover)
                        record.value(f"{key}/depth_cover_own", cover[0])
                        record.value(f"{key}/depth_cover_running", cover[1])
                        record.value(f"{key}/depth_cover_window", cover[2])
                        record.value(f"{key}/depth_cover_whole", cover[3])
                        record.value(f"{key}/tie_rows", len(coarse.ties))
                        ratios["coarse"].extend(rc)
                        costs["coarse"].append(coarse_cost)
                        record.value(f"{key}/coarse_ratio", float(rc.min()) if rc.size else np.nan)
                        record.value(f"{key}/order", coarse.order)
                    ratios["doubling"].extend(rd)
                    costs["doubling"].append(double_cost)
                    record.value(f"{key}/doubling_ratio", float(rd.min()) if rd.size else np.nan)
                    order = "-" if coarse.order is None else f"{coarse.order:.2f}"
                    print(
                        f"| {method} | {fraction:g} | {k} | {eps:g} | {true.max():.2e} | "
                        f"{rc.min() if rc.size else np.nan:.2f} | {order} | {coarse.route} | "
                        f"{rd.min() if rd.size else np.nan:.2f} | {coarse_cost:.2f} | {double_cost:.2f} | "
                        f"{(raw[seen] / true[seen]).min():.2f} | "
                        f"{', '.join(f'{c:.2f}' for c in cover)} | "
                        f"{tie_rows(coarse) if coarse.route == 'coarse' else '-'} |",
                        flush=True,
                    )
    print()
    if covers:
        own, running, window, whole = np.asarray(covers).min(axis=0)
        record.value("reliability/coarse/depth_cover_own", float(own))
        record.value("reliability/coarse/depth_cover_running", float(running))
        record.value("reliability/coarse/depth_cover_window", float(window))
        record.value("reliability/coarse/depth_cover_whole", float(whole))
        print(
            f"coarse: depth bound / true error, least: own {own:.3g}, running {running:.3g}, "
            f"window {window:.3g}, whole run {whole:.3g}"
        )
    for route in ("coarse", "doubling"):
        r = np.asarray(ratios[route])
        if r.size:
            record.value(f"reliability/{route}/min_ratio", float(r.min()))
            record.value(f"reliability/{route}/median_cost", float(np.median(costs[route])))
            print(
                f"{route}: estimate / true over {r.size} (case, quantity) pairs: min {r.min():.3g}, median "
                f"{np.median(r):.3g}, max {r.max():.3g} (SAFETY={step_check.SAFETY:g} included in coarse); "
                f"check cost / run: median {np.median(costs[route]):.2f}"
            )


def deep_config():
    """The deep scene (config.yaml ``nonlinear_deep``, completed by ``deep_scene``)."""
    from granular_column.scenes.nonlinear_deep import deep_scene

    return deep_scene(yaml.safe_load(_common.CONFIG.read_text()))


def deep_case(deep, n, eps):
    """The deep scene's run at N = ``n`` and ``eps``: its column, options (the scene's step and
    run options) and output times (every 10 until the front reaches 0.9 N)."""
    from granular_column.models import theory
    from granular_column.scenes.nonlinear import scene_step
    from granular_column.scenes.nonlinear_deep import run_options

    column = HertzColumn(deep["alpha"], n, eps)
    options = {"dt": scene_step({**deep, "n_grains": n}, eps), **run_options(deep, eps)}
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, deep["alpha"])), 10.0)
    return column, options, times


def deep_table(record, n=100_000):
    """The deep scene's runs (config.yaml ``nonlinear_deep``: the moving window, window_step,
    pulse_steps 16, forming_steps 128) at N = 10^5, the front to 0.9 N: the estimate of each
    route against the true error (dt / 8), and where the true error is largest (row, depth)."""
    from granular_column.scenes.track_check import check_step

    deep = deep_config()
    print(f"\n## The deep scene's runs, N={n}, front to 0.9 N\n")
    print(
        "| epsilon | true | worst row | its z_v | doubling | coarse | coarse order | coarse / true "
        "| doubling / true | tie rows (jump at the worst) | depth bound / true (own, running, window, whole) "
        "| doubling cost | coarse cost |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|")
    for eps in (1e-3, 1.0, 100.0, 1e4):
        column, options, times = deep_case(deep, n, eps)
        observe(column, times[:2], [PeakTrack(times[:2], ties=True)], deep["method"], **options)  # warm-up
        t0 = time.perf_counter()
        track = observe(column, times, [PeakTrack(times, 0.9 * n)], deep["method"], **options).results[0]
        run_s = time.perf_counter() - t0
        head = track["t"].to_numpy()
        finer = observe(
            column, head, [PeakTrack(head)], deep["method"], **refined_options(options, REFINE, shadow=False)
        ).results[0]
        compare = track_deviation(deep["alpha"])
        true = np.nan_to_num(compare(track[QUANTITIES].to_numpy(), finer[QUANTITIES].to_numpy()), nan=0.0)
        row = int(np.unravel_index(np.argmax(true), true.shape)[0])
        t0 = time.perf_counter()
        double = check_step(column, track, deep["method"], 1.0, route="doubling", **options)
        t1 = time.perf_counter()
        coarse = check_step(column, track, deep["method"], 1.0, route="coarse", **options)
        t2 = time.perf_counter()
        cost = ((t1 - t0) / run_s, (t2 - t1) / run_s)
        cover = depth_cover(coarse, track, finer, deep["alpha"])
        jump = 0.0 if coarse.jumps is None else float(coarse.jumps[row].max())
        key = f"deep/eps={eps:g}"
        record.value(f"{key}/true", float(true.max()))
        record.value(f"{key}/doubling", double.estimate)
        record.value(f"{key}/coarse", coarse.estimate)
        record.value(f"{key}/coarse_ratio", coarse.estimate / true.max())
        record.value(f"{key}/doubling_ratio", double.estimate / true.max())
        record.value(f"{key}/tie_rows", len(coarse.ties))
        record.value(f"{key}/worst_row_jump", jump)
        record.value(f"{key}/depth_cover_own", cover[0])
        record.value(f"{key}/depth_cover_running", cover[1])
        record.value(f"{key}/depth_cover_window", cover[2])
        record.value(f"{key}/depth_cover_whole", cover[3])
        record.value(f"{key}/doubling_cost", cost[0])
        record.value(f"{key}/coarse_cost", cost[1])
        order = "-" if coarse.order is None else f"{coarse.order:.2f}"
        print(
            f"| {eps:g} | {true.max():.3g} | {row} | {track['z_v'].iloc[row]:.5f} | {double.estimate:.3g} | "
            f"{coarse.estimate:.3g} | {order} | {coarse.estimate / true.max():.2f} | "
            f"{double.estimate / true.max():.2f} | {tie_rows(coarse)} ({jump:.3g}) | "
            f"{', '.join(f'{c:.2f}' for c in cover)} | {cost[0]:.2f} | {cost[1]:.2f} |",
            flush=True,
        )


def deep_checks_table(record, n=1_000_000):
    """The deep scene's runs at N (its 10^6) by both routes, against the scene's peak_tol:
    each route's estimate, the coarse route's tie rows and their largest jump (no reference:
    at dt / 8 it would cost 8 runs)."""
    from granular_column.scenes.track_check import check_step

    deep = deep_config()
    print(f"\n## The deep scene's step checks, N={n}, front to 0.9 N, peak_tol {deep['peak_tol']:g}\n")
    print(
        "| epsilon | outputs | doubling | coarse (p_obs) | tie rows | largest jump | coarse worst row "
        "| fallback |"
    )
    print("|---:|---:|---:|---:|---:|---:|---|---|")
    for eps in (1e-3, 1.0, 100.0, 1e4):
        column, options, times = deep_case(deep, n, eps)
        track = observe(column, times, [PeakTrack(times, 0.9 * n)], deep["method"], **options).results[0]
        double = check_step(column, track, deep["method"], 1.0, route="doubling", **options)
        coarse = check_step(column, track, deep["method"], 1.0, route="coarse", **options)
        jump = 0.0 if coarse.jumps is None else float(coarse.jumps.max())
        tied = "a tie" if coarse.row in coarse.ties else "smooth"
        key = f"deep-checks/n={n}/eps={eps:g}"
        record.value(f"{key}/doubling", double.estimate)
        record.value(f"{key}/coarse", coarse.estimate)
        record.value(f"{key}/tie_rows", len(coarse.ties))
        record.value(f"{key}/largest_jump", jump)
        order = "-" if coarse.order is None else f"{coarse.order:.2f}"
        print(
            f"| {eps:g} | {len(track)} | {double.estimate:.3g} | {coarse.estimate:.3g} ({order}) | "
            f"{len(coarse.ties)} | {jump:.3g} | row {coarse.row}, {coarse.quantity}, {tied} | "
            f"{coarse.fallback or '-'} |",
            flush=True,
        )


def linear_table(record, n=600):
    """The coarse route on the linear column (Column, alpha = 3/2, N = 600, peaks every 5 to
    t = 195) against chebyshev (exact to 1e-12): estimate / true per quantity."""
    from granular_column import Column

    print(f"\n## The coarse route on the linear column against chebyshev, N={n}\n")
    print("| method | dt / stable | order | estimate / true (min over quantities) |")
    print("|---|---:|---:|---:|")
    column = Column(1.5, n)
    times = np.arange(5.0, 200.0, 5.0)
    exact = observe(column, times, [PeakTrack(times)], "chebyshev").results[0]
    for method, fraction in (("rkn4", 0.9), ("rkn4", 0.45), ("rkn4", 0.2), ("rk4", 0.9), ("rk4", 0.45)):
        options = {"dt": fraction * stable_dt(column, method)}

        def run(opts, count=None, method=method):
            head = times if count is None else times[:count]
            return observe(column, head, [PeakTrack(head)], method, **opts).results[0]

        track = run(options)
        check = step_check.estimate_step_error(
            run,
            track,
            options,
            QUANTITIES,
            method=method,
            stable_dt=stable_dt(column, method),
            order=ORDER[method],
        )
        true = np.nan_to_num(
            track_deviation(1.5)(track[QUANTITIES].to_numpy(), exact[QUANTITIES].to_numpy()), nan=0.0
        ).max(axis=0)
        ratio = float(min(check.by_quantity[q] / t for q, t in zip(QUANTITIES, true, strict=True)))
        record.value(f"linear/{method}/{fraction:g}/ratio", ratio)
        order = "-" if check.order is None else f"{check.order:.2f}"
        print(f"| {method} | {fraction:g} | {order} | {ratio:.2f} |", flush=True)


def embedded_table(record, n=10_000):
    config = scene()
    print(f"\n## A lower-order solution carried along: verlet at rkn4's steps, N={n}\n")
    print("| epsilon | rkn4 true error | verlet - rkn4 | ratio |")
    print("|---:|---:|---:|---:|")
    for eps in (1e-3, 1.0, 100.0, 1e4):
        case = Case("rkn4", 0.9, config["options"]["pulse_steps"], eps, n, config["alpha"])
        true, _ = case.true_error()
        # verlet at rkn4's step (within verlet's bound: 0.9 * 3.16 / 2 > 1 of verlet's stable dt is not)
        dt = min(case.options["dt"], 0.999 * stable_dt(case.column, "verlet"))
        low = case.run({**case.options, "dt": dt}, method="verlet")
        m = min(len(low), len(case.track))
        diff = step_check.relative_deviation(
            low[QUANTITIES].to_numpy()[:m], case.track[QUANTITIES].to_numpy()[:m]
        )
        ratio = float(diff.max() / true.max())
        record.value(f"embedded/eps={eps:g}/ratio", ratio)
        print(f"| {eps:g} | {true.max():.2e} | {diff.max():.2e} | {ratio:.3g} |", flush=True)


def higher_order_table(record, n=10_000):
    config = scene()
    print(f"\n## A higher-order stepper: gear5 (3/16) against rkn4, both at 0.9 of their bound, N={n}\n")
    print("| epsilon | rkn4 run (s) | rkn4 error | gear5 run (s) | gear5 error | gear5 / rkn4 time |")
    print("|---:|---:|---:|---:|---:|---:|")
    k = config["options"]["pulse_steps"]
    Case("gear5", 0.9, k, 1.0, n, config["alpha"])  # warm-up: the kernels compile or load
    for eps in (1e-3, 1.0, 100.0, 1e4):
        rkn4 = Case("rkn4", 0.9, k, eps, n, config["alpha"])
        rkn4_true, reference = rkn4.true_error()
        gear = Case("gear5", 0.9, k, eps, n, config["alpha"])
        m = min(len(gear.track), len(reference))
        gear_true = np.nan_to_num(
            track_deviation(config["alpha"])(
                gear.track[QUANTITIES].to_numpy()[:m], reference[QUANTITIES].to_numpy()[:m]
            ),
            nan=0.0,
        ).max()
        ratio = gear.run_s / rkn4.run_s
        record.value(f"higher-order/eps={eps:g}/time_ratio", ratio)
        record.value(f"higher-order/eps={eps:g}/gear5_error", float(gear_true))
        print(
            f"| {eps:g} | {rkn4.run_s:.3f} | {rkn4_true.max():.2e} | {gear.run_s:.3f} | {gear_true:.2e} "
            f"| {ratio:.2f} |",
            flush=True,
        )


TABLES = {
    "reliability": (reliability_table, True),
    "deep": (deep_table, False),
    "deep-checks": (deep_checks_table, True),
    "linear": (linear_table, False),
    "embedded": (embedded_table, True),
    "higher-order": (higher_order_table, True),
}

if __name__ == "__main__":
    _common.run_tables("step_check", __doc__, TABLES, "grains of the column (default 10^4)")
