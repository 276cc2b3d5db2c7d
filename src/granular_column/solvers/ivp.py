"""scipy's DOP853, the general-purpose baseline."""

from typing import ClassVar

import numpy as np
from scipy.integrate import solve_ivp

from granular_column.errors import IntegrationFailedError
from granular_column.solvers.base import Solver, is_number, register


@register
class DOP853(Solver):
    """``scipy.integrate.solve_ivp(method="DOP853")`` on (w, v), restarted each interval."""

    name = "dop853"
    defaults: ClassVar[dict] = {"rtol": 1e-8, "atol": 1e-12}

    def check_options(self):
        for key in ("rtol", "atol"):
            value = self.options[key]
            if not (is_number(value) and np.isfinite(value) and value > 0):
                raise ValueError(f"{key} must be a finite number > 0, got {key}={self.options[key]!r}")
        self.work.update(rhs_evaluations=0)

    def advance(self, state, span, law=None):
        w, v = state
        m = len(w)
        force = np.empty(m)
        law = self.law if law is None else law

        def rhs(_t, y):
            law.acceleration(np.ascontiguousarray(y[:m]), force, np.ascontiguousarray(y[m:]))
            return np.concatenate([y[m:], force])

        sol = solve_ivp(
            rhs,
            (0.0, span),
            np.concatenate([w, v]),
            method="DOP853",
            rtol=self.options["rtol"],
            atol=self.options["atol"],
            t_eval=[span],
        )
        if not sol.success:
            raise IntegrationFailedError(f"dop853 failed: {sol.message}")
        self.work["rhs_evaluations"] += sol.nfev
        self.count(m, sol.nfev)
        return sol.y[:m, -1], sol.y[m:, -1]
