"""The nonlinear scene's measurements (granular_column.scenes.nonlinear): peak tracks measured while
simulating, the comparison with the linear run, validity depths, the crossover fit, the
table for real beads, and the config checks. References are independent: closed forms,
synthetic data with known answers, and scipy's solve_ivp on a pure-numpy force."""

import copy

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy.integrate import solve_ivp

from conftest import ROOT
from granular_column import Column, simulate
from granular_column.cost import hertz as hertz_cost
from granular_column.cost.request import request
from granular_column.errors import ConfigError, PulseAtBottomError
from granular_column.measure import validity
from granular_column.measure.peaks import peak_track
from granular_column.models.hertz import HertzColumn
from granular_column.report import impact_speeds
from granular_column.scenes import nonlinear
from granular_column.scenes.grid import interval_times


def ivp_fields(alpha, n, epsilon, times):
    """The Hertz column from the issue's equations, pure numpy, by solve_ivp (DOP853)."""
    s = np.arange(1, n + 1, dtype=float) ** (1 / alpha)

    def rhs(_, y):
        w = y[:n]
        d = s + epsilon * (w - np.append(w[1:], 0.0))
        f = np.maximum(d, 0.0) ** alpha
        return np.concatenate([y[n:], (np.append(0.0, f[:-1]) - f + 1.0) / (alpha * epsilon)])

    y0 = np.zeros(2 * n)
    y0[n] = 1.0
    sol = solve_ivp(rhs, (0, times[-1]), y0, "DOP853", t_eval=times, rtol=1e-11, atol=1e-13)
    return sol.y[:n].T, sol.y[n:].T


@pytest.mark.parametrize("epsilon", [0.5, 50.0])
def test_measured_track_and_overlap_match_solve_ivp(epsilon):
    n, times = 200, np.arange(2.0, 30.0, 2.0)
    column = HertzColumn(1.5, n, epsilon)
    track, min_overlap = nonlinear.measure_peaks(column, times, "rkn4", samples=4, dt=0.01)
    fine = np.arange(0.5, 28.0 + 1e-9, 0.5)
    w, v = ivp_fields(1.5, n, epsilon, fine)
    keep = np.isin(np.round(fine, 6), np.round(times, 6))
    expected = peak_track(times, w[keep], v[keep])
    np.testing.assert_allclose(track["v_max"], expected["v_max"], rtol=1e-6)
    np.testing.assert_allclose(track["z_v"], expected["z_v"], rtol=1e-6)
    stretch = w - np.append(w[:, 1:], np.zeros((len(w), 1)), axis=1)
    d = (np.arange(1, n + 1) ** (2 / 3) + epsilon * stretch).min(axis=0)
    np.testing.assert_allclose(
        min_overlap, np.minimum(d, np.arange(1, n + 1) ** (2 / 3)), atol=1e-6 * epsilon
    )
    assert (validity.opening_depth(min_overlap) > 0) == (epsilon > 10)


def test_track_stops_once_the_peak_passes_stop_depth():
    column = HertzColumn(1.5, 400, 1.0)
    times = np.arange(5.0, 200.0, 5.0)
    track, _ = nonlinear.measure_peaks(column, times, "rkn4", stop_depth=100, dt=0.05)
    assert track["z_v"].iloc[-1] > 100 >= track["z_v"].iloc[-2]


@pytest.mark.parametrize("gravity", [True, False])
def test_measure_peaks_is_one_run_seen_at_its_samples(gravity):
    """The track is peak_track of simulate's fields at the outputs, the overlap the smallest
    of the fields' at every sample, bit for bit: one run through the sample times, nothing
    restarted. Without gravity no static overlap is added (contacts open behind the wave)."""
    n, epsilon, samples = 300, 2.0, 4
    column = HertzColumn(1.5, n, epsilon, gravity=gravity)
    times = np.arange(4.0, 60.0, 4.0)
    track, min_overlap = nonlinear.measure_peaks(column, times, "rkn4", samples=samples, dt=0.02)
    sample_times = np.arange(1.0, times[-1] + 0.5)  # every 4 / samples
    fields = simulate(column, sample_times, "rkn4", dt=0.02)
    at_outputs = slice(samples - 1, None, samples)
    np.testing.assert_array_equal(fields.times[at_outputs], times)
    expected = peak_track(times, fields.w[at_outputs], fields.v[at_outputs])
    pd.testing.assert_frame_equal(track, expected, check_exact=True)
    static = np.arange(1, n + 1) ** (1 / 1.5) if gravity else np.zeros(n)
    stretch = fields.w - np.append(fields.w[:, 1:], np.zeros((len(sample_times), 1)), axis=1)
    d = np.minimum(static, (static + epsilon * stretch).min(axis=0))
    np.testing.assert_allclose(min_overlap, d, rtol=0, atol=1e-14)
    assert (min_overlap < 0).any() != gravity  # without the static load the contacts open


def test_a_pulse_at_the_bottom_stops_the_run():
    column = HertzColumn(1.5, 120, 1.0)
    with pytest.raises(PulseAtBottomError, match="n_grains=120"):
        nonlinear.measure_peaks(column, np.arange(5.0, 400.0, 5.0), "rkn4", dt=0.05)


def test_small_epsilon_gives_the_linear_peaks():
    """epsilon -> 0 is Eq. (3): the ratio to the exact linear run is 1 + O(epsilon)."""
    n, times = 300, np.arange(5.0, 60.0, 5.0)
    linear = simulate(Column(1.5, n), times, "chebyshev")
    lin = peak_track(times, linear.w, linear.v)
    errors = []
    for epsilon in (1e-3, 1e-2):
        track, _ = nonlinear.measure_peaks(HertzColumn(1.5, n, epsilon), times, "rkn4", dt=0.01)
        errors.append(validity.compare_with_linear(track, lin)["error"].max())
    assert errors[0] < 1e-3 and 8 < errors[1] / errors[0] < 12


def test_linear_at_interpolates_a_power_law_exactly():
    z = np.geomspace(10, 1000, 30)
    linear = pd.DataFrame({"z_v": z, "v_max": 2 * z**-0.25})
    q = np.array([5.0, 15.0, 333.0, 2000.0])
    out = validity.linear_at(linear, q)
    assert np.isnan(out[0]) and np.isnan(out[-1])
    np.testing.assert_allclose(out[1:3], 2 * q[1:3] ** -0.25, rtol=1e-12)


def test_validity_depth_finds_the_crossing():
    z = np.arange(1.0, 11.0)
    error = np.array([0.5, 0.3, 0.2, 0.15, 0.05, 0.2, 0.08, 0.02, 0.01, 0.0])
    assert validity.validity_depth(z, error, 0.1) == pytest.approx(6 + 0.1 / 0.12)
    assert validity.validity_depth(z, error, 0.6) == 0.0
    assert validity.validity_depth(z, np.append(error[:-1], 0.2), 0.1) == np.inf
    with pytest.raises(ValueError, match="no depth"):
        validity.validity_depth(z, np.full(10, np.nan), 0.1)


def test_opening_depth():
    assert validity.opening_depth([1.0, 2.0, 3.0]) == 0
    assert validity.opening_depth([-1.0, 0.5, -0.1, 2.0]) == 3


def test_fit_power_law_recovers_a_synthetic_exponent():
    rng = np.random.default_rng(1)
    x = np.geomspace(1, 1e4, 12)
    y = 0.3 * x**1.2 * np.exp(0.01 * rng.standard_normal(12))
    p, c, stderr = validity.fit_power_law(x, y)
    assert p == pytest.approx(1.2, abs=3 * stderr) and stderr < 0.01
    assert c == pytest.approx(0.3, rel=0.05)
    p2, c2, s2 = validity.fit_power_law([1, 10, np.nan, -1], [2, 20, 5, 5])
    assert p2 == pytest.approx(1.0) and c2 == pytest.approx(2.0) and np.isnan(s2)
    with pytest.raises(ValueError, match="at least 2"):
        validity.fit_power_law([1.0, np.nan], [1.0, 1.0])


def test_crossover_fit_of_a_synthetic_table():
    eps = np.geomspace(1, 1e4, 9)
    table = pd.DataFrame({"epsilon": eps, "depth_0.1": 0.12 * eps**1.35, "deepest": 9000.0})
    p, c, _, used = validity.fit_crossover(table, "depth_0.1")
    assert p == pytest.approx(1.35) and c == pytest.approx(0.12)
    assert used.min() >= 100 and 0.12 * used.max() ** 1.35 < 0.9 * 9000
    assert validity.crossover_exponent(1.5) == pytest.approx(1.2)


def test_speed_table_interpolates_in_log_log():
    table = pd.DataFrame(
        {
            "epsilon": [1.0, 100.0, 1e4],
            "depth_0.1": [10.0, 1000.0, np.inf],
            "decay_depth_0.1": [0.0, 10.0, 1000.0],
        }
    )
    out = impact_speeds.speed_table(table, 1e-3, [1e-2, 0.1, 1.0, 100.0], tolerances=(0.1,))
    np.testing.assert_allclose(out["epsilon"], [10, 100, 1000, 1e5])
    np.testing.assert_allclose(out["depth_0.1"][:2], [100.0, 1000.0])
    assert out["depth_0.1"][2] == np.inf and np.isnan(out["depth_0.1"][3])
    assert out["decay_depth_0.1"][0] == pytest.approx(np.sqrt(10.0))  # 0 counts as 1 grain


def test_max_stop_depth_keeps_the_front_inside():
    column = HertzColumn(1.5, 2000, 100.0)
    z = nonlinear.max_stop_depth(column, 10.0)
    assert 1000 < z < 2000 - 16
    assert column.front_reach(z, 10.0) < 2000 - 16 <= column.front_reach(z + 1, 10.0)


def test_epsilon_labels():
    assert [nonlinear.epsilon_label(e) for e in (1e-3, 1.0, 3e-2, 1e4, 0.0001)] == [
        "0.001",
        "1",
        "0.03",
        "10000",
        "0.0001",
    ]


@pytest.fixture
def scene():
    return copy.deepcopy(yaml.safe_load((ROOT / "config.yaml").read_text())["nonlinear"])


def test_config_scene_passes_up_to_its_deepest_safe_stop_depth(scene):
    nonlinear.check_scene(scene)
    n, span = scene["n_grains"], scene["interval"]
    fastest = HertzColumn(scene["alpha"], n, max(scene["epsilon"]))
    allowed = nonlinear.max_stop_depth(fastest, span)
    # a wave from there stays clear of the last 16 grains within one interval, from one deeper not
    assert float(fastest.front_reach(allowed, span)) < n - 16 <= float(fastest.front_reach(allowed + 1, span))
    assert scene["stop_depth"] <= allowed
    nonlinear.check_scene({**scene, "stop_depth": allowed})
    with pytest.raises(ConfigError, match=rf"\['stop_depth'\]={allowed + 1} .* must be <= {allowed} "):
        nonlinear.check_scene({**scene, "stop_depth": allowed + 1})


def test_stop_depth_too_deep_names_key_and_limit(scene):
    scene["stop_depth"] = 9990
    with pytest.raises(ValueError, match=r"\['stop_depth'\]=9990 .* must be <= \d+"):
        nonlinear.check_scene(scene)


@pytest.mark.parametrize("key", ["epsilon", "speeds", "tolerances"])
def test_unsorted_lists_are_refused(scene, key):
    scene[key] = scene[key][::-1]
    with pytest.raises(ValueError, match=key):
        nonlinear.check_scene(scene)


def test_work_precision_epsilon_must_be_simulated(scene):
    scene["work_precision"]["epsilon"] = [7.0]
    with pytest.raises(ValueError, match=r"\[7.0\]"):
        nonlinear.check_scene(scene)


def test_schema_refuses_duplicate_epsilon(scene, tmp_path):
    import jsonschema

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    config["nonlinear"]["epsilon"] = [1.0, 1.0]
    with pytest.raises(jsonschema.ValidationError, match="non-unique"):
        jsonschema.validate(config, schema)
    config["nonlinear"]["epsilon"] = [1.0, 1e6]
    with pytest.raises(jsonschema.ValidationError, match="1000000"):
        jsonschema.validate(config, schema)


@pytest.mark.slow
def test_resources_grow_with_the_work(scene):
    small = hertz_cost.scene_job({**scene, "n_grains": 2000, "stop_depth": 1500}, 1.0, 0.3)
    big = hertz_cost.scene_job({**scene, "n_grains": 10**6, "stop_depth": 9 * 10**5}, 1.0, 0.3)
    assert small["runtime"] >= 2 and big["mem_mb"] > small["mem_mb"] and big["runtime"] > small["runtime"]
    # the request is the policy's (cost.request) applied to the work model's seconds and arrays:
    # the run (an output at every sample), its step check (the coarse route: again at dt, and
    # at dt / 2 and 2 pulse_steps to the first tenth of the outputs, t = 237 of 2370) and the
    # sensors' run; no fields are stored, 26 arrays of N doubles (208 MB at N = 10^6) are held
    k = scene["options"]["pulse_steps"]

    def seconds(t_end, dt, k, every):
        options = {"dt": dt, "output_every": every, "pulse_steps": k}
        return hertz_cost.run_cost(1.5, 10_000, t_end, 1.0, "rkn4", **options)[0]

    t_sensors = interval_times(10.0, nonlinear.sensor_stop_depth(scene["sensors"], 1.5), 1.5)[-1]
    work = 2 * seconds(2370.0, 0.3, k, 1.0) + seconds(237.0, 0.15, 2 * k, 1.0)
    work += seconds(t_sensors, 0.3, k, scene["sensor_interval"])
    assert hertz_cost.scene_job(scene, 1.0, 0.3) == request(work, 26 * 10_000 * 8 / 1e6)
    assert big["mem_mb"] == 600  # 250 MB + 1.5 x 208 MB, rounded up


def test_speed_markdown_names_every_case():
    speeds = pd.DataFrame(
        {
            "speed_m_s": [0.001, 0.1, 10.0],
            "epsilon": [1.5, 150.0, 15000.0],
            "decay_depth_0.1": [0.0, 108.2, np.nan],
            "depth_0.1": [1.0, np.inf, np.nan],
        }
    )
    text = impact_speeds.speed_markdown(speeds, [0.1], 8998.0)
    rows = text.strip().splitlines()[2:]
    assert rows[0] == "| 0.001 | 1.5 | everywhere | everywhere |"
    assert rows[1] == "| 0.1 | 150 | 108 | > 8998 |"
    assert rows[2] == "| 10 | 1.5e+04 | outside the ε range | outside the ε range |"


def test_a_decay_law_that_never_holds_says_by_how_much_it_misses():
    speeds = pd.DataFrame(
        {
            "speed_m_s": [0.01, 0.1],
            "epsilon": [14.8, 150.0],
            "decay_depth_0.01": [np.inf, np.inf],
            "depth_0.01": [np.inf, np.inf],
            "decay_error_tail": [0.01525, np.nan],  # no run at 150: interpolated, nothing to say
        }
    )
    rows = impact_speeds.speed_markdown(speeds, [0.01], 898854.0).strip().splitlines()[2:]
    assert rows == [
        "| 0.01 | 14.8 | > 898854 (off by 1.5 %) | > 898854 |",
        "| 0.1 | 150 | > 898854 | > 898854 |",
    ]


def test_the_decay_error_tail_is_the_largest_over_the_deepest_decade():
    z = np.geomspace(10.0, 1e5, 41)
    error = np.where(z < 1e4, 0.5, 0.01 + 1e-3 * np.sin(z))  # large above the deepest decade only
    compared = pd.DataFrame({"z_v": z, "error": 0.0, "decay_error": error, "ratio": 1.0, "v_max": 1.0})
    row = validity.validity_table([(10.0, compared, 0)], tolerances=(0.01,)).iloc[0]
    deep = z >= validity.TAIL_FRACTION * z[-1]
    assert row["decay_error_tail"] == error[deep].max() and 0.01 < row["decay_error_tail"] < 0.011
    assert row["decay_depth_0.01"] == np.inf


def test_a_run_at_a_speeds_own_epsilon_is_read_not_interpolated():
    # within ON_GRID (a speed's epsilon to 6 digits) the run's own depth; beyond it, interpolated
    grid, depth = [3.0, 4.43891, 10.0], [100.0, 250.0, np.inf]
    assert impact_speeds.depth_at(grid, depth, 4.438908165979204) == 250.0
    assert impact_speeds.depth_at(grid, depth, 4.43891 * (1 + 2 * impact_speeds.ON_GRID)) == np.inf
    assert impact_speeds.depth_at(grid, depth, 3.0) == 100.0
    midway = np.sqrt(3.0 * 4.43891)  # half way in ln epsilon: half way in ln depth
    assert impact_speeds.depth_at(grid, depth, midway) == pytest.approx(np.sqrt(100.0 * 250.0))
