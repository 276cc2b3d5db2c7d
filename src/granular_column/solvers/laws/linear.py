"""The linear law of :class:`~granular_column.models.column.Column`: w'' = -A w.

Contact i (below grain i; the last one is the wall) is a spring of stiffness k_i =
``column.springs[i]``: g_i = k_i (w_i - w_{i+1}), w_m = 0, and the force per unit mass on
grain i is g_{i-1} - g_i, which is -A w. It is the law the exact methods propagate.
"""

import numpy as np

from granular_column.solvers.laws import register_law
from granular_column.solvers.laws.base import ForceLaw
from granular_column.solvers.laws.stepping import make_kernels


def contact(law, i, upper, lower):
    """The spring force k_i (w_i - w_{i+1}); ``law`` is (k,)."""
    return law[0][i] * (upper - lower)


def scale(law, x):
    """Unit mass: the force is the acceleration."""
    return x


KERNELS = make_kernels("linear", contact, scale)


@register_law
class LinearLaw(ForceLaw):
    """w'' = -A w with springs ``column.springs``; the energy is ``column.energy``."""

    name = "linear"
    linear = True
    kernels = KERNELS

    def arguments(self, m):
        return (self.column.springs[:m],)

    def energy(self, w, v):
        return float(self.column.energy(w, v))

    def derivatives(self, w, v):
        """[x, x', ..., x^(5)] from the equations of motion, x^(j+2) = -A x^(j); and the
        number of force evaluations they took."""
        out = [w, v]
        for _ in range(4):
            a = np.empty_like(w)
            self.acceleration(out[-2], a)
            out.append(a)
        return out, 4
