"""The largest stable time step of the explicit methods, by bisection on actual runs."""

import logging
import time
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from granular_column.models.column import Column
from granular_column.solvers import UnstableIntegrationError, simulate, stable_dt
from granular_column.studies import timing
from granular_column.studies.variants import as_variants, warm_up

LOG = logging.getLogger("granular_column")
# The first bracket of stability_limit, in units of the method's bound (stable_dt)
BRACKET = (0.7, 1.3)


@dataclass(frozen=True)
class StabilityTest:
    """How a run is judged stable, and how the limit is searched for.

    A run starts from :func:`high_mode_state` (``seed``, ``power``) and is stable if its
    energy stays below ``energy_growth`` times the initial one at each of ``checks`` equally
    spaced times over ``periods`` periods of the column's fastest mode. The bisection stops
    when its bracket is ``rel_tol`` wide (relative).
    """

    periods: float = 200
    energy_growth: float = 10.0
    checks: int = 20
    rel_tol: float = 0.01
    seed: int = 0
    power: int = 4

    @classmethod
    def of(cls, test) -> "StabilityTest":
        """``test`` itself, or a StabilityTest from a config dict (``None``: the defaults)."""
        return test if isinstance(test, cls) else cls(**(test or {}))


def high_mode_state(column: Column, seed=0, power=4) -> tuple[np.ndarray, np.ndarray]:
    """A random displacement filtered towards the fast modes, (A / omega_max^2)^power r,
    scaled to max |w| = 1, at rest. Every mode is excited, the fastest the most."""
    rng = np.random.default_rng(seed)
    w = rng.standard_normal(column.n_grains)
    lam = column.omega_max**2
    for _ in range(power):
        w = column.apply(w) / lam
    return w / np.abs(w).max(), np.zeros(column.n_grains)


def starting_state(column: Column, test: StabilityTest):
    return high_mode_state(column, test.seed, test.power)


def stays_stable(column, method, options, dt, state, test: StabilityTest):
    """Run ``test.periods`` periods of omega_max from ``state`` at step ``dt`` on the whole
    column; stable if the energy stays finite and below ``test.energy_growth`` times its
    initial value at each check. The checks fall on whole steps (a stepper shortens its step
    to fit each output interval, which would move dt), so the run lasts ``test.periods``
    periods rounded up to ``test.checks`` times a whole number of steps.
    Returns (stable, t_stop, wall_s).
    """
    per_check = int(np.ceil(test.periods * 2 * np.pi / column.omega_max / dt / test.checks))
    times = dt * per_check * np.arange(1, test.checks + 1)
    reached = [0.0]
    start = time.perf_counter()
    try:
        simulate(
            column,
            times,
            method,
            w0=state[0],
            v0=state[1],
            window=False,
            dt=dt,
            max_energy_growth=test.energy_growth - 1,
            progress=lambda t, _: reached.__setitem__(0, t),
            **options,
        )
    except UnstableIntegrationError:
        return False, reached[0], time.perf_counter() - start
    return True, times[-1], time.perf_counter() - start


def stability_limit(column, method, options=None, test=None, *, max_factor=16.0, state=None) -> dict:
    """Largest stable dt of an explicit method on ``column``, by bisection on actual runs.

    The bracket starts at the method's bound (:func:`stable_dt`) times ``BRACKET`` and is
    widened by 1.5 until it holds a stable and an unstable step (up to ``max_factor`` times
    the bound), then halved (geometrically) until its ends differ by ``test.rel_tol``.
    Returns dt_max (the largest stable step found), dt_fail (the smallest unstable one; NaN
    if none below max_factor times the bound), the bound, and the number of runs and their time.
    """
    options = dict(options or {})
    test = StabilityTest.of(test)
    state = starting_state(column, test) if state is None else state
    bound = stable_dt(column, method, **options)
    runs, wall = 0, 0.0
    memo = {}

    def stable(dt):
        nonlocal runs, wall
        if dt not in memo:
            ok, _, seconds = stays_stable(column, method, options, dt, state, test)
            memo[dt] = ok
            runs += 1
            wall += seconds
        return memo[dt]

    def limit(lo, hi):
        return {
            "dt_max": lo,
            "dt_fail": hi,
            "dt_bound": bound,
            "omega_max": column.omega_max,
            "h_max": lo * column.omega_max,
            "h_bound": bound * column.omega_max,
            "runs": runs,
            "wall_s": wall,
        }

    lo, hi = BRACKET[0] * bound, BRACKET[1] * bound
    while not stable(lo):
        hi, lo = lo, lo / 1.5
        if lo < 1e-3 * bound:
            raise RuntimeError(f"{method} {options}: unstable even at dt={lo:.3g} (bound {bound:.3g})")
    while stable(hi):
        lo, hi = hi, hi * 1.5
        if hi > max_factor * bound:
            return limit(lo, np.nan)
    while hi / lo > 1 + test.rel_tol:
        mid = np.sqrt(lo * hi)
        if stable(mid):
            lo = mid
        else:
            hi = mid
    return limit(lo, hi)


def _row(variant, column, test, limit):
    return {
        "method": variant.label,
        "alpha": column.alpha,
        "n_grains": column.n_grains,
        "periods": test.periods,
        "energy_growth": test.energy_growth,
        **limit,
    }


def stability_map(variants, alphas, sizes, test=None, log=LOG) -> pd.DataFrame:
    """:func:`stability_limit` for every variant (config entries or Variants), alpha and
    column size; one row each."""
    test = StabilityTest.of(test)
    rows = []
    for alpha in alphas:
        for n in sizes:
            column = Column(alpha, n)
            state = starting_state(column, test)
            for variant in as_variants(variants):
                warm_up(variant, column)
                limit = stability_limit(column, variant.method, variant.options, test, state=state)
                rows.append(_row(variant, column, test, limit))
                log.info(
                    "%s alpha=%g N=%d: omega_max*dt_max=%.4f (bound %.4f), %d runs in %.2f s",
                    variant.label,
                    alpha,
                    n,
                    limit["h_max"],
                    limit["h_bound"],
                    limit["runs"],
                    limit["wall_s"],
                )
    return pd.DataFrame(rows)


def run_length_scan(variants, alpha, n_grains, periods, test=None, log=LOG) -> pd.DataFrame:
    """Measured omega_max*dt_max of each variant against the length of the test run (the
    ``periods`` replace ``test.periods``), on one column."""
    test = StabilityTest.of(test)
    column = Column(alpha, n_grains)
    state = starting_state(column, test)
    rows = []
    for variant in as_variants(variants):
        warm_up(variant, column)
        for p in periods:
            run = replace(test, periods=p)
            limit = stability_limit(column, variant.method, variant.options, run, state=state)
            rows.append(_row(variant, column, run, limit))
            log.info(
                "%s, %g periods: omega_max*dt_max=%.4f, %d runs in %.2f s",
                variant.label,
                p,
                limit["h_max"],
                limit["runs"],
                limit["wall_s"],
            )
    return pd.DataFrame(rows)


# A limit of the table (its test, method, column and run length), and the columns of its
# timing file (granular_column.studies.timing): the rest is deterministic, the runs counted too.
STABILITY_KEYS = ["test", "method", "alpha", "n_grains", "periods"]
STABILITY_TIMING = ["wall_s"]
STABILITY_COLUMNS = [
    "test",
    "method",
    "alpha",
    "n_grains",
    "periods",
    "energy_growth",
    "omega_max",
    "dt_max",
    "dt_fail",
    "dt_bound",
    "h_max",
    "h_bound",
    "runs",
    "wall_s",
]


def split(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(accuracy, timing) of a stability table with its ``test`` column (:func:`timing.split`)."""
    return timing.split(table[STABILITY_COLUMNS], STABILITY_KEYS, STABILITY_TIMING)


def join(accuracy: pd.DataFrame, times: pd.DataFrame) -> pd.DataFrame:
    """The stability table again from its two files (:func:`timing.join`)."""
    return timing.join(accuracy, times, STABILITY_KEYS)[STABILITY_COLUMNS]
