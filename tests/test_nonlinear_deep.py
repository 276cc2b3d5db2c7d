"""The nonlinear scene followed to 10^6 grains (scenes/nonlinear_deep.py): its config checks,
the request's replay of the moving window against the grain-steps a run takes, and the
sensors recorded only while the pulse passes. (The scene end to end at CI size is in
test_nonlinear_pipeline.py.)"""

import re

import numpy as np
import pandas as pd
import pytest

from granular_column import Column, HertzColumn, stable_dt
from granular_column.cost.hertz import KICK_BOUND, ReplayColumn, moving_grain_steps
from granular_column.errors import ConfigError
from granular_column.measure.observers import PeakTrack
from granular_column.models.beads import bead_units
from granular_column.pipeline.config import check_config
from granular_column.report.impact_speeds import ON_GRID, speed_table
from granular_column.scenes import nonlinear, track_check
from granular_column.scenes.deep import track_peaks
from granular_column.scenes.grid import interval_times
from granular_column.scenes.nonlinear_deep import (
    deep_scene,
    linked,
    measure_deep,
    run_options,
    run_route,
    speed_epsilons,
    unlinked_reason,
)
from granular_column.solvers.run import observe
from granular_column.solvers.window import LATER_OFFSETS
from granular_column.solvers.window.wake_cone import WakeCone


def test_the_shipped_scene_takes_the_nonlinear_scenes_method_and_tolerance(config):
    check_config(config)
    scene = deep_scene(config)
    for key in ("alpha", "method", "dt_fraction", "peak_tol", "interval"):
        assert scene[key] == config["nonlinear"][key]
    # its own options over the nonlinear scene's: the moving window, its own pulse_steps, and a
    # step decision per output interval (control_every)
    deep = {
        "window": "moving",
        "window_step": True,
        "pulse_steps": 16,
        "forming_steps": 128,
        "control_every": 10,
    }
    assert scene["options"] == {**config["nonlinear"]["options"], **deep} != config["nonlinear"]["options"]
    assert scene["n_grains"] == config["deep"]["n_grains"] == 1_000_000


def test_a_run_takes_its_own_options_over_the_scenes(config):
    scene = deep_scene(config)
    listed = {float(entry["epsilon"]): entry.get("options", {}) for entry in scene["epsilon_options"]}
    assert listed  # the shipped scene lists some
    for epsilon in scene["epsilon"]:
        options = run_options(scene, epsilon)
        assert options == {**scene["options"], **listed.get(float(epsilon), {})}
    epsilon, extra = next((e, o) for e, o in listed.items() if o)
    assert run_options(scene, epsilon) != scene["options"]
    assert all(run_options(scene, epsilon)[key] == value for key, value in extra.items())


def test_a_run_takes_its_own_step_route_and_the_request_prices_it(config, monkeypatch):
    from granular_column.cost import hertz as hertz_cost

    scene = deep_scene(config)
    routes = {float(e["epsilon"]): e["step_route"] for e in scene["epsilon_options"] if "step_route" in e}
    assert set(routes.values()) == {"doubling"}  # the shipped scene names some
    for epsilon in scene["epsilon"]:
        assert run_route(scene, epsilon) == routes.get(float(epsilon), track_check.STEP_ROUTE)
    calls = []
    replay = lambda *args, stretches: calls.append((args[2:], stretches)) or 0.0  # noqa: E731
    monkeypatch.setattr(hertz_cost, "moving_grain_steps", replay)
    run = {**scene, "options": {"pulse_steps": 16}}
    for route in ("coarse", "doubling"):
        calls.clear()
        hertz_cost.deep_job({**run, "step_route": route}, 100.0, 0.1)
        if route == "doubling":  # the run, then its companion at dt / 2 under the shadow's rule
            assert calls == [((10.0, 16), (1.0,)), ((20.0, 32), (2.0,))]
        else:  # the run, the companion at r dt (priced at dt) and the order check at dt / 2
            assert [c[1] for c in calls] == [(1.0,), (2.0,), (2.0,)] and calls[2][0] == (20.0, 32)


def test_speed_runs_are_at_the_axis_beads_epsilons_and_the_table_reads_them(config):
    scene = deep_scene(config)
    material = config["materials"][config["nonlinear"]["axis_material"]]
    constants = ("diameter", "density", "youngs_modulus", "poisson_ratio")
    velocity = bead_units(**{key: material[key] for key in constants}).velocity
    speeds = config["nonlinear_deep"]["speed_runs"]
    epsilons = speed_epsilons(config)
    assert len(epsilons) == len(speeds) == 3
    for speed, epsilon in zip(speeds, epsilons, strict=True):
        assert epsilon == pytest.approx(speed / velocity, rel=ON_GRID) and epsilon != speed / velocity
        assert epsilon in scene["epsilon"] and epsilon not in config["nonlinear_deep"]["epsilon"]
    assert scene["epsilon"] == sorted(scene["epsilon"])
    assert len(scene["epsilon"]) == len(config["nonlinear_deep"]["epsilon"]) + 3
    # an entry given by its speed: that speed's run takes it (0.03 m/s: as eps = 30)
    assert run_options(scene, epsilons[2])["lag_safety"] == 3.0
    assert "lag_safety" not in run_options(scene, epsilons[1])
    # the table reads a speed's own run, not the grid around it (whose depths say nothing)
    table = pd.DataFrame(
        {"epsilon": [3.0, epsilons[0], 10.0], "depth_0.01": 1.0, "decay_depth_0.01": [100.0, 250.0, np.inf]}
    )
    own = speed_table(table, velocity, speeds[:1], tolerances=(0.01,))
    assert own["decay_depth_0.01"].iloc[0] == 250.0
    around = speed_table(table.drop(index=1), velocity, speeds[:1], tolerances=(0.01,))
    assert around["decay_depth_0.01"].iloc[0] == np.inf


def test_speed_runs_need_the_axis_material(config):
    config["nonlinear"]["axis_material"] = "tungsten"
    with pytest.raises(ConfigError, match=r"\['axis_material'\]='tungsten' is not in config\['materials'\]"):
        speed_epsilons(config)
    config["nonlinear_deep"]["speed_runs"] = []
    assert speed_epsilons(config) == []


@pytest.mark.parametrize(
    "change, match",
    [
        (
            lambda c: c["nonlinear_deep"]["speed_runs"].append(0.05),
            r"\['speed_runs'\]: speed=0.05 must be one of config\['nonlinear'\]\['speeds'\]",
        ),
        (
            lambda c: c["nonlinear_deep"]["epsilon_options"].append({"speed": 0.1, "options": {}}),
            r"\['epsilon_options'\]: speed=0.1 must be one of config\['nonlinear_deep'\]\['speed_runs'\]",
        ),
        (
            lambda c: (
                c["nonlinear"].update(speeds=[*c["nonlinear"]["speeds"], 500.0])
                or c["nonlinear_deep"]["speed_runs"].append(500.0)
            ),
            r"speed=500 m/s is epsilon=739818 on the steel beads, outside \[0.0001, 100000\]",
        ),
        (lambda c: c["nonlinear_deep"].update(stop_depth=899_990), r"\['stop_depth'\]=899990"),
        (
            lambda c: c["nonlinear_deep"]["epsilon_options"].append({"epsilon": 0.5, "options": {}}),
            r"\['epsilon_options'\]: epsilon=0.5 must be one of",
        ),
        (
            lambda c: c["nonlinear_deep"]["epsilon_options"].extend(c["nonlinear_deep"]["epsilon_options"]),
            r"\['epsilon_options'\]: epsilon=0.001 must be one of .* \(each listed once\)",
        ),
        (
            lambda c: c["nonlinear_deep"]["epsilon_options"].append({"epsilon": 3.0, "step_route": "half"}),
            r"\['epsilon_options'\]: step_route='half' must be one of \['coarse', 'doubling'\]",
        ),
        (lambda c: c["nonlinear_deep"].update(sensors=[10, 899_000]), r"\['sensors'\]=\[10, 899000\]"),
        (lambda c: c["nonlinear_deep"].update(sensors=[100, 10]), r"\['sensors'\]=\[100, 10\]"),
    ],
)
def test_a_bad_deep_scene_is_named(config, change, match):
    change(config)
    with pytest.raises(ConfigError, match=match):
        check_config(config)


@pytest.mark.parametrize(
    "change, match",
    [
        (lambda c: c["nonlinear_deep"].update(n_grains=500_000), r"n_grains=500000, but config\['deep'\]"),
        (lambda c: c["deep"].update(alpha=[2.0]), r"alpha=1.5.*config\['deep'\] has alpha=\[2.0\]"),
    ],
)
def test_a_deep_scene_without_its_linear_run_is_left_out_and_named(config, change, match):
    change(config)
    check_config(config)
    assert not linked(config)
    assert re.search(match, unlinked_reason(config))


@pytest.mark.parametrize("epsilon", [1.0, 100.0, 1000.0])
def test_the_request_replays_the_window_from_above(epsilon):
    column = HertzColumn(1.5, 20_000, epsilon)
    times = interval_times(10.0, 18_000, 1.5)
    dt = 0.9 * stable_dt(column, "rkn4")
    run = observe(column, times, [PeakTrack(times)], "rkn4", dt=dt, window="moving")
    ratio = moving_grain_steps(column, times, 1.0 / dt) / run.work["grain_steps"]
    assert 1.0 <= ratio <= 1.5, ratio  # measured 1.16, 1.10, 1.21
    assert np.isfinite(ratio)


@pytest.mark.parametrize("epsilon", [1e-3, 1.0, 100.0, 1e5])
def test_the_replay_column_interpolates_the_energy_bound_within_1e_6(epsilon):
    exact, replay = HertzColumn(1.5, 100_000, epsilon), ReplayColumn(1.5, 100_000, epsilon)
    bound = exact.max_overlap(KICK_BOUND)
    assert np.max(np.abs(replay.max_overlap(KICK_BOUND) / bound - 1)) < 1e-6
    assert np.array_equal(replay.max_overlap(0.0), exact.max_overlap(0.0))
    times = interval_times(10.0, 90_000, 1.5)
    steps = [moving_grain_steps(column, times, 10.0, 16) for column in (exact, replay)]
    assert abs(steps[1] / steps[0] - 1) < 1e-6, steps


@pytest.mark.slow
def test_small_epsilon_follows_the_exact_linear_deep_track_to_first_order(config):
    """At epsilon -> 0 the shipped scene's Hertz run (its method, step and window; without the
    step check) follows the exact linear run of the deep scene (chebyshev) to depth 9e5 within
    O(epsilon): at equal times, each column of the peak track differs by C epsilon, C the same
    at both epsilons. Left out of v_max: the outputs where the two tracks' largest samples are
    different grains (a peak about half-way between two), whose three-point parabolas differ
    whatever epsilon (2.6e-3 at t = 90, depth 175.5)."""
    scene = deep_scene(config)
    alpha, n_grains, stop = scene["alpha"], scene["n_grains"], scene["stop_depth"]
    times = interval_times(scene["interval"], stop, alpha)
    linear = track_peaks(Column(alpha, n_grains), times, method_options=config["deep"]["options"]).track
    linear = linear.set_index("t")
    largest = {}
    for epsilon in (3e-3, 3e-2):
        track, _ = nonlinear.measure_peaks(
            HertzColumn(alpha, n_grains, epsilon),
            times,
            scene["method"],
            stop_depth=stop,
            dt=nonlinear.scene_step(scene, epsilon),
            **run_options(scene, epsilon),
        )
        track = track.set_index("t")
        assert track["z_v"].max() > 0.99 * stop
        lin = linear.loc[track.index]
        tie = np.round(track["z_v"]) != np.round(lin["z_v"])  # each vertex is within 1/2 of its grain
        assert tie.mean() < 0.1  # measured 0.8 % at 3e-3, 6.9 % at 3e-2
        deviation = (track / lin - 1).abs()
        deviation.loc[tie, "v_max"] = 0.0
        largest[epsilon] = deviation.max() / epsilon
    # measured: z_w 0.038, w_max 0.032, z_v 0.024, v_max 0.028 at both epsilons
    for key in ("z_w", "w_max", "z_v", "v_max"):
        small, large = largest[3e-3][key], largest[3e-2][key]
        assert 0.01 < large < 0.05 and 0.8 < small / large < 1.25, (key, small, large)


# --- sensors recorded in the run itself (measure_deep) -------------------------------------
SENSOR_GRAINS = [10, 100, 1000]


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", [1.0, 100.0])
def test_the_deep_run_records_sensors_as_sensors_sampled_from_the_kick(epsilon):
    """The deep scene's one run (the moving window, the sensors sampled around each passage
    inside its output intervals) against the 10^4 scene's sensors (a full column sampled
    every 0.02 from the start as outputs), both at one step, 0.02, without window_step (which
    lengthens the step where the window is shallow)."""
    column = HertzColumn(1.5, 2000, epsilon)
    dt = 0.02
    reference, _ = nonlinear.measure_sensors(column, SENSOR_GRAINS, 10.0, 0.02, "rkn4", dt=dt)
    scene = {
        "alpha": 1.5, "interval": 10.0, "stop_depth": 1500, "method": "rkn4", "sensors": SENSOR_GRAINS,
        "sensor_interval": 0.02, "options": {"window": "moving"},
    }  # fmt: skip
    track, maxima, trace = measure_deep(scene, column, dt)
    np.testing.assert_array_equal(maxima["n"], SENSOR_GRAINS)
    for key in ("force_max", "v_max", "t_force", "t_v"):
        np.testing.assert_allclose(maxima[key], reference[key], rtol=1e-9, err_msg=key)
    for row in maxima.itertuples():  # the thinned trace holds each passage
        near = trace[trace["n"] == row.n]
        assert near["t"].min() < row.t_force < near["t"].max()
    assert track["z_v"].iloc[-1] > 1500


def test_the_cut_rule_honours_the_end_of_every_protected_span():
    """A protection that ends (a sensor's record) binds at its last output, which the cut
    rule's sampled later outputs may skip (33 outputs on is not among them): it is taken too."""
    column = HertzColumn(1.5, 20_000, 1.0)
    times = 10.0 * np.arange(1, 400)
    end, i = 100, 67
    assert end - i not in set(LATER_OFFSETS)
    free = WakeCone(column, times, 0.525, 8.0, 1.5, np.full(len(times), np.inf))
    record = 0.5 * free.z0[end]  # shallower than the peaks: it binds
    protect = np.where(np.arange(len(times)) <= end, record, np.inf)
    cone = WakeCone(column, times, 0.525, 8.0, 1.5, protect)
    np.testing.assert_array_equal(cone.span_ends, [end])
    tau = times[end] - times[i - 1]

    def reach(z_b):  # the energy bound's (no wake seen)
        return cone.reach(z_b, cone.front(z_b, tau))

    assert reach(cone.back_edge(i, times[i - 1])) <= record  # measured 1618.2 <= 1618.6
    cone.span_ends = np.array([], dtype=int)  # without the span's end the rule cuts into the record
    assert reach(cone.back_edge(i, times[i - 1])) > record  # measured 1653.0
