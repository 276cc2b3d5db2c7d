"""The Hertz law with a dashpot on the relative velocity, of
:class:`~granular_column.models.dashpot.DashpotColumn`: a second contact-loss law beside
Kuwabara and Kono's (:mod:`.hertz_damped`).

In SI units the force of a closed contact is F = [K delta^alpha + eta delta']_+ (eta in kg/s,
none where delta <= 0: an open contact has no dashpot either). With delta = Delta_1 d,
t = T s and forces in units of m g = K Delta_1^alpha (:mod:`granular_column.models.beads`),
delta' = (Delta_1 / T) dd/ds and

    F / (K Delta_1^alpha) = d^alpha + gamma dd/ds,   gamma = eta Delta_1 / (T K Delta_1^alpha)
                                                           = eta / (T K Delta_1^(alpha-1)),

and T^2 = m / (alpha K Delta_1^(alpha-1)) gives K Delta_1^(alpha-1) = m / (alpha T^2), so

    gamma = alpha eta T / m

(m the grain's mass; :func:`granular_column.models.dashpot.gamma_for`). Contact i has
d_i = s_i + x_i and dd/ds = x_i' = eps (v_i - v_{i+1}) (v_m = 0: the wall does not move), so

    f_i = [d_i^alpha + gamma eps (v_i - v_{i+1})]_+  where d_i > 0,   0 where d_i <= 0,

rate = gamma eps in the kernels. As in :mod:`.hertz` the static load sp_i = s_i^alpha is
subtracted, G_i = f_i - sp_i, with the elastic law's sp (:func:`.hertz.static_force`: the
expression the contact evaluates at rest, where rate times 0 adds +0), so a grain at rest
feels exactly zero force. At rate = 0 a closed contact computes max(d sqrt(d) + 0, 0) =
d sqrt(d), and an open one 0: the elastic law's values bit for bit. The kernels are
:func:`.stepping.make_kernels`'s velocity form; ``scale`` and the energy are the elastic
law's (the energy now only falls).

Stability. Linearised, the dashpot adds -(gamma / alpha) L v to w'', L = D^T D the chain's
Laplacian with unit springs (eigenvalues below 4): a damping matrix that is not a multiple of
the stiffness matrix D^T diag(d_n^(alpha-1)) D, as the steppers' bound assumes
(:mod:`granular_column.solvers.steppers`). ``damping`` is the tau that keeps the bound
cautious: its oscillator at a frequency bound omega, mu = omega tau, is at least as damped as
the most damped mode (c <= 4 gamma / alpha, mu = c / omega) if tau >= (gamma / alpha) (2 /
omega)^2. Under gravity every bound the steppers use (the column's, a moving window's) is at
least 2, the top contact's at rest: tau = gamma / alpha. Without gravity omega is the kick's
bound (``omega_max``): tau = (gamma / alpha) max(1, (2 / omega)^2), and a run of lower energy
gets a less cautious bound. This assumes, as the bound does, that h_c(mu) falls with mu, and
also that mu h_c(mu) does not.

The conservative law stays its own (``hertz``): a column with gamma = 0 never reaches this one.
"""

import numpy as np

from granular_column.solvers.laws import register_law
from granular_column.solvers.laws.hertz import HertzLaw, contact_difference, power_derivatives, scale
from granular_column.solvers.laws.stepping import COMPUTE_BOUND, make_kernels


def contact_three_halves(law, i, upper, lower, v_upper, v_lower):
    """G_i at alpha = 3/2; ``law`` is (s, sp, eps, alpha, rate)."""
    s, sp, eps, _, rate = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    f = max(d * np.sqrt(d) + rate * (v_upper - v_lower), 0.0)
    return (f if d > 0.0 else 0.0) - sp[i]


def contact_pow(law, i, upper, lower, v_upper, v_lower):
    """G_i at any alpha; ``law`` is (s, sp, eps, alpha, rate)."""
    s, sp, eps, alpha, rate = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    f = max(d**alpha + rate * (v_upper - v_lower), 0.0)
    return (f if d > 0.0 else 0.0) - sp[i]


THREE_HALVES = make_kernels(
    "hertz_dashpot_three_halves", contact_three_halves, scale, **COMPUTE_BOUND, velocity=True
)
POW = make_kernels("hertz_dashpot_pow", contact_pow, scale, **COMPUTE_BOUND, velocity=True)


@register_law
class HertzDashpotLaw(HertzLaw):
    """The dashpot column's contact forces: the elastic law's arguments plus rate = gamma eps
    (``column.damping`` is gamma); ``damping`` is the steppers' equivalent tau (module
    docstring)."""

    name = "hertz_dashpot"
    linear = False

    def __init__(self, column):
        super().__init__(column)
        self.kernels = THREE_HALVES if column.three_halves else POW
        self._rate = column.damping * column.epsilon
        self.damping = equivalent_tau(column)

    def arguments(self, m):
        return (self._s[:m], self._sp[:m], self.column.epsilon, self.column.alpha, self._rate)

    def derivatives(self, w, v):
        """[x, x', ..., x^(5)] by the chain rule: f = F + gamma x' with F = d^alpha, so
        f^(k) = F^(k) + gamma x^(k+1), and x^(k+1) is known from the acceleration one order
        lower. A contact that is open, just touching or clamped (f = 0) contributes no
        derivatives (Gear starts one-sided there, as for the elastic law)."""
        col = self.column
        alpha, eps, g = col.alpha, col.epsilon, col.damping
        m = len(w)
        d = col.static_overlap[:m] + col.overlap_change(w)
        x1 = col.overlap_change(v)
        pushing = (d > 0) & (np.maximum(d, 0.0) ** alpha + g * x1 > 0)
        p1, p2, p3 = (np.where(pushing, p, 0.0) for p in power_derivatives(d, alpha, 3))
        rate = np.where(pushing, g, 0.0)
        a = np.empty(m)
        self.acceleration(w, a, v)
        x2 = col.overlap_change(a)
        f1 = p1 * x1  # divided as the elastic law divides: at gamma = 0 the same start, bit for bit
        a1 = contact_difference(f1 + rate * x2) / (alpha * eps)
        x3 = col.overlap_change(a1)
        f2 = p2 * x1**2 + p1 * x2
        a2 = contact_difference(f2 + rate * x3) / (alpha * eps)
        x4 = col.overlap_change(a2)
        f3 = p3 * x1**3 + 3 * p2 * x1 * x2 + p1 * x3
        a3 = contact_difference(f3 + rate * x4) / (alpha * eps)
        return [w, v, a, a1, a2, a3], 1


def equivalent_tau(column) -> float:
    """The tau of the steppers' damped bound for a dashpot of gamma = ``column.damping``
    (module docstring): gamma / alpha, without gravity times max(1, (2 / omega_max)^2)."""
    tau = column.damping / column.alpha
    return tau if column.gravity or not tau else tau * max(1.0, (2.0 / column.omega_max) ** 2)
