"""Benchmark the steppers' moving-window cut (solvers/step_cone.py) and the steps the deep
nonlinear scene needs at large epsilon. Tables (markdown), everything pinned to one core:

1. wake: the wake bound against the energy bound alone (speed_safety = 1e6), N = 2e4, rkn4 at
   0.9 stable_dt, stopped where the velocity peak passes 0.9 N: the largest window, the
   largest wake ratio the cone check used, and the peaks' deviation from the full column;
2. margin: back_margin 8, 4, 3, 2 at N = 1e5 (front to 9e4): grain-steps, the deviation from
   the full column, and whether the self-check (twice the margin) passes;
3. order: the deep scene's step at eps = 1e5, N = 2e4, pulse_steps 20, 40, 80 (dt, dt/2,
   dt/4): how far v_max moves between neighbours (peak_tol is 1e-4);
4. opening: the 10^4 scene's runs at eps = 1e4 and 3e4 with their step check
   (scenes.nonlinear.measure_peaks with peak_tol), at pulse_steps 16 and 20;
5. forming: eps = 1e5, N = 2e4, the deep scene's window and window_step: the peak track at
   pulse_steps 16 and 32, with and without 8 times as many steps while the pulse forms
   (forming_steps, solvers.step_control), against pulse_steps 128 and forming_steps 1024;
6. parts: where the moving run of bench_hertz.py --window-speedup (N = 1e5, eps = 100, rkn4)
   spends its time, each part timed per call: the kernel, the rest of the advance, the cut
   rule, the cone check with its wake, the energy check, the peaks; the shadow's included.
   Three runs with the rule's flows on the column's travel tables (solvers/cone_tables.py),
   each followed by one on step_cone's numpy path (the same cuts, bit for bit), in one
   process on one core, so that the two compare on the same machine state;
7. ahead: the lead of the window ahead of the energy bound's reach (moving_steps.AHEAD_AIRY,
   grains per cube root of the reach), 2 (its previous value) against 0, N = 1e5, front to
   9e4, rkn4 and verlet at 0.9 stable_dt: grain-steps, steps (a redone interval adds its
   steps) and the track's largest relative deviation from the one with lead 2.

    python benchmarks/bench_window_cut.py [--tables 1,2,3,4,5,6,7] [--cpu K]
"""

import os

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from granular_column import HertzColumn, stable_dt  # noqa: E402
from granular_column.errors import MovingWindowError, StepTooCoarseError  # noqa: E402
from granular_column.measure.observers import PeakTrack  # noqa: E402
from granular_column.models import theory  # noqa: E402
from granular_column.scenes import nonlinear  # noqa: E402
from granular_column.scenes.grid import interval_times  # noqa: E402
from granular_column.solvers.base import observe  # noqa: E402

CONFIG = os.path.join(os.path.dirname(__file__), "..", "config.yaml")


def run(column, times, stop, **options):
    return observe(column, times, [PeakTrack(times, stop)], "rkn4", **options)


def deviation(a, b):
    a, b = (r.results[0].to_numpy()[:, 1:] for r in (a, b))
    return float(np.max(np.abs(a - b) / np.abs(b)))


def wake_table():
    print("| epsilon | window (wake) | window (energy alone) | wake ratio | deviation (wake) | (energy) |")
    print("|---|---|---|---|---|---|")
    n = 20_000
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
    print()


def margin_table():
    print("| epsilon | back_margin | grain-steps | deviation from the full column | self-check |")
    print("|---|---|---|---|---|")
    n = 100_000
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
            except MovingWindowError as error:
                steps, dev, check = "", "", f"fails: {str(error).split('by ')[1].split(' (')[0]}"
            print(f"| {epsilon:g} | {margin:g} | {steps} | {dev} | {check} |", flush=True)
    print()


def widest_kick(n=20_000):
    """The column of tables 3 and 5 (eps = 1e5, N = n), its output times to the front at 0.9 n,
    the stop depth, and rkn4's step at 0.9 stable_dt."""
    column = HertzColumn(1.5, n, 1e5)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    return column, times, 0.9 * n, 0.9 * stable_dt(column, "rkn4")


def order_table():
    print("| pulse_steps | dt | v_max moves against the next (relative, largest) |")
    print("|---|---|---|")
    column, times, stop, dt = widest_kick()
    runs = [run(column, times, stop, dt=dt / f, pulse_steps=20 * f, window="moving") for f in (1, 2, 4)]
    tracks = [r.results[0] for r in runs]
    for i in range(2):
        a, b, f = tracks[i], tracks[i + 1], 2**i
        k = min(len(a), len(b))
        moved = np.max(np.abs(a["v_max"][:k] - b["v_max"][:k]) / b["v_max"][:k])
        print(f"| {20 * f} against {40 * f} | dt/{f} | {moved:.2g} |", flush=True)
    print()


def opening_table():
    print("| epsilon | pulse_steps | step check (v_max etc. at dt/2) |")
    print("|---|---|---|")
    scene = yaml.safe_load(open(CONFIG))["nonlinear"]
    times = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])
    for epsilon in (1e4, 3e4):
        column = HertzColumn(scene["alpha"], scene["n_grains"], epsilon)
        dt = nonlinear.scene_step(scene, epsilon)
        for k in (16, 20):
            options = {**scene.get("options", {}), "pulse_steps": k, "dt": dt, "peak_tol": scene["peak_tol"]}
            options.update(stop_depth=scene["stop_depth"], samples=scene["samples"])
            try:
                track, _ = nonlinear.measure_peaks(column, times, scene["method"], **options)
                moved = f"{track.attrs['step_check']:.2g}"
            except StepTooCoarseError as error:
                moved = f"fails: {str(error).split('moves by ')[1].split(' (')[0]}"
            print(f"| {epsilon:g} | {k} | {moved} |", flush=True)
    print()


def forming_table():
    print("| pulse_steps | forming_steps | steps | largest relative deviation (z_w, w_max, z_v, v_max) |")
    print("|---|---|---|---|")
    column, times, stop, dt = widest_kick()
    options = {"dt": dt, "window": "moving", "window_step": True}
    reference = run(column, times, stop, pulse_steps=128, forming_steps=1024, **options)
    for k in (16, 32):
        for forming in (0, 8 * k):
            r = run(column, times, stop, pulse_steps=k, forming_steps=forming, **options)
            a, b = (x.results[0].to_numpy()[:, 1:] for x in (r, reference))
            rows = min(len(a), len(b))  # the runs stop at the first output past 0.9 N
            moved = np.max(np.abs(a[:rows] - b[:rows]) / np.abs(b[:rows]))
            print(f"| {k} | {forming or '-'} | {r.work['steps']} | {moved:.2g} |", flush=True)
    print()


def parts_table():
    import time
    from collections import Counter

    from granular_column.solvers import moving_steps, step_cone, steppers

    spent = Counter()

    def timed(part, function):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                spent[part] += time.perf_counter() - start

        return wrapper

    run = moving_steps.SteppingRun
    places = {
        "kernel": (steppers._KickDrift, "step"),
        "advance": (run, "_advance"),
        "rule": (run, "_cut"),
        "cone": (run, "_check_cone"),
        "energy": (run, "_check"),
        "peaks": (moving_steps, "window_peaks"),
    }
    originals = {part: getattr(owner, name) for part, (owner, name) in places.items()}
    for part, (owner, name) in places.items():
        setattr(owner, name, timed(part, originals[part]))
    n = 100_000
    column = HertzColumn(1.5, n, 100.0)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    parts = "kernel | rest of the advance | cut rule | cone check | energy check | peaks"
    print(f"| run | rule's flows | total s | {parts} |")
    print("|---|---|---|---|---|---|---|---|---|")
    paths = {"travel tables": step_cone.Tables, "numpy": lambda column, energy: None}
    try:
        observe(column, times[:2], [PeakTrack(times[:2])], "rkn4", dt=dt, window="moving")
        for k in range(6):
            path = list(paths)[k % 2]
            step_cone.Tables = paths[path]
            spent.clear()
            wall = observe(column, times, [PeakTrack(times)], "rkn4", dt=dt, window="moving").wall_time
            spent["advance"] -= spent["kernel"]
            cells = " | ".join(f"{spent[p]:.3f}" for p in places)
            print(f"| {k // 2 + 1} | {path} | {wall:.2f} | {cells} |", flush=True)
    finally:
        step_cone.Tables = paths["travel tables"]
        for part, (owner, name) in places.items():
            setattr(owner, name, originals[part])
    print()


def ahead_table():
    from granular_column.solvers import moving_steps

    print("| method | epsilon | lead | grain-steps | steps | deviation from lead 2 |")
    print("|---|---|---|---|---|---|")
    n = 100_000
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    lead = moving_steps.AHEAD_AIRY
    try:
        for method in ("rkn4", "verlet"):
            for epsilon in (1e-3, 1.0, 100.0, 1e4):
                column = HertzColumn(1.5, n, epsilon)
                dt = 0.9 * stable_dt(column, method)
                reference = None
                for moving_steps.AHEAD_AIRY in (2.0, 0.0):
                    result = observe(column, times, [PeakTrack(times)], method, dt=dt, window="moving")
                    reference = reference or result
                    print(
                        f"| {method} | {epsilon:g} | {moving_steps.AHEAD_AIRY:g} | "
                        f"{result.work['grain_steps']:.4e} | {result.work['steps']} | "
                        f"{deviation(result, reference):.2g} |",
                        flush=True,
                    )
    finally:
        moving_steps.AHEAD_AIRY = lead
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tables", default="1,2,3,4,5,6,7", help="comma-separated table numbers")
    parser.add_argument("--cpu", type=int, default=None, help="core to pin to (default: the first allowed)")
    args = parser.parse_args()
    cpu = args.cpu if args.cpu is not None else min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    tables = [wake_table, margin_table, order_table, opening_table, forming_table, parts_table, ahead_table]
    tables = dict(enumerate(tables, 1))
    for number in map(int, args.tables.split(",")):
        tables[number]()


if __name__ == "__main__":
    main()
