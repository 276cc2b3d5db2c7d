"""Fingerprints of a few short runs, one per way the steppers run, to show that a refactor
leaves every run the same bit for bit: run it at two commits and compare the lines.

Each run's peak track (every column, every output) is hashed with SHA-256: rkn4 under the
moving window with the step control and the window's own step (the deep scene's options),
verlet on a damped column in the moving window, gear5 in the moving window, rk4 and
chebyshev in the growing window.

    python -m tools.run_fingerprint
    python -m tools.run_fingerprint --linear-moving   # also chebyshev's moving window (the linear cone)
    git stash; python -m tools.run_fingerprint; git stash pop   # the same lines: the same runs
"""

import hashlib
import sys

import numpy as np

from granular_column import Column, HertzColumn, stable_dt
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.solvers.run import observe

RUNS = {
    "rkn4 moving, pulse_steps, window_step": (
        HertzColumn(1.5, 5000, 100.0),
        "rkn4",
        {"window": "moving", "pulse_steps": 8, "window_step": True},
    ),
    "verlet moving, damped": (HertzColumn(1.5, 5000, 30.0, damping=0.02), "verlet", {"window": "moving"}),
    "gear5 moving": (HertzColumn(1.5, 3000, 1.0), "gear5", {"window": "moving"}),
    "rk4 growing": (HertzColumn(1.5, 3000, 1.0), "rk4", {"window": True}),
    "chebyshev growing, linear": (Column(2.0, 3000), "chebyshev", {"window": True}),
}
# With --linear-moving: the linear cone's runs of the one moving-window driver, on the free end
# and on a coasting ghost (chebyshev's ExactState carries it)
LINEAR_MOVING = {
    "chebyshev moving, linear": (Column(2.0, 3000), "chebyshev", {"window": "moving"}),
    "chebyshev moving, coast": (Column(5.0, 16000), "chebyshev", {"window": "moving", "back_bc": "coast"}),
}


def fingerprint(column, method, options, front=1500):
    """SHA-256 (16 hex digits) of the peak track of one run until the front reaches ``front``."""
    times = np.arange(10.0, float(theory.front_arrival_time(front, 1.5)), 10.0)
    if method != "chebyshev":
        options = {"dt": 0.5 * stable_dt(column, method), **options}
    track = observe(column, times, [PeakTrack(times)], method, **options).results[0].to_numpy()
    return hashlib.sha256(np.ascontiguousarray(track).tobytes()).hexdigest()[:16]


def main():
    runs = {**RUNS, **(LINEAR_MOVING if "--linear-moving" in sys.argv[1:] else {})}
    for name, (column, method, options) in runs.items():
        print(f"{fingerprint(column, method, options)}  {name}")


if __name__ == "__main__":
    main()
