"""The one entry for the checks of a workflow config that a JSON schema cannot express.

:func:`check_config` runs the checks of every block: the linear scenes and the deep scene
(:func:`granular_column.scenes.linear.check_scenes`), the nonlinear scene
(:func:`granular_column.scenes.nonlinear.check_scene`, its losses
:func:`granular_column.scenes.losses.check_losses`), its deep version
(:func:`granular_column.scenes.nonlinear_deep.check_deep`), the studies
(:func:`granular_column.studies.variants.check_studies`), the bead materials and their
restitution (:func:`granular_column.models.beads.check_materials`, ``check_restitution``) and
the loss map (:func:`granular_column.scenes.loss_map.check_loss_map`). Each raises
:class:`~granular_column.errors.ConfigError` naming the key, its value and what is allowed.

:func:`validate_config` is what the workflow runs first (the Snakefile): the JSON schema
(:func:`granular_column.scenes.schema.check_schema`), then :func:`check_config`, each failure
one line, its full report in a log file.
"""

import traceback
from pathlib import Path

from granular_column.errors import ConfigError
from granular_column.models.beads import check_materials, check_restitution
from granular_column.scenes import linear, loss_map, losses, nonlinear, nonlinear_deep
from granular_column.scenes.schema import check_schema
from granular_column.studies.variants import check_studies


def check_config(config: dict):
    """Check every block of ``config`` that has checks (the workflow calls this once)."""
    linear.check_scenes(config)
    if "nonlinear" in config:
        nonlinear.check_scene(config["nonlinear"])
        losses.check_losses(config["nonlinear"], config.get("materials", {}))
        if "loss_map" in config["nonlinear"]:
            loss_map.check_loss_map(config["nonlinear"])
    if "nonlinear_deep" in config:
        nonlinear_deep.check_deep(config)
    if "studies" in config:
        check_studies(config)
    if "materials" in config:
        check_materials(config["materials"])
    if "nonlinear" in config:
        names = config["nonlinear"]["losses"]["materials"]
        check_restitution(config.get("restitution", {}), names, materials=config.get("materials"))


def validate_config(config: dict, schema, log=None) -> dict:
    """The schema (``schema``: its path or the dict; defaults filled in), then
    :func:`check_config`; return ``config``. A failure raises a one-line ConfigError naming the
    key, the value and what is allowed; with ``log`` (a file path) the full report (the
    jsonschema error, or check_config's traceback) goes there and the message names it."""
    check_schema(config, schema, log=log)
    try:
        check_config(config)
    except ConfigError as error:
        if log is None:
            raise
        log = Path(log)
        log.parent.mkdir(parents=True, exist_ok=True)
        log.write_text(f"ConfigError: {error}\n\n{traceback.format_exc()}")
        raise ConfigError(f"{error} (the full report: {log})") from error
    return config
