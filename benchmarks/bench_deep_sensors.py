"""One deep epsilon's CPU time with its sensors: the two runs it took before (the peak track
with its step check, ``scenes.nonlinear.measure_peaks``; then a second run through the
sensors' records, ``scenes.nonlinear_deep.measure_passages``) against the one run that
records them inside its output intervals (``scenes.nonlinear_deep.measure_deep``), on the
deep scene's config (``nonlinear_deep``: its options, sensors and step) at N = ``--n-grains``
(default 10^5; stop_depth 0.899 N, the sensors above it), interleaved ``--repeats`` times.

Pinned to one core; each run appends a record (benchmarks/results/deep_sensors/).

    python -m benchmarks.bench_deep_sensors [--n-grains N] [--epsilon E] [--repeats R]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import time

import numpy as np
import yaml

from granular_column import HertzColumn
from granular_column.scenes import nonlinear, nonlinear_deep
from granular_column.scenes.grid import interval_times


def scene(n):
    config = yaml.safe_load(_common.CONFIG.read_text())
    deep = nonlinear_deep.deep_scene(config)
    deep.update(n_grains=n, stop_depth=int(0.899 * n), sensors=[g for g in deep["sensors"] if g < 0.5 * n])
    return deep


def two_runs(deep, column, dt):
    times = interval_times(deep["interval"], deep["stop_depth"], deep["alpha"])
    track, _ = nonlinear.measure_peaks(
        column, times, deep["method"], stop_depth=deep["stop_depth"], peak_tol=deep.get("peak_tol"),
        dt=dt, **deep["options"],
    )  # fmt: skip
    maxima, _ = nonlinear_deep.measure_passages(
        column, deep["sensors"], track, deep["interval"], deep["sensor_interval"], deep["method"], dt=dt,
        **deep["options"],
    )  # fmt: skip
    return track, maxima


def one_run(deep, column, dt):
    track, maxima, _ = nonlinear_deep.measure_deep(deep, column, dt)
    return track, maxima


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--n-grains", type=int, default=100_000)
    parser.add_argument("--epsilon", type=float, default=1.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    record = _common.start("deep_sensors", args)
    deep = scene(args.n_grains)
    column = HertzColumn(deep["alpha"], deep["n_grains"], args.epsilon)
    dt = nonlinear.scene_step(deep, args.epsilon)
    routes = {"two_runs": two_runs, "one_run": one_run}
    cpu = {name: [] for name in routes}
    results = {}
    small = scene(3000)
    for route in routes.values():  # warm-up: loads (or compiles) the kernels
        route(small, HertzColumn(small["alpha"], 3000, args.epsilon), nonlinear.scene_step(small, args.epsilon))
    for _ in range(args.repeats):
        for name, route in routes.items():
            start = time.process_time()
            results[name] = route(deep, column, dt)
            cpu[name].append(time.process_time() - start)
            print(f"{name}: {cpu[name][-1]:.2f} s CPU", flush=True)
    for name in routes:
        record.time(f"{name}_cpu", cpu[name])
    ratio = np.median(cpu["one_run"]) / np.median(cpu["two_runs"])
    record.value("one_over_two", float(ratio))
    old, new = results["two_runs"][1], results["one_run"][1]
    change = float((new[["force_max", "v_max"]] - old[["force_max", "v_max"]]).abs().max().max())
    record.value("maxima_change", change)
    print(f"median one run / two runs: {ratio:.3f}; sensors at {deep['sensors']}; maxima change {change:.3g}")
    print(new.to_string(index=False))
    _common.finish(record, args)


if __name__ == "__main__":
    main()
