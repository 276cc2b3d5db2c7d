"""Work-precision: every method swept over its accuracy setting on the decay task, timed."""

import logging
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np
import pandas as pd

from granular_column.errors import ConfigError
from granular_column.measure.exponents import fit_exponent
from granular_column.measure.peaks import peak_track
from granular_column.models.column import Column
from granular_column.scenes import linear as scenes
from granular_column.solvers import simulate, stable_dt
from granular_column.solvers.timing import timed_run  # the one timer, shared with benchmarks/
from granular_column.studies import timing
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


@dataclass(frozen=True)
class SweepSettings:
    """How a sweep runs and when it stops: the config's ``sweep`` block.

    The points of a fixed-step method: ``probe`` times its stability bound (a run that is
    expected to fail; kept whether it fails or not; ``probe=0`` skips it), then ``start``
    times the bound and ever smaller steps (factor ``ratio``), at most ``max_points`` of them.
    Every stop depends on the settings and the errors only, never on a wall time
    (:class:`StopPolicy`), so that a rerun makes the same points. ``repeats`` and
    ``single_run_above_s`` decide how a point is timed (:func:`timed_run`), nothing else.
    """

    repeats: int = 3
    single_run_above_s: float = 1.0
    probe: float = 1.05
    start: float = 0.95
    ratio: float = 0.5
    max_points: int = 12
    target_error: float = 1e-8
    max_run_matvecs: float = 2e9

    @classmethod
    def of(cls, settings) -> "SweepSettings":
        """``settings`` itself, or SweepSettings from a config dict (``None``: the defaults);
        ConfigError naming an unknown key."""
        if isinstance(settings, cls):
            return settings
        settings = dict(settings or {})
        known = [f.name for f in fields(cls)]
        for key in settings:
            if key not in known:
                raise ConfigError(f"sweep setting {key!r}={settings[key]!r} is unknown; known: {known}")
        return cls(**settings)

    def points(self, variant: Variant, column):
        """(value, bound): the setting's values, largest first; ``bound`` is stable_dt or NaN."""
        if not variant.explicit:
            for value in variant.values:
                yield value, np.nan
            return
        bound = stable_dt(column, variant.method, **variant.options)
        if self.probe:
            yield self.probe * bound, bound
        for k in range(self.max_points):
            yield self.start * self.ratio**k * bound, bound


@dataclass
class StopPolicy:
    """When one variant's sweep stops, on its settings and errors alone (no wall time).

    Before a fixed-step run below the bound: stop if it would do more than
    ``max_run_matvecs`` grain matvecs (the last stable run's count, scaled by its step over
    this one). After a stable run below the bound: stop once its field error is at most
    ``target_error``. A method without a step runs its ``values`` in turn until then.
    """

    settings: SweepSettings
    explicit: bool
    last: tuple | None = None  # (value, grain_matvecs) of the last stable run below the bound

    def before(self, value: float, above: bool) -> str:
        """Why not to run at ``value`` ('' to run it)."""
        if above or not self.explicit or self.last is None:
            return ""
        predicted = self.last[1] * self.last[0] / value
        if predicted > self.settings.max_run_matvecs:
            return f"stopped before dt={value:.4g}: ~{predicted:.3g} grain matvecs > max_run_matvecs"
        return ""

    def after(self, value: float, row: dict) -> str:
        """Why to stop after the run at ``value`` whose row is ``row`` ('' to go on)."""
        if row["status"] != "ok":
            return ""
        self.last = (value, row["grain_matvecs"])
        if row["field_err"] <= self.settings.target_error:
            return f"field error {row['field_err']:.2e} <= target_error={self.settings.target_error:g}"
        return ""


@dataclass(frozen=True)
class Points:
    """The row builder of a sweep: the task it runs on (``column``, output ``times``), the
    reference and the exponent fit (``lags``, ``z_min``) its points are measured against,
    and ``measure(result)``, if given, more entries of a stable run's row."""

    column: object
    times: np.ndarray
    ref: Reference
    lags: list
    z_min: list
    measure: Callable | None = None

    def row(self, variant: Variant, value: float, bound: float, result, error: str) -> dict:
        """The accuracy of one point: its setting, status and errors against the reference
        (``result`` None: the run went unstable with message ``error``)."""
        column, ref = self.column, self.ref
        row = {
            "method": variant.label,
            "alpha": column.alpha,
            "n_grains": column.n_grains,
            "setting_name": variant.setting,
            "setting": value,
            "dt_over_bound": value / bound if variant.explicit else np.nan,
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
            beta1, beta2 = exponents(result.times, result.w, result.v, self.lags, self.z_min)
            row.update(
                status="above_bound" if variant.explicit and value >= bound else "ok",
                field_err=field_error(result, ref),
                beta1=beta1,
                beta2=beta2,
                grain_matvecs=result.work.get("grain_matvecs", np.nan),
                note="",
                **(self.measure(result) if self.measure else {}),
            )
        row["beta1_err"] = abs(row["beta1"] - ref.beta1)
        row["beta2_err"] = abs(row["beta2"] - ref.beta2)
        return row


def sweep(variant: Variant, points: Points, settings=None, *, log=LOG) -> list[dict]:
    """One method's points of the work-precision chart: :meth:`SweepSettings.points` run in
    turn until the :class:`StopPolicy` stops them; each point's row is :meth:`Points.row`
    with its time (``wall_s``, ``runs``: :func:`timed_run`'s, after a warm-up of the method on
    the task's column). Every run is kept, unstable ones with the time at which they were
    stopped.
    """
    settings = SweepSettings.of(settings)
    column, times = points.column, points.times
    warm_up(variant, column, times)
    stop = StopPolicy(settings, variant.explicit)
    rows = []
    for value, bound in settings.points(variant, column):
        above = variant.explicit and value >= bound
        reason = stop.before(value, above)
        if reason:
            log.info("%s: %s", variant.label, reason)
            break
        result, wall, runs, error = timed_run(
            column,
            times,
            variant.method,
            variant.options_at(value),
            repeats=1 if above else settings.repeats,
            single_run_above_s=settings.single_run_above_s,
        )
        row = points.row(variant, value, bound, result, error)
        rows.append({**row, "wall_s": wall, "runs": runs})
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
        reason = stop.after(value, row)
        if reason:
            log.info("%s: %s", variant.label, reason)
            break
    return rows


# A point of the table: its method, alpha and setting. The accuracy file holds every column
# but TIMING_COLUMNS (the wall times and the Pareto flags drawn from them), the timing file
# KEYS and those (granular_column.studies.timing).
KEYS = ["method", "alpha", "setting"]
TIMING_COLUMNS = ["wall_s", "runs", "pareto_field", "pareto_beta"]
COLUMNS = [
    "method",
    "alpha",
    "setting_name",
    "setting",
    "status",
    "field_err",
    "beta1_err",
    "beta2_err",
    "beta_err",
    "dt_over_bound",
    "beta1",
    "beta2",
    "beta1_ref",
    "beta2_ref",
    "grain_matvecs",
    "n_grains",
    "note",
    *TIMING_COLUMNS,
]


def work_precision(task: dict, alpha: float, variants, settings=None, *, reference_options=None, log=LOG):
    """The work-precision table of the decay scene at ``alpha``, every variant swept
    (:func:`sweep`, by :class:`SweepSettings` ``settings``), with the Pareto fronts marked.

    ``task`` is the decay scene's n_grains, interval, stop_depth and fit (lags, z_min);
    ``variants`` are :class:`Variant` or config entries. :func:`split` it to write it.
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
        rows += sweep(variant, Points(column, times, ref, lags, z_min), settings, log=log)
    table = pd.DataFrame(rows).assign(beta1_ref=ref.beta1, beta2_ref=ref.beta2)
    return mark_pareto(table)[COLUMNS]


def split(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(accuracy, timing) of a work-precision table (:func:`granular_column.studies.timing.split`)."""
    return timing.split(table[COLUMNS], KEYS, TIMING_COLUMNS)


def join(accuracy: pd.DataFrame, times: pd.DataFrame) -> pd.DataFrame:
    """The work-precision table again from its two files (:func:`granular_column.studies.timing.join`)."""
    return timing.join(accuracy, times, KEYS)[COLUMNS]


def decay_periods(task: dict, alphas) -> dict:
    """Length of the decay task's run at each alpha, in periods of its column's omega_max."""
    out = {}
    for alpha in alphas:
        column, times = decay_task(task, float(alpha))
        out[float(alpha)] = float(times[-1] * column.omega_max / (2 * np.pi))
    return out
