"""Work-precision on the nonlinear scene: the steppers and dop853 on the Hertz column.

The machinery is that of :mod:`granular_column.studies.work_precision` (a sweep of each
method's setting, timed by its ``timed_run``, the Pareto front); the task is the nonlinear
scene at one epsilon (its column, peaks every ``interval`` until the linear front passes the
study's ``stop_depth``). The errors are the field error of the sweep and the error of the
peak velocity along the track (what the scene measures; the peak is the parabola through
the largest grain, a smooth function of the fields).

No exact solution exists. The reference (:func:`reference`) must be at least
``REFERENCE_MARGIN`` times more accurate than the sweep's ``target_error``, the best a point
needs to be:

* rkn4 at steps h and h/2 (h = ``reference_fraction`` of its bound, fitted to the output
  interval), extrapolated to h = 0 (Richardson, order 4: (16 y(h/2) - y(h)) / 15). Its own
  error is estimated as its difference from the same extrapolation from 2h and h.
* Where that estimate is too large (where a contact opens, the Hertz force is not smooth at
  zero overlap, and neither is a fixed step's error in h), dop853 at ``reference_rtol``,
  its own error estimated as its difference from dop853 at 10 x ``reference_rtol``.

The estimates (field and peak) are columns of the table, for the chart.
"""

import numpy as np
import pandas as pd

from granular_column.measure.peaks import peak_track
from granular_column.models.hertz import HertzColumn
from granular_column.scenes.grid import interval_times
from granular_column.solvers import simulate, stable_dt
from granular_column.studies import timing
from granular_column.studies.pareto import mark_pareto, pareto_front
from granular_column.studies.variants import Variant
from granular_column.studies.work_precision import LOG, Points, Reference, exponents, sweep

LAGS, Z_MIN = [10], [300]  # the exponent fits of the sweep, on the shorter track
REFERENCE_MARGIN = 100  # the reference's field error must be below target_error / this
DOP853_ATOL_PER_RTOL = 1e-3  # the reference's dop853 runs, as the sweep's dop853 entries


def task(scene, epsilon, stop_depth):
    """The column and the output times of the study at one epsilon."""
    column = HertzColumn(scene["alpha"], scene["n_grains"], float(epsilon))
    return column, interval_times(scene["interval"], stop_depth, scene["alpha"])


def peak_velocities(times, w, v) -> np.ndarray:
    """The peak velocity v_max at each output (the scene's measure)."""
    return peak_track(times, w, v)["v_max"].to_numpy()


def peak_error(w, v, times, v_max_ref) -> float:
    """max over outputs of |v_max - v_max,ref| / v_max,ref."""
    return float(np.max(np.abs(peak_velocities(times, w, v) / v_max_ref - 1)))


def difference(fields, ref_fields, times) -> tuple[float, float]:
    """(field, peak) error of ``fields`` = (w, v) against ``ref_fields``: max |w - w_ref|
    relative to max |w_ref|, and :func:`peak_error`."""
    (w, v), (w_ref, v_ref) = fields, ref_fields
    field = float(np.abs(w - w_ref).max() / np.abs(w_ref).max())
    return field, peak_error(w, v, times, peak_velocities(times, w_ref, v_ref))


def richardson(coarse, fine) -> tuple[np.ndarray, np.ndarray]:
    """(w, v) extrapolated to dt = 0 from two rkn4 runs at dt and dt/2 (order 4)."""
    if fine.work["steps"] != 2 * coarse.work["steps"]:
        steps = coarse.work["steps"], fine.work["steps"]
        raise ValueError(f"Richardson needs runs at dt and dt/2, got {steps[0]} and {steps[1]} steps")
    return (16 * fine.w - coarse.w) / 15, (16 * fine.v - coarse.v) / 15


def reference(column, times, interval, study, log=LOG):
    """The reference fields of the study (see the module docstring): a :class:`Reference`,
    its peak velocities, and a dict of its name and estimated errors (``reference``,
    ``reference_field_err``, ``reference_peak_err``)."""
    # rkn4 at 2h, h and h/2, each a whole number of steps per output interval
    steps = int(np.ceil(interval / (2 * study["reference_fraction"] * stable_dt(column, "rkn4"))))
    runs = [simulate(column, times, "rkn4", dt=interval / (steps * 2**i)) for i in range(3)]
    fields = richardson(runs[1], runs[2])
    field_err, peak_err = difference(richardson(runs[0], runs[1]), fields, times)
    name = f"rkn4 at dt={interval / (2 * steps):.4g} and dt/2, extrapolated"
    wall = runs[1].wall_time + runs[2].wall_time
    log.info("reference %s: error (against 2 dt and dt) field %.1e, peak %.1e", name, field_err, peak_err)
    needed = study["sweep"]["target_error"] / REFERENCE_MARGIN
    if field_err > needed:
        rtol = study["reference_rtol"]
        tight, loose = (
            simulate(column, times, "dop853", rtol=r, atol=DOP853_ATOL_PER_RTOL * r)
            for r in (rtol, 10 * rtol)
        )
        dop853 = (tight.w, tight.v)
        log.info(
            "that is above target_error / %d = %.1e (a contact opens); dop853 at rtol=%g differs from it by "
            "field %.1e, peak %.1e",
            REFERENCE_MARGIN,
            needed,
            rtol,
            *difference(fields, dop853, times),
        )
        fields, wall, name = dop853, tight.wall_time, f"dop853 at rtol={rtol:g}"
        field_err, peak_err = difference((loose.w, loose.v), dop853, times)
        log.info("reference %s: error (against 10 x rtol) field %.1e, peak %.1e", name, field_err, peak_err)
    beta1, beta2 = exponents(times, *fields, LAGS, Z_MIN)
    ref = Reference(times, fields[0], beta1, beta2, wall)
    info = {"reference": name, "reference_field_err": field_err, "reference_peak_err": peak_err}
    return ref, peak_velocities(times, *fields), info


def work_precision(scene, epsilon, study, log=LOG):
    """The work-precision table of the nonlinear scene at ``epsilon``: every method of
    ``study['methods']`` swept by the studies' ``sweep`` (settings ``study['sweep']``), with
    the peak velocity error of each stable run and the reference's estimated errors.
    :func:`split` it to write it."""
    column, times = task(scene, epsilon, study["stop_depth"])
    log.info("epsilon=%g N=%d, %d outputs to t=%g", epsilon, column.n_grains, len(times), times[-1])
    ref, v_max_ref, info = reference(column, times, scene["interval"], study, log=log)
    points = Points(
        column,
        times,
        ref,
        LAGS,
        Z_MIN,
        measure=lambda result: {"peak_err": peak_error(result.w, result.v, times, v_max_ref)},
    )
    rows = []
    for entry in study["methods"]:
        rows += sweep(Variant.from_config(entry), points, study["sweep"], log=log)
    table = pd.DataFrame(rows).assign(epsilon=float(epsilon), alpha=column.alpha, **info)
    table["peak_err"] = table.get("peak_err", np.nan)
    table["beta1_ref"], table["beta2_ref"] = ref.beta1, ref.beta2
    table = mark_pareto(table)
    table["pareto_peak"] = pareto_front(table.where(table["status"] == "ok"), "wall_s", "peak_err")
    return table[COLUMNS]


# A point of the table, and the columns of its timing file (granular_column.studies.timing)
KEYS = ["method", "epsilon", "setting"]
TIMING_COLUMNS = ["wall_s", "runs", "pareto_field", "pareto_beta", "pareto_peak"]
COLUMNS = [
    "method",
    "alpha",
    "n_grains",
    "epsilon",
    "setting_name",
    "setting",
    "dt_over_bound",
    "status",
    "field_err",
    "peak_err",
    "beta1",
    "beta2",
    "beta1_err",
    "beta2_err",
    "beta_err",
    "beta1_ref",
    "beta2_ref",
    "grain_matvecs",
    "note",
    "reference",
    "reference_field_err",
    "reference_peak_err",
    *TIMING_COLUMNS,
]


def split(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(accuracy, timing) of a nonlinear work-precision table (:func:`timing.split`)."""
    return timing.split(table[COLUMNS], KEYS, TIMING_COLUMNS)


def join(accuracy: pd.DataFrame, times: pd.DataFrame) -> pd.DataFrame:
    """The table again from its two files (:func:`timing.join`)."""
    return timing.join(accuracy, times, KEYS)[COLUMNS]
