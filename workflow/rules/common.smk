from pathlib import Path

import numpy as np

from granular_column import analysis, scenes
from granular_column.model import Column
from granular_column.provenance import code_hash

scenes.check_config(config)


def key_sorted(value):
    """``value`` with the keys of every dict in it sorted."""
    if isinstance(value, dict):
        return {key: key_sorted(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [key_sorted(item) for item in value]
    return value


# Params are compared as text: with sorted keys, reordering a config block reruns nothing.
for block in list(config):
    config[block] = key_sorted(config[block])

RESULTS = config["results_dir"]
DECAY = config["decay"]
COLLAPSE = config["collapse"]
PROFILES = config["profiles"]
PROFILE_FIELDS = (
    f"{RESULTS}/fields/profiles/alpha_{scenes.alpha_label(PROFILES['alpha'])}.npz"
)
FIGURE_ALPHA = scenes.alpha_label(DECAY["figure_alpha"])


wildcard_constraints:
    scene="|".join(scenes.scene_names(config)),
    alpha=r"[0-9]+(\.[0-9]+)?",


def labels(scene):
    """The alpha labels of a scene, as they appear in file names."""
    return [scenes.alpha_label(a) for a in scenes.alphas(scene)]


def times_of(wildcards):
    return scenes.scene_times(config[wildcards.scene], float(wildcards.alpha)).tolist()


def reflection_time(scene):
    """When the front reaches the bottom of a scene's column (theory's z0(t) = N)."""
    column = Column(scenes.alphas(scene)[0], scene["n_grains"])
    return round(analysis.reflection_time(column), 1)


def figure(number):
    """Both files of one figure; the PNG goes into the report with its caption."""
    png = f"{RESULTS}/figures/fig{number}.png"
    return {
        "png": report(png, caption=f"../report/fig{number}.rst", category="Figures"),
        "pdf": f"{RESULTS}/figures/fig{number}.pdf",
    }


def library_code(script):
    """Content hash of scripts/<script>.py and of the modules of this workflow's library
    (src/granular_column) that it imports: as a param, it makes a change to that code rerun
    the rule (see granular_column.provenance).
    """
    root = Path(workflow.basedir)
    return code_hash(
        root / "scripts" / f"{script}.py", root / "src" / "granular_column"
    )
