"""Physical units of the model for real beads: from material constants to K, Delta_1, T, epsilon.

For two identical elastic spheres of radius R (Hertz), the contact force is F = K delta^(3/2)
with K = E sqrt(2 R) / (3 (1 - nu^2)) (the effective radius R/2 and the effective modulus
E / (2 (1 - nu^2)) in F = (4/3) E* sqrt(R*) delta^(3/2)). With the force law F = K delta^alpha
and a bead of mass m = rho (4/3) pi R^3, the paper's nondimensionalisation (DIGEST.md) gives

- the static overlap of the top contact, Delta_1 = (m g / K)^(1/alpha) (it carries m g);
- the time unit T, T^2 = m / (alpha K Delta_1^(alpha-1)): alpha K Delta_1^(alpha-1) is the
  stiffness dF/d delta of the top contact, so T = 1 / sqrt(top stiffness / m);
- the velocity unit Delta_1 / T, and for an impact speed V, epsilon = V T / Delta_1.

10 mm steel beads (E = 200 GPa, nu = 0.3, rho = 7800 kg/m^3, g = 9.81 m/s^2): Delta_1 = 31 nm,
T = 46 us, Delta_1 / T = 0.68 mm/s, and V = 1 m/s gives epsilon = 1.5e3.

Viscoelastic beads (the config's ``materials`` and ``restitution`` blocks, :func:`bead`). The
contact force gains A times its rate of change, F = [K delta^alpha + alpha A K delta^(alpha-1)
delta']_+, with the dissipative constant A (s) set by the user's coefficient of restitution e
at a relative impact speed
(:mod:`granular_column.models.restitution`). In the paper's units (delta = Delta_1 d, t = T s,
K Delta_1^alpha = m g) the force on contact n is

    f_n = [ d_n^alpha + tau alpha d_n^(alpha-1) epsilon (v_n - v_{n+1}) ]_+,   tau = A / T,

so a damped column needs (epsilon, tau): :func:`material_units` gives the units with the
damping, ``units.epsilon(speed)`` and ``units.tau``.
"""

from dataclasses import dataclass, replace

import numpy as np

from granular_column.errors import ConfigError
from granular_column.models.restitution import check_number, damping_for_restitution, lowest_restitution
from granular_column.reads import Keys

# The elastic constants and size of a material's beads: what its units depend on (its
# restitution only sets the damping; granular_column.reads)
CONSTANTS = Keys(("diameter", "density", "youngs_modulus", "poisson_ratio"))


@dataclass(frozen=True)
class BeadUnits:
    """The model's units for one kind of bead (SI units)."""

    stiffness: float  # K, in N / m^alpha
    mass: float  # m, kg
    overlap: float  # Delta_1, m
    time: float  # T, s
    alpha: float
    damping: float = 0.0  # A, s: the viscoelastic dissipative constant (0: elastic beads)

    @property
    def tau(self) -> float:
        """A / T: the damping in the paper's time unit."""
        return self.damping / self.time

    @property
    def velocity(self) -> float:
        """Delta_1 / T, m/s."""
        return self.overlap / self.time

    def epsilon(self, speed) -> float:
        """epsilon = V T / Delta_1 for an impact at ``speed`` (m/s, > 0); arrays allowed."""
        speed = np.asarray(speed, dtype=float)
        if not np.all(np.isfinite(speed) & (speed > 0)):
            raise ConfigError(f"speed must be finite and > 0 (m/s), got speed={speed!r}")
        out = speed / self.velocity
        return float(out) if out.ndim == 0 else out

    def speed(self, epsilon) -> float:
        """The impact speed (m/s) of a kick ``epsilon``; arrays allowed."""
        out = np.asarray(epsilon, dtype=float) * self.velocity
        return float(out) if out.ndim == 0 else out


def hertz_stiffness(diameter, youngs_modulus, poisson_ratio) -> float:
    """K = E sqrt(2 R) / (3 (1 - nu^2)) for two identical spheres of radius R = diameter / 2."""
    radius = 0.5 * diameter
    return youngs_modulus * np.sqrt(2 * radius) / (3 * (1 - poisson_ratio**2))


def bead_units(diameter, density, youngs_modulus, poisson_ratio, g=9.81, alpha=1.5, stiffness=None):
    """K, Delta_1, T and the velocity unit of a column of identical beads (SI units).

    ``stiffness`` overrides K (needed for alpha != 3/2, where the Hertz formula does not apply).
    """
    for key, value in (("diameter", diameter), ("density", density), ("youngs_modulus", youngs_modulus)):
        check_number(key, value, 0.0)
    check_number("g", g, 0.0)
    check_number("poisson_ratio", poisson_ratio, -1.0, high=0.5)
    check_number("alpha", alpha, 1.0)
    if stiffness is None:
        if alpha != 1.5:
            raise ConfigError(f"alpha={alpha!r}: the Hertz stiffness holds for alpha = 1.5; pass stiffness")
        stiffness = hertz_stiffness(diameter, youngs_modulus, poisson_ratio)
    check_number("stiffness", stiffness, 0.0)
    mass = density * np.pi * diameter**3 / 6
    overlap = (mass * g / stiffness) ** (1 / alpha)
    time = np.sqrt(mass / (alpha * stiffness * overlap ** (alpha - 1)))
    return BeadUnits(float(stiffness), float(mass), float(overlap), float(time), float(alpha))


# The example: 10 mm steel beads.
STEEL_10MM = {"diameter": 0.01, "density": 7800.0, "youngs_modulus": 200e9, "poisson_ratio": 0.3}


# A material of the config's ``materials`` block: each key, its allowed open interval (SI
# units), as in workflow/schemas/config.schema.yaml; each but the diameter has its source.
MATERIAL_RANGES = {
    "youngs_modulus": (0.0, 2e12),  # Pa
    "poisson_ratio": (-1.0, 0.5),
    "density": (0.0, 3e4),  # kg/m^3
    "diameter": (0.0, 1.0),  # m
}
SOURCED = ("youngs_modulus", "poisson_ratio", "density")
# An entry of the ``restitution`` block: e of two beads, measured at this relative speed (m/s)
RESTITUTION_RANGES = {"value": (0.0, 1.0), "speed": (0.0, 10.0)}
# The source of a restitution that no measurement of that bead pair gives
ASSUMED = "assumed"


def _check_entry(entry, ranges, extra, at):
    if not isinstance(entry, dict):
        raise ConfigError(f"{at} must be a mapping of {sorted([*ranges, *extra])}, got {entry!r}")
    missing = sorted((set(ranges) | set(extra)) - set(entry))
    unknown = sorted(set(entry) - set(ranges) - set(extra))
    if missing or unknown:
        raise ConfigError(
            f"{at}: missing keys {missing}, unknown keys {unknown}; allowed {sorted([*ranges, *extra])}"
        )
    for key, (low, high) in ranges.items():
        check_number(f"{at}[{key!r}]", entry[key], low, high=high)


def check_units(material, where):
    """ConfigError naming ``where`` and the constants unless the units of ``material``'s beads
    (:func:`elastic_units`: K, m, Delta_1, T) are finite and > 0: constants each in range can
    still underflow or overflow together (a diameter of 1e-300 m has a mass of 0)."""
    try:
        with np.errstate(all="ignore"):
            units = elastic_units(material)
        values = {"K": units.stiffness, "m": units.mass, "Delta_1": units.overlap, "T": units.time}
    except OverflowError:  # a float's power beyond 1.8e308
        values = {"K": np.inf, "m": np.inf, "Delta_1": np.inf, "T": np.inf}
    if not all(np.isfinite(value) and value > 0 for value in values.values()):
        shown = ", ".join(f"{key}={value:.3g}" for key, value in values.items())
        raise ConfigError(
            f"{where}: its beads' units ({shown}) are not all finite and > 0: diameter="
            f"{material['diameter']!r}, density={material['density']!r} and youngs_modulus="
            f"{material['youngs_modulus']!r} are beyond what double precision can take"
        )


def check_materials(block, where="config['materials']"):
    """Checks of the ``materials`` block (name -> entry); ConfigError naming the material and key."""
    if not isinstance(block, dict) or not block:
        raise ConfigError(f"{where} must map material names to their entries, got {block!r}")
    for name, material in block.items():
        at = f"{where}[{name!r}]"
        _check_entry(material, MATERIAL_RANGES, ("sources",), at)
        sources = material["sources"]
        if not isinstance(sources, dict) or sorted(sources) != sorted(SOURCED):
            raise ConfigError(
                f"{at}['sources'] must give a source for each of {list(SOURCED)}, got {sources!r}"
            )
        check_units(material, at)


def check_restitution(block, names, where="config['restitution']", materials=None):
    """Checks of the ``restitution`` block: an entry (value, speed, source) for each material
    of ``names``, e reachable by the viscoelastic law, the source a citation or ``assumed``;
    with ``materials`` (the ``materials`` block), each named material's damping found for its
    e (:func:`material_units`, the tabulated inverse); ConfigError naming the material, the
    key and the value."""
    if not isinstance(block, dict):
        raise ConfigError(f"{where} must map material names to (value, speed, source), got {block!r}")
    missing = sorted(set(names) - set(block))
    if missing:
        raise ConfigError(f"{where} has no entry for {missing}: each material run with losses needs one")
    for name, entry in block.items():
        at = f"{where}[{name!r}]"
        _check_entry(entry, RESTITUTION_RANGES, ("source",), at)
        if not isinstance(entry["source"], str) or not entry["source"].strip():
            raise ConfigError(f"{at}['source'] must be a citation or {ASSUMED!r}, got {entry['source']!r}")
        if entry["value"] <= lowest_restitution():
            raise ConfigError(
                f"{at}['value']={entry['value']!r} is not reachable by the viscoelastic law: it must be "
                f"> {lowest_restitution():.3g}"
            )
    for name in names if materials else ():
        try:
            material_units(bead(materials[name], block[name]), exact=False)
        except ConfigError as error:
            raise ConfigError(
                f"{where}[{name!r}] of the beads of config['materials'][{name!r}]: {error}"
            ) from None


def elastic_units(material, g=9.81) -> BeadUnits:
    """The units of a column of one ``materials`` entry's beads without losses (its e only
    sets the damping): K, Delta_1, T and the velocity unit."""
    return bead_units(**{key: material[key] for key in MATERIAL_RANGES}, g=g)


def bead(material, restitution) -> dict:
    """One kind of bead as :func:`material_units` takes it: a ``materials`` entry's constants
    and a ``restitution`` entry's e (``restitution``) and its speed (``impact_speed``)."""
    return {
        **{key: material[key] for key in MATERIAL_RANGES},
        "restitution": restitution["value"],
        "impact_speed": restitution["speed"],
    }


def restitution_note(restitution) -> str:
    """How a table prints a restitution entry: "e = 0.85 at 1 m/s, assumed" or "..., from <source>"."""
    source = restitution["source"]
    told = ASSUMED if source == ASSUMED else f"from {source}"
    return f"e = {restitution['value']:g} at {restitution['speed']:g} m/s, {told}"


def material_units(material, g=9.81, exact=True) -> BeadUnits:
    """The units of a column of one kind of bead (:func:`bead`: youngs_modulus, poisson_ratio,
    density, diameter, restitution e and the relative impact_speed it holds at), with the
    dissipative constant A that reproduces e at that speed (two identical beads, reduced mass
    m / 2, the Hertz stiffness). A damped column takes ``units.epsilon(speed)`` and
    ``units.tau``. ``exact=False``: A from the tabulated inverse where it reaches (no ODE
    solve: ``restitution.damping_for_restitution``). (Bad values raise ConfigError naming the
    key; :func:`check_materials` and :func:`check_restitution` also name the material.)"""
    units = bead_units(
        material["diameter"], material["density"], material["youngs_modulus"], material["poisson_ratio"], g=g
    )
    damping = damping_for_restitution(
        material["restitution"], material["impact_speed"], units.stiffness, units.mass / 2, units.alpha, exact
    )
    return replace(units, damping=damping)
