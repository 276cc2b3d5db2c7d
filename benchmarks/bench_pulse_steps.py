"""The steps a Hertz run needs where the pulse is short (solvers/step_control.py: pulse_steps,
forming_steps; the deep nonlinear scene at large epsilon): named tables (markdown), rkn4 at
alpha = 3/2:

- ``error``: the peak track's largest relative error against dt/10 (and 10 pulse_steps) for
  pulse_steps 0, 8, 12, 16 at eps = 1e3, 1e4, 1e5, 0.9 stable_dt, N = 3000, to depth 2000;
- ``order``: the deep scene's step at eps = 1e5, N = 2e4, pulse_steps 20, 40, 80 (dt, dt/2,
  dt/4): how far v_max moves between neighbours (peak_tol is 1e-4);
- ``opening``: the 10^4 scene's runs (config.yaml's ``nonlinear``) at eps = 1e4 and 3e4 with
  their step check (scenes.nonlinear.measure_peaks with peak_tol), at pulse_steps 16 and 20;
- ``forming``: eps = 1e5, N = 2e4, the deep scene's window and window_step: the peak track at
  pulse_steps 16 and 32, with and without 8 times as many steps while the pulse forms
  (forming_steps), against pulse_steps 128 and forming_steps 1024.

``--n-grains`` replaces the N of error, order and forming. Pinned to one core; each run
appends a record (benchmarks/results/pulse_steps/).

    python -m benchmarks.bench_pulse_steps [--tables error,order,opening,forming] [--n-grains N]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import numpy as np
import yaml

from granular_column import HertzColumn, stable_dt
from granular_column.errors import StepTooCoarseError
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.scenes import nonlinear
from granular_column.scenes.grid import interval_times
from granular_column.solvers.run import observe


def run(column, times, stop, **options):
    return observe(column, times, [PeakTrack(times, stop)], "rkn4", **options)


def widest_kick(n=20_000):
    """The column of the order and forming tables (eps = 1e5, N = n), its output times to the front at 0.9 n,
    the stop depth, and rkn4's step at 0.9 stable_dt."""
    column = HertzColumn(1.5, n, 1e5)
    times = np.arange(10.0, float(theory.front_arrival_time(0.9 * n, 1.5)), 10.0)
    return column, times, 0.9 * n, 0.9 * stable_dt(column, "rkn4")


def error_table(record, n=3000):
    """The peak track's largest relative error against dt/10 (and 10 K) for the step that
    follows the pulse (solvers.step_control), rkn4 at 0.9 stable_dt, N = 3000, to depth 2/3 N."""
    print(
        f"## Step control: rkn4 at 0.9 stable_dt, N={n}, peaks to depth {2 * n // 3}, error against dt/10\n"
    )
    print("| epsilon | pulse_steps | steps | error |")
    print("|---:|---:|---:|---:|")
    for eps in (1e3, 1e4, 1e5):
        column = HertzColumn(1.5, n, eps)
        dt = 0.9 * stable_dt(column, "rkn4")
        times = np.arange(10.0, float(theory.front_arrival_time(2 * n // 3, 1.5)), 10.0)
        for k in (0, 8, 12, 16):
            runs = [
                observe(column, times, [PeakTrack(times)], "rkn4", dt=dt / f, pulse_steps=k * f)
                for f in (1, 10)
            ]
            run, fine = (r.results[0].to_numpy()[:, 1:] for r in runs)
            m = min(len(run), len(fine))
            error = float(np.max(np.abs(run[:m] - fine[:m]) / np.abs(fine[:m])))
            print(f"| {eps:g} | {k} | {runs[0].work['steps']} | {error:.2g} |", flush=True)
            record.value(f"error/eps={eps:g}/pulse_steps={k}/error", error)
            record.value(f"error/eps={eps:g}/pulse_steps={k}/steps", runs[0].work["steps"])


def order_table(record, n=20_000):
    print("| pulse_steps | dt | v_max moves against the next (relative, largest) |")
    print("|---|---|---|")
    column, times, stop, dt = widest_kick(n)
    runs = [run(column, times, stop, dt=dt / f, pulse_steps=20 * f, window="moving") for f in (1, 2, 4)]
    tracks = [r.results[0] for r in runs]
    for i in range(2):
        a, b, f = tracks[i], tracks[i + 1], 2**i
        k = min(len(a), len(b))
        moved = np.max(np.abs(a["v_max"][:k] - b["v_max"][:k]) / b["v_max"][:k])
        print(f"| {20 * f} against {40 * f} | dt/{f} | {moved:.2g} |", flush=True)
        record.value(f"order/pulse_steps={20 * f}/v_max_moves", moved)
    print()


def opening_table(record):
    print("| epsilon | pulse_steps | step check (v_max etc. at dt/2) |")
    print("|---|---|---|")
    scene = yaml.safe_load(_common.CONFIG.read_text())["nonlinear"]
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
            if moved[0].isdigit():
                record.value(f"opening/eps={epsilon:g}/pulse_steps={k}/step_check", track.attrs["step_check"])
    print()


def forming_table(record, n=20_000):
    print("| pulse_steps | forming_steps | steps | largest relative deviation (z_w, w_max, z_v, v_max) |")
    print("|---|---|---|---|")
    column, times, stop, dt = widest_kick(n)
    options = {"dt": dt, "window": "moving", "window_step": True}
    reference = run(column, times, stop, pulse_steps=128, forming_steps=1024, **options)
    for k in (16, 32):
        for forming in (0, 8 * k):
            r = run(column, times, stop, pulse_steps=k, forming_steps=forming, **options)
            a, b = (x.results[0].to_numpy()[:, 1:] for x in (r, reference))
            rows = min(len(a), len(b))  # the runs stop at the first output past 0.9 N
            moved = np.max(np.abs(a[:rows] - b[:rows]) / np.abs(b[:rows]))
            print(f"| {k} | {forming or '-'} | {r.work['steps']} | {moved:.2g} |", flush=True)
            record.value(f"forming/pulse_steps={k}/forming_steps={forming}/deviation", moved)
            record.value(f"forming/pulse_steps={k}/forming_steps={forming}/steps", r.work["steps"])
    print()


TABLES = {
    "error": (error_table, True),
    "order": (order_table, True),
    "opening": (opening_table, False),
    "forming": (forming_table, True),
}


def main():
    _common.run_tables("pulse_steps", __doc__, TABLES, "the N of error, order and forming")


if __name__ == "__main__":
    main()
