"""The peak tracks (z_w, w_max, z_v, v_max at every output) of a short run of every stepper on a
10^4-grain Hertz column, as the nonlinear scene runs it (0.9 stable_dt, pulse_steps 20, outputs
every 1, to depth 2000), printed as JSON: run it at two commits to see what a change of the
numerics moves (``--compare``: the largest relative change of each column over the track).

    python -m tools.stepper_peaks > before.json; (change); python -m tools.stepper_peaks > after.json
    python -m tools.stepper_peaks --compare before.json after.json
    python -m tools.stepper_peaks --factor 2 > half.json   # each method's own error: compare with it
"""

import argparse
import json

import numpy as np

from granular_column import HertzColumn, stable_dt
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.solvers.run import observe
from granular_column.solvers.steppers import STEPPER_VARIANTS

EPSILONS = (1.0, 100.0, 1.0e4)


def peaks(depth=2000.0, factor=1):
    """The tracks; ``factor``: at dt / factor and factor x pulse_steps (the step check's rerun)."""
    out = {}
    for eps in EPSILONS:
        column = HertzColumn(1.5, 10_000, eps)
        times = np.arange(1.0, float(theory.front_arrival_time(depth, 1.5)), 1.0)
        for method, extra in STEPPER_VARIANTS:
            dt = 0.9 * stable_dt(column, method, **extra) / factor
            options = {"dt": dt, "pulse_steps": 20 * factor, **extra}
            track = observe(column, times, [PeakTrack(times, depth)], method, **options).results[0]
            key = f"{method}{'/' + extra['corrector'] if extra else ''} eps={eps:g}"
            out[key] = track[["t", "z_w", "w_max", "z_v", "v_max"]].to_numpy().tolist()
    return out


def compare(before, after):
    for key, old in before.items():
        old, new = np.array(old), np.array(after[key])
        rows = min(len(old), len(new))  # (a run stops at the first output past the depth)
        old, new = old[:rows], new[:rows]
        rel = (np.abs(new[:, 1:] - old[:, 1:]) / np.abs(old[:, 1:])).max(axis=0)
        print(
            f"{key:24s} {rows} outputs to t={old[-1, 0]:g}: "
            + " ".join(
                f"{name}={r:.2e}" for name, r in zip(("z_w", "w_max", "z_v", "v_max"), rel, strict=True)
            )
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--compare", nargs=2, metavar=("BEFORE", "AFTER"))
    parser.add_argument("--factor", type=int, default=1, help="dt / factor, factor x pulse_steps")
    args = parser.parse_args()
    if args.compare:
        compare(*(json.load(open(path)) for path in args.compare))
        return
    print(json.dumps(peaks(factor=args.factor), indent=1))


if __name__ == "__main__":
    main()
