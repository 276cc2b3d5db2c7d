"""Bad input, fuzzed (issue 31): configs made by mutating config.yaml, and bead commands.

Each generated config goes through what the workflow runs on a config before any job: the
schema and check_config (``pipeline.config.validate_config``, the Snakefile's first step), then
what common.smk and loss_map.smk derive from it at the start and what a dry run asks of every
job's inputs and requests that is cheap (:func:`workflow_start`). It must be accepted, or
refused with a one-line ConfigError that names a key; never another exception, and never slowly.
The bead command's arguments go through ``granular_column.cli.main`` the same way: exit 0 or
exit 2 with a one-line message naming the option.

Deterministic (``derandomize``) and small: the examples are sized for CI (about 30 s in all).
The counts (inputs tried, distinct key paths hit) are printed (``pytest -s``) and held to a floor.
"""

import copy
import math
import signal
import time
from contextlib import contextmanager
from pathlib import Path

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from conftest import STEEL_BEAD  # noqa: E402
from granular_column.errors import ConfigError  # noqa: E402
from granular_column.pipeline.config import validate_config  # noqa: E402
from granular_column.scenes.schema import load_schema  # noqa: E402

pytestmark = [pytest.mark.slow]  # some 800 generated inputs

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config.yaml").read_text())
SCHEMA = load_schema(ROOT / "workflow/schemas/config.schema.yaml")
SLOW_S = 10.0  # one config's checks and start, at most (the shipped config's: well under 1 s)
# the examples: sized so that the fuzzing of the config takes about 25 s on a CI runner
CONFIG_EXAMPLES = 500
BEAD_EXAMPLES = 300


def all_paths(value, path=()):
    """The path of every mapping, list and leaf inside ``value`` (a config), itself excluded."""
    found = []
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        found.append((*path, key))
        found += all_paths(item, (*path, key))
    return found


PATHS = all_paths(CONFIG)
UNKNOWN = "unknown_key"
# a number that is wrong in most places
ODD_NUMBERS = [-1, 0, -0.0, 1, 2, 0.5, 1e-300, 1e300, 10**12, 10**18, math.nan, math.inf, -math.inf]
WRONG_TYPES = ["text", "", [], {}, True, False, None, [1, 2], {"a": 1}]
# the mutations that fit a value of each type
KINDS = {
    "number": ["number", "number", "scale", "type", "delete"],
    "list": ["duplicate", "reverse", "shuffle", "empty", "type", "delete"],
    "dict": ["unknown", "empty", "type", "delete"],
    "other": ["string", "type", "delete", "number"],
}


def kinds_of(value):
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return KINDS["number"]
    return KINDS["list" if isinstance(value, list) else "dict" if isinstance(value, dict) else "other"]


def _parent(config, path):
    """The container that holds ``path``'s last component, or None if the path is gone."""
    node = config
    for key in path[:-1]:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            return None
    if isinstance(node, dict) and path[-1] in node:
        return node
    if isinstance(node, list) and isinstance(path[-1], int) and path[-1] < len(node):
        return node
    return None


def _number(draw, value):
    """A number for a key that holds ``value``: an odd one, any float, or any integer."""
    return draw(
        st.one_of(
            st.sampled_from(ODD_NUMBERS),
            st.sampled_from(ODD_NUMBERS),
            st.floats(),
            st.integers(min_value=-(10**6), max_value=10**15),
            st.just(float(value)) if isinstance(value, int) and not isinstance(value, bool) else st.nothing(),
        )
    )


def mutate(draw, config, path, kind):
    """Apply one mutation of ``kind`` at ``path``; False if it does not apply there."""
    parent = _parent(config, path)
    if parent is None:
        return False
    key, value = path[-1], parent[path[-1]]
    if kind == "type":
        parent[key] = copy.deepcopy(draw(st.sampled_from([*WRONG_TYPES, [value], str(value)])))
    elif kind == "number":
        parent[key] = _number(draw, value)
    elif kind == "scale":
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            return False
        factor = draw(st.sampled_from([-1, 1e-6, 0.5, 0.999, 1.001, 2, 10, 1e6]))
        parent[key] = type(value)(value * factor) if isinstance(value, float) else round(value * factor)
    elif kind == "delete":
        del parent[key]
    elif kind == "unknown":
        if isinstance(value, dict):
            value[UNKNOWN] = draw(st.sampled_from([1, "x", [1], {}]))
        elif isinstance(parent, dict):
            parent[UNKNOWN] = value
        else:
            return False
    elif kind in ("duplicate", "reverse", "shuffle", "empty"):
        if not isinstance(value, list):
            if kind == "empty" and isinstance(value, dict):
                parent[key] = {}
                return True
            return False
        if kind == "duplicate" and value:
            value.append(copy.deepcopy(value[draw(st.integers(0, len(value) - 1))]))
        elif kind == "reverse":
            value.reverse()
        elif kind == "shuffle":
            parent[key] = draw(st.permutations(value))
        else:
            parent[key] = []
    elif kind == "string":
        parent[key] = draw(st.sampled_from(["", "nonexistent", "Steel", "chebyshev", "rkn4", "x" * 200]))
    return True


class Case:
    """A mutated config and its mutations; shown as the mutations and the values they left."""

    def __init__(self, config, mutations):
        self.config, self.mutations = config, mutations

    def __repr__(self):
        shown = []
        for path, kind in self.mutations:
            parent = _parent(self.config, path)
            value = repr(parent[path[-1]])[:80] if parent is not None else "(gone)"
            shown.append(f"{kind} at {list(path)} -> {value}")
        return f"Case({'; '.join(shown)})"


@st.composite
def mutated_configs(draw):
    """config.yaml with one to three mutations, each (path, kind)."""
    config = copy.deepcopy(CONFIG)
    done = []
    rnd = draw(st.randoms(use_true_random=False))  # the paths uniformly (sampled_from favours the first)
    for _ in range(draw(st.integers(1, 3))):
        path = rnd.choice(PATHS)
        parent = _parent(config, path)
        if parent is None:
            continue
        kind = draw(st.sampled_from(kinds_of(parent[path[-1]])))
        if mutate(draw, config, path, kind):
            done.append((path, kind))
    return Case(config, done)


def workflow_start(config):
    """What the workflow derives from an accepted config before any job runs (common.smk,
    loss_map.smk), and the cheap part of what a dry run asks of each job: every linear scene's
    output times, request and reflection time, every label, the damped runs, the speed axis,
    the sweep's dampings, the deep nonlinear scene's runs and options, the bead block."""
    from granular_column.cost import linear as linear_cost
    from granular_column.measure import pulses
    from granular_column.models import beads
    from granular_column.models.column import Column
    from granular_column.report import bead as bead_report
    from granular_column.scenes import linear as scenes
    from granular_column.scenes import losses, nonlinear, nonlinear_deep

    for name in scenes.scene_names(config):
        scene = config[name]
        for alpha in scenes.alphas(scene):
            scenes.alpha_label(alpha)
            times = scenes.scene_times(scene, alpha)
            if "method" in scene:
                linear_cost.simulation(
                    alpha, scene["n_grains"], times, scene["method"], scene.get("options", {})
                )
        pulses.reflection_time(Column(scenes.alphas(scene)[0], scene["n_grains"]))
    scenes.alpha_label(config["decay"]["figure_alpha"])
    base = config["nonlinear"]
    labels = [nonlinear.epsilon_label(e) for e in base["epsilon"]]
    scene = nonlinear_deep.deep_scene(config)
    labels += [nonlinear.epsilon_label(e) for e in scene["epsilon"]]
    if not nonlinear_deep.linked(config):
        nonlinear_deep.unlinked_reason(config)
    for epsilon in scene["epsilon"]:
        nonlinear_deep.run_options(scene, epsilon)
    nonlinear.scene_step(base, max(map(float, base["epsilon"])))
    for material, epsilon in losses.loss_runs(base, config["materials"], config["restitution"]):
        labels.append(nonlinear.epsilon_label(epsilon))
        beads.bead(config["materials"][material], config["restitution"][material])
    if base.get("loss_map"):
        labels += [nonlinear.epsilon_label(e) for e in base["loss_map"]["epsilon"]]
    sweep = base["losses"].get("restitution_sweep")
    axis = config["materials"][base["axis_material"]]
    if sweep:
        losses.restitution_dampings(axis, sweep["values"], sweep["speed"], exact=False)
    for speed in base["speeds"]:
        beads.elastic_units(axis).epsilon(speed)
    if config.get("bead"):
        bead_report.bead_config(config["bead"])
    assert all(isinstance(label, str) and label for label in labels)


class Hang(Exception):
    """A config whose checks ran past SLOW_S."""


@contextmanager
def time_limit(seconds):
    """Raise Hang in the main thread after ``seconds`` (SIGALRM)."""

    def stop(signum, frame):
        raise Hang(f"past {seconds} s")

    previous = signal.signal(signal.SIGALRM, stop)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def names_a_key(text, path):
    """Whether a ConfigError's message names the mutated key (its last name) or a key of the
    config in the form config[...] / key=value."""
    last = next((str(part) for part in reversed(path) if isinstance(part, str)), None)
    return (last is not None and last in text) or "config[" in text


def check_outcome(config, mutations, counts):
    """Accepted, or a one-line ConfigError naming a key; quickly."""
    start = time.perf_counter()
    outcome = "accepted"
    with time_limit(SLOW_S):
        try:
            validate_config(config, SCHEMA)
            workflow_start(config)
        except ConfigError as error:
            outcome = "refused"
            text = str(error)
            assert "\n" not in text, text
            assert any(names_a_key(text, path) for path, _ in mutations), text
    assert time.perf_counter() - start < SLOW_S
    counts["tried"] += 1
    counts[outcome] += 1
    counts["keys"].update(path for path, _ in mutations)


def fuzz_settings(examples):
    """Deterministic, no example database (nothing written to the checkout), no deadline (the
    time limit is SLOW_S per input)."""
    return settings(
        max_examples=examples,
        derandomize=True,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )


def test_the_harness_accepts_the_shipped_config():
    """The property's baseline: config.yaml itself passes the checks and the start."""
    config = copy.deepcopy(CONFIG)
    validate_config(config, SCHEMA)
    workflow_start(config)


def test_mutated_configs_are_accepted_or_get_a_one_line_config_error():
    counts = {"tried": 0, "accepted": 0, "refused": 0, "keys": set()}
    test_the_harness_accepts_the_shipped_config()  # the first calls' compilation, outside the time limit

    @fuzz_settings(CONFIG_EXAMPLES)
    @given(mutated_configs())
    def check(case):
        check_outcome(case.config, case.mutations, counts)

    start = time.perf_counter()
    check()
    print(
        f"\nconfig fuzz: {counts['tried']} configs tried ({counts['accepted']} accepted, "
        f"{counts['refused']} refused), {len(counts['keys'])} distinct key paths of {len(PATHS)} hit, "
        f"{time.perf_counter() - start:.1f} s"
    )
    assert counts["tried"] >= CONFIG_EXAMPLES // 2
    assert counts["refused"] > 0 and counts["accepted"] > 0
    blocks = {path[0] for path in counts["keys"]}
    assert blocks == set(CONFIG), sorted(set(CONFIG) - blocks)


# --- the bead command (granular-column bead, granular_column.cli): its arguments fuzzed ---

STEEL = {**STEEL_BEAD, "tolerance": 0.1}
BEAD_TEXT = ["nan", "inf", "-inf", "abc", "", "1e400", "-0", "0", "1", "0x10", "1,5", " 2 "]


@st.composite
def bead_commands(draw):
    """(argv, changed): the bead command for 10 mm steel beads at 1 mm/s with one to three
    arguments changed (or left out: "missing"), and an odd --law at times."""
    values = {key: repr(value) for key, value in STEEL.items()}
    changed = []
    for _ in range(draw(st.integers(1, 3))):
        key = draw(st.sampled_from(sorted(STEEL)))
        values[key] = draw(
            st.one_of(
                st.sampled_from(BEAD_TEXT),
                st.sampled_from([repr(x) for x in ODD_NUMBERS]),
                st.floats().map(repr),
                st.floats(min_value=-2, max_value=2).map(repr),
                st.just(None),
            )
        )
        changed.append(key)
    law = draw(st.sampled_from(["kuwabara_kono", "kuwabara_kono", "dashpot", "hooke"]))
    if law != "kuwabara_kono":
        changed.append("law")
    argv = ["bead", f"--law={law}", f"--results={ROOT / 'results'}"]
    argv += [f"--{key.replace('_', '-')}={value}" for key, value in values.items() if value is not None]
    return argv, changed


def check_bead(argv, changed, counts):
    """granular-column bead: exit 0 with an answer, or 2 with one line naming a changed option."""
    import contextlib
    import io

    from granular_column.cli import main

    err, out = io.StringIO(), io.StringIO()
    with time_limit(SLOW_S), contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            status = main(argv)
        except SystemExit as exit_:  # argparse: a missing option, or a value that is not a number
            status = exit_.code
    text = err.getvalue().strip()
    assert status in (0, 2), (status, text)
    if status == 2:
        assert "\n" not in text and text, text
        named = {*changed, *(key.replace("_", "-") for key in changed)}
        # out of the map: the message names the inputs that set epsilon or tau
        assert any(name in text for name in named) or "epsilon=" in text or "tau=" in text, (changed, text)
    else:
        assert out.getvalue().strip()
    counts["tried"] += 1
    counts["exit 0" if status == 0 else "exit 2"] += 1
    counts["keys"].update(changed)


def test_fuzzed_bead_commands_answer_or_exit_2_with_one_line():
    counts = {"tried": 0, "exit 0": 0, "exit 2": 0, "keys": set()}

    @fuzz_settings(BEAD_EXAMPLES)
    @given(bead_commands())
    def check(case):
        check_bead(*case, counts)

    start = time.perf_counter()
    check()
    print(
        f"\nbead fuzz: {counts['tried']} commands tried ({counts['exit 0']} answered, {counts['exit 2']} "
        f"refused), {len(counts['keys'])} distinct options hit, {time.perf_counter() - start:.1f} s"
    )
    assert counts["exit 0"] > 0 and counts["exit 2"] > 0
    assert counts["keys"] == {*STEEL, "law"}
