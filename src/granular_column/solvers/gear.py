"""Gear's predictor-corrector (``gear5``), the paper's integrator: a stepper (:mod:`.steppers`:
its stability, order and damping there) on the Nordsieck vector of six scaled derivatives."""

import numpy as np

from granular_column.solvers import dense
from granular_column.solvers.base import pad_fields, register
from granular_column.solvers.steppers import Stepper

# Gear corrector for second-order equations (Gear 1966; Allen & Tildesley, Computer
# Simulation of Liquids, app. E): c0 = 3/20 for position-only forces, 3/16 otherwise.
GEAR_CORRECTORS = {
    "3/20": np.array([3 / 20, 251 / 360, 1, 11 / 18, 1 / 6, 1 / 60]),
    "3/16": np.array([3 / 16, 251 / 360, 1, 11 / 18, 1 / 6, 1 / 60]),
}


@register
class Gear5(Stepper):
    """The paper's integrator: Gear's predictor-corrector on six scaled derivatives for x'' = f(x).

    Measured global order: 5 with corrector 3/16, 6 with 3/20 (the coefficient Gear derived
    for forces that depend on positions only), both started from exact derivatives. They come
    from the equations of motion (x'' = -A x, x''' = -A v, x'''' = A^2 x, x''''' = A^2 v;
    for a nonlinear column by the chain rule, see ``laws.hertz.HertzLaw.derivatives``);
    starting them from zeros would drop the global error to second order. Not symplectic:
    the energy drifts (down with 3/16, up with 3/20). Stability: see the module docstring.
    """

    name = "gear5"
    defaults = {**Stepper.defaults, "corrector": "3/16"}
    shape_options = ("corrector",)

    def check_options(self):
        super().check_options()
        if self.options["corrector"] not in GEAR_CORRECTORS:
            raise ValueError(
                f"corrector must be one of {sorted(GEAR_CORRECTORS)}, "
                f"got corrector={self.options['corrector']!r}"
            )

    own_extension = True  # its Nordsieck vector's Taylor polynomial (dense.nordsieck)

    def grid_start(self, w, v):
        derivatives, forces = self.law.derivatives(w, v)
        self.count(len(w), forces)
        dt = self.options["dt"]
        factorials = np.cumprod([1, 1, 2, 3, 4, 5])
        return np.array(derivatives) * (dt ** np.arange(6) / factorials)[:, None], dt

    def grid_fields(self, grid):
        r, dt = grid
        return r[0], r[1] / dt

    def grid_resize(self, grid, m):
        return pad_fields(grid[0], m), grid[1]

    def grid_copy(self, grid):
        return grid[0].copy(), grid[1]

    def grid_drop(self, grid, k):
        return grid[0][:, k:].copy(), grid[1]

    def interpolate(self, state, back):
        r, dt = state.grid
        return dense.nordsieck(r, dt, back)

    def step(self, state, dt, n_steps, law):
        r, dt_r = state
        if dt != dt_r:  # rescale the scaled derivatives to the new step
            r = r * ((dt / dt_r) ** np.arange(6))[:, None]
        law.gear5(r, dt, n_steps, GEAR_CORRECTORS[self.options["corrector"]])
        return (r, dt), n_steps

    @staticmethod
    def step_matrix(h, corrector="3/16", damping=0.0):
        pascal = np.array(
            [
                [
                    np.prod(range(j - i + 1, j + 1)) / np.prod(range(1, i + 1)) if j >= i else 0
                    for j in range(6)
                ]
                for i in range(6)
            ],
            dtype=float,
        )
        # mismatch = (h^2/2)(-r0) - r2 on the predicted values; damped: (h^2/2)(-r0 - mu r1/h) - r2
        if damping or np.ndim(h):  # h may be an array: a stack of matrices
            h = np.asarray(h, dtype=float)
            mismatch = np.zeros(h.shape + (6,))
            mismatch[..., 0], mismatch[..., 1], mismatch[..., 2] = -0.5 * h * h, -0.5 * h * damping, -1.0
            correct = np.eye(6) + GEAR_CORRECTORS[corrector][:, None] * mismatch[..., None, :]
            return correct @ pascal
        mismatch = np.zeros(6)
        mismatch[0], mismatch[2] = -0.5 * h * h, -1.0
        return (np.eye(6) + np.outer(GEAR_CORRECTORS[corrector], mismatch)) @ pascal
