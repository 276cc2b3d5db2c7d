"""Impulse waves in a vertical column of heavy grains (Phys. Rev. E 66, 011307, 2002)."""

from granular_column.model import Column
from granular_column.solvers import METHODS, SimulationResult, UnstableIntegrationError, simulate, stable_dt

__all__ = ["Column", "METHODS", "SimulationResult", "UnstableIntegrationError", "simulate", "stable_dt"]
