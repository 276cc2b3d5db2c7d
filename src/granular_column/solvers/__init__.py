"""Solvers for the linearized and the nonlinear (Hertz) column: :func:`simulate` (the fields at
given times) and :func:`observe` (one run, measured by observers while it goes)."""

from granular_column.errors import MovingWindowError, UnstableIntegrationError
from granular_column.solvers import exact, gear, ivp, steppers  # noqa: F401  (registers the methods)
from granular_column.solvers.base import METHODS, SimulationResult, Solver, get_method
from granular_column.solvers.run import ObservedRun, observe, simulate, stable_dt

__all__ = [
    "METHODS",
    "MovingWindowError",
    "ObservedRun",
    "SimulationResult",
    "Solver",
    "UnstableIntegrationError",
    "get_method",
    "observe",
    "simulate",
    "stable_dt",
]
