"""The nonlinear law of :class:`~granular_column.models.hertz.HertzColumn`: Hertz contacts.

Contact i (below grain i) has static overlap ``s[i]`` and static force ``sp[i]`` = s^alpha;
it moves by x_i = eps (w_i - w_{i+1}) (w_m = 0). The static load is subtracted before
anything is summed:

    G_i = [s_i + x_i]_+^alpha - s_i^alpha,      a_i = c (G_{i-1} - G_i),   G_{-1} = 0,

with c = 1 / (alpha eps) (``scale``). The gravity term and the static forces cancel exactly
(s_{i-1}^alpha - s_i^alpha + 1 = 0), so nothing of size n enters the sum: a small
perturbation is not lost in the cancellation of O(n) forces. ``sp`` comes from
:func:`static_force`, which evaluates s^alpha exactly as the sweeps do, so a grain at rest
feels exactly zero force (the active window relies on that).

At alpha = 3/2 (``three_halves``) d^alpha is d sqrt(d): no pow, and the loops vectorise
(AVX2 sqrt). G = d sqrt(d) - s sqrt(s) loses digits like s / x for x << s (1e-11 relative at
x = 1e-4, s = 10: far below what the tests resolve). The cancellation-free quotient
x (d^2 + d s + s^2) / (d sqrt(d) + s sqrt(s)) was measured 4x slower (its division and the
branch for open contacts kept the loop scalar). Other alpha use pow (scalar, ~20x slower).
Each has its own contact function and kernels: a loop-invariant branch inside one loop
stops vectorisation. No fastmath: results are reproducible bit for bit.

The law refuses the exact methods, which propagate w'' = -A w.
"""

import numpy as np
from numba import njit

from granular_column.models.bregman import bregman_series
from granular_column.solvers.laws import register_law
from granular_column.solvers.laws.base import ForceLaw
from granular_column.solvers.laws.stepping import COMPUTE_BOUND, make_kernels


def contact_three_halves(law, i, upper, lower):
    """G_i at alpha = 3/2; ``law`` is (s, sp, eps, alpha)."""
    s, sp, eps, _ = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    return d * np.sqrt(d) - sp[i]


def contact_pow(law, i, upper, lower):
    """G_i at any alpha; ``law`` is (s, sp, eps, alpha)."""
    s, sp, eps, alpha = law
    return max(s[i] + eps * (upper - lower), 0.0) ** alpha - sp[i]


def scale(law, x):
    """x / (alpha eps): c at x = 1, a kick's factor at x = its size."""
    return x / (law[3] * law[2])


THREE_HALVES = make_kernels("hertz_three_halves", contact_three_halves, scale, **COMPUTE_BOUND)
POW = make_kernels("hertz_pow", contact_pow, scale, **COMPUTE_BOUND)


@njit(cache=True, nogil=True)
def static_force(s, alpha, three_halves):
    """s^alpha, evaluated exactly as the sweeps evaluate a closed contact (so that
    G = 0 exactly at rest)."""
    out = np.empty_like(s)
    for i in range(s.shape[0]):
        out[i] = s[i] * np.sqrt(s[i]) if three_halves else s[i] ** alpha
    return out


@njit(cache=True, nogil=True)
def energy(w, v, s, sp, eps, alpha, three_halves, series):
    """The conserved energy (granular_column.models.hertz), as HertzColumn.energy computes it:
    sum v^2/2 + sum_n B(s_n + x_n, s_n) / (alpha eps^2), B from its Taylor ``series`` in
    r = x/s (coefficients of r^2, r^3, ...) where |r| < 0.05, or at alpha = 3/2 from a
    factored closed form (a different formula from HertzColumn.energy's, so that the two check
    each other). One pass, for the driver's check after every output."""
    n = w.shape[0]
    p = alpha + 1.0
    kinetic = 0.0
    potential = 0.0
    for i in range(n):
        kinetic += v[i] * v[i]
        x = eps * (w[i] - (w[i + 1] if i + 1 < n else 0.0))
        if x == 0.0:  # at rest (most of the column ahead of the wave)
            continue
        if s[i] > 0.0:
            r = x / s[i]
            if three_halves and r > -1.0:
                # q = sqrt(1 + r): q^5 - 1 - (5/2) r = (q - 1)^2 (q^3 + 2 q^2 + 3 q + 3/2) and
                # q - 1 = r / (q + 1): no cancellation at any r, no series
                q = np.sqrt(1.0 + r)
                u = r / (q + 1.0)
                b = u * u * (((q + 2.0) * q + 3.0) * q + 1.5) / 2.5
            elif abs(r) < 0.05:
                b = 0.0
                for k in range(series.shape[0] - 1, -1, -1):
                    b = b * r + series[k]
                b *= r * r
            else:
                q = max(1.0 + r, 0.0)
                b = ((q * q * np.sqrt(q) if three_halves else q**p) - 1.0) / p - r
            potential += sp[i] * s[i] * b
        elif x > 0.0:
            potential += (x * x * np.sqrt(x) if three_halves else x**p) / p
    return 0.5 * kinetic + potential / (alpha * eps * eps)


@register_law
class HertzLaw(ForceLaw):
    """The nonlinear column's contact forces (see :mod:`granular_column.models.hertz`), from its
    ``static_overlap``, ``epsilon``, ``alpha`` and ``three_halves`` (``overlap_change`` for
    Gear's start)."""

    name = "hertz"
    linear = False
    energy_warns = False  # a numba pass

    def __init__(self, column):
        super().__init__(column)
        self.kernels = THREE_HALVES if column.three_halves else POW
        self._s = column.static_overlap
        self._sp = static_force(self._s, column.alpha, column.three_halves)
        self._series = bregman_series(column.alpha)

    def arguments(self, m):
        return (self._s[:m], self._sp[:m], self.column.epsilon, self.column.alpha)

    def energy(self, w, v):
        """HertzColumn.energy of one state (a numba pass: the driver checks it every output)."""
        col = self.column
        m = len(w)
        return energy(w, v, self._s[:m], self._sp[:m], col.epsilon, col.alpha, col.three_halves, self._series)

    def window_energy(self, w, v, lo):
        """The energy of a moving window's grains lo on: the numba pass on its own contacts
        (the dropped contacts have x = 0, which it skips, and v = 0: the same sums, bit for bit)."""
        col, m = self.column, len(w)
        s, sp = self._s[lo : lo + m], self._sp[lo : lo + m]
        return energy(w, v, s, sp, col.epsilon, col.alpha, col.three_halves, self._series)

    def derivatives(self, w, v):
        """[x, x', ..., x^(5)] by the chain rule on F = d^alpha of each closed contact
        (d > 0); an open or just touching contact contributes no derivatives (its force is
        only C^(alpha-1) there, so Gear starts one-sided)."""
        col = self.column
        alpha, eps = col.alpha, col.epsilon
        m = len(w)
        p1, p2, p3 = power_derivatives(col.static_overlap[:m] + col.overlap_change(w), alpha, 3)
        a = np.empty(m)
        self.acceleration(w, a)
        x1, x2 = col.overlap_change(v), col.overlap_change(a)
        f1 = p1 * x1
        a1 = contact_difference(f1) / (alpha * eps)
        f2 = p2 * x1**2 + p1 * x2
        a2 = contact_difference(f2) / (alpha * eps)
        x3 = col.overlap_change(a1)
        f3 = p3 * x1**3 + 3 * p2 * x1 * x2 + p1 * x3
        a3 = contact_difference(f3) / (alpha * eps)
        return [w, v, a, a1, a2, a3], 1


def power_derivatives(d, alpha, orders):
    """The derivatives of F = d^alpha at each overlap d, orders 1 .. ``orders``: alpha
    d^(alpha-1), alpha (alpha-1) d^(alpha-2), ...; zero where the contact is open (d <= 0)."""
    closed = d > 0
    dc = np.where(closed, d, 1.0)
    return [
        np.where(closed, np.prod([alpha - j for j in range(q)]) * dc ** (alpha - q), 0.0)
        for q in range(1, orders + 1)
    ]


def contact_difference(f):
    """f_{n-1} - f_n with f_0 = 0 (nothing above the top grain)."""
    out = -f
    out[1:] += f[:-1]
    return out
