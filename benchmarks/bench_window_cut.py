"""The steppers' moving-window cut (solvers/window/wake_cone.py, solvers/window/driver.py): named
tables (markdown), each on a Hertz column at alpha = 3/2, rkn4 at 0.9 stable_dt unless it says
otherwise, the peaks every 10 time units until the linear front reaches 0.9 N:

- ``wake``: the wake bound against the energy bound alone (speed_safety = 1e6), N = 2e4: the
  largest window, the largest wake ratio the cone check used, and the peaks' deviation from
  the full column;
- ``margin``: back_margin 8, 4, 3, 2 at N = 1e5: grain-steps, the deviation from the full
  column, and whether the self-check (twice the margin) passes;
- ``parts``: where the moving run of ``bench_hertz --tables window-speedup`` (N = 1e5,
  eps = 100) spends its time, each part timed per call: the kernel, the rest of the advance,
  the cut rule, the cone check with its wake, the energy check, the peaks; the shadow's
  included. Three runs with the rule's flows on the column's travel tables
  (solvers/window/cone_tables.py), each followed by one on wake_cone's numpy path (the same cuts,
  bit for bit), in one process on one core, so that the two compare on the same machine state;
- ``ahead``: the lead of the window ahead of the energy bound's reach
  (wake_cone.ENERGY_BOUND_LEAD, grains per cube root of the reach), 2 against 0, N = 1e5, rkn4 and
  verlet: grain-steps, steps (a redone interval adds its steps) and the track's largest
  relative deviation from the one with lead 2.

``--n-grains`` replaces every table's N (a quicker run). Pinned to one core; each run appends
a record (benchmarks/results/window_cut/).

    python -m benchmarks.bench_window_cut [--tables wake,margin,parts,ahead] [--n-grains N] [--cpu K]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import numpy as np

from granular_column import HertzColumn, stable_dt
from granular_column.errors import MovingWindowError
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.solvers.run import observe


def run(column, times, stop, **options):
    return observe(column, times, [PeakTrack(times, stop)], "rkn4", **options)


def deviation(a, b):
    a, b = (r.results[0].to_numpy()[:, 1:] for r in (a, b))
    return float(np.max(np.abs(a - b) / np.abs(b)))


def wake_table(record, n=20_000):
    print("| epsilon | window (wake) | window (energy alone) | wake ratio | deviation (wake) | (energy) |")
    print("|---|---|---|---|---|---|")
    for epsilon in (100.0, 1000.0, 1e4):
        column = HertzColumn(1.5, n, epsilon)
        times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
        dt = 0.9 * stable_dt(column, "rkn4")
        full = run(column, times, 0.9 * n, dt=dt)
        wake = run(column, times, 0.9 * n, dt=dt, window="moving")
        energy = run(column, times, 0.9 * n, dt=dt, window="moving", speed_safety=1e6)
        print(
            f"| {epsilon:g} | {wake.self_check['window_max']} | {energy.self_check['window_max']} | "
            f"{wake.self_check['wake_ratio_max']:.5f} | {deviation(wake, full):.2g} | "
            f"{deviation(energy, full):.2g} |",
            flush=True,
        )
        key = f"wake/eps={epsilon:g}"
        record.value(f"{key}/window_max", [wake.self_check["window_max"], energy.self_check["window_max"]])
        record.value(f"{key}/deviation", [deviation(wake, full), deviation(energy, full)])
    print()


def margin_table(record, n=100_000):
    print("| epsilon | back_margin | grain-steps | deviation from the full column | self-check |")
    print("|---|---|---|---|---|")
    for epsilon in (1e-3, 100.0):
        column = HertzColumn(1.5, n, epsilon)
        times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
        dt = 0.9 * stable_dt(column, "rkn4")
        full = run(column, times, 0.9 * n, dt=dt)
        for margin in (8.0, 4.0, 3.0, 2.0):
            try:
                moving = run(column, times, 0.9 * n, dt=dt, window="moving", back_margin=margin)
                check = f"{moving.self_check['check_max_dev']:.2g}"
                steps, dev = f"{moving.work['grain_steps']:.3e}", f"{deviation(moving, full):.2g}"
                key = f"margin/eps={epsilon:g}/back_margin={margin:g}"
                record.value(f"{key}/grain_steps", moving.work["grain_steps"])
                record.value(f"{key}/deviation", deviation(moving, full))
            except MovingWindowError as error:
                steps, dev, check = "", "", f"fails: {str(error).split('by ')[1].split(' (')[0]}"
            print(f"| {epsilon:g} | {margin:g} | {steps} | {dev} | {check} |", flush=True)
    print()


def parts_table(record, n=100_000):
    import time
    from collections import Counter, defaultdict

    from granular_column.solvers import steppers
    from granular_column.solvers.window import driver, wake_cone

    spent, samples = Counter(), defaultdict(list)

    def timed(part, function):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                spent[part] += time.perf_counter() - start

        return wrapper

    run = driver.WindowRun
    places = {
        "kernel": (steppers._KickDrift, "step"),
        "advance": (run, "advance"),
        "rule": (run, "cut"),
        "cone": (run, "check_cuts"),
        "energy": (steppers.Stepper, "check"),
        "peaks": (driver, "window_peaks"),
    }
    originals = {part: getattr(owner, name) for part, (owner, name) in places.items()}
    for part, (owner, name) in places.items():
        setattr(owner, name, timed(part, originals[part]))
    column = HertzColumn(1.5, n, 100.0)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    parts = "kernel | rest of the advance | cut rule | cone check | energy check | peaks"
    print(f"| run | rule's flows | total s | {parts} |")
    print("|---|---|---|---|---|---|---|---|---|")
    paths = {"travel tables": wake_cone.Tables, "numpy": lambda column, energy: None}
    try:
        observe(column, times[:2], [PeakTrack(times[:2])], "rkn4", dt=dt, window="moving")
        for k in range(6):
            path = list(paths)[k % 2]
            wake_cone.Tables = paths[path]
            spent.clear()
            wall = observe(column, times, [PeakTrack(times)], "rkn4", dt=dt, window="moving").wall_time
            spent["advance"] -= spent["kernel"]
            cells = " | ".join(f"{spent[p]:.3f}" for p in places)
            print(f"| {k // 2 + 1} | {path} | {wall:.2f} | {cells} |", flush=True)
            samples[f"parts/{path}/total"].append(wall)
            for p in places:
                samples[f"parts/{path}/{p}"].append(spent[p])
    finally:
        wake_cone.Tables = paths["travel tables"]
        for part, (owner, name) in places.items():
            setattr(owner, name, originals[part])
    for key, walls in samples.items():
        record.time(key, walls)
    print()


def ahead_table(record, n=100_000):
    from granular_column.solvers.window import wake_cone

    print("| method | epsilon | lead | grain-steps | steps | deviation from lead 2 |")
    print("|---|---|---|---|---|---|")
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    lead = wake_cone.ENERGY_BOUND_LEAD
    try:
        for method in ("rkn4", "verlet"):
            for epsilon in (1e-3, 1.0, 100.0, 1e4):
                column = HertzColumn(1.5, n, epsilon)
                dt = 0.9 * stable_dt(column, method)
                reference = None
                for wake_cone.ENERGY_BOUND_LEAD in (2.0, 0.0):
                    try:
                        result = observe(column, times, [PeakTrack(times)], method, dt=dt, window="moving")
                    except MovingWindowError as error:  # a solitary wave outran a short column's front
                        tried = wake_cone.ENERGY_BOUND_LEAD
                        print(f"| {method} | {epsilon:g} | {tried:g} | fails: {str(error)[:40]}... | | |")
                        break
                    reference = reference or result
                    print(
                        f"| {method} | {epsilon:g} | {wake_cone.ENERGY_BOUND_LEAD:g} | "
                        f"{result.work['grain_steps']:.4e} | {result.work['steps']} | "
                        f"{deviation(result, reference):.2g} |",
                        flush=True,
                    )
                    key = f"ahead/{method}/eps={epsilon:g}/lead={wake_cone.ENERGY_BOUND_LEAD:g}"
                    record.value(f"{key}/grain_steps", result.work["grain_steps"])
                    record.value(f"{key}/deviation", deviation(result, reference))
    finally:
        wake_cone.ENERGY_BOUND_LEAD = lead
    print()


TABLES = {
    "wake": (wake_table, True),
    "margin": (margin_table, True),
    "parts": (parts_table, True),
    "ahead": (ahead_table, True),
}


def main():
    _common.run_tables("window_cut", __doc__, TABLES, "every table's N (default: each its own)")


if __name__ == "__main__":
    main()
