"""One bead, one command (granular_column.report.bead, .bead_maps, .bead_text,
granular_column.scenes.bead_check, granular_column.cli): the maps' interpolation (grid points
exactly, a power law exactly, bounds never extrapolated), the tabulated units against
models.beads, bad input (ConfigError naming the key; the CLI's exit status 2), and the map's
answer against direct runs of the same beads within the uncertainty it states."""

import inspect
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import ROOT, STEEL_BEAD
from granular_column import cli
from granular_column.errors import ConfigError
from granular_column.models.beads import material_units
from granular_column.models.restitution import damping_for_restitution, tabulated_damping_number
from granular_column.report import bead, bead_maps
from granular_column.scenes import bead_check

RESULTS = ROOT / "results"
SCENE = yaml.safe_load((ROOT / "config.yaml").read_text())["nonlinear"]
LOSS_MAP = RESULTS / "nonlinear" / "loss_map.csv"

# 10 mm steel at 1 mm/s, e = 0.85 at 1 m/s: (epsilon, tau) = (1.48, 0.020)
STEEL = STEEL_BEAD
# 10 mm soda-lime glass at 3 mm/s, e = 0.97 at 1 m/s: (4.47, 0.0037)
GLASS = {**STEEL, "youngs_modulus": 6.9e10, "poisson_ratio": 0.2, "density": 2500.0, "restitution": 0.97}
GLASS["impact_speed"] = 3e-3

EPSILONS = [10.0**k * m for k in range(-3, 5) for m in (1, 3)] + [1e5]
TAUS = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1]


def synthetic_map(depth_of, epsilons=EPSILONS, taus=TAUS, tolerances=(0.01, 0.1), n_grains=None):
    """A loss map of ``depth_of(epsilon, tau, tol)``: inf beyond 0.9 of its column (10^4 grains,
    10^5 below tau = 1e-3, or ``n_grains``), 0 above depth 1.5."""
    rows = []
    for e in epsilons:
        for t in taus:
            for tol in tolerances:
                n = n_grains or (10_000 if t >= 1e-3 else 100_000)
                deepest = 0.9 * n
                d = depth_of(e, t, tol)
                d = np.inf if d > deepest else (0.0 if d < 1.5 else d)
                rows.append((e, t, tol, d, n, deepest))
    return pd.DataFrame(rows, columns=["epsilon", "tau", "tolerance", "loss_depth", "n_grains", "deepest"])


def steel_like(e, t, tol):
    """C(epsilon) tau^-2, C from steel's 10 % loss depth 13.8 at (1, 0.02), falling as epsilon^-0.3."""
    return (0.0055 if tol == 0.1 else 0.0006) * (1 + e) ** -0.3 * t**-2


@pytest.fixture(scope="module")
def maps():
    return {
        "loss_map": synthetic_map(steel_like),
        "validity": bead_maps.read_table(RESULTS / "nonlinear_deep" / "validity.csv"),
        "shallow_validity": bead_maps.read_table(RESULTS / "nonlinear" / "validity.csv"),
    }


@pytest.fixture
def results_dir(tmp_path, maps):
    """A results folder with the synthetic loss map beside the committed validity maps."""
    (tmp_path / "nonlinear").mkdir()
    (tmp_path / "nonlinear_deep").mkdir()
    maps["loss_map"].to_csv(tmp_path / "nonlinear" / "loss_map.csv", index=False)
    for parts in (("nonlinear", "validity.csv"), ("nonlinear_deep", "validity.csv")):
        (tmp_path.joinpath(*parts)).write_text(RESULTS.joinpath(*parts).read_text())
    return tmp_path


def argv(inputs, *extra):
    args = ["bead"]
    for key, value in inputs.items():
        args += [f"--{key.replace('_', '-')}", repr(float(value))]
    return [*args, *extra]


# --- interpolation -----------------------------------------------------------------------


def test_grid_points_are_reproduced_exactly(maps):
    table = maps["loss_map"]
    kinds = set()
    for row in table.itertuples():
        got = bead_maps.loss_at(table, row.epsilon, row.tau, row.tolerance)
        kinds.add(got.kind)
        if np.isinf(row.loss_depth):
            assert got.kind == "beyond" and got.low == row.deepest
            assert got.text().startswith(">")
        elif row.loss_depth == 0:
            assert got.kind == "from the top" and got.text() == "from the top"
        else:
            assert got.kind == "value"
            assert got.value == row.loss_depth  # exactly: the cell's own run
            assert got.uncertainty == 0.0
    assert kinds == {"value", "beyond", "from the top"}
    # the decay law's depths on every epsilon of the validity maps, within ON_GRID as well
    for validity in (maps["validity"], maps["shallow_validity"]):
        for i, e in enumerate(validity["epsilon"]):
            for tol in (0.01, 0.1):
                depth, deepest = validity[f"decay_depth_{tol:g}"][i], validity["deepest"][i]
                got = bead_maps.decay_at(validity, e * (1 + 1e-7), tol)
                if np.isfinite(depth):
                    assert got.kind == "value" and got.value == max(depth, 100.0) and got.uncertainty == 0
                else:
                    assert got.kind == "beyond" and got.low == deepest


def test_a_power_law_is_interpolated_exactly(monkeypatch):
    # bilinear in the logs is exact for C eps^a tau^b; the stated uncertainty is then the map's
    # resolution alone (no interpolation term: it does not change with INTERP_SAFETY)
    table = synthetic_map(lambda e, t, tol: 0.5 * e**-0.2 * t**-1.5, tolerances=(0.1,), n_grains=10**8)
    rng = np.random.default_rng(3)
    points = list(zip(10 ** rng.uniform(-2.5, 4.5, 30), 10 ** rng.uniform(-3.4, -1.1, 30), strict=True))
    first = []
    for e, t in points:
        got = bead_maps.loss_at(table, e, t, 0.1)
        assert got.kind == "value"
        assert got.value == pytest.approx(0.5 * e**-0.2 * t**-1.5, rel=1e-12)
        assert got.uncertainty > bead_maps.resolution(0.1)
        first.append(got.uncertainty)
    monkeypatch.setattr(bead_maps, "INTERP_SAFETY", 100.0)
    again = [bead_maps.loss_at(table, e, t, 0.1).uncertainty for e, t in points]
    assert again == pytest.approx(first, rel=1e-6)


def test_corners_beyond_the_column_or_at_the_top_give_bounds_not_values():
    table = synthetic_map(steel_like)
    # between tau = 1e-4 (beyond its 10^5-grain column at small eps) and 3e-4 (inside): a lower bound
    got = bead_maps.loss_at(table, 0.05, 2e-4, 0.1)
    assert got.kind == "beyond" and got.text().startswith("> ")
    finite = table[(table.tau == 3e-4) & (table.tolerance == 0.1) & (table.epsilon.isin([0.03, 0.1]))]
    assert got.low > finite["loss_depth"].min()
    # between tau = 3e-2 (inside) and 0.1 (0: from the top): an upper bound
    got = bead_maps.loss_at(table, 10.0, 0.05, 0.1)
    assert got.kind == "above" and got.text().startswith("< ")
    assert (
        got.high
        < table[(table.tau == 3e-2) & (table.tolerance == 0.1) & (table.epsilon == 10)]["loss_depth"].iloc[0]
    )
    # every corner from the top
    assert bead_maps.loss_at(table, 1e3, 0.07, 0.01).kind == "from the top"
    # outside the map
    assert bead_maps.loss_at(table, 2e5, 0.01, 0.1).kind == "outside"


def test_the_loss_depth_grows_as_the_restitution_goes_to_one(maps):
    tables = [maps["loss_map"]]
    if LOSS_MAP.exists():
        tables.append(bead_maps.read_table(LOSS_MAP))
    for table in tables:
        depths = []
        for e in (0.8, 0.85, 0.9, 0.95, 0.98, 0.99, 0.995):
            answer = bead.bead_answer(
                **{**STEEL, "restitution": e}, loss_map=table, validity=maps["validity"]
            )
            loss = answer.loss
            depths.append(loss.value if loss.kind == "value" else loss.low)
        assert np.all(np.diff(depths) > 0), depths


@pytest.mark.slow
def test_the_tabulated_units_are_material_units():
    # the map path's units (the tabulated inverse) against the exact ones
    for e in (0.02, 0.3, 0.6, 0.85, 0.97, 0.999, 0.99999):
        for speed in (0.01, 1.0, 5.0):
            inputs = {**GLASS, "restitution": e, "restitution_speed": speed}
            fast, tau = bead.bead_units_of(inputs, "kuwabara_kono")
            exact = material_units({**inputs, "impact_speed": speed})
            assert fast.time == pytest.approx(exact.time, rel=1e-14)
            assert fast.overlap == pytest.approx(exact.overlap, rel=1e-14)
            assert tau == pytest.approx(exact.tau, rel=1e-6)
    # the inverse's table, against the exact inverse, at e between its nodes
    units = material_units({**STEEL, "impact_speed": 1.0})
    for e in np.linspace(0.01, 0.9999, 37):
        exact = damping_for_restitution(e, 1.0, units.stiffness, units.mass / 2) / units.time
        inputs = {**STEEL, "restitution": float(e)}
        assert bead.bead_units_of(inputs, "kuwabara_kono")[1] == pytest.approx(exact, rel=1e-6)
    assert tabulated_damping_number(0.9999999999) is None  # beyond the table: the exact inverse is used


def test_the_constants_kept_on_the_map_path_are_their_homes():
    # kept in report.bead_maps because their homes import pandas
    from granular_column.measure import losses, validity
    from granular_column.report import impact_speeds

    assert bead_maps.LOSS_FROM == losses.LOSS_FROM
    assert bead_maps.ON_GRID == impact_speeds.ON_GRID
    for function in (validity.validity_table, validity.compare_with_linear):
        assert inspect.signature(function).parameters["decay_from"].default == bead_maps.DECAY_FROM


def test_a_direct_run_takes_the_loss_maps_column():
    columns = SCENE["loss_map"]["columns"]
    for column in columns:
        assert bead_check.loss_column(SCENE, column["min_tau"]) is column
    # below every min_tau: the largest column (its loss depth may lie beyond it)
    assert bead_check.loss_column(SCENE, 0.1 * columns[-1]["min_tau"]) is columns[-1]
    # without a loss_map block: the scene's own column
    own = {k: v for k, v in SCENE.items() if k != "loss_map"}
    assert bead_check.loss_column(own, 0.01) == {
        "n_grains": SCENE["n_grains"],
        "stop_depth": SCENE["stop_depth"],
        "options": {},
    }


# --- bad input ---------------------------------------------------------------------------

BAD = [
    ({"restitution": 0.0}, "restitution"),
    ({"restitution": 1.0}, "restitution"),
    ({"restitution": 1.5}, "restitution"),
    ({"restitution": 1e-7}, "restitution"),  # below what the viscoelastic law reaches
    ({"restitution_speed": 0.0}, "restitution_speed"),
    ({"restitution_speed": -1.0}, "restitution_speed"),
    ({"impact_speed": 0.0}, "impact_speed"),
    ({"impact_speed": -0.1}, "impact_speed"),
    ({"youngs_modulus": 0.0}, "youngs_modulus"),
    ({"density": -7800.0}, "density"),
    ({"diameter": 0.0}, "diameter"),
    ({"poisson_ratio": -1.0}, "poisson_ratio"),
    ({"poisson_ratio": 0.5}, "poisson_ratio"),
    ({"impact_speed": 1e3}, "epsilon"),  # epsilon = 1.5e6, beyond the map's 1e5
    ({"impact_speed": 1e-7}, "epsilon"),  # 1.5e-4, below its 1e-3
    ({"restitution": 0.2}, "tau"),  # tau = 0.29, beyond the map's 0.1
    ({"restitution": 0.99999}, "tau"),  # tau = 1.2e-6, below its least
]


@pytest.mark.parametrize(("change", "key"), BAD)
def test_bad_input_raises_config_error_naming_the_key(maps, monkeypatch, change, key):
    with pytest.raises(ConfigError, match=key):
        bead.bead_answer(**{**STEEL, **change}, loss_map=maps["loss_map"], validity=maps["validity"])
    if key not in ("epsilon", "tau"):  # (outside the map: verify runs it directly)
        # before anything runs: with verify, no direct run starts
        def no_run(*args, **kwargs):
            raise AssertionError("a run started")

        monkeypatch.setattr(bead, "direct_answer", no_run)
        with pytest.raises(ConfigError, match=key):
            bead.bead_answer(
                **{**STEEL, **change},
                loss_map=maps["loss_map"],
                validity=maps["validity"],
                verify=True,
                scene=SCENE,
            )


def test_the_range_messages_name_the_allowed_range(maps):
    with pytest.raises(ConfigError, match=r"allowed 0.001 <= epsilon <= 100000.*impact_speed from"):
        bead.bead_answer(
            **{**STEEL, "impact_speed": 1e3}, loss_map=maps["loss_map"], validity=maps["validity"]
        )
    with pytest.raises(ConfigError, match=r"allowed 0.0001 <= tau <= 0.1.*--verify"):
        bead.bead_answer(
            **{**STEEL, "restitution": 0.2}, loss_map=maps["loss_map"], validity=maps["validity"]
        )


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"law": "hooke"}, r"law='hooke' is unknown: allowed laws are \['kuwabara_kono'"),
        ({"tolerance": 0.05}, r"tolerance=0.05 is not a tolerance of the loss map: allowed \[0.01, 0.1\]"),
        ({"tolerance": 1.5}, "tolerance"),
    ],
)
def test_bad_options_raise_config_error(maps, options, match):
    with pytest.raises(ConfigError, match=match):
        bead.bead_answer(**STEEL, loss_map=maps["loss_map"], validity=maps["validity"], **options)


def test_the_dashpot_needs_verify(maps):
    with pytest.raises(ConfigError, match=r"law='dashpot' has no committed loss map.*--verify"):
        bead.bead_answer(**STEEL, loss_map=maps["loss_map"], validity=maps["validity"], law="dashpot")


def test_the_workflow_block_arrives_as_text_and_is_checked():
    block = {key: f"{value:g}" for key, value in STEEL.items()}  # as --config gives it
    parsed = bead.bead_config({**block, "verify": "true"})
    assert parsed["inputs"] == STEEL and parsed["verify"] is True and parsed["tolerance"] == 0.1
    with pytest.raises(ConfigError, match=r"unknown keys \['colour'\]"):
        bead.bead_config({**block, "colour": "red"})
    with pytest.raises(ConfigError, match=r"missing keys \['impact_speed'\]"):
        bead.bead_config({k: v for k, v in block.items() if k != "impact_speed"})
    with pytest.raises(ConfigError, match=r"\['density'\]='heavy' is not a number"):
        bead.bead_config({**block, "density": "heavy"})
    with pytest.raises(ConfigError, match="poisson_ratio"):
        bead.bead_config({**block, "poisson_ratio": "0.7"})


# --- the command line --------------------------------------------------------------------

CLI_BAD = [
    ("--restitution", "1.0", "restitution"),
    ("--restitution", "0", "restitution"),
    ("--restitution-speed", "0", "restitution_speed"),
    ("--impact-speed", "-1", "impact_speed"),
    ("--youngs-modulus", "0", "youngs_modulus"),
    ("--density", "0", "density"),
    ("--diameter", "-0.01", "diameter"),
    ("--poisson-ratio", "0.5", "poisson_ratio"),
    ("--impact-speed", "1000", "epsilon"),
    ("--restitution", "0.2", "tau"),
    ("--law", "hooke", "law"),
    ("--tolerance", "0.05", "tolerance"),
]


@pytest.mark.parametrize(("flag", "value", "key"), CLI_BAD)
def test_cli_bad_input_exits_2_with_the_message_on_stderr(results_dir, capsys, flag, value, key):
    args = argv(STEEL, "--results", str(results_dir))
    if flag in args:
        args[args.index(flag) + 1] = value
    else:
        args += [flag, value]
    assert cli.main(args) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.startswith("granular-column bead: ") and key in err


def test_cli_without_maps_exits_2(tmp_path, capsys):
    assert cli.main(argv(STEEL, "--results", str(tmp_path))) == 2
    assert "loss_map.csv" in capsys.readouterr().err


def test_cli_prints_the_answer_in_units(results_dir, capsys):
    assert cli.main(argv(STEEL, "--results", str(results_dir))) == 0
    out = capsys.readouterr().out
    for text in (
        "E = 200 GPa",
        "rho = 7800 kg/m^3",
        "d = 10 mm",
        "at 1 m/s",
        "0.001 m/s",
        "Delta_1 = 31.04 nm",
    ):
        assert text in out
    assert "T = 45.93 us" in out and "Delta_1/T = 0.6758 mm/s" in out
    assert "epsilon = V T/Delta_1 = 1.48" in out and "tau = A/T = 0.01997" in out
    assert "beyond depth" in out and " mm)" in out  # a depth in grains and in metres
    assert "Table I describes these beads nowhere" in out


def test_cli_map_path_imports_no_solvers_scipy_or_pandas(results_dir):
    run = subprocess.run(
        [
            sys.executable,
            "-X",
            "importtime",
            "-m",
            "granular_column.cli",
            *argv(STEEL, "--results", str(results_dir)),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    imported = {
        line.split("|")[-1].strip() for line in run.stderr.splitlines() if line.startswith("import time:")
    }
    assert {"granular_column.report.bead", "granular_column.report.bead_maps"} <= imported
    heavy = {name for name in imported if name.split(".")[0] in ("numba", "scipy", "pandas")}
    assert not heavy and "granular_column.solvers" not in imported, sorted(heavy)
    assert "granular_column.scenes.bead_check" not in imported


# --- against direct runs -----------------------------------------------------------------


def local_map(epsilons, taus):
    """The cells of the loss map around a point, computed here as the map's are."""
    rows = []
    for e in epsilons:
        for t in taus:
            depths, n, deepest = bead_check.direct_losses(SCENE, e, t, (0.01, 0.1))
            rows += [(e, t, tol, d, n, deepest) for tol, d in depths.items()]
    return pd.DataFrame(rows, columns=["epsilon", "tau", "tolerance", "loss_depth", "n_grains", "deepest"])


def check_against_direct(answer):
    """The answer's loss depth against the --verify path's direct run of the same bead: within
    the stated uncertainty. Returns the direct loss depth."""
    direct = bead.direct_answer(answer, SCENE, decay=False)
    got = direct.loss[answer.tolerance]
    assert answer.loss.kind == "value"
    assert abs(got - answer.loss.value) <= answer.loss.uncertainty, (got, answer.loss)
    return got


@pytest.mark.slow
def test_steel_from_cells_computed_here_agrees_with_its_direct_run(maps):
    # the nine cells around (1.48, 0.020) on the map's grid, as the map measures them
    table = local_map([0.3, 1.0, 3.0], [1e-2, 3e-2, 1e-1])
    answer = bead.bead_answer(**STEEL, loss_map=table, validity=maps["validity"])
    assert answer.epsilon == pytest.approx(1.48, abs=0.005) and answer.tau == pytest.approx(0.020, abs=0.0005)
    direct = check_against_direct(answer)
    assert direct == pytest.approx(13, abs=1)


@pytest.mark.slow
@pytest.mark.skipif(not LOSS_MAP.exists(), reason="results/nonlinear/loss_map.csv not made yet")
@pytest.mark.parametrize("inputs", [STEEL, GLASS], ids=["steel_1mm_s", "glass_3mm_s"])
def test_the_committed_map_agrees_with_direct_runs(maps, inputs):
    table = bead_maps.read_table(LOSS_MAP)
    answer = bead.bead_answer(**inputs, loss_map=table, validity=maps["validity"])
    # between the map's grid points on both axes
    assert not np.isclose(table["epsilon"], answer.epsilon, rtol=1e-3).any()
    assert not np.isclose(table["tau"], answer.tau, rtol=1e-3).any()
    direct = check_against_direct(answer)
    if inputs is STEEL:
        assert direct == pytest.approx(13, abs=1)


@pytest.mark.slow
def test_verify_through_the_cli_prints_both_answers(results_dir, capsys):
    assert (
        cli.main(
            argv(STEEL, "--results", str(results_dir), "--verify", "--config", str(ROOT / "config.yaml"))
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "Direct runs (--verify):" in out
    assert "losses > 10 % beyond depth" in out and "(N = 10000)" in out and "difference" in out
    # the conservative run at 10^4 grains: the decay law holds from depth 100 at epsilon = 1.48,
    # as the 10^4-grain map says
    assert "Table I's law within 1 % below depth 100 (1 m) in 10000 grains; the 10000-grain map: 100" in out


@pytest.mark.slow
def test_verify_runs_a_bead_outside_the_map(maps):
    # e = 0.2: tau = 0.29, beyond the map; the direct run answers alone
    answer = bead.bead_answer(
        **{**STEEL, "restitution": 0.2},
        loss_map=maps["loss_map"],
        validity=maps["validity"],
        verify=True,
        scene=SCENE,
    )
    assert answer.loss.kind == "outside" and answer.direct is not None
    assert answer.tau == pytest.approx(0.291, rel=0.01)
    assert "direct run: the bead lies outside the loss map" in answer.summary()
    assert math.isfinite(answer.direct.loss[0.1])


def test_the_schema_takes_the_bead_block_as_text_or_numbers():
    validate = pytest.importorskip("snakemake.utils").validate
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    schema = str(ROOT / "workflow" / "schemas" / "config.schema.yaml")
    text = {key: f"{value:g}" for key, value in STEEL.items()}
    for block in (text, STEEL, {**text, "verify": "true", "tolerance": "0.01"}, {**STEEL, "law": "dashpot"}):
        validate({**config, "bead": dict(block)}, schema)
    for bad in ({"restitution": 1.5}, {"colour": "red"}, {"law": "hooke"}, {"impact_speed": -1.0}):
        with pytest.raises(Exception, match="validating"):
            validate({**config, "bead": {**STEEL, **bad}}, schema)
    with pytest.raises(Exception, match="validating"):
        validate({**config, "bead": {k: v for k, v in STEEL.items() if k != "density"}}, schema)
