"""The work model of a simulation of the linear column (rule simulate, the jobs that load its
fields, the nonlinear scene's linear prediction), for :func:`~granular_column.cost.request.request`.

A simulation's work is counted in grain updates, before it runs, from what the solver
will do: the active window follows the front (:meth:`Column.front_reach`), the highest
frequency of a window of m grains is at most ``2 m^(gamma/2)`` (Gershgorin), and

* ``chebyshev`` does ``2 (a/2 + 10 a^(1/3) + 30)`` products with A per output interval,
  ``a = omega * span`` (the series length of :func:`propagator_coefficients`, an upper
  bound: a loose ``tol`` cuts it shorter);
* a stepper (verlet, rkn4, rk4, gear5) takes ``span / dt`` steps;
* ``dop853`` and ``modal`` are counted as ``omega * span`` per grain, like chebyshev
  without the constant terms.

The seconds per grain update of each method (``SECONDS_PER_UPDATE``) are measured by
``tools/fit_resources.py`` (constants.json; docs/benchmarks.md); a simulate job holds
``ARRAY_COPIES`` times its fields above the baseline (the result's arrays plus part of a copy
on saving).
"""

import numpy as np

from granular_column.cost.constants import section
from granular_column.cost.request import LIGHT_BASELINE_MB, request
from granular_column.errors import ConfigError
from granular_column.models.column import Column
from granular_column.solvers.window import window_size

SECONDS_PER_UPDATE = section("linear")["seconds_per_update"]
ARRAY_COPIES = 1.5


def _grains_and_omega(column: Column, times: np.ndarray, window: bool):
    """Grains computed in each output interval and their highest frequency (upper bound)."""
    n = column.n_grains
    if window:
        m = window_size(column, 1.0, times)
    else:
        m = np.full(times.shape, float(n))
    return m, 2.0 * m ** (column.gamma / 2)


def grain_updates(alpha: float, n_grains: int, times, method: str, options: dict | None = None) -> float:
    """The work of one simulation in grain updates (see the module docstring)."""
    options = dict(options or {})
    if method not in SECONDS_PER_UPDATE:
        raise ConfigError(f"method={method!r} has no cost model; known: {sorted(SECONDS_PER_UPDATE)}")
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size == 0 or np.any(np.diff(times) < 0) or times[0] < 0:
        raise ConfigError(f"times must be a non-empty increasing sequence >= 0, got {times[:5]}...")
    column = Column(alpha, n_grains)
    spans = np.diff(np.concatenate([[0.0], times]))
    m, omega = _grains_and_omega(column, times, options.get("window", True))
    a = omega * spans
    if method == "chebyshev":
        per_grain = 2 * (a / 2 + 10 * np.cbrt(a) + 30) * (spans > 0)
    elif method in ("dop853", "modal"):
        per_grain = a
    else:
        dt = float(options.get("dt", 0.01))
        if not dt > 0:
            raise ConfigError(f"options['dt']={dt!r} must be > 0")
        per_grain = np.ceil(spans / dt)
    return float(np.sum(m * per_grain))


def simulation_seconds(alpha, n_grains, times, method, options=None) -> float:
    """The model's computing time of one simulation (start-up excluded)."""
    return SECONDS_PER_UPDATE[method] * grain_updates(alpha, n_grains, times, method, options)


def fields_mb(n_outputs: int, n_grains: int) -> float:
    """Size of the fields w and v of a simulation, in MB (float64)."""
    return 2 * 8 * n_outputs * n_grains / 1e6


def simulation(alpha, n_grains, times, method, options=None) -> dict:
    """``{"mem_mb", "runtime"}`` of one simulation job (rule simulate, nonlinear_linear)."""
    seconds = simulation_seconds(alpha, n_grains, times, method, options)
    return request(seconds, ARRAY_COPIES * fields_mb(len(times), n_grains))


def fields_job(n_outputs: int, n_grains: int) -> dict:
    """A job that loads one simulation's fields and reduces them (peaks, pulses, Figs 1-2)."""
    arrays = fields_mb(n_outputs, n_grains)
    # a few passes over the arrays, counted at 1 s per 100 MB (chosen; tools/fit_resources.py
    # --results checks it against the jobs' benchmark records)
    return request(arrays / 100, ARRAY_COPIES * arrays, baseline_mb=LIGHT_BASELINE_MB)
