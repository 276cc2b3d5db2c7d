"""Sensors (granular_column.measure.sensors): the force beyond the static load and the velocity
in a few grains, their maxima and times. References are independent of the solvers and of the
sensors' parabola: the closed form of the uniform chain, the dense eigendecomposition of A at
a very fine grid, the linear column as the limit epsilon -> 0, synthetic power laws."""

import copy

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy.optimize import minimize_scalar
from scipy.special import jv

from conftest import ROOT
from granular_column import Column
from granular_column.errors import ConfigError, MovingWindowError, RunError
from granular_column.measure.sensors import Sensors, passage, sensor_exponents
from granular_column.models.exact_chains import uniform_chain_velocity
from granular_column.models.hertz import HertzColumn
from granular_column.scenes import nonlinear
from granular_column.scenes.grid import interval_times
from granular_column.solvers import observe

H = 0.02  # the scene's sample interval


def record(column, grains, t_end, method, h=H, **options):
    """The sensors' maxima (and trace) of one run sampled every ``h`` up to ``t_end``."""
    times = h * np.arange(1, int(round(t_end / h)) + 1)
    sensors = Sensors(column, grains, times, trace=True)
    observe(column, times, [sensors], method, **options)
    assert sensors.passed().all()
    return sensors.result()


def uniform_chain_force(n, t):
    """Force of contact n of the uniform chain, f_n = w_n - w_{n+1} = (2n/t) J_{2n}(2t).

    With v_n = (2n-1)/t J_{2n-1}(2t) = J_{2n-2}(2t) + J_{2n}(2t) and d/dt J_k(2t) =
    J_{k-1}(2t) - J_{k+1}(2t), f_n' = v_n - v_{n+1} = J_{2n-2} - J_{2n+2} is the derivative of
    J_{2n-1}(2t) + J_{2n+1}(2t), which vanishes at t = 0 (checked against the equation of
    motion v_n' = f_{n-1} - f_n below)."""
    return 2 * n / t * jv(2 * n, 2 * t)


def closed_form_maximum(function, t_guess):
    found = minimize_scalar(
        lambda t: -function(t),
        bounds=(t_guess - 0.5, t_guess + 0.5),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return -found.fun, found.x


def test_uniform_chain_force_obeys_the_equation_of_motion():
    t, dt = np.linspace(5.0, 40.0, 15), 1e-5
    for n in (2, 7, 20):
        dv = (uniform_chain_velocity(n, t + dt) - uniform_chain_velocity(n, t - dt)) / (2 * dt)
        np.testing.assert_allclose(dv, uniform_chain_force(n - 1, t) - uniform_chain_force(n, t), atol=1e-8)


@pytest.mark.parametrize("method", ["chebyshev", "modal"])
def test_uniform_chain_maxima_match_the_closed_form(method):
    grains = [5, 20, 60]
    maxima, _ = record(Column(1.0, 200), grains, 75.0, method)
    for row in maxima.itertuples():
        n = row.n
        force, t_force = closed_form_maximum(lambda t, n=n: uniform_chain_force(n, t), row.t_force)
        v, t_v = closed_form_maximum(lambda t, n=n: uniform_chain_velocity(n, t), row.t_v)
        assert row.force_max == pytest.approx(force, rel=1e-6)
        assert row.v_max == pytest.approx(v, rel=1e-6)
        assert row.t_force == pytest.approx(t_force, abs=1e-4)
        assert row.t_v == pytest.approx(t_v, abs=1e-4)


def test_linear_column_maxima_match_the_fields_at_a_fine_grid(exact):
    """alpha = 3/2: the largest force k_n (w_n - w_{n+1}) and velocity of the dense exact
    solution every 1e-4 near each maximum, taken as they are (no interpolation)."""
    column = Column(1.5, 300)
    grains = np.array([5, 30, 100])
    maxima, _ = record(column, grains, 60.0, "chebyshev")
    for quantity, t_column in (("force", "t_force"), ("v", "t_v")):
        for row in maxima.itertuples():
            fine = getattr(row, t_column) + np.arange(-0.05, 0.05, 1e-4)
            w, v = exact(column, fine)
            i = row.n - 1
            field = column.springs[i] * (w[:, i] - w[:, i + 1]) if quantity == "force" else v[:, i]
            peak = getattr(row, "force_max" if quantity == "force" else "v_max")
            assert peak == pytest.approx(field.max(), rel=1e-6), (quantity, row.n)
            assert getattr(row, t_column) == pytest.approx(fine[np.argmax(field)], abs=2e-4)


def test_hertz_sensors_tend_to_the_linear_ones_to_first_order():
    """Force / (alpha epsilon) and velocity of the Hertz column against the linear column:
    the difference is O(epsilon) (slope 1 in log-log over epsilon = 1e-4 .. 1e-2)."""
    n, grains, t_end = 300, [5, 20, 60], 40.0
    linear, _ = record(Column(1.5, n), grains, t_end, "chebyshev")
    epsilons = np.array([1e-4, 1e-3, 1e-2])
    errors = {"force": [], "v": []}
    for eps in epsilons:
        hertz, _ = record(HertzColumn(1.5, n, eps), grains, t_end, "rkn4", dt=H)
        force = hertz["force_max"] / (1.5 * eps)
        errors["force"].append(np.max(np.abs(force / linear["force_max"] - 1)))
        errors["v"].append(np.max(np.abs(hertz["v_max"] / linear["v_max"] - 1)))
    for quantity, error in errors.items():
        slope = np.polyfit(np.log(epsilons), np.log(error), 1)[0]
        assert slope == pytest.approx(1.0, abs=0.05), (quantity, error)
        assert error[0] < 1e-3


def test_hertz_force_is_beyond_the_static_load():
    column = HertzColumn(1.5, 50, 2.0)
    w = np.zeros(50)
    w[9], w[10] = 0.3, -0.1  # contact 10 pressed by 2 x 0.4 Delta_1, contact 11 stretched
    sensors = Sensors(column, [1, 10, 11, 30], [1.0, 2.0, 3.0])
    sensors.observe(1.0, 0, w, np.zeros(50))
    d = column.overlap(w)[[0, 9, 10, 29]]
    expected = np.maximum(d, 0) ** 1.5 - np.array([1, 10, 11, 30])
    np.testing.assert_allclose(sensors.samples[0, :, 0], expected, rtol=1e-12, atol=1e-12)
    w[10] = 5.0  # contact 10 opens: no force, -10 m g beyond the static load
    sensors.observe(2.0, 0, w, np.zeros(50))
    assert sensors.samples[0, 1, 1] == -10.0
    free = Sensors(HertzColumn(1.5, 50, 2.0, gravity=False), [10, 11], [1.0, 2.0, 3.0])
    free.observe(1.0, 0, w, np.zeros(50))  # no static load: [d]_+^alpha, d = eps (w_n - w_{n+1})
    np.testing.assert_allclose(free.samples[0, :, 0], [0.0, (2.0 * 5.0) ** 1.5], rtol=1e-12)


def test_grains_below_the_window_read_zero_and_dropped_ones_raise():
    column = Column(1.5, 100)
    sensors = Sensors(column, [3, 40, 100], [1.0, 2.0, 3.0])
    sensors.observe(1.0, 0, np.ones(10), np.ones(10))  # grains 11.. at rest
    np.testing.assert_array_equal(sensors.samples[:, 1:, 0], 0.0)
    sensors.observe(2.0, 0, np.arange(100.0), np.ones(100))  # the wall below grain 100
    assert sensors.samples[0, 2, 1] == pytest.approx(100 ** (1 / 3) * 99.0)
    with pytest.raises(MovingWindowError, match=r"grain\(s\) \[3\] dropped"):
        sensors.observe(3.0, 5, np.ones(50), np.ones(50))


def test_a_record_protects_its_shallowest_grain_until_its_last_time():
    sensors = Sensors(Column(1.5, 100), [30, 40], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(sensors.protected([0.5, 3.0, 3.5, 10.0]), [30.0, 30.0, np.inf, np.inf])


@pytest.mark.parametrize("grains", [[0, 5], [5, 101], [20, 5], [2.5, 5], []])
def test_bad_grains_are_refused_naming_them(grains):
    with pytest.raises(ConfigError, match=r"Sensors: grains=.*in 1\.\.100"):
        Sensors(Column(1.5, 100), grains, [1.0, 2.0, 3.0])


def test_uneven_or_too_few_times_are_refused():
    with pytest.raises(ConfigError, match="evenly spaced"):
        Sensors(Column(1.5, 100), [5], [1.0, 2.0, 4.0])
    with pytest.raises(ConfigError, match="at least 3"):
        Sensors(Column(1.5, 100), [5], [1.0, 2.0])


def test_a_run_that_stops_before_the_pulse_passes_is_not_passed():
    column = Column(1.5, 200)
    times = H * np.arange(1, 501)  # to t = 10: the pulse is at grain ~13
    sensors = Sensors(column, [5, 50], times)
    observe(column, times, [sensors], "chebyshev")
    np.testing.assert_array_equal(sensors.passed(), [[True, False], [True, False]])


def test_measure_sensors_matches_a_finer_sampling_and_keeps_the_passage():
    column = HertzColumn(1.5, 400, 1.0)
    grains = [5, 40]
    maxima, trace = nonlinear.measure_sensors(column, grains, 10, H, "rkn4", dt=0.2)
    assert trace["t"].iloc[-1] <= interval_times(10, nonlinear.sensor_stop_depth(grains, 1.5), 1.5)[-1]
    fine, _ = record(column, grains, trace["t"].iloc[-1], "rkn4", h=H / 4, dt=0.2)
    for column_name, tolerance in {"force_max": 1e-6, "v_max": 1e-6, "t_force": 1e-5, "t_v": 1e-5}.items():
        np.testing.assert_allclose(maxima[column_name], fine[column_name], rtol=tolerance)
    kept = passage(trace, maxima, points=100)
    for row in maxima.itertuples():
        near = kept[kept["n"] == row.n]
        assert len(near) <= 100 and near["t"].min() < row.t_force < near["t"].max()
        assert near["force"].max() == pytest.approx(row.force_max, rel=0.05)


def test_the_scenes_one_run_serves_the_peaks_and_the_sensors():
    """measure_scene: the peak track, the overlaps and the sensors from one run, the same as
    the peaks' run and the sensors' run apart (the steppers' dense output: the sensors' samples
    do not move the steps; the kick-drift calls split at other outputs, so to roundoff)."""
    column = HertzColumn(1.5, 400, 100.0)
    grains, times, dt = [5, 40], np.arange(10.0, 110.0, 10.0), 0.05
    track, overlaps, (maxima, trace) = nonlinear.measure_scene(
        column, times, "rkn4", samples=10, sensors=(grains, 10, H), dt=dt, pulse_steps=20
    )
    alone, overlaps_alone = nonlinear.measure_peaks(column, times, "rkn4", samples=10, dt=dt, pulse_steps=20)
    sensors_alone, trace_alone = nonlinear.measure_sensors(
        column, grains, 10, H, "rkn4", dt=dt, pulse_steps=20
    )
    assert track.attrs["steps"] == alone.attrs["steps"]
    np.testing.assert_allclose(track.to_numpy(), alone.to_numpy(), rtol=1e-12)
    np.testing.assert_allclose(overlaps, overlaps_alone, rtol=1e-12)
    np.testing.assert_allclose(maxima.to_numpy(), sensors_alone.to_numpy(), rtol=1e-10)
    assert len(trace) >= len(trace_alone)  # (the sensors' run alone stops once they passed)


def test_decay_exponents_of_power_laws():
    depths = np.array([10, 100, 1000])
    maxima = pd.DataFrame({"n": depths, "force_max": 2.0 * depths**-0.3, "v_max": depths**-0.2})
    z = np.geomspace(20.0, 2000.0, 50)
    track = pd.DataFrame({"z_v": z, "v_max": 3.0 * z**-0.25})
    table = sensor_exponents(maxima, track)
    assert list(table["quantity"].unique()) == ["sensor force_max", "sensor v_max", "track v_max"]
    expected = {
        "sensor force_max": [0.3] * 3,
        "sensor v_max": [0.2] * 3,
        "track v_max": [np.nan, np.nan, 0.25],
    }
    for quantity, values in expected.items():
        rows = table[table["quantity"] == quantity]
        assert rows[["n_from", "n_to", "points"]].values.tolist() == [
            [10, 1000, 3],
            [10, 100, 2],
            [100, 1000, 2],
        ]
        np.testing.assert_allclose(rows["exponent"], values, rtol=1e-9)


@pytest.fixture
def scene():
    return copy.deepcopy(yaml.safe_load((ROOT / "config.yaml").read_text())["nonlinear"])


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("sensors", [10, 100, 10000], r"\['sensors'\]=\[10, 100, 10000\] must be .* in 1\.\.9999"),
        ("sensors", [100, 10], r"\['sensors'\]"),
        ("sensors", [10, 100, 8990], r"\['sensors'\]: the deepest sensor 8990 .* stop_depth=9000"),
        ("sensor_interval", 0.03, "sensor_interval=0.03 must divide interval=10"),
        ("figure_sensors", [0.5], r"\['figure_sensors'\] has \[0.5\]"),
    ],
)
def test_scene_refuses_bad_sensor_keys_naming_them(scene, key, value, message):
    nonlinear.check_scene(scene)
    scene[key] = value
    with pytest.raises(ConfigError, match=message):
        nonlinear.check_scene(scene)


def test_measure_sensors_raises_when_a_maximum_is_not_reached(monkeypatch):
    monkeypatch.setattr(nonlinear, "sensor_stop_depth", lambda grains, alpha: 20)
    with pytest.raises(RunError, match=r"grain\(s\) \[60\]: the pulse has not passed"):
        nonlinear.measure_sensors(HertzColumn(1.5, 300, 1.0), [5, 60], 10, H, "rkn4", dt=0.2)
