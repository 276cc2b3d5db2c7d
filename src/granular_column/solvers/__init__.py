"""Solvers for the linearized and the nonlinear (Hertz) column: one entry point, :func:`simulate`."""

from granular_column.solvers import exact, ivp, steppers  # noqa: F401  (registers the methods)
from granular_column.solvers.base import (
    METHODS,
    SimulationResult,
    Solver,
    UnstableIntegrationError,
    get_method,
    simulate,
    stable_dt,
)
from granular_column.solvers.moving import MovingWindowError

__all__ = [
    "METHODS",
    "MovingWindowError",
    "SimulationResult",
    "Solver",
    "UnstableIntegrationError",
    "get_method",
    "simulate",
    "stable_dt",
]
