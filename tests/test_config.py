"""The configuration is checked before anything runs; files are written and read safely."""

import copy

import numpy as np
import pytest
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from conftest import ROOT
from granular_column import Column, simulate
from granular_column.errors import ConfigError
from granular_column.models import theory
from granular_column.pipeline import io
from granular_column.pipeline.config import check_config
from granular_column.scenes import linear as scenes
from granular_column.scenes.grid import interval_times

SCHEMA = str(ROOT / "workflow/schemas/config.schema.yaml")


def changed(config, scene, key, value):
    config = copy.deepcopy(config)
    config[scene][key] = value
    return config


def test_the_shipped_config_is_valid(config):
    validate(config, SCHEMA)
    check_config(config)


@pytest.mark.parametrize(
    ("block", "key", "value", "message"),
    [
        (
            "decay",
            "stop_depth",
            9990,
            r"config\['decay'\]\['stop_depth'\]=9990: .* largest allowed stop_depth is 9658",
        ),
        ("deep", "stop_depth", 998_000, r"config\['deep'\]\['stop_depth'\]=998000: .* stop_depth is 996205"),
        ("nonlinear", "stop_depth", 9990, r"config\['nonlinear'\]\['stop_depth'\]=9990 .* must be <= \d+"),
        (
            "studies",
            "stability",
            {"methods": [{"method": "chebyshev", "setting": "tol", "values": [1.0e-6]}]},
            r"config\['studies'\]\['stability'\]\['methods'\]\[0\]: 'chebyshev' has no time step",
        ),
        (
            "materials",
            "glass",
            {"poisson_ratio": 0.6},
            r"config\['materials'\]\['glass'\]\['poisson_ratio'\]=0.6",
        ),
        ("restitution", "steel", {"value": 1.5}, r"config\['restitution'\]\['steel'\]\['value'\]=1.5"),
    ],
)
def test_one_entry_checks_every_block(config, block, key, value, message):
    """check_config reaches the checks of every scene and of the studies: one key of the
    shipped config changed is refused, naming the block, the key, its value and the limit."""
    broken = copy.deepcopy(config)
    if block in ("studies", "materials", "restitution"):
        broken[block][key] = {**broken[block][key], **value}
    else:
        broken[block][key] = value
    with pytest.raises(ConfigError, match=message):
        check_config(broken)


@pytest.mark.parametrize(
    ("scene", "key", "value", "named"),
    [
        ("decay", "alpha", [1.0, 2.0], "['decay']['alpha'][0]"),
        ("profiles", "alpha", 0.5, "['profiles']['alpha']"),
        ("profiles", "n_grains", 2, "['profiles']['n_grains']"),
        ("profiles", "times", [-1, 2], "['profiles']['times'][0]"),
        ("decay", "interval", 0, "['decay']['interval']"),
        ("decay", "alpha", [2.0, 2.0, 3.0], "['decay']['alpha']"),
        ("collapse", "alpha", [1.5, 3.0, 1.5], "['collapse']['alpha']"),
        ("collapse", "dephts", [1000], "'dephts'"),
    ],
)
def test_schema_rejects_bad_values_naming_the_key(config, scene, key, value, named):
    with pytest.raises(WorkflowError) as error:
        validate(changed(config, scene, key, value), SCHEMA)
    assert named in str(error.value)


@pytest.mark.parametrize(
    ("scene", "key", "value", "message"),
    [
        ("profiles", "times", [50, 350, 250], r"config\['profiles'\]\['times'\] must be strictly increasing"),
        ("decay", "stop_depth", 10000, r"\['stop_depth'\]=10000 must be < n_grains=10000"),
        ("collapse", "depths", [1000, 20000], r"\['depths'\] must all be < n_grains=10000"),
        ("decay", "figure_alpha", 2.1, r"\['figure_alpha'\]=2.1 is not in"),
        (
            "decay",
            "options",
            {"tol": 1e-10, "dt": 0.1},
            r"\['options'\]: method 'chebyshev' got unknown option\(s\) \['dt'\]",
        ),
        ("profiles", "method", "euler", r"'euler' is unknown; known methods: \["),
    ],
)
def test_check_config_rejects_what_the_schema_cannot_see(config, scene, key, value, message):
    with pytest.raises(ConfigError, match=message):
        check_config(changed(config, scene, key, value))


def test_scene_times():
    decay = {"interval": 10, "stop_depth": 9000}
    times = scenes.scene_times(decay, 2.0)
    assert times[0] == 10 and np.all(np.diff(times) == 10)
    t_stop = 4 / 3 * 9000**0.75  # the front z0(t) = (3t/4)^(4/3) passes 9000 at t = 1231.5
    assert times[-2] < t_stop <= times[-1] == 1240
    collapse = scenes.scene_times({"depths": [1000, 9000]}, 2.0)
    np.testing.assert_allclose(collapse, [4 / 3 * 1000**0.75, 4 / 3 * 9000**0.75])
    assert scenes.alpha_label(2.0) == "2" and scenes.alpha_label(1.75) == "1.75"


def test_interval_times_end_at_the_first_output_past_the_front(config):
    """The one time grid of the decay, deep and nonlinear scenes: every interval, up to the
    first multiple of it at or after the time the front z0(t) reaches the depth."""
    cases = [(config["decay"], a) for a in config["decay"]["alpha"]]
    cases += [(config["deep"], a) for a in config["deep"]["alpha"]]
    cases += [(config["nonlinear"], config["nonlinear"]["alpha"])]
    for scene, alpha in cases:
        interval = scene["interval"]
        times = interval_times(interval, scene["stop_depth"], alpha)
        t_stop = 4 / 3 * scene["stop_depth"] ** 0.75 if alpha == 2 else None
        steps = np.rint(times / interval)
        assert times.dtype == np.float64 and np.array_equal(steps, np.arange(1, len(times) + 1))
        assert np.array_equal(times, interval * steps)
        assert (
            theory.front_position(times[-2], alpha)
            < scene["stop_depth"]
            <= theory.front_position(times[-1], alpha)
        )
        if t_stop is not None:  # the paper's z0(t) = (3t/4)^(4/3) at alpha = 2
            assert times[-2] < t_stop <= times[-1]


@pytest.mark.parametrize("alpha", [2.0, 1.75, 1.23456789, 3.0000001, 4.999999999999999, 1 + 2**-40])
def test_alpha_labels_read_back_exactly(alpha):
    assert float(scenes.alpha_label(alpha)) == alpha  # ":g" made 1.23457 of 1.23456789


@pytest.mark.parametrize(
    ("scene", "key", "value", "largest"),
    [
        ("decay", "stop_depth", 9990, 9658),  # alpha = 5: the last output has z0 = 10054 > N
        ("collapse", "depths", [1000, 9900], 9841),  # x_range reaches 4 pulse lengths ahead
    ],
)
def test_the_front_and_its_pulse_must_stay_inside_the_column(config, scene, key, value, largest):
    with pytest.raises(ConfigError, match=rf"\['{key}'\]=.*largest allowed {key.rstrip('s')} is {largest}"):
        check_config(changed(config, scene, key, value))
    # the largest allowed value itself passes; the reflection reaches no measurement
    check_config(changed(config, scene, key, largest if key == "stop_depth" else [1000, largest]))


def test_the_front_check_follows_the_collapse_window(config):
    wide = changed(config, "collapse", "x_range", [-12, 30])
    with pytest.raises(ConfigError, match=r"30 pulse lengths"):
        check_config(wide)


def test_atomic_write_leaves_nothing_when_the_writer_fails(tmp_path):
    target = tmp_path / "table.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), io.atomic_write(target, "w") as handle:
        handle.write("half a line")
        raise RuntimeError("killed")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]


def test_damaged_fields_file_names_the_file(tmp_path):
    path = tmp_path / "alpha_2.npz"
    io.save_fields(path, simulate(Column(2.0, 50), [1.0, 2.0]), alpha=2.0, n_grains=50)
    times, w, v, meta = io.load_fields(path)
    assert w.shape == (2, 50) and meta["alpha"] == 2.0
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])  # a truncated file, as a crash mid-copy leaves it
    with pytest.raises(io.CorruptResultError, match="alpha_2.npz.*rerun"):
        io.load_fields(path)
    path.write_bytes(b"not a zip file")
    with pytest.raises(io.CorruptResultError, match="alpha_2.npz"):
        io.load_fields(path)


def deep_changed(config, **changes):
    config = copy.deepcopy(config)
    for key, value in changes.items():
        if key in ("lag", "z_min", "models", "p_bounds"):
            config["deep"]["fit"][key] = value
        else:
            config["deep"][key] = value
    return config


@pytest.mark.parametrize(
    ("changes", "named"),
    [
        ({"alpha": [2.0, 2.0]}, "['deep']['alpha']"),
        ({"alpha": [1.0]}, "['deep']['alpha'][0]"),
        ({"n_grains": 2}, "['deep']['n_grains']"),
        ({"models": ["free", "free"]}, "['deep']['fit']['models']"),
        ({"models": ["p-free"]}, "['deep']['fit']['models'][0]"),
        ({"z_min": [1000, 1000]}, "['deep']['fit']['z_min']"),
        ({"ahead": -1}, "['deep']['ahead']"),
    ],
)
def test_schema_rejects_bad_deep_values(config, changes, named):
    with pytest.raises(WorkflowError) as error:
        validate(deep_changed(config, **changes), SCHEMA)
    assert named in str(error.value)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        # alpha = 5: L(z0) = z0^0.4, so z0 + 10 L(z0) <= 10^6 allows z0 up to 997490, and the last
        # output on the grid of interval 10 (the front moves ~2500 grains per interval) at 996205
        ({"stop_depth": 998_000}, r"\['deep'\]\['stop_depth'\]=998000: at alpha=5 .* stop_depth is 996205"),
        (
            {"stop_depth": 1_000_000},
            r"\['stop_depth'\]=1000000: at alpha=.* the largest allowed stop_depth is",
        ),
        ({"z_min": [1000, 950_000]}, r"\['fit'\]\['z_min'\] must all be < stop_depth=900000"),
        ({"lag": 15}, r"\['fit'\]\['lag'\]=15 must be a multiple of interval=10"),
        ({"p_bounds": [1.0, 0.5]}, r"\['p_bounds'\]=\[1.0, 0.5\] must be increasing"),
        (
            {"options": {"dt": 0.1}},
            r"\['deep'\]\['options'\]: method 'chebyshev' got unknown option\(s\) \['dt'\]",
        ),
    ],
)
def test_check_config_rejects_bad_deep_scenes(config, changes, message):
    with pytest.raises(ConfigError, match=message):
        check_config(deep_changed(config, **changes))


def test_largest_front_depth_keeps_the_front_and_its_span_inside():
    for alpha in (1.0, 1.5, 3.0, 5.0, float("inf")):
        z = scenes.largest_front_depth(10**6, alpha, 10)
        assert z + 10 * theory.pulse_length(z, alpha) == pytest.approx(10**6, rel=1e-9)
    infinity = float("inf")
    assert scenes.alpha_label(infinity) == "inf" and float(scenes.alpha_label(infinity)) == infinity


@pytest.mark.parametrize(
    "entry",
    [
        {"epsilon": 30.0, "speed": 0.03, "options": {}},
        {"options": {"lag_safety": 3.0}},
        {"speed": -0.1, "options": {}},
        {"epsilon": 10.0, "step_route": "half"},
    ],
)
def test_schema_takes_a_deep_runs_options_by_its_epsilon_or_its_speed(config, entry):
    validate(copy.deepcopy(config), SCHEMA)  # the shipped entries name one each
    config["nonlinear_deep"]["epsilon_options"].append(entry)
    with pytest.raises(WorkflowError) as error:
        validate(config, SCHEMA)
    assert "epsilon_options" in str(error.value)
