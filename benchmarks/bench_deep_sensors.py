"""One deep epsilon's CPU time with its sensors, and what a sensor's sample inside an output
interval costs (``hertz.sub_sample_s`` of cost/constants.json):

- ``one_run``: ``scenes.nonlinear_deep.measure_deep`` (the peak track with its step check,
  and the sensors recorded inside its output intervals) on the deep scene's config
  (``nonlinear_deep``: its options, sensors and step) at N = ``--n-grains`` (default 10^5;
  stop_depth 0.899 N, the sensors above N / 2), ``--repeats`` times. The route it replaced
  (a second run through the sensors' records, ``measure_passages``) was timed beside it,
  interleaved, by this benchmark at commit 5e53403 (its records: ``two_runs_cpu``);
- ``sub_sample``: the growing window's run (N = 3000, the deep scene's step) with the
  PassageSensors at 10, 100, 1000 and without them, interleaved: the difference per sample.

Pinned to one core; each run appends a record (benchmarks/results/deep_sensors/).

    python -m benchmarks.bench_deep_sensors [--n-grains N] [--epsilon E] [--repeats R]
"""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import time

import numpy as np
import yaml

from granular_column import HertzColumn
from granular_column.measure.observers import PeakTrack
from granular_column.measure.passages import PassageSensors
from granular_column.scenes import nonlinear, nonlinear_deep
from granular_column.scenes.grid import interval_times
from granular_column.solvers.run import observe


def scene(n):
    config = yaml.safe_load(_common.CONFIG.read_text())
    deep = nonlinear_deep.deep_scene(config)
    deep.update(n_grains=n, stop_depth=int(0.899 * n), sensors=[g for g in deep["sensors"] if g < 0.5 * n])
    return deep


def sampled_run(deep, column, dt, sensors):
    """The growing window's peak track to stop_depth, with or without the PassageSensors;
    returns the samples they took."""
    times = interval_times(deep["interval"], deep["stop_depth"], deep["alpha"])
    track = PeakTrack(times, deep["stop_depth"])
    fine = nonlinear.sample_times(times, nonlinear.sensor_samples(deep["interval"], deep["sensor_interval"]))
    extra = [PassageSensors(column, deep["sensors"], track, fine, deep["interval"])] if sensors else []
    run = observe(
        column, times, [track, *extra], deep["method"], dt=dt, pulse_steps=deep["options"]["pulse_steps"]
    )
    return len(run.results[1][1]) if sensors else 0


def main():
    parser = _common.parser(__doc__)
    parser.add_argument("--n-grains", type=int, default=100_000)
    parser.add_argument("--epsilon", type=float, default=1.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    record = _common.start("deep_sensors", args)
    deep, small = scene(args.n_grains), scene(3000)
    column, small_column = (HertzColumn(s["alpha"], s["n_grains"], args.epsilon) for s in (deep, small))
    dt = nonlinear.scene_step(deep, args.epsilon)
    nonlinear_deep.measure_deep(small, small_column, nonlinear.scene_step(small, args.epsilon))  # warm-up
    cpu = {"one_run": [], "with_sensors": [], "without": []}
    samples = 0
    for _ in range(args.repeats):
        start = time.process_time()
        _, maxima, _ = nonlinear_deep.measure_deep(deep, column, dt)
        cpu["one_run"].append(time.process_time() - start)
        print(f"one run: {cpu['one_run'][-1]:.2f} s CPU", flush=True)
        for key in ("with_sensors", "without"):
            start = time.process_time()
            samples = max(samples, sampled_run(small, small_column, dt, key == "with_sensors"))
            cpu[key].append(time.process_time() - start)
    for key, values in cpu.items():
        record.time(f"{key}_cpu", values)
    per_sample = (np.median(cpu["with_sensors"]) - np.median(cpu["without"])) / samples
    record.value("sub_sample_s", float(per_sample), "s")
    print(f"sensors at {deep['sensors']}:\n{maxima.to_string(index=False)}")
    print(f"a sub-sample: {per_sample * 1e6:.1f} us ({samples} samples at N = 3000)")
    _common.finish(record, args)


if __name__ == "__main__":
    main()
