"""A bad config gives a one-line ConfigError naming the key (issue 31): the schema's failures
(scenes.schema.check_schema, what the Snakefile runs instead of Snakemake's validate) and one
plain regression test for each bug the fuzzing (tests/test_config_fuzz.py) found."""

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from conftest import STEEL_BEAD
from granular_column.cli import main
from granular_column.errors import ConfigError
from granular_column.pipeline.config import validate_config
from granular_column.report.bead import check_inputs
from granular_column.scenes.schema import check_schema, load_schema

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = load_schema(ROOT / "workflow/schemas/config.schema.yaml")
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())
STEEL = STEEL_BEAD


def changed(path, value=None, delete=False):
    config = copy.deepcopy(CONFIG)
    node = config
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return config


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (("profiles", "n_grains"), -5, r"^config\['profiles'\]\['n_grains'\]=-5: must be an integer >= 3"),
        (("decay", "alpha", 0), 1.0, r"^config\['decay'\]\['alpha'\]\[0\]=1.0: must be a number > 1"),
        (
            ("decay", "alpha"),
            [2.0, 2.0],
            r"^config\['decay'\]\['alpha'\]=\[2.0, 2.0\]: must not list an entry twice",
        ),
        (("collapse", "dephts"), [1000], r"^config\['collapse'\]: unknown key 'dephts' \(allowed: \["),
        (("nonlinear", "method"), "euler", r"^config\['nonlinear'\]\['method'\]='euler': must be one of \["),
        (("restitution", "steel", "value"), 1.5, r"must be a number > 0 and < 1"),
        (("materials", "Steel!"), {}, r"^config\['materials'\]\['Steel!'\]: the name 'Steel!' must match"),
        (("profiles",), [1], r"^config\['profiles'\]=\[1\]: must be of type object"),
    ],
)
def test_a_schema_failure_is_one_line_naming_the_key_value_and_rule(path, value, message):
    with pytest.raises(ConfigError, match=message) as error:
        check_schema(changed(path, value), SCHEMA)
    assert "\n" not in str(error.value)


def test_a_missing_key_is_named():
    with pytest.raises(ConfigError, match=r"config\['profiles'\]: the key 'n_grains' is missing"):
        check_schema(changed(("profiles", "n_grains"), delete=True), SCHEMA)


def test_the_full_report_goes_to_the_log(tmp_path):
    log = tmp_path / "log" / "config_error.log"
    with pytest.raises(ConfigError, match=rf"\(the full report: {log}\)$"):
        validate_config(changed(("profiles", "n_grains"), -5), SCHEMA, log=log)
    report = log.read_text()
    assert "Failed validating 'minimum'" in report and "On instance['profiles']['n_grains']" in report


def test_defaults_are_filled_in_as_snakemake_does():
    config = changed(("results_dir",), delete=True)
    check_schema(config, SCHEMA)
    assert config["results_dir"] == "results"


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_nan_and_infinity_are_refused_by_key(value):
    """JSON Schema lets NaN past every bound; an infinite interval is no interval."""
    with pytest.raises(ConfigError, match=r"config\['decay'\]\['interval'\]=(nan|inf): must be a finite"):
        check_schema(changed(("decay", "interval"), value), SCHEMA)


def test_an_infinite_alpha_is_allowed_where_the_exact_chain_is():
    """alpha = inf is the exact k_n = n chain (models.column): the schema keeps it."""
    check_schema(changed(("collapse", "alpha", 2), float("inf")), SCHEMA)


# --- one regression test per bug the fuzzing found: each raised another exception ---


@pytest.mark.parametrize(
    ("path", "value", "delete", "message"),
    [
        # KeyError in nonlinear_deep.deep_scene: the block was optional in the schema
        (("nonlinear",), None, True, r"config: the key 'nonlinear' is missing"),
        # ValueError (arange too large) at the start's scene_times
        (("decay", "interval"), 1e-300, False, r"config\['decay'\]\['interval'\]=1e-300 .* outputs"),
        # ValueError (arange too large) inside check_front_inside's message
        (("deep", "stop_depth"), 1e300, False, r"config\['deep'\]\['interval'\]=10 and stop_depth=1e\+300"),
        # ValueError from brentq: no front depth fits a margin this wide
        (("collapse", "x_range", 1), 10**12, False, r"config\['collapse'\]\['depths'\].* is 0$"),
        (("deep", "ahead"), 1e300, False, r"config\['deep'\]\['stop_depth'\].* is 0$"),
        # MemoryError building the checks' arrays of n_grains
        (
            ("nonlinear", "n_grains"),
            10**12,
            False,
            r"config\['nonlinear'\]\['n_grains'\]=1000000000000: .* <= 1e\+07",
        ),
        # TypeError / ValueError from the stepper's own option check, at the start's scene_step
        (
            ("nonlinear", "options", "pulse_steps"),
            "text",
            False,
            r"config\['nonlinear'\]\['options'\]=.*pulse_steps",
        ),
        (
            ("nonlinear", "options", "pulse_steps"),
            -1,
            False,
            r"config\['nonlinear'\]\['options'\]=.*pulse_steps",
        ),
        # a ConfigError naming no key of the config (reduced_mass=0.0): the diameter underflows
        (
            ("materials", "brass", "diameter"),
            1e-300,
            False,
            r"config\['materials'\]\['brass'\]: its beads' units",
        ),
        # a ConfigError naming no key of the config (restitution=1e-300 is not reachable)
        (
            ("nonlinear", "losses", "restitution_sweep", "values", 0),
            1e-300,
            False,
            r"config\['nonlinear'\]\['losses'\]\['restitution_sweep'\] on the beads of "
            r"config\['materials'\]\['steel'\]",
        ),
    ],
)
def test_fuzzed_bug_is_a_config_error_naming_the_key(path, value, delete, message):
    with pytest.raises(ConfigError, match=message) as error:
        validate_config(changed(path, value, delete), SCHEMA)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("diameter", 1e-300, r"the bead's inputs: its beads' units .* diameter=1e-300"),  # reduced_mass=0.0
        ("diameter", 1e300, r"the bead's inputs: its beads' units .* diameter=1e\+300"),  # OverflowError
        (
            "restitution_speed",
            1.3407807929942597e154,
            r"restitution_speed must be a finite number > 0 and < 10",
        ),
    ],
)
def test_fuzzed_bead_bug_is_a_config_error_naming_the_input(key, value, message):
    with pytest.raises(ConfigError, match=message):
        check_inputs(**{**STEEL, key: value})


def test_a_bead_argument_that_is_not_a_number_is_one_line(capsys):
    argv = ["bead", *(f"--{k.replace('_', '-')}={v}" for k, v in {**STEEL, "density": "abc"}.items())]
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--density" in err and "'abc'" in err


@pytest.mark.pipeline
@pytest.mark.slow
def test_snakemake_dry_run_on_a_bad_config_prints_one_line(tmp_path):
    """snakemake -n with one bad value: one ConfigError line naming the key, no schema dump,
    and jsonschema's full report in .snakemake/log/config_error.log."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"profiles": {**CONFIG["profiles"], "n_grains": -5}}))
    log = ROOT / ".snakemake/log/config_error.log"
    log.unlink(missing_ok=True)
    run = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--configfile", str(bad)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert run.returncode != 0
    errors = [line for line in (run.stdout + run.stderr).splitlines() if "rror" in line]
    assert errors == [
        "ConfigError: config['profiles']['n_grains']=-5: must be an integer >= 3 and <= 1e+07 (number of "
        "grains in the column, 3 to 10^7) (the full report: .snakemake/log/config_error.log)"
    ]
    assert "Failed validating 'minimum'" in log.read_text()
