"""The deep scene's job with its step check's first companion after the run and beside it.

One job of rule nonlinear_deep_simulate (``scenes.nonlinear_deep.measure_deep``: the run at
the scene's settings for that epsilon, its sensors and its step check by the epsilon's route),
N grains (default 10^6; the stop depth and the sensors at the scene's fractions of N), run
``--rounds`` times (default 3) each way, interleaved, after a warm-up:

- ``workers=1``: the check's companions after the run, one thread (the workflow's default);
- ``workers=2``: its first companion (the coarse one at r dt, or the run at dt / 2 for the
  doubling route) in a thread beside the run (``solvers.step_check.Companions``).

It prints and records each way's wall time and CPU time (the process's, both threads), and
asserts that the two give the same track, summary and sensors bit for bit. Then, as a
workflow runs its jobs on two cores, two such jobs at once with one worker each, in two
processes (``pair``: the wall time until both are done, ``--rounds`` times), and the peak RSS
of one job each way, each in a fresh process. The process runs on every core it may (``--cpu``
is not taken: the second worker needs the second core).

    python -m benchmarks.bench_companion [--epsilon E] [--n-grains N] [--rounds R]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import multiprocessing
import os
import resource
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml

from granular_column.models.hertz import HertzColumn
from granular_column.scenes.nonlinear import scene_step
from granular_column.scenes.nonlinear_deep import deep_scene, measure_deep, run_options, run_route

WORKERS = (1, 2)


def job(scene, column, dt, workers):
    """One job's computation: (its result, wall s, CPU s)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = measure_deep(scene, column, dt, workers=workers)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def job_alone(scene, epsilon, dt, workers=1):
    """One job in a process of its own: its wall time and the process's peak RSS (MB)."""
    column = HertzColumn(scene["alpha"], scene["n_grains"], epsilon)
    wall = job(scene, column, dt, workers)[1]
    return wall, peak_rss_mb()


def peak_rss_mb():
    """This process's peak RSS (MB): /proc's VmHWM, which starts afresh in a spawned process
    (getrusage's ru_maxrss is kept across exec, so it holds the parent's peak)."""
    status = Path("/proc/self/status")
    if status.exists():
        for line in status.read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--epsilon", type=float, default=100.0, help="the kick (default 100)")
    parser.add_argument("--n-grains", type=int, default=1_000_000, help="default 10^6, the scene's")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    allowed = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    record = _common.start("companion", args)
    if allowed is not None:
        os.sched_setaffinity(0, allowed)  # every core: start() pinned one
        record.data["machine"]["affinity"] = sorted(allowed)
    base = deep_scene(yaml.safe_load(_common.CONFIG.read_text()))
    share = args.n_grains / base["n_grains"]
    scene = {
        **base,
        "n_grains": args.n_grains,
        "stop_depth": int(base["stop_depth"] * share),
        "options": run_options(base, args.epsilon),
        "step_route": run_route(base, args.epsilon),
        "sensors": [g for g in base["sensors"] if g <= base["sensors"][-1] * share],  # as deep in N
    }
    column = HertzColumn(scene["alpha"], args.n_grains, args.epsilon)
    dt = scene_step(scene, args.epsilon)
    warm = {**scene, "n_grains": 2000, "stop_depth": 1000, "sensors": [10, 100]}
    measure_deep(warm, HertzColumn(scene["alpha"], 2000, args.epsilon), dt, workers=2)
    print(f"## The deep job at epsilon = {args.epsilon:g}, N = {args.n_grains}, route {scene['step_route']}")
    print(f"({len(os.sched_getaffinity(0)) if allowed else '?'} cores)\n")
    print("| round | workers | wall (s) | CPU (s) | step check |\n|---:|---:|---:|---:|---:|")
    walls, cpus, results = {w: [] for w in WORKERS}, {w: [] for w in WORKERS}, {}
    for i in range(args.rounds):
        for workers in WORKERS:
            result, wall, cpu = job(scene, column, dt, workers)
            walls[workers].append(wall)
            cpus[workers].append(cpu)
            results.setdefault(workers, result)
            check = result[0].attrs["step_check"]
            print(f"| {i + 1} | {workers} | {wall:.1f} | {cpu:.1f} | {check:.3g} |", flush=True)
    (track, *tables), (beside, *tables_beside) = results[1], results[2]
    same = track.equals(beside) and track.attrs == beside.attrs
    assert same and all(a.equals(b) for a, b in zip(tables, tables_beside, strict=True)), "the ways differ"
    for workers in WORKERS:
        record.time(f"deep-job/workers={workers}/wall", walls[workers])
        record.time(f"deep-job/workers={workers}/cpu", cpus[workers])
    record.value("deep-job/step_check", float(track.attrs["step_check"]))
    median = {w: sorted(walls[w])[len(walls[w]) // 2] for w in WORKERS}
    print(f"\nmedian wall: {median[1]:.1f} s after, {median[2]:.1f} s beside; the same tables bit for bit")
    pairs = []
    with ProcessPoolExecutor(2) as pool:
        for _ in range(args.rounds):
            start = time.perf_counter()
            each = [wall for wall, _ in pool.map(job_alone, [scene] * 2, [args.epsilon] * 2, [dt] * 2)]
            pairs.append(time.perf_counter() - start)
            print(f"two jobs at once, one worker each: {pairs[-1]:.1f} s (each {each[0]:.1f}, {each[1]:.1f})")
    record.time("deep-job/pair/wall", pairs)
    for workers in WORKERS:  # a fresh interpreter each (spawned, not forked): its own peak
        with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
            rss = pool.submit(job_alone, scene, args.epsilon, dt, workers).result()[1]
        record.memory(f"deep-job/workers={workers}/max_rss", [rss])
        print(f"peak RSS of a job with workers={workers}: {rss:.0f} MB")
    _common.finish(record, args)


if __name__ == "__main__":
    main()
