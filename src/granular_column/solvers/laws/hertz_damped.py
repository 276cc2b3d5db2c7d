"""The damped nonlinear law of ``HertzColumn(..., damping=tau)``: Hertz contacts with
viscoelastic losses (Kuwabara and Kono; :mod:`granular_column.models.hertz`).

Contact i has the force, in units of m g, with d_i = [s_i + x_i]_+ and x_i' = eps (v_i - v_{i+1})
(v_m = 0: the wall does not move),

    f_i = [d_i^alpha + tau alpha d_i^(alpha-1) x_i']_+ = d_i^(alpha-1) [d_i + rate (v_i - v_{i+1})]_+,

rate = tau alpha eps (the second form: d^(alpha-1) >= 0 factors out of the clamp, one power
per contact). As in :mod:`.hertz` the static load sp_i is subtracted, G_i = f_i - sp_i, and sp
is evaluated by the same expression at rest (:func:`static_force`), so a grain at rest feels
exactly zero force. At alpha = 3/2 d^(alpha-1) is sqrt(d) and the loops vectorise. The
kernels are :func:`.stepping.make_kernels`'s velocity form (which velocity each stepper uses:
its docstring); ``scale`` and the energy are the elastic law's (the energy now only falls).

The conservative law stays its own (``hertz``): a column with tau = 0 never reaches this one.
"""

import numpy as np
from numba import njit

from granular_column.solvers.laws import register_law
from granular_column.solvers.laws.hertz import HertzLaw, contact_difference, power_derivatives, scale
from granular_column.solvers.laws.stepping import COMPUTE_BOUND, make_kernels


def contact_three_halves(law, i, upper, lower, v_upper, v_lower):
    """G_i at alpha = 3/2; ``law`` is (s, sp, eps, alpha, rate)."""
    s, sp, eps, _, rate = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    return np.sqrt(d) * max(d + rate * (v_upper - v_lower), 0.0) - sp[i]


def contact_pow(law, i, upper, lower, v_upper, v_lower):
    """G_i at any alpha; ``law`` is (s, sp, eps, alpha, rate)."""
    s, sp, eps, alpha, rate = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    return d ** (alpha - 1.0) * max(d + rate * (v_upper - v_lower), 0.0) - sp[i]


THREE_HALVES = make_kernels(
    "hertz_damped_three_halves", contact_three_halves, scale, **COMPUTE_BOUND, velocity=True
)
POW = make_kernels("hertz_damped_pow", contact_pow, scale, **COMPUTE_BOUND, velocity=True)


@njit(cache=True, nogil=True)
def static_force(s, alpha, three_halves):
    """f at rest, s^(alpha-1) s (s >= 0), evaluated exactly as the contacts evaluate it."""
    out = np.empty_like(s)
    for i in range(s.shape[0]):
        out[i] = np.sqrt(s[i]) * s[i] if three_halves else s[i] ** (alpha - 1.0) * s[i]
    return out


@register_law
class HertzDampedLaw(HertzLaw):
    """The damped column's contact forces: the elastic law's arguments plus rate = tau alpha eps
    (``column.damping`` is tau)."""

    name = "hertz_damped"
    linear = False

    def __init__(self, column):
        super().__init__(column)
        self.kernels = THREE_HALVES if column.three_halves else POW
        self._sp = static_force(self._s, column.alpha, column.three_halves)
        self.damping = column.damping
        self._rate = column.damping * column.alpha * column.epsilon

    def arguments(self, m):
        return (self._s[:m], self._sp[:m], self.column.epsilon, self.column.alpha, self._rate)

    def derivatives(self, w, v):
        """[x, x', ..., x^(5)] by the chain rule: f = F + tau dF/dt with F = d^alpha, so
        f^(k) = F^(k) + tau F^(k+1), and F^(k+1) needs x^(k+1), known from the acceleration
        one order lower. A contact that is open, just touching or clamped (f = 0) contributes
        no derivatives (Gear starts one-sided there, as for the elastic law)."""
        col = self.column
        alpha, eps, tau = col.alpha, col.epsilon, col.damping
        m = len(w)
        d = col.static_overlap[:m] + col.overlap_change(w)
        x1 = col.overlap_change(v)
        pushing = d + tau * alpha * x1 > 0  # d^(alpha-1) (d + tau alpha x') > 0: not clamped
        p1, p2, p3, p4 = (np.where(pushing, p, 0.0) for p in power_derivatives(d, alpha, 4))
        a = np.empty(m)
        self.acceleration(w, a, v)
        x2 = col.overlap_change(a)
        c = 1.0 / (alpha * eps)
        # F^(1), F^(2) and the acceleration's derivatives, each from the one before
        f1 = p1 * x1
        f2 = p2 * x1**2 + p1 * x2
        a1 = contact_difference(f1 + tau * f2) * c
        x3 = col.overlap_change(a1)
        f3 = p3 * x1**3 + 3 * p2 * x1 * x2 + p1 * x3
        a2 = contact_difference(f2 + tau * f3) * c
        x4 = col.overlap_change(a2)
        f4 = p4 * x1**4 + 6 * p3 * x1**2 * x2 + p2 * (3 * x2**2 + 4 * x1 * x3) + p1 * x4
        a3 = contact_difference(f3 + tau * f4) * c
        return [w, v, a, a1, a2, a3], 1
