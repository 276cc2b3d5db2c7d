"""Fixed-step explicit methods: velocity Verlet, a 4th-order symplectic splitting, RK4, Gear.

Each method's stability interval (the largest omega*dt that stays bounded) follows from
its one-step matrix on a single oscillator of unit frequency, ``step_matrix(h)``,
h = omega*dt: the first h at which that matrix's spectral radius exceeds one.
"""

from functools import cache
from typing import ClassVar

import numpy as np
from scipy.optimize import brentq

from granular_column.solvers import kernels
from granular_column.solvers.base import Solver, _pad, register

# Blanes & Moan, J. Comput. Appl. Math. 142, 313 (2002), Table 3, SRKN_6^b (order 4):
# kick b1, drift a1, kick b2, drift a2, kick b3, drift a3, kick b4, then the mirror image.
_A1, _A2 = 0.245298957184271, 0.604872665711080
_B1, _B2, _B3 = 0.0829844064174052, 0.396309801498368, -0.0390563049223486
_A3 = 0.5 - (_A1 + _A2)
_B4 = 1 - 2 * (_B1 + _B2 + _B3)
SRKN6B_KICKS = np.array([_B1, _B2, _B3, _B4, _B3, _B2, _B1])
SRKN6B_DRIFTS = np.array([_A1, _A2, _A3, _A3, _A2, _A1])

# Gear corrector for second-order equations (Gear 1966; Allen & Tildesley, Computer
# Simulation of Liquids, app. E): c0 = 3/20 for position-only forces, 3/16 otherwise.
GEAR_CORRECTORS = {
    "3/20": np.array([3 / 20, 251 / 360, 1, 11 / 18, 1 / 6, 1 / 60]),
    "3/16": np.array([3 / 16, 251 / 360, 1, 11 / 18, 1 / 6, 1 / 60]),
}


class Stepper(Solver):
    """A fixed-step method: ``dt`` is shortened to fit each output interval exactly."""

    explicit: ClassVar[bool] = True
    matvecs_per_step: ClassVar[int] = 1
    order: ClassVar[int]
    defaults: ClassVar[dict] = {"dt": 0.01, "max_energy_growth": 0.05}

    def check_options(self):
        dt = self.options["dt"]
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0, got dt={dt!r}")
        growth = self.options["max_energy_growth"]
        if not growth > 0:
            raise ValueError(f"max_energy_growth must be > 0, got max_energy_growth={growth!r}")
        self.work.update(steps=0, grain_steps=0)

    def advance(self, state, span):
        n_steps = int(np.ceil(span / self.options["dt"] * (1 - 1e-12)))
        dt = span / n_steps
        m = self.fields(state)[0].shape[-1]
        diag, off = self.blocks(m)
        state = self.step(state, diag, off, dt, n_steps)
        self.work["steps"] += n_steps
        self.work["grain_steps"] += m * n_steps
        self.count(m, n_steps * self.matvecs_per_step)
        return state

    @classmethod
    def stability_interval(cls, **options) -> float:
        return _stability_interval(cls, tuple(sorted((k, v) for k, v in options.items() if k in cls.shape_options)))

    shape_options: ClassVar[tuple] = ()

    @classmethod
    def spectral_radius(cls, h, **options):
        return float(np.max(np.abs(np.linalg.eigvals(cls.step_matrix(h, **options)))))


@cache
def _stability_interval(cls, options, growth=1e-12):
    """First h = omega*dt where the one-step spectral radius exceeds 1 + growth."""
    options = dict(options)
    grid = np.linspace(1e-3, 4.0, 4000)
    unstable = [h for h in grid if cls.spectral_radius(h, **options) > 1 + growth]
    if not unstable:
        return float(grid[-1])
    hi = unstable[0]
    lo = grid[max(0, np.searchsorted(grid, hi) - 1)]
    return brentq(lambda h: cls.spectral_radius(h, **options) - 1 - growth, lo, hi, xtol=1e-12)


class _KickDrift(Stepper):
    """State (w, v, -A w): the force is carried over so each step costs its kicks less one."""

    def start(self, w, v):
        a = np.empty_like(w)
        kernels.accel(w, *self.blocks(len(w)), a)
        self.count(len(w), 1)
        return w.copy(), v.copy(), a

    def fields(self, state):
        return state[0], state[1]

    def resize(self, state, m):
        w, v, a = (_pad(x, m) for x in state)
        if m > len(state[0]):  # new grains at rest carry no force, but the old last grain
            kernels.accel(w, *self.blocks(m), a)  # now has a neighbour instead of the wall
        return w, v, a


@register
class Verlet(_KickDrift):
    """Velocity Verlet: second order, symplectic, stable for omega_max*dt < 2."""

    name = "verlet"
    order = 2

    def step(self, state, diag, off, dt, n_steps):
        kernels.verlet(*state, diag, off, dt, n_steps)
        return state

    @staticmethod
    def step_matrix(h):
        return _splitting_matrix(h, np.array([0.5, 0.5]), np.array([1.0]))


@register
class RKN4(_KickDrift):
    """Blanes & Moan (2002) SRKN_6^b: fourth order, symplectic, six forces per step."""

    name = "rkn4"
    order = 4
    matvecs_per_step = len(SRKN6B_DRIFTS)

    def step(self, state, diag, off, dt, n_steps):
        kernels.splitting(*state, diag, off, dt, n_steps, SRKN6B_KICKS, SRKN6B_DRIFTS)
        return state

    @staticmethod
    def step_matrix(h):
        return _splitting_matrix(h, SRKN6B_KICKS, SRKN6B_DRIFTS)


def _splitting_matrix(h, kicks, drifts):
    """One step of kick(k0) drift(d0) kick(k1) ... on (w, v) for w'' = -w, h = dt."""
    matrix = np.eye(2)
    for i, kick in enumerate(kicks):
        matrix = np.array([[1, 0], [-kick * h, 1]]) @ matrix
        if i < len(drifts):
            matrix = np.array([[1, drifts[i] * h], [0, 1]]) @ matrix
    return matrix


@register
class RK4(Stepper):
    """Classical Runge-Kutta: fourth order, not symplectic, stable for omega_max*dt < 2.83."""

    name = "rk4"
    order = 4
    matvecs_per_step = 4

    def step(self, state, diag, off, dt, n_steps):
        kernels.rk4(*state, diag, off, dt, n_steps)
        return state

    @staticmethod
    def step_matrix(h):
        z = np.array([[0, 1], [-1, 0]]) * h
        return sum(np.linalg.matrix_power(z, k) / np.prod(np.arange(1, k + 1)) for k in range(5))


@register
class Gear5(Stepper):
    """The paper's integrator: Gear's order-five predictor-corrector for x'' = f(x).

    The state is the six scaled derivatives dt^k x^(k)/k!. They start from the equations
    of motion (x'' = -A x, x''' = -A v, x'''' = A^2 x, x''''' = A^2 v); starting them from
    zeros would drop the global error to second order.
    """

    name = "gear5"
    order = 5
    defaults = {**Stepper.defaults, "corrector": "3/16"}
    shape_options = ("corrector",)

    def check_options(self):
        super().check_options()
        if self.options["corrector"] not in GEAR_CORRECTORS:
            raise ValueError(
                f"corrector must be one of {sorted(GEAR_CORRECTORS)}, "
                f"got corrector={self.options['corrector']!r}"
            )

    def start(self, w, v):
        diag, off = self.blocks(len(w))
        derivatives = [w, v]
        for _ in range(4):  # x^(k+2) = -A x^(k)
            a = np.empty_like(w)
            kernels.accel(derivatives[-2], diag, off, a)
            derivatives.append(a)
        self.count(len(w), 4)
        dt = self.options["dt"]
        factorials = np.cumprod([1, 1, 2, 3, 4, 5])
        return np.array(derivatives) * (dt ** np.arange(6) / factorials)[:, None], dt

    def fields(self, state):
        r, dt = state
        return r[0], r[1] / dt

    def resize(self, state, m):
        return _pad(state[0], m), state[1]

    def copy(self, state):
        return state[0].copy(), state[1]

    def step(self, state, diag, off, dt, n_steps):
        r, dt_r = state
        if dt != dt_r:  # rescale the scaled derivatives to the new step
            r = r * ((dt / dt_r) ** np.arange(6))[:, None]
        kernels.gear5(r, diag, off, dt, n_steps, GEAR_CORRECTORS[self.options["corrector"]])
        return r, dt

    @staticmethod
    def step_matrix(h, corrector="3/16"):
        pascal = np.array([[np.prod(range(j - i + 1, j + 1)) / np.prod(range(1, i + 1)) if j >= i else 0
                            for j in range(6)] for i in range(6)], dtype=float)
        # mismatch = (h^2/2)(-r0) - r2 on the predicted values
        mismatch = np.zeros(6)
        mismatch[0], mismatch[2] = -0.5 * h * h, -1.0
        return (np.eye(6) + np.outer(GEAR_CORRECTORS[corrector], mismatch)) @ pascal
