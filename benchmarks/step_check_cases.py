"""What the step check's benchmark (``bench_step_check``) runs and reads: one column and method
at a fraction of its stable step (:class:`Case`: the run, its companions, the true error against
dt / REFINE), and the readings of a check (:func:`tie_rows`, :func:`depth_cover`)."""

from benchmarks import _common  # noqa: I001  (first: it sets the thread counts)

import time

import numpy as np
import yaml

from granular_column import HertzColumn, stable_dt
from granular_column.measure.observers import PeakTrack
from granular_column.measure.peaks import MAX_TIES, depth_error, tie_jumps, track_deviation
from granular_column.scenes.grid import interval_times
from granular_column.solvers import step_check
from granular_column.solvers.run import observe
from granular_column.solvers.step_control import refined_options

QUANTITIES = ["z_w", "w_max", "z_v", "v_max"]
# the reference: this many times finer (dt / REFINE, REFINE times the steps per passage)
REFINE = 8
# the methods' orders (step_check.ORDERS has rkn4's alone: verlet's is given, as the caller would)
ORDER = {"rkn4": 4.0, "verlet": 2.0, "rk4": 4.0}


def scene():
    return yaml.safe_load(_common.CONFIG.read_text())["nonlinear"]


class Case:
    """One column and method: the run at ``fraction`` of its stable step (with pulse_steps),
    its track's times, and a timed run function for the step check."""

    def __init__(self, method, fraction, pulse_steps, epsilon, n, alpha):
        self.column = HertzColumn(alpha, n, epsilon)
        self.method = method
        self.stable = stable_dt(self.column, method)
        self.options = {"dt": fraction * self.stable, "pulse_steps": pulse_steps}
        depth = 0.3 * n
        times = interval_times(10, depth, alpha)
        t0 = time.perf_counter()
        self.track = observe(self.column, times, [PeakTrack(times, depth)], method, **self.options).results[0]
        self.run_s = time.perf_counter() - t0
        self.times = self.track["t"].to_numpy()
        self.spent = 0.0

    def run(self, options, count=None, method=None):
        head = self.times if count is None else self.times[:count]
        t0 = time.perf_counter()
        observers = [PeakTrack(head, ties=True)]
        track = observe(self.column, head, observers, method or self.method, **options).results[0]
        self.spent += time.perf_counter() - t0
        return track

    def estimate(self, route):
        self.spent = 0.0
        check = step_check.estimate_step_error(
            self.run,
            self.track,
            self.options,
            QUANTITIES,
            method=self.method,
            stable_dt=self.stable,
            compare=track_deviation(self.column.alpha),
            max_ties=MAX_TIES,
            route=route,
            order=ORDER[self.method],
            jumps=tie_jumps,
        )
        return check, self.spent / self.run_s

    def true_error(self, values=None):
        """The largest relative deviation of each quantity from the run at dt / REFINE (ties out)."""
        reference = self.run(refined_options(self.options, factor=REFINE, shadow=False))
        values = self.track if values is None else values
        n = min(len(values), len(reference))
        deviation = track_deviation(self.column.alpha)(
            values[QUANTITIES].to_numpy()[:n], reference[QUANTITIES].to_numpy()[:n]
        )
        return np.nan_to_num(deviation, nan=0.0).max(axis=0), reference


def tie_rows(check, shown=6):
    """The rows that took a tie's jump: how many, and the first ``shown``."""
    ties = list(check.ties)
    return f"{len(ties)}: {ties[:shown]}{' ...' if len(ties) > shown else ''}"


def depth_cover(check, track, reference, alpha):
    """The coarse route's depth bound over the depth's true error, row by row, in grains: the
    least over the rows and both depths (z_w, z_v), of the row's own smooth estimate (its tie
    jumps taken out), of their running maximum over the outputs, of their largest within
    TIE_WINDOW outputs (``measure.peaks.depth_error``, what ``tie_jumps`` takes) and of the
    run's largest, where the true error exceeds 1e-8 grains (rounding) and the row is no lobe
    tie."""
    smooth = check.estimates - (0.0 if check.jumps is None else check.jumps)
    n = min(len(smooth), len(reference))
    lobes = np.isnan(
        track_deviation(alpha)(track[QUANTITIES].to_numpy()[:n], reference[QUANTITIES].to_numpy()[:n])
    ).any(axis=1)
    own, running, window, whole = [np.inf], [np.inf], [np.inf], [np.inf]
    for col, q in ((0, "z_w"), (2, "z_v")):
        z = track[q].to_numpy()[:n]
        true = np.abs(z - reference[q].to_numpy()[:n])
        bound = smooth[:n, col] * np.abs(z)
        seen = (true > 1e-8) & ~lobes
        if seen.any():
            own.append(float((bound[seen] / true[seen]).min()))
            running.append(float((np.maximum.accumulate(bound)[seen] / true[seen]).min()))
            window.append(float((depth_error(smooth[:n, col], z)[seen] / true[seen]).min()))
            whole.append(float(bound.max() / true[seen].max()))
    return min(own), min(running), min(window), min(whole)
