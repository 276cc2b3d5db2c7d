"""The work models of the studies (stability, work-precision of the linear and of the nonlinear
column), for :func:`~granular_column.cost.request.request`.

A stability job's work is that of its bisection (:func:`bisection_runs` runs of every method
on every column); a work-precision job's time is bounded by its own config (every method's
sweep stops before a run of more than ``max_run_matvecs``), so it asks for that bound without
the time safety factor. The memory per grain of ``stability_map`` and of ``work_precision`` (the
modal method's dense eigenvectors, far more than the fields) is measured by
``tools/fit_resources.py --results`` on a finished ``snakemake all`` (constants.json,
docs/benchmarks.md).
"""

import math

import numpy as np

from granular_column.cost import hertz, linear
from granular_column.cost.constants import section
from granular_column.cost.request import SAFETY, request
from granular_column.models.hertz import HertzColumn
from granular_column.scenes.grid import interval_times
from granular_column.solvers import METHODS, stable_dt
from granular_column.studies import work_precision
from granular_column.studies.stability import BRACKET, StabilityTest

STABILITY_BYTES_PER_GRAIN = section("studies")["stability_bytes_per_grain"]
WORK_PRECISION_MB_PER_GRAIN = section("studies")["work_precision_mb_per_grain"]


def bisection_runs(rel_tol: float) -> int:
    """Runs of :func:`studies.stability.stability_limit`: the bracket ``BRACKET`` x bound,
    halved geometrically to ``rel_tol``, plus two to check its ends and two to widen it."""
    low, high = BRACKET
    return 4 + math.ceil(math.log2(math.log(high / low) / math.log1p(rel_tol)))


def stability_updates(sizes, methods, periods, rel_tol) -> float:
    """Grain updates of a stability study, in verlet-equivalent units: every method, on
    the whole column of every size, for every run of its bisection, each of ``periods``
    periods of omega_max at the bracket's lower end (the smallest step of the first
    bracket, so the most steps a run takes)."""
    runs = bisection_runs(rel_tol)
    total = 0.0
    for entry in methods:
        interval = METHODS[entry["method"]].stability_interval(**entry.get("options", {}))
        steps_per_period = 2 * math.pi / (BRACKET[0] * interval)
        rate = linear.SECONDS_PER_UPDATE[entry["method"]] / linear.SECONDS_PER_UPDATE["verlet"]
        for n in sizes:
            for p in np.atleast_1d(periods):
                total += rate * runs * n * float(p) * steps_per_period
    return total


def stability_job(sizes, methods, test, periods=None) -> dict:
    """``{"mem_mb", "runtime"}`` of stability_map (one alpha) or stability_run_length: the
    study's ``test`` (a :class:`StabilityTest` or its config) on columns of ``sizes``, runs of
    ``periods`` (default: the test's)."""
    test = StabilityTest.of(test)
    periods = test.periods if periods is None else periods
    seconds = linear.SECONDS_PER_UPDATE["verlet"] * stability_updates(sizes, methods, periods, test.rel_tol)
    state_mb = STABILITY_BYTES_PER_GRAIN * max(sizes) / 1e6
    return request(seconds, linear.ARRAY_COPIES * state_mb)


def sweep_seconds(n_methods: int, sweep: dict) -> float:
    """The most a study's sweeps take, from their settings (no sweep stops on a wall time):
    a fixed-step method's runs below its bound do at most ``max_run_matvecs`` / (1 - ratio)
    grain matvecs in all (each run ``ratio`` times the work of the next, the last at most
    ``max_run_matvecs``), ``repeats`` times, at the slowest stepper's rate per grain matvec
    (gear5's, one matvec a step); its probe, its warm-up and the reference are counted as one
    run of ``max_run_matvecs`` each. A method without a step is counted as a fixed-step one
    (its values are the config's: their cost is the config's to keep within this). The
    settings not in ``sweep`` are :class:`~granular_column.studies.work_precision.SweepSettings`'."""
    settings = work_precision.SweepSettings.of(sweep)
    run = linear.SECONDS_PER_UPDATE["gear5"] * settings.max_run_matvecs
    per_method = settings.repeats * run * (1 / (1 - settings.ratio) + 1) + run
    return run + n_methods * per_method


def work_precision_job(n_outputs: int, n_grains: int, n_methods: int, sweep: dict) -> dict:
    """``{"mem_mb", "runtime"}`` of work_precision at one alpha: the bound of its sweeps;
    its memory per grain of the column (measured), or three copies of the fields."""
    held_mb = max(
        WORK_PRECISION_MB_PER_GRAIN * n_grains,
        linear.ARRAY_COPIES * 3 * linear.fields_mb(n_outputs, n_grains),
    )
    return request(sweep_seconds(n_methods, sweep), held_mb, safety=1.0)


def nonlinear_work_precision_job(scene: dict, epsilon: float, study: dict) -> dict:
    """``{"mem_mb", "runtime"}`` of nonlinear_work_precision at one epsilon: the bound of its
    sweeps, plus its reference (:func:`granular_column.studies.nonlinear_precision.reference`),
    which nothing bounds, so it gets the time safety factor: rkn4 at three steps (the output
    interval over 2^i whole steps, h = ``reference_fraction`` of the bound the middle one) and,
    counted always (it runs where a contact opens), dop853 at ``reference_rtol`` and ten times
    that, by the Hertz work model (dop853 at its rate measured at rtol = 1e-8). Memory: the
    three rkn4 runs' fields, their two extrapolations and a sweep run's, ``ARRAY_COPIES``
    each."""
    alpha, n_grains, interval = scene["alpha"], scene["n_grains"], scene["interval"]
    times = interval_times(interval, study["stop_depth"], alpha)
    bound = stable_dt(HertzColumn(alpha, n_grains, float(epsilon)), "rkn4")
    steps = math.ceil(interval / (2 * study["reference_fraction"] * bound))
    args = (alpha, n_grains, times[-1], epsilon)
    dts = [interval / (steps * 2**i) for i in range(3)]
    rkn4 = [hertz.run_cost(*args, "rkn4", dt=dt, output_every=interval) for dt in dts]
    dop853 = 2 * hertz.run_cost(*args, "dop853", output_every=interval)[0]  # reference_rtol and 10 x
    reference_s = sum(seconds for seconds, _ in rkn4) + dop853
    seconds = sweep_seconds(len(study["methods"]), study["sweep"]) + SAFETY * reference_s
    held_mb = linear.ARRAY_COPIES * 6 * linear.fields_mb(len(times), n_grains)
    return request(seconds, held_mb, safety=1.0)
