"""One bead, one command: for a user's own beads and impact speed, below which depth Table I's
decay law holds and beyond which depth the contact losses take over (docs/beads.md).

In the paper's units the damped Hertz column (alpha = 3/2) depends on two numbers only: the
kick epsilon = V T / Delta_1 (the impact speed V) and the damping tau = A / T (Kuwabara and
Kono's dissipative constant A, from the restitution e measured at a relative speed u;
:func:`granular_column.models.beads.material_units`). Two committed maps answer for every bead
(:mod:`granular_column.report.bead_maps`): the conservative column's validity in epsilon and
the loss map in (epsilon, tau).

:func:`bead_answer` checks the inputs, reads both maps at the bead's (epsilon, tau) and returns
a :class:`granular_column.report.bead_text.BeadAnswer`; with ``verify`` it also runs the bead
directly (:func:`direct_answer`, :mod:`granular_column.scenes.bead_check`) and the answer
carries both. The map path imports numpy and the maps' reader only (the units from the
tabulated inverse of the restitution): no scipy, no numba, no solvers, no pandas. The direct
runs import the solvers when they start, and take the exact units.
"""

from dataclasses import replace

from granular_column.errors import ConfigError
from granular_column.models.beads import RESTITUTION_RANGES, bead_units, check_units, material_units
from granular_column.models.restitution import check_number
from granular_column.report.bead_maps import (
    DECAY_TOLERANCES,
    MAP_LAW,
    ON_GRID,
    Depth,
    decay_at,
    loss_at,
    loss_grid,
)
from granular_column.report.bead_text import BeadAnswer

INPUT_KEYS = (
    "youngs_modulus",
    "poisson_ratio",
    "density",
    "diameter",
    "restitution",
    "restitution_speed",
    "impact_speed",
)


def check_inputs(
    youngs_modulus,
    poisson_ratio,
    density,
    diameter,
    restitution,
    restitution_speed,
    impact_speed,
    tolerance=0.1,
    law=MAP_LAW,
    verify=False,
) -> dict:
    """The bead's inputs as floats, checked before anything runs; ConfigError naming the key,
    the value and the allowed range."""
    values = {}
    for key, value in (
        ("youngs_modulus", youngs_modulus),
        ("density", density),
        ("diameter", diameter),
        ("impact_speed", impact_speed),
    ):
        values[key] = check_number(key, value, 0.0)
    # e measured at a relative speed below 10 m/s, as config.yaml's restitution entries
    values["restitution_speed"] = check_number(
        "restitution_speed", restitution_speed, 0.0, high=RESTITUTION_RANGES["speed"][1]
    )
    values["poisson_ratio"] = check_number("poisson_ratio", poisson_ratio, -1.0, high=0.5)
    values["restitution"] = check_number("restitution", restitution, 0.0, high=1.0)
    check_number("tolerance", tolerance, 0.0, high=1.0)
    check_law(law, verify)
    check_units(values, "the bead's inputs")
    return {key: values[key] for key in INPUT_KEYS}


# the workflow's ``bead`` block: the inputs, and these options with their defaults
BEAD_OPTIONS = {"tolerance": 0.1, "law": MAP_LAW, "verify": False}


def bead_config(block, where="config['bead']") -> dict:
    """The workflow's ``bead`` block (``snakemake bead --config 'bead={...}'``, whose values
    arrive as text) as {"inputs": {key: float}, "tolerance", "law", "verify"}, checked as
    :func:`check_inputs`; ConfigError naming the key, the value and what is allowed."""
    if not isinstance(block, dict):
        raise ConfigError(f"{where} must map {list(INPUT_KEYS)} to numbers, got {block!r}")
    missing = [key for key in INPUT_KEYS if key not in block]
    unknown = sorted(set(block) - set(INPUT_KEYS) - set(BEAD_OPTIONS))
    if missing or unknown:
        raise ConfigError(
            f"{where}: missing keys {missing}, unknown keys {unknown}; allowed {[*INPUT_KEYS, *BEAD_OPTIONS]}"
        )
    options = {**BEAD_OPTIONS, **{key: block[key] for key in BEAD_OPTIONS if key in block}}

    def number(key, value):
        if isinstance(value, str):
            try:
                return float(value)
            except ValueError:
                raise ConfigError(f"{where}[{key!r}]={value!r} is not a number") from None
        return value

    inputs = {key: number(key, block[key]) for key in INPUT_KEYS}
    verify = options["verify"]
    if isinstance(verify, str) and verify.lower() in ("true", "false", "yes", "no"):
        verify = verify.lower() in ("true", "yes")
    if not isinstance(verify, bool):
        raise ConfigError(f"{where}['verify']={options['verify']!r} must be true or false")
    tolerance = number("tolerance", options["tolerance"])
    law = str(options["law"])
    inputs = check_inputs(**inputs, tolerance=tolerance, law=law, verify=verify)
    return {"inputs": inputs, "tolerance": float(tolerance), "law": law, "verify": verify}


def check_law(law, verify=False):
    """``law`` must be the map's ("kuwabara_kono"), or "dashpot" with verify (there is no dashpot
    map; :mod:`granular_column.models.dashpot`); else ConfigError naming the allowed laws."""
    if law == MAP_LAW:
        return
    if law == "dashpot":
        if verify:
            return
        raise ConfigError(
            f"law={law!r} has no committed loss map (only {MAP_LAW!r} has one): pass verify "
            f"(--verify) to run the bead directly, or law={MAP_LAW!r}"
        )
    raise ConfigError(f"law={law!r} is unknown: allowed laws are {[MAP_LAW, 'dashpot (with verify)']}")


def _material(inputs):
    """The bead's inputs as ``models.beads.material_units`` takes them (e at ``impact_speed``)."""
    keys = ("youngs_modulus", "poisson_ratio", "density", "diameter", "restitution")
    return {**{key: inputs[key] for key in keys}, "impact_speed": inputs["restitution_speed"]}


def bead_units_of(inputs, law, exact=False):
    """(units, damping) of the bead: its ``models.beads.BeadUnits`` and the damping in the
    paper's units, for Kuwabara-Kono tau (``material_units``; ``exact=False``: the tabulated
    inverse of the restitution, no scipy), for the dashpot its gamma
    (``models.dashpot.material_gamma``)."""
    material = _material(inputs)
    if law == MAP_LAW:
        units = material_units(material, exact=exact)
        return units, units.tau
    from granular_column.models.dashpot import material_gamma  # scipy: with verify only

    units = bead_units(
        material["diameter"], material["density"], material["youngs_modulus"], material["poisson_ratio"]
    )
    return units, float(material_gamma(material))


def map_range(loss_map, tolerance):
    """((eps_min, eps_max), (tau_min, tau_max)) of the loss map at ``tolerance``."""
    epsilons, taus, _, _ = loss_grid(loss_map, tolerance)
    return (float(epsilons[0]), float(epsilons[-1])), (float(taus[0]), float(taus[-1]))


def check_in_map(loss_map, epsilon, tau, tolerance, inputs):
    """ConfigError unless (epsilon, tau) lies in the loss map, naming the key, the value, the
    allowed range and the inputs that set it."""
    (e0, e1), (t0, t1) = map_range(loss_map, tolerance)
    if not e0 * (1 - ON_GRID) <= epsilon <= e1 * (1 + ON_GRID):
        raise ConfigError(
            f"epsilon={epsilon:.6g} (impact_speed={inputs['impact_speed']:g} m/s on these beads) lies "
            f"outside the loss map: allowed {e0:g} <= epsilon <= {e1:g}, i.e. impact_speed from "
            f"{inputs['impact_speed'] * e0 / epsilon:.3g} to "
            f"{inputs['impact_speed'] * e1 / epsilon:.3g} m/s; "
            f"verify (--verify) runs the bead directly"
        )
    if not t0 * (1 - ON_GRID) <= tau <= t1 * (1 + ON_GRID):
        raise ConfigError(
            f"tau={tau:.6g} (restitution={inputs['restitution']:g} at restitution_speed="
            f"{inputs['restitution_speed']:g} m/s on these beads) lies outside the loss map: allowed "
            f"{t0:g} <= tau <= {t1:g}; verify (--verify) runs the bead directly"
        )


def bead_answer(
    youngs_modulus,
    poisson_ratio,
    density,
    diameter,
    restitution,
    restitution_speed,
    impact_speed,
    *,
    loss_map,
    validity,
    tolerance=0.1,
    law=MAP_LAW,
    shallow_validity=None,
    verify=False,
    scene=None,
    progress=None,
) -> BeadAnswer:
    """The answer for beads of Young's modulus ``youngs_modulus`` (Pa), Poisson ratio
    ``poisson_ratio``, density ``density`` (kg/m^3) and ``diameter`` (m), restitution
    ``restitution`` measured at relative speed ``restitution_speed`` (m/s), kicked at
    ``impact_speed`` (m/s): from the maps (``loss_map``, ``validity`` (10^6 grains) and
    optionally ``shallow_validity`` (10^4); ``bead_maps.load_maps``, or DataFrames), the loss depth at
    ``tolerance`` (one of the map's). Bad input raises ConfigError before anything runs,
    naming the key, the value and the allowed range; so does (epsilon, tau) outside the loss
    map, unless ``verify``: then (and always with verify) the bead also runs directly in the
    ``scene`` (config.yaml's ``nonlinear`` block; :func:`direct_answer`)."""
    inputs = check_inputs(
        youngs_modulus,
        poisson_ratio,
        density,
        diameter,
        restitution,
        restitution_speed,
        impact_speed,
        tolerance,
        law,
        verify,
    )
    tolerance = float(tolerance)
    if verify and scene is None:
        raise ConfigError("verify needs scene (config.yaml's nonlinear block) to run the bead in")
    if loss_map is None and not verify:
        raise ConfigError("loss_map is missing (results/nonlinear/loss_map.csv): make it, or pass verify")
    if validity is None and not verify:
        raise ConfigError(
            "validity is missing (results/nonlinear_deep/validity.csv): make it, or pass verify"
        )
    units, tau = bead_units_of(inputs, law, exact=verify)
    epsilon = units.epsilon(inputs["impact_speed"])
    on_map = law == MAP_LAW and loss_map is not None
    if on_map:
        loss_grid(loss_map, tolerance)  # the tolerance must be the map's
        if not verify:
            check_in_map(loss_map, epsilon, tau, tolerance, inputs)
    loss = loss_at(loss_map, epsilon, tau, tolerance) if on_map else Depth("outside")
    decay = {
        t: decay_at(validity, epsilon, t) if validity is not None else Depth("outside")
        for t in DECAY_TOLERANCES
    }
    shallow = (
        {t: decay_at(shallow_validity, epsilon, t) for t in DECAY_TOLERANCES}
        if shallow_validity is not None
        else {}
    )
    answer = BeadAnswer(
        inputs,
        law,
        tolerance,
        units.time,
        units.overlap,
        units.velocity,
        float(epsilon),
        float(tau),
        decay,
        shallow,
        loss,
    )
    if verify:
        answer = replace(answer, direct=direct_answer(answer, scene, progress=progress))
    return answer


def direct_answer(answer, scene, *, decay=True, linear=None, progress=None):
    """The bead of ``answer`` run directly in the ``scene``
    (:func:`granular_column.scenes.bead_check.run_bead`): the loss depths at every tolerance of
    the map and the answer's, and (``decay``) the decay law's depths at the scene's N. A
    dashpot's run takes the column of the Kuwabara-Kono tau of the same restitution."""
    from granular_column.scenes.bead_check import run_bead

    column_tau = None if answer.law == MAP_LAW else material_units(_material(answer.inputs), exact=False).tau
    return run_bead(
        scene,
        answer.epsilon,
        answer.tau,
        sorted({*DECAY_TOLERANCES, answer.tolerance}),
        DECAY_TOLERANCES,
        law=answer.law,
        column_tau=column_tau,
        decay=decay,
        linear=linear,
        progress=progress,
    )
