"""The nonlinear scene with contact losses (granular_column.scenes.losses, measure.losses): the
loss depth, the damped run beside its conservative twin, the table for each material, and the
config checks. References: synthetic tracks with known answers, scipy's solve_ivp on a
pure-numpy damped force, and separate runs of the conservative column."""

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy.integrate import solve_ivp

from conftest import ROOT
from granular_column import simulate
from granular_column.cost import hertz as hertz_cost
from granular_column.errors import ConfigError
from granular_column.measure import losses
from granular_column.measure.validity import linear_at
from granular_column.models.beads import BeadUnits, bead, material_units
from granular_column.models.hertz import HertzColumn
from granular_column.models.peak import peaks
from granular_column.models.theory import front_arrival_time
from granular_column.pipeline import config as scene_config
from granular_column.report import impact_speeds
from granular_column.scenes import losses as loss_scene


def synthetic_runs(length, z_damped):
    """A conservative track v = z^-1/4 and a damped one e^(-z/length) below it, sampled at
    other depths, with v_conservative interpolated along the first as the runs do."""
    z = np.geomspace(1.0, 5000.0, 400)
    conservative = pd.DataFrame({"z_v": z, "v_max": z**-0.25})
    v_conservative = linear_at(conservative, z_damped, "v")
    return pd.DataFrame(
        {
            "t": np.arange(len(z_damped), dtype=float),
            "z_v": z_damped,
            "v_max": z_damped**-0.25 * np.exp(-z_damped / length),
            "v_conservative": v_conservative,
        }
    )


def test_loss_depth_of_a_synthetic_damped_track():
    # change = 1 - e^(-z/L) crosses 0.1 at z = -L ln 0.9
    length = 200.0
    track = synthetic_runs(length, np.linspace(1.0, 300.0, 3000))
    table = losses.loss_table([("glass", 10.0, 0.004, track)], 0.1)
    assert list(table.columns) == ["material", "epsilon", "tau", "loss_depth_0.1", "deepest"]
    assert table["loss_depth_0.1"].iloc[0] == pytest.approx(-length * np.log(0.9), rel=1e-4)
    assert table["deepest"].iloc[0] == pytest.approx(300.0)
    # no losses within the track: beyond the column; losses from the first point on: 0
    assert (
        losses.loss_table([("glass", 10.0, 0.0, synthetic_runs(1e9, np.linspace(2, 300, 50)))], 0.1)[
            "loss_depth_0.1"
        ].iloc[0]
        == np.inf
    )
    short = synthetic_runs(5.0, np.linspace(2.0, 30.0, 50))
    assert losses.loss_table([("steel", 10.0, 0.02, short)], 0.1)["loss_depth_0.1"].iloc[0] == 0.0


def test_loss_depth_is_the_last_crossing_and_skips_the_top_grain():
    z = np.array([1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    change = np.array([0.5, 0.5, 0.05, 0.12, 0.08, 0.09, 0.13])  # a wiggle above 0.1 at z = 3
    assert losses.loss_depth(z, change, 0.1) == pytest.approx(5.0 + 0.01 / 0.04)
    with pytest.raises(ValueError, match="no depth below 1"):
        losses.loss_depth(z[:2], change[:2], 0.1)


def track_of(w, v):
    """The velocity peaks of fields (times x grains): z_v, v_max (no check that they advance:
    at first the peak stays on the top grain)."""
    z, v_max = peaks(v)
    return pd.DataFrame({"z_v": z, "v_max": v_max})


def damped_ivp_track(n, epsilon, tau, times):
    """The damped Hertz column from the issue's force law, pure numpy, by solve_ivp (DOP853)."""
    s = np.arange(1, n + 1, dtype=float) ** (1 / 1.5)

    def rhs(_, y):
        w, v = y[:n], y[n:]
        d = np.maximum(s + epsilon * (w - np.append(w[1:], 0.0)), 0.0)
        rate = epsilon * (v - np.append(v[1:], 0.0))
        f = np.maximum(d**1.5 + tau * 1.5 * np.sqrt(d) * rate, 0.0)
        return np.concatenate([v, (np.append(0.0, f[:-1]) - f + 1.0) / (1.5 * epsilon)])

    y0 = np.zeros(2 * n)
    y0[n] = 1.0
    sol = solve_ivp(rhs, (0, times[-1]), y0, "DOP853", t_eval=times, rtol=1e-11, atol=1e-13)
    return track_of(sol.y[:n].T, sol.y[n:].T)


def test_damped_run_and_its_twin_match_independent_runs():
    """The damped track matches solve_ivp's; its twin's peak velocity is that of a separate
    run of the conservative column, interpolated at the damped depths; the run stops at the
    first output beyond stop_change, past the loss depth."""
    n, epsilon, tau = 80, 3.0, 0.02
    times = np.arange(0.25, 60.0, 0.25)
    column = HertzColumn(1.5, n, epsilon, damping=tau)
    track = loss_scene.measure_losses(column, times, "rk4", 0.15, dt=0.01)
    stop = len(track)
    assert track["change"].iloc[-1] > 0.15 and (track["change"].iloc[:-1].fillna(0) <= 0.15).all()
    expected = damped_ivp_track(n, epsilon, tau, times[:stop])
    np.testing.assert_allclose(track["v_max"], expected["v_max"], rtol=1e-6)
    np.testing.assert_allclose(track["z_v"], expected["z_v"], rtol=1e-6)
    twin = simulate(HertzColumn(1.5, n, epsilon), times[: stop + 10], "rk4", dt=0.01)
    separate = track_of(twin.w, twin.v)
    moving = int(np.argmax(separate["z_v"] > 1)) - 1  # the last output with the peak on the top grain
    reference = linear_at(separate[moving:], track["z_v"], "v")
    compared = track["z_v"] > losses.LOSS_FROM
    np.testing.assert_allclose(track["v_conservative"][compared], reference[compared], rtol=1e-12)
    assert track["v_conservative"][~compared].isna().all()
    depth = losses.loss_depth(track["z_v"], track["change"], 0.1)
    assert 1 < depth < track["z_v"].iloc[-1]


def test_without_damping_the_twin_is_the_run_itself():
    column = HertzColumn(1.5, 300, 10.0)
    times = np.arange(0.5, 150.0, 0.5)
    track = loss_scene.measure_losses(column, times, "rk4", 0.15, stop_depth=150, dt=0.1)
    assert track["z_v"].iloc[-1] > 150 >= track["z_v"].iloc[-2]
    assert track["change"].dropna().max() < 1e-13  # at the same depths: log-log interpolation rounds
    assert losses.loss_depth(track["z_v"], track["change"], 0.1) == np.inf


def test_loss_epsilons_cover_the_speeds():
    grid = [0.1, 1.0, 10.0, 100.0, 1000.0]
    units = BeadUnits(1.0, 1.0, 1e-3, 1.0, 1.5)  # velocity unit 1 mm/s
    assert loss_scene.loss_epsilons(grid, units, [0.002, 0.05]) == [1.0, 10.0, 100.0]
    assert loss_scene.loss_epsilons(grid, units, [0.001, 0.01]) == [1.0, 10.0]  # exactly on the grid
    assert loss_scene.loss_epsilons(grid, units, [1e-6, 10.0]) == grid  # as far as the grid reaches


def test_loss_times_are_fine_then_geometric():
    scene = {"alpha": 1.5, "stop_depth": 9000, "losses": {"interval": 0.02, "growth": 0.002}}
    times = loss_scene.loss_times(scene)
    np.testing.assert_allclose(times[:500], 0.02 * np.arange(1, 501))
    np.testing.assert_allclose(times[501:] / times[500:-1], 1.002)
    t_stop = front_arrival_time(9000, 1.5)
    assert times[-2] < t_stop <= times[-1]
    short = loss_scene.loss_times({**scene, "stop_depth": 5})
    np.testing.assert_allclose(short, 0.02 * np.arange(1, len(short) + 1))


def test_the_config_runs_every_material_at_the_epsilons_of_its_speeds(config):
    scene_config.check_config(config)
    runs = loss_scene.loss_runs(config["nonlinear"], config["materials"], config["restitution"])
    assert {m for m, _ in runs} == set(config["nonlinear"]["losses"]["materials"])
    for name in config["nonlinear"]["losses"]["materials"]:
        eps = [e for m, e in runs if m == name]
        units = material_units(bead(config["materials"][name], config["restitution"][name]))
        speeds = config["nonlinear"]["speeds"]
        assert eps[0] <= units.epsilon(speeds[0]) and units.epsilon(speeds[-1]) <= eps[-1]


def test_an_unknown_material_is_named(config):
    config["nonlinear"]["losses"]["materials"] = ["steel", "tungsten"]
    with pytest.raises(ConfigError, match=r"\['tungsten'\].*known materials are \['brass', 'glass'"):
        scene_config.check_config(config)


def test_an_unknown_axis_material_is_named(config):
    config["nonlinear"]["axis_material"] = "tungsten"
    with pytest.raises(ConfigError, match=r"\['axis_material'\]='tungsten' is not in config\['materials'\]"):
        scene_config.check_config(config)


@pytest.mark.parametrize(
    "change, match",
    [
        ({"materials": ["steel", "steel"]}, "each material once"),
        ({"stop_change": 0.1}, r"\['stop_change'\]=0.1 must be > .*\['tolerance'\]=0.1"),
        ({"method": "dop853"}, r"\['step_tol'\]=0.01 checks a fixed step, but .*\['method'\]='dop853'"),
    ],
)
def test_bad_losses_are_refused(config, change, match):
    config["nonlinear"]["losses"].update(change)
    with pytest.raises(ConfigError, match=match):
        loss_scene.check_losses(config["nonlinear"], config["materials"])


def test_the_schema_refuses_a_bad_losses_block(config):
    import jsonschema

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    jsonschema.validate(config, schema)
    config["nonlinear"]["losses"]["tolerance"] = 1.5
    with pytest.raises(jsonschema.ValidationError, match="1.5"):
        jsonschema.validate(config, schema)


def test_material_table_and_markdown():
    """One block per material: its own epsilon for each speed, the conservative depths at it
    and the loss depth of its own runs, interpolated in log-log; NaN outside its runs."""
    table = pd.DataFrame(
        {
            "epsilon": [1.0, 100.0, 1e4],
            "depth_0.1": [10.0, 1000.0, np.inf],
            "decay_depth_0.1": [100.0, 100.0, 1000.0],
        }
    )
    loss_table = pd.DataFrame(
        {
            "material": ["slow", "slow", "fast", "fast"],
            "epsilon": [1.0, 100.0, 100.0, 1e4],
            "tau": [0.02, 0.02, 0.003, 0.003],
            "loss_depth_0.1": [40.0, 4.0, 0.0, np.inf],
        }
    )
    units = {"slow": BeadUnits(1.0, 1.0, 1e-3, 1.0, 1.5), "fast": BeadUnits(1.0, 1.0, 1e-2, 1.0, 1.5)}
    speeds = impact_speeds.material_table(table, loss_table, units, [0.01, 1.0], (0.1,), 0.1)
    assert list(speeds.columns) == [
        "material",
        "speed_m_s",
        "epsilon",
        "depth_0.1",
        "decay_depth_0.1",
        "loss_depth_0.1",
    ]
    assert list(speeds["material"]) == ["slow", "slow", "fast", "fast"]
    np.testing.assert_allclose(speeds["epsilon"], [10.0, 1000.0, 1.0, 100.0])
    np.testing.assert_allclose(speeds["depth_0.1"][[0, 2, 3]], [100.0, 10.0, 1000.0])
    assert speeds["depth_0.1"][1] == np.inf
    assert speeds["loss_depth_0.1"][0] == pytest.approx(np.sqrt(40 * 4))
    assert np.isnan(speeds["loss_depth_0.1"][1]) and np.isnan(speeds["loss_depth_0.1"][2])
    assert speeds["loss_depth_0.1"][3] == 1.0  # 0 (from the top) counts as 1 grain
    text = impact_speeds.material_markdown(
        speeds,
        (0.1,),
        8998.0,
        0.1,
        {"slow": "**slow**", "fast": "**fast**"},
        {"slow": "e = 0.9 at 1 m/s, assumed"},
    )
    blocks = text.split("\n\n")
    assert blocks[0] == "**slow**" and blocks[2] == "**fast**"
    slow, fast = (block.strip().splitlines() for block in (blocks[1], blocks[3]))
    # the restitution a loss depth rests on is printed where the depths are
    assert slow[0].endswith(
        "| losses change the peak velocity by > 10 % beyond depth (e = 0.9 at 1 m/s, assumed) |"
    )
    assert fast[0].endswith("| losses change the peak velocity by > 10 % beyond depth |")
    assert slow[2:] == [
        "| 0.01 | 10 | 100 | 100 | 13 |",
        "| 1 | 1e+03 | 316 | > 8998 | outside the ε range |",
    ]
    assert fast[2:] == [
        "| 0.01 | 1 | 100 | 10 | outside the ε range |",
        "| 1 | 100 | 100 | 1000 | from the top |",
    ]


def test_a_damped_job_asks_for_both_runs_and_their_step_check(config):
    scene = config["nonlinear"]
    job = hertz_cost.damped_job(scene, 100.0, 0.27)
    times = loss_scene.loss_times(scene)
    k = scene["losses"]["options"]["pulse_steps"]

    def cost(dt, pulse_steps):
        every = times[-1] / len(times)
        return hertz_cost.run_cost(
            1.5,
            scene["n_grains"],
            times[-1],
            100.0,
            "rk4",
            dt=dt,
            output_every=every,
            pulse_steps=pulse_steps,
        )[0]

    seconds = cost(0.27, k) + cost(0.135, 2 * k)  # the run and its step check at dt / 2
    assert job == hertz_cost.request(2 * seconds, 2 * hertz_cost.STATE_ARRAYS * scene["n_grains"] * 8 / 1e6)
    unchecked = {**scene, "losses": {k: v for k, v in scene["losses"].items() if k != "step_tol"}}
    assert hertz_cost.damped_job(unchecked, 100.0, 0.27)["runtime"] <= job["runtime"]
    assert hertz_cost.damped_job({**scene, "n_grains": 10**6}, 100.0, 0.27)["mem_mb"] > job["mem_mb"]


def _steel_run(config, epsilon, **losses):
    """A steel column of the nonlinear scene at ``epsilon``, 3000 grains followed to 600, its
    times and its scene with ``losses`` over the config's."""
    scene = {**config["nonlinear"], "n_grains": 3000, "stop_depth": 600}
    scene["losses"] = {**scene["losses"], **losses}
    column = loss_scene.damped_column(
        scene, bead(config["materials"]["steel"], config["restitution"]["steel"]), epsilon
    )
    return column, loss_scene.loss_times(scene), scene, loss_scene.loss_step(scene, column)


def test_a_checked_material_run_is_within_its_step_tol_of_a_far_smaller_step(config):
    """With the config's pulse_steps the loss depth passes its check, and lies within step_tol
    of the same run at dt / 16 (the reference)."""
    column, times, scene, dt = _steel_run(config, 1e4)
    track = loss_scene.measure_checked_losses(column, times, scene, dt=dt)
    assert track.attrs["step_change"] < scene["losses"]["step_tol"]
    k = scene["losses"]["options"]["pulse_steps"]
    fine = loss_scene.measure_losses(
        column, times, "rk4", 0.15, stop_depth=600, dt=dt / 16, pulse_steps=16 * k
    )
    reference = losses.loss_depth(fine["z_v"], fine["change"], scene["losses"]["tolerance"])
    assert abs(track.attrs["loss_depth"] / reference - 1) < scene["losses"]["step_tol"]


def test_a_material_run_without_pulse_steps_is_refused_by_its_step_check(config):
    """At eps = 1e4 the loss depth at 0.9 x stable_dt alone moves by percents at dt / 2."""
    from granular_column.errors import StepTooCoarseError

    column, times, scene, dt = _steel_run(config, 1e4, options={}, dt_fraction=0.9)
    with pytest.raises(
        StepTooCoarseError, match=r"loss_depth at the loss depth of 10000 .*above the tolerance 0.01"
    ):
        loss_scene.measure_checked_losses(column, times, scene, dt=dt)
    unchecked = {**scene, "losses": {k: v for k, v in scene["losses"].items() if k != "step_tol"}}
    assert loss_scene.measure_checked_losses(column, times, unchecked, dt=dt).attrs["step_change"] is None
