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
"""

from granular_column.models.beads import check_materials, check_restitution
from granular_column.scenes import linear, loss_map, losses, nonlinear, nonlinear_deep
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
        check_restitution(config.get("restitution", {}), config["nonlinear"]["losses"]["materials"])
