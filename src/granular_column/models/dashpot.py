"""Hertz contacts with a dashpot on the relative velocity: the column, and the restitution of
two beads (a second contact-loss law beside Kuwabara and Kono's, :mod:`.restitution`).

The law. In SI units a closed contact (overlap delta > 0) pushes with

    F = [K delta^alpha + eta delta']_+,

eta (kg/s) the dashpot's constant; an open contact has neither spring nor dashpot, and the
clamp lets two beads part while delta > 0 still (the force would turn attractive). In the
paper's units (delta = Delta_1 d, t = T s, force in m g = K Delta_1^alpha;
:mod:`.beads`) contact n has

    f_n = [d_n^alpha + gamma x_n']_+,   x_n' = epsilon (v_n - v_{n+1}),   gamma = alpha eta T / m,

since delta' = (Delta_1 / T) dd/ds gives gamma = eta Delta_1 / (T K Delta_1^alpha) =
eta / (T K Delta_1^(alpha-1)), and T^2 = m / (alpha K Delta_1^(alpha-1)) turns the
denominator into m / (alpha T) (m the grain's mass: :func:`gamma_for`). The wall's contact
(v_{N+1} = 0) has the same eta: a dashpot on the relative velocity does not involve the masses.
:class:`DashpotColumn` is :class:`.hertz.HertzColumn` with ``damping`` meaning gamma and this
force (law ``hertz_dashpot``, :mod:`granular_column.solvers.laws.hertz_dashpot`); its energy
is the same function of the state, and it only falls: dE/dt = -(1 / (alpha eps^2)) sum_n
(f_n - [d_n]_+^alpha) x_n', each term gamma x_n'^2 where the clamp is off and -d_n^alpha x_n' > 0
where it is on (there x_n' < 0).

The collision. Two beads at relative speed v (reduced mass m_eff, m / 2 for identical beads,
m for a bead on an immovable one): m_eff delta'' = -F, delta(0) = 0, delta'(0) = v; the
collision ends where F returns to 0 with delta' < 0, and e = -delta'(end) / v. With the
elastic peak compression delta_m = ((alpha+1) m_eff v^2 / (2 K))^(1/(alpha+1)) as the length
and delta_m / v as the time (:func:`.restitution.peak_compression`; delta = delta_m x, t =
delta_m s / v), m_eff v^2 / delta_m x'' = -[K delta_m^alpha x^alpha + eta v x'] and
K delta_m^(alpha+1) / (m_eff v^2) = (alpha+1)/2, so

    x'' = -[(alpha+1)/2 x^alpha + b x']_+,   x(0) = 0,   x'(0) = 1,
    b = eta delta_m / (m_eff v) = eta ((alpha+1) / (2 K))^(1/(alpha+1)) m_eff^(-alpha/(alpha+1))
        v^(-(alpha-1)/(alpha+1)),

and e depends on alpha and the damping number b alone (:func:`damping_number`). For Hertz beads
b ~ eta v^(-1/5): the dashpot's 1 - e (~ b for small b) falls as the speed grows, while
Kuwabara and Kono's damping number A v / delta_m grows as v^(1/5) (:mod:`.restitution`). Each
number is the ratio of the damping force to the spring's at peak compression, K delta_m^alpha
~ m_eff v^2 / delta_m ~ v^(6/5): the dashpot's eta delta' grows as v, slower, while Kuwabara
and Kono's alpha A K delta^(alpha-1) delta' grows as delta_m^(1/2) v ~ v^(7/5), faster. At
alpha = 1 (a linear spring) b does not depend on v, nor does e.

The dashpot's force jumps to eta v at contact, and x^alpha ~ s^alpha is not smooth at s = 0;
in q = sqrt(s) (d/dq = 2 q d/ds) the right-hand side is analytic at alpha = 3/2, and the solve
runs in q (DOP853 near scipy's floor, as :mod:`.restitution`). e falls from 1 at b = 0 towards
0 as b grows (:func:`scaled_restitution`); :func:`eta_for_restitution` inverts it by brentq on
0 .. B_MAX.
"""

from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from granular_column.errors import ConfigError, IntegrationFailedError
from granular_column.models.beads import BeadUnits, bead_units
from granular_column.models.column import is_real
from granular_column.models.hertz import HertzColumn
from granular_column.models.restitution import check_number, peak_compression

# The damping numbers searched by the inverse (e at B_MAX: lowest_restitution)
B_MAX = 100.0
# DOP853 near scipy's floor, as restitution.py
_RTOL = 2.5e-14
_ATOL = 1e-16
_Q_MAX = 100.0  # sqrt of the longest scaled contact time integrated


@dataclass(frozen=True)
class DashpotColumn(HertzColumn):
    """:class:`.hertz.HertzColumn` whose contacts have a dashpot: ``damping`` is gamma = alpha
    eta T / m (module docstring; 0: elastic contacts, the law "hertz" itself)."""

    force_laws: ClassVar[dict] = {False: "hertz", True: "hertz_dashpot"}  # keys of solvers.laws.LAWS

    def __post_init__(self):
        if not (is_real(self.damping) and np.isfinite(self.damping) and self.damping >= 0):
            raise ConfigError(
                "damping must be a finite number >= 0 (gamma = alpha eta T / m), "
                f"got damping={self.damping!r}"
            )
        super().__post_init__()

    @property
    def force_law(self) -> str:
        """Its force law for the solvers: "hertz", or "hertz_dashpot" if damping > 0."""
        return self.force_laws[self.damping > 0]

    def contact_force(self, w: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """f_n in units of m g, straight from the module docstring (``v``: needed with damping;
        leading axes allowed)."""
        d = self.overlap(w)
        elastic = np.maximum(d, 0.0) ** self.alpha
        if not self.damping:
            return elastic
        pushing = np.maximum(elastic + self.damping * self.overlap_change(v), 0.0)
        return np.where(d > 0, pushing, 0.0)

    def dissipation(self, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """-dE/dt >= 0: sum_n gamma x_n'^2 over the closed contacts that push, -d_n^alpha x_n'
        over the clamped ones, over alpha eps^2 (module docstring); 0 without damping."""
        d = self.overlap(w)
        rate = self.overlap_change(v)
        elastic = np.maximum(d, 0.0) ** self.alpha
        pushing = (d > 0) & (elastic + self.damping * rate > 0)
        clamped = (d > 0) & ~pushing
        loss = np.where(pushing, self.damping * rate**2, 0.0) - np.where(clamped, elastic * rate, 0.0)
        return np.sum(loss, axis=-1) / (self.alpha * self.epsilon**2)


def gamma_for(eta, units: BeadUnits) -> float:
    """gamma = alpha eta T / m of a dashpot ``eta`` (kg/s) in a column of ``units``
    (:func:`.beads.bead_units`; module docstring)."""
    eta = check_number("eta", eta, 0.0, strict_low=False)
    return units.alpha * eta * units.time / units.mass


def damping_number(speed, eta, stiffness, reduced_mass, alpha=1.5) -> float:
    """b = eta delta_m / (m_eff v) of the collision at relative ``speed`` (module docstring)."""
    eta = check_number("eta", eta, 0.0, strict_low=False)
    length = peak_compression(speed, stiffness, reduced_mass, alpha)
    return eta * length / (float(reduced_mass) * float(speed))


@lru_cache(maxsize=4096)
def _solve(b: float, alpha: float) -> float:
    half = 0.5 * (alpha + 1)

    def rhs(q, y):  # q = sqrt(s): d/dq = 2 q d/ds (the clamp's end stops it first, below)
        x, v = y
        return [2 * q * v, -2 * q * (half * max(x, 0.0) ** alpha + b * v)]

    def force_vanishes(q, y):  # F / (m_eff v^2 / delta_m), before the clamp
        return half * max(y[0], 0.0) ** alpha + b * y[1]

    force_vanishes.terminal, force_vanishes.direction = True, -1
    sol = solve_ivp(
        rhs, (0.0, _Q_MAX), [0.0, 1.0], method="DOP853", rtol=_RTOL, atol=_ATOL, events=force_vanishes
    )
    if not sol.t_events[0].size:
        raise IntegrationFailedError(
            f"the dashpot collision at damping number b={b!r} (alpha={alpha}) did not end by the "
            f"scaled time {_Q_MAX**2:g}: {sol.message}"
        )
    return float(-sol.y_events[0][0][1])


def scaled_restitution(b, alpha=1.5) -> float:
    """e of the scaled collision x'' = -[(alpha+1)/2 x^alpha + b x']_+ at damping number ``b``
    (>= 0)."""
    b = check_number("b", b, 0.0, strict_low=False)
    alpha = check_number("alpha", alpha, 1.0, strict_low=False)
    return 1.0 if b == 0.0 else _solve(b, alpha)


def dashpot_restitution(speed, eta, stiffness, reduced_mass, alpha=1.5) -> float:
    """e of a head-on collision at relative ``speed`` (m/s) with dashpot ``eta`` (kg/s),
    contact stiffness ``stiffness`` (K, N/m^alpha) and reduced mass ``reduced_mass`` (m_eff,
    kg; m / 2 for two identical beads of mass m)."""
    return scaled_restitution(damping_number(speed, eta, stiffness, reduced_mass, alpha), alpha)


def lowest_restitution(alpha=1.5) -> float:
    """The smallest e the inverse reaches: e at the damping number B_MAX."""
    return scaled_restitution(B_MAX, alpha)


def eta_for_restitution(restitution, speed, stiffness, reduced_mass, alpha=1.5) -> float:
    """The dashpot eta (kg/s) for which a collision at ``speed`` (m/s) parts with the coefficient
    of restitution ``restitution`` (the other arguments as :func:`dashpot_restitution`).
    ConfigError if e is outside (0, 1) or not above :func:`lowest_restitution`."""
    e = check_number("restitution", restitution, 0.0, high=1.0)
    length = peak_compression(speed, stiffness, reduced_mass, alpha)
    floor = lowest_restitution(alpha)
    if e <= floor:
        raise ConfigError(
            f"restitution={restitution!r} is not reachable: the dashpot gives e > {floor:.3g} for "
            f"damping numbers up to {B_MAX:g} (alpha={alpha})"
        )
    b = brentq(lambda x: scaled_restitution(x, alpha) - e, 0.0, B_MAX, xtol=1e-300)
    return b * float(reduced_mass) * float(speed) / length


def material_gamma(material, g=9.81) -> float:
    """gamma of a column of one kind of bead, ``material`` as :func:`.beads.material_units`
    takes it (diameter, density, youngs_modulus, poisson_ratio, restitution, impact_speed): the
    dashpot that gives two such beads (m_eff = m / 2, the Hertz stiffness) that restitution at
    that relative speed."""
    units = bead_units(
        material["diameter"], material["density"], material["youngs_modulus"], material["poisson_ratio"], g=g
    )
    speed = material["impact_speed"]
    eta = eta_for_restitution(material["restitution"], speed, units.stiffness, units.mass / 2)
    return gamma_for(eta, units)
