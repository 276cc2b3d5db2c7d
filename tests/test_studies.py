"""The studies (work-precision, stability map) and the checks that keep a run inside the
methods' limits: bounds on dt, tolerances that double precision cannot deliver."""

import copy
import json
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, STEPPERS
from granular_column import Column, UnstableIntegrationError, simulate, stable_dt
from granular_column.errors import ConfigError
from granular_column.models.hertz import HertzColumn
from granular_column.pipeline.config import check_config
from granular_column.solvers import timing
from granular_column.studies import (
    nonlinear_precision,
    pareto,
    stability,
    step_matrix,
    variants,
    work_precision,
)

TEST = {"periods": 200, "energy_growth": 10.0, "checks": 20, "rel_tol": 0.005}


# --- Pareto front -------------------------------------------------------------------------
def test_pareto_front_of_a_handmade_table():
    table = pd.DataFrame(
        {
            "wall_s": [1.0, 2.0, 3.0, 0.5, 2.0, 0.1, 4.0],
            "field_err": [1e-2, 1e-4, 1e-3, 1e-1, 1e-4, np.nan, 1e-6],
        },
        index=list("ABCDEFG"),
    )
    front = pareto.pareto_front(table, "wall_s", "field_err")
    # C is beaten by B; E ties B and comes later; F has no error; G is slow but best
    assert list(front[front].index) == ["A", "B", "D", "G"]


def test_only_stable_runs_within_the_bound_are_on_the_front():
    table = pd.DataFrame(
        {
            "alpha": 2.0,
            "method": ["a", "a", "b", "b"],
            "status": ["ok", "unstable", "above_bound", "ok"],
            "wall_s": [1.0, 0.1, 0.2, 2.0],
            "field_err": [1e-3, np.nan, 1e-6, 1e-5],
            "beta1_err": [1e-4, np.nan, 1e-8, 1e-6],
            "beta2_err": [2e-4, np.nan, 1e-8, 1e-7],
        }
    )
    marked = pareto.mark_pareto(table)
    assert list(marked["pareto_field"]) == [True, False, False, True]
    assert list(marked["beta_err"].iloc[[0, 3]]) == [2e-4, 1e-6]
    best = pareto.fastest(marked, target=5e-4)
    assert list(best["method"]) == ["a", "b"] and best["wall_s"].iloc[0] == 1.0


# --- the work-precision sweep on a tiny task ------------------------------------------------
TINY_DECAY = {"n_grains": 200, "interval": 5, "stop_depth": 150, "fit": {"lags": [5], "z_min": [20]}}


def test_sweep_keeps_unstable_runs_and_verlet_converges_at_second_order():
    variants = [{"method": "verlet"}, {"method": "chebyshev", "values": [1e-3, 1e-6, 1e-9]}]
    settings = {"repeats": 1, "probe": 1.5, "target_error": 1e-8, "max_points": 5}
    table = work_precision.work_precision(TINY_DECAY, 2.0, variants, settings)
    verlet = table[table["method"] == "verlet"]
    assert verlet["status"].iloc[0] == "unstable"  # 1.5 x the bound: kept, as a failure
    assert verlet["wall_s"].iloc[0] > 0 and np.isnan(verlet["field_err"].iloc[0])
    ok = verlet[verlet["status"] == "ok"]
    assert len(ok) >= 3 and (ok["dt_over_bound"] < 1).all()
    ratios = ok["field_err"].to_numpy()[:-1] / ok["field_err"].to_numpy()[1:]
    assert np.all((ratios > 3) & (ratios < 5)), ratios  # halving dt: 4x smaller error
    cheb = table[table["method"] == "chebyshev"]
    assert (np.diff(cheb["field_err"]) < 0).all() and cheb["field_err"].iloc[-1] < 1e-8
    assert set(work_precision.COLUMNS) <= set(table.columns)


# A fresh interpreter (JIT state shared with other tests would hide a missed warm-up) sweeps
# both studies' tiny tasks and reports, for each timed run, how many numba kernels it compiled
# or loaded from numba's cache: a timed run must find every kernel it uses ready.
COMPILES_IN_TIMED_RUNS = """
import json
import sys

from numba.core.dispatcher import Dispatcher

from granular_column.studies import nonlinear_precision, work_precision


def compiled():
    return sum(
        len(f.overloads)
        for name, module in list(sys.modules.items())
        if name.startswith("granular_column")
        for f in vars(module).values()
        if isinstance(f, Dispatcher)
    )


timed = work_precision.timed_run
report = []


def checked(column, times, method, options, **kwargs):
    before = compiled()
    out = timed(column, times, method, options, **kwargs)
    report.append([type(column).__name__, method, compiled() - before])
    return out


work_precision.timed_run = checked
sweep = {"repeats": 1, "probe": 0, "max_points": 2, "target_error": 1e-30}
methods = [
    {"method": "verlet"},
    {"method": "gear5", "options": {"corrector": "3/20"}},
    {"method": "dop853", "setting": "rtol", "values": [1e-4, 1e-6], "linked": {"atol": 1e-3}},
]
study = {"stop_depth": 60, "reference_fraction": 0.05, "reference_rtol": 1e-10}
study.update(sweep=sweep, methods=methods)
nonlinear_precision.work_precision({"alpha": 1.5, "n_grains": 200, "interval": 5}, 1.0, study)
task = {"n_grains": 200, "interval": 5, "stop_depth": 100, "fit": {"lags": [5], "z_min": [20]}}
work_precision.work_precision(task, 2.0, methods, sweep)
print(json.dumps(report))
"""


@pytest.mark.slow
def test_no_timed_run_includes_jit_compilation():
    run = subprocess.run(
        [sys.executable, "-c", COMPILES_IN_TIMED_RUNS], capture_output=True, text=True, cwd=ROOT, check=True
    )
    report = json.loads(run.stdout.splitlines()[-1])
    # two points of each method, on the Hertz column and on the linear one
    assert sorted({(kind, method) for kind, method, _ in report}) == [
        (kind, method) for kind in ("Column", "HertzColumn") for method in ("dop853", "gear5", "verlet")
    ]
    assert len(report) == 12
    assert [compiles for *_, compiles in report] == [0] * 12, report


@pytest.fixture
def clock(monkeypatch):
    """A stub of simulate and a clock that gives, per run, the durations set in ``clock.runs``."""

    def stub(*_args, **_kwargs):
        clock.now += clock.runs.pop(0)
        return "result"

    clock.now = 0.0
    monkeypatch.setattr(timing, "simulate", stub)
    monkeypatch.setattr(timing.time, "perf_counter", lambda: clock.now)
    return clock


def test_timed_run_keeps_the_median_of_its_repeats(clock):
    clock.runs = [0.25, 0.75, 0.5]
    assert work_precision.timed_run(None, [1.0], "verlet", {}) == ("result", 0.5, 3, "")


def test_timed_run_times_a_long_run_once(clock):
    clock.runs = [1.5, 0.25, 0.25]  # above single_run_above_s = 1 s: one run
    assert work_precision.timed_run(None, [1.0], "verlet", {}) == ("result", 1.5, 1, "")


# --- the nonlinear study's reference ------------------------------------------------------------
REFERENCE_STUDY = {"reference_fraction": 0.05, "reference_rtol": 1e-11, "sweep": {"target_error": 1e-6}}


def test_richardson_reference_is_far_more_accurate_than_its_runs_and_knows_its_error(exact):
    # on a linear column, where the exact solution is known (dense eigendecomposition)
    column, times = Column(2.0, 100), np.arange(2.0, 42.0, 2.0)
    w_exact, v_exact = exact(column, times)
    ref, v_max, info = nonlinear_precision.reference(column, times, 2.0, REFERENCE_STUDY)
    assert info["reference"].startswith("rkn4")
    scale = np.abs(w_exact).max()
    error = np.abs(ref.w - w_exact).max() / scale
    # rkn4 alone at the finer of the two steps
    dt = float(info["reference"].split("dt=")[1].split()[0]) / 2
    rkn4 = simulate(column, times, "rkn4", dt=dt)
    assert error < np.abs(rkn4.w - w_exact).max() / scale / 30
    # the estimate is conservative: the error of the extrapolation from the coarser steps
    assert error <= info["reference_field_err"] < 1e-6 / nonlinear_precision.REFERENCE_MARGIN
    peak = nonlinear_precision.peak_error(w_exact, v_exact, times, v_max)
    assert peak <= info["reference_peak_err"]


def test_reference_falls_back_to_dop853_when_extrapolation_is_not_accurate_enough():
    column = HertzColumn(1.5, 100, 1.0)
    times = np.arange(2.0, 22.0, 2.0)
    study = {**REFERENCE_STUDY, "sweep": {"target_error": 1e-14}}  # the extrapolation misses 1e-16
    ref, v_max, info = nonlinear_precision.reference(column, times, 2.0, study)
    assert info["reference"] == "dop853 at rtol=1e-11"
    tight, loose = (simulate(column, times, "dop853", rtol=r, atol=1e-3 * r) for r in (1e-11, 10 * 1e-11))
    assert np.array_equal(ref.w, tight.w)
    field, peak = nonlinear_precision.difference((loose.w, loose.v), (tight.w, tight.v), times)
    assert (info["reference_field_err"], info["reference_peak_err"]) == (field, peak) and field > 0


# --- stability -------------------------------------------------------------------------------
def test_bisection_finds_the_verlet_and_rk4_limits():
    column = Column(2.0, 50)
    for method, bound in (("verlet", 2.0), ("rk4", 2 * np.sqrt(2))):
        limit = stability.stability_limit(column, method, test=TEST)
        assert abs(limit["h_max"] / bound - 1) < 0.02, (method, limit)
        assert limit["dt_max"] < limit["dt_fail"] <= limit["dt_max"] * 1.006


@pytest.mark.slow
@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=lambda x: str(x) if x else "")
def test_each_method_fails_just_above_its_measured_limit(method, options):
    column = Column(5.0, 10_000)
    limit = stability.stability_limit(column, method, options, TEST)
    # the measured limit is never below the bound that stable_dt and the config use
    assert limit["h_max"] >= 0.99 * limit["h_bound"]
    # a run of the same length at 1.05 x the measured limit, checked at other times, fails early;
    # the checks fall on whole steps (a stepper shortens dt to fit each output interval)
    state = stability.high_mode_state(column)
    dt = 1.05 * limit["dt_max"]
    per_check = int(np.ceil(TEST["periods"] * 2 * np.pi / column.omega_max / dt / 50))
    times = dt * per_check * np.arange(1, 51)
    t_end = times[-1]
    reached = []
    with pytest.raises(UnstableIntegrationError, match=method) as error:
        simulate(
            column,
            times,
            method,
            w0=state[0],
            v0=state[1],
            window=False,
            dt=dt,
            max_energy_growth=TEST["energy_growth"] - 1,
            progress=lambda t, _: reached.append(t),
            **options,
        )
    # it stops at an output before the end, having reported every output before that one
    t_fail = float(re.search(r"unstable at t=(\S+):", str(error.value)).group(1))
    assert t_fail < t_end
    assert np.allclose(reached, times[: len(reached)]) and np.isclose(times[len(reached)], t_fail, rtol=1e-5)


def test_predicted_limits_from_the_step_matrix():
    periods = [10, 1e3, 1e6]
    assert np.allclose(step_matrix.predicted_limit("verlet", periods, 10.0), 2.0, atol=2e-3)
    strong = step_matrix.predicted_limit("gear5", periods, 10.0, {"corrector": "3/16"}, h_max=1.3)
    weak = step_matrix.predicted_limit("gear5", periods, 10.0, {"corrector": "3/20"}, h_max=1.3)
    assert np.all(np.diff(weak) < 0) and np.all(np.diff(strong) < 0)
    assert strong[-1] > 0.3  # 3/16 levels off at its principal root's crossing, h = 0.313
    assert weak[-1] < 0.2  # 3/20 is weakly unstable at every dt: long runs need ever smaller ones


# --- the config: dt above the bound is refused before anything runs ---------------------------
@pytest.mark.parametrize(("method", "options"), [("verlet", {}), ("gear5", {"corrector": "3/20"})])
def test_check_config_quotes_the_bound(config, method, options):
    config = copy.deepcopy(config)
    config["decay"]["method"] = method
    config["decay"]["options"] = {**options, "dt": 0.2}
    # the first alpha of the scene at which dt = 0.2 is too large
    bounds = [
        stable_dt(Column(a, config["decay"]["n_grains"]), method, **options) for a in config["decay"]["alpha"]
    ]
    bound = next(b for b in bounds if b <= 0.2)
    with pytest.raises(ConfigError, match=r"\['decay'\]\['options'\]\['dt'\]=0.2") as error:
        check_config(config)
    assert f"dt must be < {bound:.6g}" in str(error.value)


@pytest.mark.slow
@pytest.mark.pipeline
def test_dry_run_refuses_a_dt_above_the_bound(config, tmp_path):
    config["decay"]["method"] = "rk4"
    config["decay"]["options"] = {"dt": 0.1}
    config["results_dir"] = str(tmp_path / "results")
    override = tmp_path / "config.yaml"
    override.write_text(yaml.safe_dump(config))
    bounds = [stable_dt(Column(a, config["decay"]["n_grains"]), "rk4") for a in config["decay"]["alpha"]]
    bound = next(b for b in bounds if b <= 0.1)
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "-n",
            "--nolock",
            "--cores",
            "1",
            "--configfile",
            str(override),
            "--",
            "all",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert run.returncode != 0
    assert f"dt must be < {bound:.6g}" in run.stderr + run.stdout
    assert not (tmp_path / "results").exists()


def test_check_studies_names_bad_entries(config):
    variants.check_studies(config)
    bad = copy.deepcopy(config)
    bad["studies"]["work_precision"]["methods"].append({"method": "rk4", "options": {"tol": 1e-3}})
    with pytest.raises(ConfigError, match=r"\['work_precision'\]\['methods'\]\[\d+\].*'tol'"):
        variants.check_studies(bad)
    bad = copy.deepcopy(config)
    bad["studies"]["stability"]["methods"].append({"method": "chebyshev", "values": [1e-3]})
    with pytest.raises(ConfigError, match="explicit methods only"):
        variants.check_studies(bad)


# --- the exact methods refuse what double precision cannot give -------------------------------
@pytest.mark.parametrize("tol", [1e-11, 1e-13])
def test_modal_refuses_a_tolerance_below_its_eigenvector_accuracy(tol):
    with pytest.raises(ValueError, match=f"tol={tol!r} is below what modal delivers"):
        simulate(Column(2.0, 50), [1.0, 2.0], "modal", tol=tol)


@pytest.mark.parametrize("method", ["chebyshev", "modal"])
@pytest.mark.parametrize("tol", [1e-16, 1e-20])
def test_exact_methods_refuse_a_tolerance_below_double_precision(method, tol):
    with pytest.raises(ValueError, match="double precision"):
        simulate(Column(2.0, 50), [1.0, 2.0], method, tol=tol)
    with pytest.raises(ValueError, match="double precision"):
        work_precision.reference(Column(2.0, 50), [1.0, 2.0], [1.0], [1.0], method=method, tol=tol)
