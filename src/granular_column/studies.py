"""Studies beyond the paper: speed against accuracy, and where the explicit methods break.

Two studies, each a set of plain functions (usable from a notebook; no Snakemake here):

* **Work-precision.** Every method is run on one task (the decay scene at one alpha) over a
  sweep of its accuracy setting: the time step of a fixed-step method, from its stability
  bound down; the tolerance of the others. Each point records the wall time and the error
  against an exact solution (the field, and the exponents beta1 and beta2 that the
  pipeline fits). :func:`work_precision` returns the table, :func:`pareto_front` marks the
  points no other point beats on both time and error.

* **Stability map.** The largest time step at which an explicit method stays stable is
  found by bisection on actual runs (:func:`stability_limit`), for columns of many sizes
  (:func:`stability_map`). A run starts from a random state filtered towards the fast modes
  (:func:`high_mode_state`; the paper's kick leaves them unexcited) and counts as stable if
  its energy stays below ``energy_growth`` times the initial one for ``periods`` periods
  of the column's fastest mode. Weak instabilities (Gear's, a narrow band of the
  fourth-order splitting) need long runs to show; :func:`predicted_limit` gives the step
  that a run of a given length can detect, from the method's one-step matrix.
"""

import logging
import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from granular_column import analysis, scenes
from granular_column.model import Column
from granular_column.solvers import METHODS, UnstableIntegrationError, simulate, stable_dt

LOG = logging.getLogger("granular_column")

# Table I gives the exponents to three digits: an error below half the last one is needed.
THREE_DIGITS = 5e-4


# --- methods and their settings ------------------------------------------------------------
@dataclass(frozen=True)
class Variant:
    """One method with fixed options (e.g. gear5 with corrector 3/20), swept over ``setting``.

    ``setting`` is ``dt`` for a fixed-step method, else the option the sweep varies
    (``tol``, ``rtol``); ``linked`` are options set in proportion to it (dop853's atol).
    """

    method: str
    options: dict = field(default_factory=dict)
    setting: str = "dt"
    values: tuple = ()
    linked: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        shape = [str(self.options[k]) for k in ("corrector",) if k in self.options]
        return " ".join([self.method, *shape])

    @property
    def explicit(self) -> bool:
        return METHODS[self.method].explicit

    def options_at(self, value) -> dict:
        """The method's options at one value of the setting."""
        return {**self.options, self.setting: value, **{k: f * value for k, f in self.linked.items()}}

    @classmethod
    def from_config(cls, entry: dict) -> "Variant":
        """From a config entry {method, options, setting, values, linked}."""
        method = entry["method"]
        if method not in METHODS:
            raise ValueError(f"unknown method={method!r}; known methods: {sorted(METHODS)}")
        explicit = METHODS[method].explicit
        setting = entry.get("setting", "dt" if explicit else "tol")
        if explicit and setting != "dt":
            raise ValueError(f"{method}: a fixed-step method is swept over dt, got setting={setting!r}")
        if not explicit and not entry.get("values"):
            raise ValueError(f"{method}: give the values of {setting!r} to sweep")
        return cls(
            method,
            dict(entry.get("options", {})),
            setting,
            tuple(entry.get("values", ())),
            dict(entry.get("linked", {})),
        )


def warm_up(variant: Variant, alpha: float):
    """Run the method once on a tiny column, so that JIT compilation is not timed."""
    column = Column(alpha, 64)
    value = 0.5 * stable_dt(column, variant.method, **variant.options) if variant.explicit else 1e-6
    simulate(column, [1.0, 2.0], variant.method, **variant.options_at(value))


# --- work-precision ------------------------------------------------------------------------
def decay_task(decay: dict, alpha: float) -> tuple[Column, np.ndarray]:
    """The decay scene at one alpha: the column and the output times."""
    return Column(alpha, decay["n_grains"]), scenes.scene_times(decay, alpha)


def exponents(times, w, v, lags, z_min) -> tuple[float, float]:
    """beta1 and beta2 as the pipeline fits them (central values); NaN if the fit fails."""
    track = analysis.peak_track(times, w, v)
    out = []
    for name in ("w", "v"):
        try:
            with np.errstate(all="ignore"):
                beta, _, _ = analysis.fit_exponent(track, name, lags, z_min)
        except (ValueError, np.linalg.LinAlgError):
            beta = np.nan
        out.append(beta if np.isfinite(beta) else np.nan)
    return out[0], out[1]


@dataclass
class Reference:
    """The exact solution of a task and what the pipeline measures on it."""

    times: np.ndarray
    w: np.ndarray
    beta1: float
    beta2: float
    wall_s: float

    @property
    def scale(self) -> float:
        return float(np.abs(self.w).max())


def reference(column, times, lags, z_min, method="chebyshev", **options) -> Reference:
    """The exact solution (Chebyshev series to tol 1e-13 by default) and its exponents."""
    options = {"tol": 1e-13, **options}
    start = time.perf_counter()
    result = simulate(column, times, method, **options)
    wall = time.perf_counter() - start
    beta1, beta2 = exponents(result.times, result.w, result.v, lags, z_min)
    return Reference(result.times, result.w, beta1, beta2, wall)


def timed_run(column, times, method, options, repeats=3, single_run_above_s=5.0):
    """Run ``method`` and time it: the minimum over ``repeats`` runs, or one run if the
    first takes longer than ``single_run_above_s``.

    Returns (result, wall_s, runs, error): ``result`` is None and ``error`` the message
    when the method went unstable; ``wall_s`` is then the time at which it was stopped.
    """
    walls = []
    result = None
    for i in range(repeats):
        start = time.perf_counter()
        try:
            out = simulate(column, times, method, **options)
        except UnstableIntegrationError as error:
            return None, time.perf_counter() - start, i + 1, str(error)
        walls.append(time.perf_counter() - start)
        result = out if result is None else result
        if walls[0] > single_run_above_s:
            break
    return result, min(walls), len(walls), ""


def field_error(result, ref: Reference) -> float:
    """max over outputs and grains of |w - w_exact|, relative to max |w_exact|."""
    return float(np.abs(result.w - ref.w).max() / ref.scale)


def _settings(variant: Variant, column, probe, start, ratio, max_points):
    """(value, bound): the setting's values, largest first; ``bound`` is stable_dt or NaN."""
    if not variant.explicit:
        for value in variant.values:
            yield value, np.nan
        return
    bound = stable_dt(column, variant.method, **variant.options)
    if probe:
        yield probe * bound, bound
    for k in range(max_points):
        yield start * ratio**k * bound, bound


def sweep(
    variant: Variant,
    column,
    times,
    ref: Reference,
    lags,
    z_min,
    *,
    repeats=3,
    single_run_above_s=5.0,
    target_error=1e-8,
    max_run_s=5.0,
    sweep_budget_s=30.0,
    probe=1.05,
    start=0.95,
    ratio=0.5,
    max_points=12,
    log=LOG,
) -> list[dict]:
    """One method's points of the work-precision chart.

    A fixed-step method is run at ``probe`` times its stability bound (a run that is
    expected to fail; kept whether it fails or not; ``probe=0`` skips it), then at
    ``start`` times the bound and ever smaller steps (factor ``ratio``), until the field
    error is below ``target_error``, or the next run would take longer than ``max_run_s``
    (the time of the last run scaled by the number of steps), or the sweep has used
    ``sweep_budget_s``. Other methods run at each of their ``values`` in turn, until the
    field error is below ``target_error`` or another point like the last would take the
    sweep past ``sweep_budget_s``. Every run is kept, unstable ones with the time at which
    they were stopped.
    """
    warm_up(variant, column.alpha)
    rows = []
    spent = 0.0
    last = None  # (value, wall) of the last stable run below the bound
    for value, bound in _settings(variant, column, probe, start, ratio, max_points):
        above = variant.explicit and value >= bound
        if not above:
            if spent > sweep_budget_s:
                log.info("%s: stopped, the sweep used its budget of %.0f s", variant.label, sweep_budget_s)
                break
            if last is not None and variant.explicit:
                predicted = last[1] * last[0] / value
                if predicted > max_run_s:
                    log.info(
                        "%s: stopped before dt=%.4g, which would take ~%.1f s > max_run_s=%g",
                        variant.label,
                        value,
                        predicted,
                        max_run_s,
                    )
                    break
        options = variant.options_at(value)
        result, wall, runs, error = timed_run(
            column,
            times,
            variant.method,
            options,
            repeats=1 if above else repeats,
            single_run_above_s=single_run_above_s,
        )
        spent += wall * runs
        row = {
            "method": variant.label,
            "alpha": column.alpha,
            "n_grains": column.n_grains,
            "setting_name": variant.setting,
            "setting": value,
            "dt_over_bound": value / bound if variant.explicit else np.nan,
            "wall_s": wall,
            "runs": runs,
        }
        if result is None:
            row.update(
                status="unstable",
                field_err=np.nan,
                beta1=np.nan,
                beta2=np.nan,
                grain_matvecs=np.nan,
                note=error.split(";")[0],
            )
        else:
            beta1, beta2 = exponents(result.times, result.w, result.v, lags, z_min)
            row.update(
                status="above_bound" if above else "ok",
                field_err=field_error(result, ref),
                beta1=beta1,
                beta2=beta2,
                grain_matvecs=result.work.get("grain_matvecs", np.nan),
                note="",
            )
        row["beta1_err"] = abs(row["beta1"] - ref.beta1)
        row["beta2_err"] = abs(row["beta2"] - ref.beta2)
        rows.append(row)
        log.info(
            "%s %s=%.4g: %s, %.3f s (min of %d), field error %.2e, |dbeta1| %.1e, |dbeta2| %.1e",
            variant.label,
            variant.setting,
            value,
            row["status"],
            wall,
            runs,
            row["field_err"],
            row["beta1_err"],
            row["beta2_err"],
        )
        if above or result is None:
            continue
        last = (value, wall)
        if row["field_err"] <= target_error:
            break
        if not variant.explicit and spent + wall * runs > sweep_budget_s:
            log.info(
                "%s: stopped, another point (~%.1f s) would exceed the budget of %.0f s",
                variant.label,
                wall * runs,
                sweep_budget_s,
            )
            break
    return rows


COLUMNS = [
    "method",
    "alpha",
    "setting_name",
    "setting",
    "status",
    "wall_s",
    "field_err",
    "beta1_err",
    "beta2_err",
    "beta_err",
    "pareto_field",
    "pareto_beta",
    "dt_over_bound",
    "beta1",
    "beta2",
    "beta1_ref",
    "beta2_ref",
    "runs",
    "grain_matvecs",
    "n_grains",
    "note",
]


def work_precision(
    decay: dict, alpha: float, variants, *, reference_options=None, log=LOG, **sweep_options
) -> pd.DataFrame:
    """The work-precision table of the decay scene at ``alpha``, every variant swept.

    ``decay`` is the config's decay scene (its n_grains, interval, stop_depth and fit);
    ``variants`` are :class:`Variant` or config entries; ``sweep_options`` go to :func:`sweep`.
    """
    column, times = decay_task(decay, alpha)
    lags, z_min = decay["fit"]["lags"], decay["fit"]["z_min"]
    ref = reference(column, times, lags, z_min, **(reference_options or {}))
    log.info(
        "alpha=%g N=%d, %d outputs to t=%g; reference in %.2f s: beta1=%.5f beta2=%.5f",
        alpha,
        column.n_grains,
        len(times),
        times[-1],
        ref.wall_s,
        ref.beta1,
        ref.beta2,
    )
    rows = []
    for variant in variants:
        variant = variant if isinstance(variant, Variant) else Variant.from_config(variant)
        rows += sweep(variant, column, times, ref, lags, z_min, log=log, **sweep_options)
    table = pd.DataFrame(rows).assign(beta1_ref=ref.beta1, beta2_ref=ref.beta2)
    return mark_pareto(table)[COLUMNS]


def mark_pareto(table: pd.DataFrame) -> pd.DataFrame:
    """Add beta_err = max(|dbeta1|, |dbeta2|) and the Pareto flags of both charts, per alpha."""
    table = table.copy()
    table["beta_err"] = table[["beta1_err", "beta2_err"]].max(axis=1, skipna=False)
    for error, flag in (("field_err", "pareto_field"), ("beta_err", "pareto_beta")):
        table[flag] = False
        for _, group in table.groupby("alpha"):
            ok = group[group["status"] == "ok"]
            table.loc[ok.index, flag] = pareto_front(ok, "wall_s", error)
    return table


def pareto_front(table: pd.DataFrame, cost="wall_s", error="field_err") -> pd.Series:
    """True for the rows that no other row beats on both ``cost`` and ``error`` (lower is
    better; a tie in both keeps the first). Rows with a NaN are never on the front."""
    valid = table[[cost, error]].notna().all(axis=1)
    order = table[valid].sort_values([cost, error], kind="stable")
    front = pd.Series(False, index=table.index)
    best = np.inf
    for index, value in order[error].items():
        if value < best:
            front[index] = True
            best = value
    return front


def fastest(table: pd.DataFrame, error="beta_err", target=THREE_DIGITS) -> pd.DataFrame:
    """Per alpha and method, the quickest ``ok`` point whose ``error`` is at most ``target``."""
    good = table[(table["status"] == "ok") & (table[error] <= target)]
    best = good.loc[good.groupby(["alpha", "method"])["wall_s"].idxmin()]
    return best.sort_values(["alpha", "wall_s"]).reset_index(drop=True)


# --- stability ------------------------------------------------------------------------------
def high_mode_state(column: Column, seed=0, power=4) -> tuple[np.ndarray, np.ndarray]:
    """A random displacement filtered towards the fast modes, (A / omega_max^2)^power r,
    scaled to max |w| = 1, at rest. Every mode is excited, the fastest the most."""
    rng = np.random.default_rng(seed)
    w = rng.standard_normal(column.n_grains)
    lam = column.omega_max**2
    for _ in range(power):
        w = column.apply(w) / lam
    return w / np.abs(w).max(), np.zeros(column.n_grains)


def stays_stable(column, method, options, dt, state, periods=200, energy_growth=10.0, checks=20):
    """Run ``periods`` periods of omega_max from ``state`` at step ``dt`` on the whole column.

    Stable: the energy stays finite and below ``energy_growth`` times its initial value at
    each of ``checks`` equally spaced times. The checks fall on whole steps (a stepper
    shortens its step to fit each output interval, which would move dt), so the run lasts
    ``periods`` periods rounded up to ``checks`` times a whole number of steps.
    Returns (stable, t_stop, wall_s).
    """
    per_check = int(np.ceil(periods * 2 * np.pi / column.omega_max / dt / checks))
    times = dt * per_check * np.arange(1, checks + 1)
    t_end = times[-1]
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
            max_energy_growth=energy_growth - 1,
            progress=lambda t, _: reached.__setitem__(0, t),
            **options,
        )
    except UnstableIntegrationError:
        return False, reached[0], time.perf_counter() - start
    return True, t_end, time.perf_counter() - start


def stability_limit(
    column,
    method,
    options=None,
    *,
    periods=200,
    energy_growth=10.0,
    checks=20,
    rel_tol=0.01,
    seed=0,
    power=4,
    max_factor=16.0,
    state=None,
) -> dict:
    """Largest stable dt of an explicit method on ``column``, by bisection on actual runs.

    The bracket starts at the method's bound (:func:`stable_dt`) times 0.7 and 1.3 and is
    widened by 1.5 until it holds a stable and an unstable step (up to ``max_factor`` times
    the bound), then halved (geometrically) until its ends differ by ``rel_tol``. Returns
    dt_max (the largest stable step found), dt_fail (the smallest unstable one; NaN if none
    below max_factor times the bound), the bound, and the number of runs and their time.
    """
    options = dict(options or {})
    state = high_mode_state(column, seed, power) if state is None else state
    bound = stable_dt(column, method, **options)
    runs, wall = 0, 0.0
    memo = {}

    def stable(dt):
        nonlocal runs, wall
        if dt not in memo:
            ok, _, seconds = stays_stable(column, method, options, dt, state, periods, energy_growth, checks)
            memo[dt] = ok
            runs += 1
            wall += seconds
        return memo[dt]

    lo, hi = 0.7 * bound, 1.3 * bound
    while not stable(lo):
        hi, lo = lo, lo / 1.5
        if lo < 1e-3 * bound:
            raise RuntimeError(f"{method} {options}: unstable even at dt={lo:.3g} (bound {bound:.3g})")
    while stable(hi):
        lo, hi = hi, hi * 1.5
        if hi > max_factor * bound:
            return _limit(column, method, options, lo, np.nan, bound, runs, wall)
    while hi / lo > 1 + rel_tol:
        mid = np.sqrt(lo * hi)
        if stable(mid):
            lo = mid
        else:
            hi = mid
    return _limit(column, method, options, lo, hi, bound, runs, wall)


def _limit(column, method, options, lo, hi, bound, runs, wall):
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


def stability_map(variants, alphas, sizes, log=LOG, **limit_options) -> pd.DataFrame:
    """:func:`stability_limit` for every variant (config entries or :class:`Variant`),
    alpha and column size; one row each."""
    rows = []
    for alpha in alphas:
        for n in sizes:
            column = Column(alpha, n)
            state = high_mode_state(column, limit_options.get("seed", 0), limit_options.get("power", 4))
            for variant in variants:
                variant = variant if isinstance(variant, Variant) else Variant.from_config(variant)
                warm_up(variant, alpha)
                limit = stability_limit(column, variant.method, variant.options, state=state, **limit_options)
                rows.append(
                    {
                        "method": variant.label,
                        "alpha": alpha,
                        "n_grains": n,
                        **limit,
                        "periods": limit_options.get("periods", 200),
                        "energy_growth": limit_options.get("energy_growth", 10.0),
                    }
                )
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


def run_length_scan(variants, alpha, n_grains, periods, log=LOG, **limit_options) -> pd.DataFrame:
    """Measured omega_max*dt_max of each variant against the length of the test run."""
    column = Column(alpha, n_grains)
    state = high_mode_state(column, limit_options.get("seed", 0), limit_options.get("power", 4))
    rows = []
    for variant in variants:
        variant = variant if isinstance(variant, Variant) else Variant.from_config(variant)
        warm_up(variant, alpha)
        for p in periods:
            limit = stability_limit(
                column, variant.method, variant.options, state=state, periods=p, **limit_options
            )
            rows.append(
                {
                    "method": variant.label,
                    "alpha": alpha,
                    "n_grains": n_grains,
                    "periods": p,
                    **limit,
                    "energy_growth": limit_options.get("energy_growth", 10.0),
                }
            )
            log.info(
                "%s, %g periods: omega_max*dt_max=%.4f, %d runs in %.2f s",
                variant.label,
                p,
                limit["h_max"],
                limit["runs"],
                limit["wall_s"],
            )
    return pd.DataFrame(rows)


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


def spectral_radius(method, h, options=None) -> float:
    """Spectral radius of the method's one-step matrix for one oscillator, h = omega*dt."""
    cls = METHODS[method]
    shape = {k: v for k, v in (options or {}).items() if k in getattr(cls, "shape_options", ())}
    return cls.spectral_radius(h, **shape)


def predicted_limit(method, periods, options=None, energy_growth=10.0, h_max=6.0, spacing=2e-3):
    """The largest omega_max*dt at which no mode (omega <= omega_max) grows in energy by
    more than ``energy_growth`` within ``periods`` periods of omega_max, from the one-step
    matrix. ``periods`` may be an array. A mode carrying all the energy is assumed."""
    h = np.arange(spacing, h_max + spacing / 2, spacing)
    log_rho = np.maximum.accumulate([np.log(max(spectral_radius(method, x, options), 1.0)) for x in h])
    periods = np.atleast_1d(np.asarray(periods, dtype=float))
    out = []
    for p in periods:
        growth = 2 * log_rho * (2 * np.pi * p / h)  # log energy gain of the worst mode
        bad = np.flatnonzero(growth > np.log(energy_growth))
        out.append(h[bad[0] - 1] if bad.size and bad[0] > 0 else (0.0 if bad.size else np.inf))
    return np.array(out)


def theory_constant(method, options=None) -> float:
    """The method's stability interval omega_max*dt (the bound that stable_dt uses)."""
    column = Column(2.0, 3)
    return stable_dt(column, method, **(options or {})) * column.omega_max


def check_studies(config: dict):
    """Checks of the config's ``studies`` block that a JSON schema cannot express; raise
    ValueError naming the key. Every method must exist and take its options, and the
    stability study takes explicit methods only."""
    blocks = config["studies"]
    for study in ("work_precision", "stability"):
        for i, entry in enumerate(blocks[study]["methods"]):
            where = f"config['studies'][{study!r}]['methods'][{i}]"
            try:
                variant = Variant.from_config(entry)
            except ValueError as error:
                raise ValueError(f"{where}: {error}") from None
            solver = METHODS[variant.method]
            allowed = {**solver.common_defaults, **solver.defaults}
            given = set(variant.options) | set(variant.linked) | {variant.setting}
            unknown = sorted(given - set(allowed))
            if unknown:
                raise ValueError(
                    f"{where}: method {variant.method!r} does not take {unknown}; it takes {sorted(allowed)}"
                )
            if study == "stability" and not variant.explicit:
                raise ValueError(
                    f"{where}: {variant.method!r} has no time step; the stability "
                    "study takes explicit methods only"
                )


def stability_theory(variants, energy_growth=10.0, periods=None) -> pd.DataFrame:
    """Each variant's bound (omega_max*dt of :func:`stable_dt`) and the limit that a test
    run of each length in ``periods`` can detect (:func:`predicted_limit`)."""
    periods = np.geomspace(3, 1e8, 67) if periods is None else np.asarray(periods, dtype=float)
    rows = []
    for variant in variants:
        variant = variant if isinstance(variant, Variant) else Variant.from_config(variant)
        bound = theory_constant(variant.method, variant.options)
        h_max = min(6.0, 3 * bound + 0.3)
        predicted = predicted_limit(
            variant.method, periods, variant.options, energy_growth, h_max=h_max, spacing=5e-4
        )
        rows += [
            {"method": variant.label, "periods": p, "h_predicted": h, "h_bound": bound}
            for p, h in zip(periods, predicted, strict=True)
        ]
    return pd.DataFrame(rows)


def decay_periods(decay: dict, alphas) -> dict:
    """Length of the decay scene's run at each alpha, in periods of its column's omega_max."""
    out = {}
    for alpha in alphas:
        column, times = decay_task(decay, float(alpha))
        out[float(alpha)] = float(times[-1] * column.omega_max / (2 * np.pi))
    return out
