"""The loss map (scenes.loss_map): one grid of (epsilon, tau) for every bead. Its cells share
one conservative twin per epsilon and column; each is checked at half the step."""

import copy

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT
from granular_column.errors import ConfigError, StepTooCoarseError
from granular_column.measure.losses import depth_deviation, loss_depth
from granular_column.models.beads import bead, material_units
from granular_column.models.hertz import HertzColumn
from granular_column.pipeline.config import check_config
from granular_column.report.loss_map import depth_cell, map_markdown
from granular_column.scenes import loss_map, losses

CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())
SCENE = CONFIG["nonlinear"]
MAP = ROOT / "results" / "nonlinear" / "loss_map.csv"


def small(scene=SCENE):
    """The scene's settings on a 2000-grain column (the map's first column shrunk)."""
    scene = copy.deepcopy(scene)
    scene["loss_map"]["columns"] = [{"min_tau": 1e-3, "n_grains": 2000, "stop_depth": 1800, "options": {}}]
    return scene


def test_tau_zero_has_no_loss_depth():
    """Without damping the run is its own twin: no change anywhere, the loss depth beyond the column."""
    cells = loss_map.measure_cells(small(), 1.0, [0.0], 2000, 1800, {}, [0.01, 0.1])
    assert np.all(np.isinf(cells["loss_depth"]))
    assert (cells["deepest"] > 1700).all()


@pytest.mark.slow
def test_shared_twin_gives_each_cell_its_own_twins_answer():
    """One twin for every tau reads the same outputs as a twin of each run's own, bit for bit."""
    scene = small()
    taus = [3e-3, 3e-2]
    cells = loss_map.measure_cells(scene, 10.0, taus, 2000, 1800, {}, [0.1])
    dt = cells.attrs["dt"]
    times = losses.loss_times({**scene, "n_grains": 2000, "stop_depth": 1800})
    for tau, depth in zip(taus, cells["loss_depth"], strict=True):
        column = HertzColumn(1.5, 2000, 10.0, damping=tau)
        options = {**scene["losses"].get("options", {}), "dt": dt}  # the scene's (pulse_steps)
        track = losses.measure_losses(
            column, times, "rk4", scene["losses"]["stop_change"], stop_depth=1800, **options
        )
        assert loss_depth(track["z_v"], track["change"], 0.1) == depth


@pytest.mark.slow
def test_the_loss_depth_grows_as_tau_falls_and_forgets_epsilon_as_it_vanishes():
    """Each direction alone: at fixed epsilon the depth grows as tau falls (about as tau^-2);
    at fixed tau it tends to one value as epsilon -> 0 (the damping term is linear in the
    kick, as the elastic one is)."""
    scene = small()
    taus = [3e-3, 1e-2, 3e-2]
    cells = loss_map.measure_cells(scene, 1e-3, taus, 2000, 1800, {}, [0.1])
    depth = cells["loss_depth"].to_numpy()
    assert np.all(np.diff(depth) < 0)
    fit = loss_map.fit_loss_law(cells, from_depth=1.0)
    assert 1.5 < fit["p"].iloc[0] < 2.5
    at = {
        e: loss_map.measure_cells(scene, e, [1e-2], 2000, 1800, {}, [0.1])["loss_depth"].iloc[0]
        for e in (1e-3, 1e-2, 1.0)
    }
    assert at[1e-2] == pytest.approx(at[1e-3], rel=0.01)
    assert abs(at[1.0] / at[1e-3] - 1) > abs(at[1e-2] / at[1e-3] - 1)


def test_steel_at_one_millimetre_per_second_loses_from_depth_13():
    """(epsilon, tau) = (1.48, 0.020): 10 mm steel at 1 mm/s with the shipped (assumed) e =
    0.85 at 1 m/s; the direct run gives 13 grains within 1, as the material table does."""
    units = material_units(bead(CONFIG["materials"]["steel"], CONFIG["restitution"]["steel"]))
    epsilon = units.epsilon(1e-3)
    assert epsilon == pytest.approx(1.48, abs=0.005) and units.tau == pytest.approx(0.020, abs=5e-4)
    cells = loss_map.measure_cells(small(), epsilon, [units.tau], 2000, 1800, {}, [0.1], step_tol=0.02)
    assert cells["loss_depth"].iloc[0] == pytest.approx(13, abs=1)


@pytest.mark.slow
def test_a_step_check_stricter_than_the_step_refuses_the_cells():
    """Deep cells (depth ~500, where the step is no longer the outputs') move at dt/2."""
    named = r"loss_depth at epsilon=1, tau=0.003, tolerance 0.1 is .* at dt/2"
    with pytest.raises(StepTooCoarseError, match=named):
        loss_map.measure_cells(small(), 1.0, [3e-3], 2000, 1800, {}, [0.1], step_tol=1e-9)


def test_depth_deviation_counts_a_cell_beyond_the_column_at_one_step_only_as_infinite():
    out = depth_deviation([10.0, np.inf, np.inf, 0.0, 5.0], [11.0, np.inf, 900.0, 0.0, 0.0])
    np.testing.assert_allclose(out, [1 / 11, 0.0, np.inf, 0.0, np.inf])


def test_each_tau_runs_in_the_smallest_column_that_holds_it():
    tiers = loss_map.map_columns(SCENE)
    assert [c["n_grains"] for c, _ in tiers] == [10_000, 100_000]
    assert tiers[1][1] == [3e-4] and min(tiers[0][1]) == 1e-3
    with pytest.raises(ConfigError, match=r"tau=0.0001 is below every loss-map column's min_tau"):
        loss_map.column_of(SCENE, 1e-4)


def test_fit_loss_law_recovers_a_power_law_and_skips_cells_without_a_depth_or_too_shallow():
    taus = np.array([1e-3, 3e-3, 1e-2, 3e-2, 0.1])
    table = pd.DataFrame(
        {
            "epsilon": 1.0,
            "tau": taus,
            "tolerance": 0.1,
            "loss_depth": [np.inf, *(5.0 * taus[1:4] ** -2), 3.0],
            "n_grains": 10_000,
            "deepest": 9000.0,
        }
    )
    fit = loss_map.fit_loss_law(table)
    assert fit["p"].iloc[0] == pytest.approx(2.0, rel=1e-12)
    assert fit["C"].iloc[0] == pytest.approx(5.0, rel=1e-12)
    assert fit["points"].iloc[0] == 3 and fit["p_stderr"].iloc[0] < 1e-10
    text = map_markdown(table, fit)
    assert "| 1 | > 9000 |" in text and "| 3 | 2.000 ± 0.000 (3 τ) |" in text
    assert loss_map.fit_loss_law(table, from_depth=1.0)["points"].iloc[0] == 4  # the 3-grain cell too
    none = loss_map.fit_loss_law(table, from_depth=1e9)  # no cell deep enough: a table without rows
    assert none.empty and list(none.columns) == list(loss_map.FIT_COLUMNS)
    assert "(fewer than 3 depths to fit)" in map_markdown(table, none)
    assert depth_cell(12.345, 100) == "12.3" and depth_cell(1234.5, 100) == "1234"


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"epsilon": [1.0, 0.1]}, r"\['loss_map'\]\['epsilon'\]=\[1.0, 0.1\] must increase"),
        ({"tau": [1e-3, 1e-3, 0.1]}, r"\['tau'\]=.* must increase, each value once"),
        ({"tau": [1e-5, 1e-3]}, r"\['tau'\] has \[1e-05\], below every column's min_tau"),
        (
            {"tolerances": [0.1, 0.2]},
            r"\['tolerances'\]=\[0.1, 0.2\] must stay below .*\['stop_change'\]=0.15",
        ),
        (
            {"columns": [{"min_tau": 1e-3, "n_grains": 1000, "stop_depth": 1000, "options": {}}]},
            r"\['columns'\]\[0\]\['stop_depth'\]=1000 must lie in \(0, n_grains=1000\)",
        ),
        (
            {
                "columns": [
                    {"min_tau": 1e-3, "n_grains": 10**5, "stop_depth": 9e4, "options": {}},
                    {"min_tau": 3e-4, "n_grains": 10**4, "stop_depth": 9e3, "options": {}},
                ]
            },
            r"\['columns'\] must grow in n_grains",
        ),
    ],
)
def test_a_bad_loss_map_is_refused_naming_the_key(change, match):
    config = copy.deepcopy(CONFIG)
    config["nonlinear"]["loss_map"].update(change)
    with pytest.raises(ConfigError, match=match):
        check_config(config)


@pytest.mark.skipif(not MAP.exists(), reason="the committed loss map (snakemake all)")
def test_the_committed_map_covers_its_grid_and_grows_as_tau_falls():
    table = pd.read_csv(MAP)
    block = SCENE["loss_map"]
    assert len(table) == len(block["epsilon"]) * len(block["tau"]) * len(block["tolerances"])
    for (_, tol), cells in table.groupby(["epsilon", "tolerance"]):
        depth = cells.sort_values("tau")["loss_depth"].to_numpy()
        reached = depth[np.isfinite(depth) & (depth > 0)]
        assert np.all(np.diff(reached) < 0), (tol, depth)
