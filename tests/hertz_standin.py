"""THROWAWAY stand-in of the nonlinear Hertz column (until hertz-lib's HertzColumn lands):
pure numpy force, scipy's solve_ivp, tiny N only. Remove once the real one is merged."""

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
from scipy.integrate import solve_ivp


@dataclass(frozen=True)
class StandInHertz:
    alpha: float
    n_grains: int
    epsilon: float


def accel(column, w):
    a, eps = column.alpha, column.epsilon
    n = np.arange(1, len(w) + 1, dtype=float)
    stretch = w.copy()
    stretch[:-1] -= w[1:]
    d = np.maximum(n ** (1 / a) + eps * stretch, 0.0) ** a
    above = np.concatenate([[0.0], d[:-1]])
    return (above - d + 1.0) / (a * eps)


def simulate(column, times, method="dop853", w0=None, v0=None, rtol=1e-10, atol=1e-12, **_):
    n = column.n_grains
    w0 = np.zeros(n) if w0 is None else w0
    v0 = np.eye(n)[0] if v0 is None else v0

    def rhs(_, y):
        return np.concatenate([y[n:], accel(column, y[:n])])

    times = np.asarray(times, dtype=float)
    sol = solve_ivp(rhs, (0, times[-1]), np.concatenate([w0, v0]), "DOP853", t_eval=times, rtol=rtol, atol=atol)
    return SimpleNamespace(times=times, w=sol.y[:n].T, v=sol.y[n:].T)
