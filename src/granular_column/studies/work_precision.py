"""Work-precision: every method swept over its accuracy setting on the decay task, timed."""

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd

from granular_column.measure.exponents import fit_exponent
from granular_column.measure.peaks import peak_track
from granular_column.models.column import Column
from granular_column.scenes import linear as scenes
from granular_column.solvers import simulate, stable_dt
from granular_column.solvers.timing import timed_run  # the one timer, shared with benchmarks/
from granular_column.studies.pareto import mark_pareto
from granular_column.studies.variants import Variant, as_variants, warm_up

LOG = logging.getLogger("granular_column")


def decay_task(task: dict, alpha: float) -> tuple[Column, np.ndarray]:
    """The decay task (n_grains, interval, stop_depth) at one alpha: the column and the times."""
    return Column(alpha, task["n_grains"]), scenes.scene_times(task, alpha)


def exponents(times, w, v, lags, z_min) -> tuple[float, float]:
    """beta1 and beta2 as the pipeline fits them (central values); NaN if the fit fails."""
    track = peak_track(times, w, v)
    out = []
    for name in ("w", "v"):
        try:
            with np.errstate(all="ignore"):
                beta, _, _ = fit_exponent(track, name, lags, z_min)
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
    result = simulate(column, times, method, **options)
    beta1, beta2 = exponents(result.times, result.w, result.v, lags, z_min)
    return Reference(result.times, result.w, beta1, beta2, result.wall_time)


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
    single_run_above_s=1.0,
    target_error=1e-8,
    max_run_s=5.0,
    sweep_budget_s=30.0,
    probe=1.05,
    start=0.95,
    ratio=0.5,
    max_points=12,
    measure=None,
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
    they were stopped. Each point's time is :func:`timed_run`'s, after a warm-up of the method
    on this column. ``measure(result)``, if given, returns more entries of a stable run's row.
    """
    warm_up(variant, column, times)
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
                **(measure(result) if measure else {}),
            )
        row["beta1_err"] = abs(row["beta1"] - ref.beta1)
        row["beta2_err"] = abs(row["beta2"] - ref.beta2)
        rows.append(row)
        log.info(
            "%s %s=%.4g: %s, %.3f s (median of %d), field error %.2e, |dbeta1| %.1e, |dbeta2| %.1e",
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
    task: dict, alpha: float, variants, *, reference_options=None, log=LOG, **sweep_options
) -> pd.DataFrame:
    """The work-precision table of the decay scene at ``alpha``, every variant swept.

    ``task`` is the decay scene's n_grains, interval, stop_depth and fit (lags, z_min);
    ``variants`` are :class:`Variant` or config entries; ``sweep_options`` go to :func:`sweep`.
    """
    column, times = decay_task(task, alpha)
    lags, z_min = task["fit"]["lags"], task["fit"]["z_min"]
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
    for variant in as_variants(variants):
        rows += sweep(variant, column, times, ref, lags, z_min, log=log, **sweep_options)
    table = pd.DataFrame(rows).assign(beta1_ref=ref.beta1, beta2_ref=ref.beta2)
    return mark_pareto(table)[COLUMNS]


def decay_periods(task: dict, alphas) -> dict:
    """Length of the decay task's run at each alpha, in periods of its column's omega_max."""
    out = {}
    for alpha in alphas:
        column, times = decay_task(task, float(alpha))
        out[float(alpha)] = float(times[-1] * column.omega_max / (2 * np.pi))
    return out
