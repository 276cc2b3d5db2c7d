"""The timing studies' accuracy files are deterministic: the sweep's settings object, its stop
policy (settings and errors, never a wall time) and row builder, and the split of each table
into its accuracy and its timing file."""

import itertools
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from granular_column import Column, stable_dt
from granular_column.errors import ConfigError
from granular_column.pipeline.io import write_csv
from granular_column.solvers import timing as solver_timing
from granular_column.studies import nonlinear_precision, stability, timing, work_precision
from granular_column.studies.variants import Variant
from granular_column.studies.work_precision import Points, StopPolicy, SweepSettings

TINY_DECAY = {"n_grains": 200, "interval": 5, "stop_depth": 150, "fit": {"lags": [5], "z_min": [20]}}
VERLET = Variant.from_config({"method": "verlet"})
CHEBYSHEV = Variant.from_config({"method": "chebyshev", "values": [1e-3, 1e-6, 1e-9]})


# --- the settings object ------------------------------------------------------------------
def test_settings_name_an_unknown_key():
    with pytest.raises(ConfigError, match=r"'sweep_budget_s'=25.*known: \['repeats'"):
        SweepSettings.of({"repeats": 1, "sweep_budget_s": 25})
    assert SweepSettings.of(None) == SweepSettings()
    settings = SweepSettings(repeats=1)
    assert SweepSettings.of(settings) is settings


def test_points_are_the_settings_alone():
    column = Column(2.0, 100)
    bound = stable_dt(column, "verlet")
    settings = SweepSettings(probe=1.05, start=0.9, ratio=0.5, max_points=3)
    points = list(settings.points(VERLET, column))
    assert points == [
        (1.05 * bound, bound),
        (0.9 * bound, bound),
        (0.45 * bound, bound),
        (0.225 * bound, bound),
    ]
    assert [value for value, _ in SweepSettings(probe=0, max_points=2).points(VERLET, column)] == [
        0.95 * bound,
        0.475 * bound,
    ]
    assert [v for v, b in settings.points(CHEBYSHEV, column) if np.isnan(b)] == [1e-3, 1e-6, 1e-9]


# --- the stop policy ----------------------------------------------------------------------
def ok(field_err, grain_matvecs=1e6):
    return {"status": "ok", "field_err": field_err, "grain_matvecs": grain_matvecs}


def test_stop_policy_stops_a_step_sweep_on_its_work_and_its_error():
    stop = StopPolicy(SweepSettings(target_error=1e-8, max_run_matvecs=4e6), explicit=True)
    assert stop.before(1.0, above=False) == ""  # nothing run yet
    assert stop.after(1.1, {"status": "above_bound", "field_err": 1e-12, "grain_matvecs": 1e6}) == ""
    assert stop.after(0.9, {"status": "unstable", "field_err": np.nan, "grain_matvecs": np.nan}) == ""
    assert stop.last is None  # neither counts as the last stable run
    assert stop.after(0.5, ok(1e-3, 1e6)) == ""
    assert stop.before(0.25, above=False) == ""  # 2e6 predicted
    assert stop.after(0.25, ok(1e-5, 2e6)) == ""
    assert stop.before(0.125, above=False) == ""  # 4e6: at the cap, still run
    stop.after(0.125, ok(1e-7, 4e6))
    assert "8e+06 grain matvecs > max_run_matvecs" in stop.before(0.0625, above=False)
    assert stop.before(2.0, above=True) == ""  # a probe above the bound always runs
    assert "target_error" in StopPolicy(SweepSettings(target_error=1e-8), True).after(0.1, ok(1e-8))


def test_stop_policy_runs_every_tolerance_until_the_target():
    stop = StopPolicy(SweepSettings(target_error=1e-8, max_run_matvecs=1.0), explicit=False)
    assert stop.after(1e-3, ok(1e-4, 1e9)) == ""
    assert stop.before(1e-6, above=False) == ""  # no work cap without a step
    assert stop.after(1e-6, ok(1e-9)) != ""


# --- the row builder ----------------------------------------------------------------------
def test_row_of_an_unstable_and_of_a_stable_run():
    column = Column(2.0, 100)
    times = np.array([1.0, 2.0])
    w = np.array([[2.0, 0.0, 0.0, 0.0], [0.0, 0.0, 2.0, 0.0]])  # a peak moving down
    ref = work_precision.Reference(times, w, 0.1, 0.2, 0.0)
    points = Points(column, times, ref, [1], [1], measure=lambda result: {"extra": 7})
    bound = stable_dt(column, "verlet")
    bad = points.row(VERLET, 1.2 * bound, bound, None, "method 'verlet' is unstable at t=3; energy")
    assert bad["status"] == "unstable" and bad["note"] == "method 'verlet' is unstable at t=3"
    assert np.isnan(bad["field_err"]) and bad["dt_over_bound"] == pytest.approx(1.2)
    result = SimpleNamespace(times=times, w=w + 0.5, v=w, work={"grain_matvecs": 42})
    good = points.row(VERLET, 0.5 * bound, bound, result, "")
    assert good["status"] == "ok" and good["field_err"] == 0.25 and good["grain_matvecs"] == 42
    assert good["extra"] == 7 and "wall_s" not in good and "runs" not in good


# --- no stop depends on a wall time -------------------------------------------------------
def sweep_with_clock(monkeypatch, tick):
    """The tiny decay task swept while every perf_counter call advances the clock by ``tick``."""
    clock = itertools.count(step=tick)
    monkeypatch.setattr(solver_timing.time, "perf_counter", lambda: next(clock))  # the one timer
    settings = {"repeats": 2, "single_run_above_s": 1.0, "probe": 1.5, "target_error": 1e-6, "max_points": 6}
    variants = [{"method": "verlet"}, {"method": "chebyshev", "values": [1e-3, 1e-6, 1e-9]}]
    return work_precision.split(work_precision.work_precision(TINY_DECAY, 2.0, variants, settings))


def test_the_same_points_however_long_the_runs_take(monkeypatch, tmp_path):
    fast_accuracy, fast_timing = sweep_with_clock(monkeypatch, 1e-6)
    slow_accuracy, slow_timing = sweep_with_clock(monkeypatch, 1e3)  # a run takes 1000 s
    assert len(fast_accuracy) >= 5
    assert not set(work_precision.TIMING_COLUMNS) & set(fast_accuracy.columns)
    for name, accuracy in (("fast", fast_accuracy), ("slow", slow_accuracy)):
        write_csv(accuracy, tmp_path / f"{name}.csv")
    assert (tmp_path / "fast.csv").read_bytes() == (tmp_path / "slow.csv").read_bytes()
    # only the timing file knows: one run (not two) of each point that took over a second
    assert (fast_timing["runs"] > 1).any() and (slow_timing["runs"] == 1).all()
    assert (slow_timing["wall_s"] > fast_timing["wall_s"]).all()


# --- the two files ------------------------------------------------------------------------
def test_split_and_join_give_the_table_back():
    table = pd.DataFrame(
        {
            "method": ["a", "a", "b"],
            "alpha": [2.0, 2.0, 2.0],
            "setting": [0.1, 0.05, 1e-6],
            "field_err": [1e-2, 3e-3, 1e-7],
            "wall_s": [0.1, 0.2, 0.3],
            "runs": [3, 3, 1],
        }
    )
    accuracy, times = timing.split(table, ["method", "alpha", "setting"], ["wall_s", "runs"])
    assert list(accuracy.columns) == ["method", "alpha", "setting", "field_err"]
    assert list(times.columns) == ["method", "alpha", "setting", "wall_s", "runs"]
    pd.testing.assert_frame_equal(timing.join(accuracy, times, ["method", "alpha", "setting"]), table)
    with pytest.raises(ValueError, match="only in the timing file"):
        timing.join(accuracy.iloc[:2], times, ["method", "alpha", "setting"])
    with pytest.raises(ValueError, match="same"):
        timing.split(pd.concat([table, table.iloc[:1]]), ["method", "alpha", "setting"], ["wall_s"])


def test_every_study_keeps_wall_times_out_of_its_accuracy_file():
    for module, keys, columns, timing_columns in (
        (work_precision, work_precision.KEYS, work_precision.COLUMNS, work_precision.TIMING_COLUMNS),
        (
            nonlinear_precision,
            nonlinear_precision.KEYS,
            nonlinear_precision.COLUMNS,
            nonlinear_precision.TIMING_COLUMNS,
        ),
        (stability, stability.STABILITY_KEYS, stability.STABILITY_COLUMNS, stability.STABILITY_TIMING),
    ):
        assert set(keys) <= set(columns) and "wall_s" in timing_columns, module.__name__
        table = pd.DataFrame([dict.fromkeys(columns, 1.0)])
        accuracy, times = module.split(table)
        assert not [c for c in accuracy.columns if "wall" in c or c.startswith("pareto")], module.__name__
        assert list(module.join(accuracy, times).columns) == list(columns)
