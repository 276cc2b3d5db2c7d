"""The work model of chebyshev's moving window (the deep scene's runs): grain-matvecs,
seconds and arrays, for :func:`~granular_column.cost.request.request`."""

import numpy as np

from granular_column.cost.constants import section
from granular_column.cost.request import request
from granular_column.errors import ConfigError
from granular_column.models import theory
from granular_column.scenes.grid import interval_times

# The cost model of moving_run_cost, fitted to runs of ``python -m benchmarks.bench_deep`` (front to
# 0.9 N, outputs every 10; docs/benchmarks.md): the window behind the front is
# WINDOW_COEFFICIENT z_end^(e - gamma/2) z^(gamma/2), e = max(1/3, gamma/2). Seconds per
# grain-matvec and per output interval (the Python around the kernel), from CPU seconds on one
# core; memory: the job's baseline (cost.request.BASELINE_MB) and MB_PER_GRAIN (constants.json).
WINDOW_COEFFICIENT = 10.0

SECONDS_PER_GRAIN_MATVEC = section("moving")["seconds_per_grain_matvec"]

SECONDS_PER_INTERVAL = section("moving")["seconds_per_interval"]

MB_PER_GRAIN = section("moving")["mb_per_grain"]  # springs, the tridiagonal, copies: ~5 arrays of N


def moving_run_work(alpha, n_grains, depth, interval=10.0):
    """Predicted (grain-matvecs, output intervals) of a moving-window ``track_peaks`` run
    on the grid of the run (:func:`~granular_column.scenes.grid.interval_times`: every
    ``interval`` until the front passes ``depth``).

    Per interval: the window (``WINDOW_COEFFICIENT`` z_end^(e - gamma/2) z^(gamma/2) behind
    the front, at most the depth, plus the long-wave reach of one interval and 8 z^(1/3)
    ahead) times twice the degree, sqrt(lam_max) span / 2 + 10 a^(1/3) + 40 with a =
    sqrt(lam_max) span and lam_max ~ 4 z^gamma; over the last tenth the self-check's second
    window (twice as wide) triples it.
    """
    for key, value, low in (("alpha", alpha, 1.0), ("n_grains", n_grains, 2), ("interval", interval, 0.0)):
        if not (np.isfinite(value) and value > low):
            raise ConfigError(f"{key} must be > {low}, got {key}={value!r}")
    if not 0 < depth <= n_grains:
        raise ConfigError(f"depth must be in (0, n_grains={n_grains}], got depth={depth!r}")
    gamma = (alpha - 1) / alpha
    times = interval_times(interval, depth, alpha)
    z = np.maximum(theory.front_position(times, alpha), 1.0)
    exponent = max(1 / 3, gamma / 2)
    behind = WINDOW_COEFFICIENT * float(depth) ** (exponent - gamma / 2) * z ** (gamma / 2)
    ahead = z ** (gamma / 2) * interval + 8 * np.cbrt(z) + 32
    window = np.minimum(behind, z) + ahead
    a = 2 * z ** (gamma / 2) * interval
    degree = a / 2 + 10 * np.cbrt(a) + 40
    work = 2 * window * degree
    work[int(0.9 * len(work)) :] *= 3
    return float(work.sum()), len(times)


def moving_run_cost(alpha, n_grains, depth, interval=10.0):
    """(seconds of computation, MB of arrays) of a moving-window ``track_peaks`` run (see
    :func:`moving_run_work`), on one core: ``SECONDS_PER_GRAIN_MATVEC`` per grain-matvec
    plus ``SECONDS_PER_INTERVAL`` per interval; ``MB_PER_GRAIN * N``."""
    work, intervals = moving_run_work(alpha, n_grains, depth, interval)
    return SECONDS_PER_GRAIN_MATVEC * work + SECONDS_PER_INTERVAL * intervals, MB_PER_GRAIN * n_grains


def deep_job(alpha, n_grains, depth, interval=10.0) -> dict:
    """``{"mem_mb", "runtime"}`` of one deep run (rule track_deep)."""
    return request(*moving_run_cost(alpha, n_grains, depth, interval))
