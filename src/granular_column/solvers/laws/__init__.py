"""Force laws: what a column gives the solvers, so that one driver serves every column.

A column names its law in its class attribute ``force_law``; :func:`force_law` returns the
registered law (:data:`LAWS`) bound to the column. A law evaluates the acceleration, runs the
steppers' kernels on the top ``m`` grains (wall below grain m), gives the energy the driver
checks and Gear's starting derivatives. The steppers only call these;
:class:`ColumnModel` lists everything else the solvers use from a column.

- ``linear`` (:mod:`.linear`, :class:`~granular_column.models.column.Column`): w'' = -A w;
- ``hertz`` (:mod:`.hertz`, :class:`~granular_column.models.hertz.HertzColumn`): the
  nonlinear contact forces. It refuses the exact methods, which propagate w'' = -A w;
- ``hertz_damped`` (:mod:`.hertz_damped`, ``HertzColumn(..., damping=tau)`` with tau > 0): the
  same contacts with viscoelastic losses, a force that depends on the velocities too;
- ``hertz_dashpot`` (:mod:`.hertz_dashpot`, ``DashpotColumn(..., damping=gamma)`` of
  :mod:`granular_column.models.dashpot` with gamma > 0): the same contacts with a dashpot on
  the relative velocity.

Adding a law is one module in this package that defines

1. its per-contact force ``contact(law, i, upper, lower)`` (or, depending on the velocities
   too, ``contact(law, i, upper, lower, v_upper, v_lower)``) and its factor ``scale(law, x)``:
   plain Python functions that numba compiles (see :mod:`.stepping` for what they mean);
2. its kernels, ``make_kernels("<name>", contact, scale)`` from :mod:`.stepping` (with
   ``velocity=True`` for the second form), at import (compiled at their first call, then
   loaded from numba's on-disk cache);
3. a subclass of :class:`.base.ForceLaw` decorated with :func:`register_law`: ``name``
   (the columns' ``force_law``), ``linear``, ``kernels``, ``arguments(m)``, ``energy(w, v)``
   and ``derivatives(w, v)`` (and ``damping``, for a velocity-dependent law; and
   ``window_energy(w, v, lo)``, a pass over a moving window's own contacts, where the default
   rebuilds the whole column: tests/test_plugin_law.py adds such a law from outside);

and its name in the import at the end of this file, which registers it and puts it into the
import closure that :mod:`granular_column.pipeline.provenance` hashes (it reads import
statements: a module found at run time would be invisible to it).
"""

from typing import Protocol

import numpy as np

from granular_column.errors import ConfigError
from granular_column.solvers.laws.base import ForceLaw


class ColumnModel(Protocol):
    """What the solvers use from a column (besides what its own law reads from it). A column
    whose ``front_reach`` reads a travel table may also give it, ``travel_table(energy)``
    (:mod:`granular_column.models.travel`): the moving window's cut rule then reads it in
    numba (:mod:`granular_column.solvers.window.cone_tables`)."""

    n_grains: int
    force_law: str  # a key of LAWS (a class attribute, or a property that picks one per column)

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(w0, v0) when simulate() is given none."""

    def omega_bound(self, energy: float) -> float:
        """An upper bound on the (linearised) mode frequencies of every state of this energy."""

    def front_reach(self, z, t, energy: float):
        """Depth that a wave starting at depth ``z`` can reach after time ``t`` at this energy
        (the active window)."""


class LinearColumnModel(ColumnModel, Protocol):
    """What the exact methods (``linear_only``: solvers.exact, its moving window) use besides:
    the matrix A of w'' = -A w and the paper's front, at any energy."""

    alpha: float
    gamma: float
    springs: np.ndarray  # stiffness of the contact below each grain (the last is the wall)

    def tridiagonal(self, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Diagonal and off-diagonal of A for the top ``n`` grains."""

    def front_reach(self, z, t, energy: float | None = None):
        """As ColumnModel.front_reach; a linear wave's speed does not depend on the energy."""


LAWS: dict[str, type[ForceLaw]] = {}


def register_law(cls):
    """Class decorator: make a force law available to columns whose ``force_law`` is ``cls.name``."""
    LAWS[cls.name] = cls
    return cls


def force_law(column: ColumnModel) -> ForceLaw:
    """The law of ``column`` (its ``force_law`` attribute), bound to it."""
    name = getattr(column, "force_law", None)
    if name not in LAWS:
        raise ConfigError(
            f"{type(column).__name__} has force_law={name!r}, which is not a registered force law; "
            f"registered laws: {sorted(LAWS)}"
        )
    return LAWS[name](column)


# importing the law modules registers their laws
from granular_column.solvers.laws import hertz, hertz_damped, hertz_dashpot, linear  # noqa: E402, F401
