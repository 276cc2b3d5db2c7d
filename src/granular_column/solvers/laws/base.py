"""The base of every force law bound to a column (:class:`ForceLaw`: the steppers' calls, run on
the law's kernels from :func:`.stepping.make_kernels`) and its restriction to a moving window's
grains (:class:`WindowLaw`)."""

from typing import ClassVar

import numpy as np

from granular_column.errors import ConfigError
from granular_column.solvers.laws.stepping import Kernels


class ForceLaw:
    """Base of a force law bound to a column: the steppers' calls, run on its ``kernels``.

    A subclass (one module in :mod:`granular_column.solvers.laws`) sets ``name`` (the
    columns' ``force_law``), ``linear`` (True: w'' = -A w, which the exact methods propagate)
    and ``kernels`` (from :func:`make_kernels`, or chosen per column in ``__init__``), and
    gives ``arguments(m)`` (the kernels' ``law`` tuple for the top m grains), ``energy`` and
    ``derivatives``. A velocity-dependent law also sets ``damping``: the tau of its
    linearised damping, tau times the stiffness matrix (the steppers' stability bound).
    """

    name: ClassVar[str]
    linear: ClassVar[bool]
    kernels: Kernels
    damping: float = 0.0
    lo: int = 0  # the column's grain that is the law's top (a moving window's: WindowLaw)
    # energy() does numpy arithmetic, which warns on overflow (the driver's check quiets it);
    # False for a numba pass, which does not
    energy_warns: ClassVar[bool] = True

    def __init__(self, column):
        self.column = column

    def arguments(self, m: int) -> tuple:
        """The law's arguments of the kernels for the top ``m`` grains (wall below grain m)."""
        raise NotImplementedError

    def energy(self, w, v) -> float:
        """The conserved energy of one state (the driver checks it after every output)."""
        raise NotImplementedError

    def window(self, lo: int) -> "WindowLaw":
        """This law on the grains lo, lo + 1, ... of its column (0-based): what a moving
        window steps, grain lo its top."""
        return WindowLaw(self, lo)

    def window_energy(self, w, v, lo: int) -> float:
        """The energy of the grains lo, lo + 1, ... in state (w, v), the grains above at rest
        beside grain lo (the same displacement: no contact above holds any energy). By default
        :meth:`energy` of the whole column so rebuilt; a law whose energy sums over contacts
        overrides it with a pass over the window's own contacts."""
        return self.energy(np.concatenate([np.full(lo, w[0]), w]), np.concatenate([np.zeros(lo), v]))

    def derivatives(self, w, v):
        """[x, x', ..., x^(5)] from the equations of motion (Gear's start), and the number of
        force evaluations they took."""
        raise NotImplementedError

    def acceleration(self, x, out, v=None):
        """out = x'' at positions ``x`` (and velocities ``v``: a velocity-dependent law needs them)."""
        if v is None:
            if self.damping:
                raise TypeError(f"the {self.name!r} force depends on the velocities: pass v")
            self.kernels.force(x, self.arguments(len(x)), out)
        else:
            self.kernels.force(x, self.arguments(len(x)), out, v)

    def kick_drift(self, w, v, dt, n_steps, kicks, drifts):
        self.kernels.kick_drift(w, v, self.arguments(len(w)), dt, n_steps, kicks, drifts)

    def kick_drift_taps(self, w, v, dt, n_steps, kicks, drifts, taps, tw, tv, ta):
        """:meth:`kick_drift`, recording the grains ``taps`` at each step end (``solvers.taps``);
        ConfigError where the window is one that kick_drift steps by its blocked loop."""
        law = self.arguments(len(w))
        if not self.kernels.kick_drift_taps(w, v, law, dt, n_steps, kicks, drifts, taps, tw, tv, ta):
            raise ConfigError(
                f"sub-samples: the {self.name!r} law steps {len(w)} grains by its blocked kick-drift loop, "
                "which the recording loop (solvers.taps) does not reproduce bit for bit"
            )

    def rk4(self, w, v, dt, n_steps):
        self.kernels.rk4(w, v, self.arguments(len(w)), dt, n_steps)

    def gear5(self, r, dt, n_steps, corrector):
        self.kernels.gear5(r, self.arguments(r.shape[1]), dt, n_steps, corrector)


class WindowLaw(ForceLaw):
    """A force law on the grains lo .. lo + m - 1 of its column (:meth:`ForceLaw.window`): the
    law's arguments (arrays over the contacts, and numbers) from contact lo on. The kernels
    then see grain lo as the top: no contact force above it beyond the static load."""

    linear: ClassVar[bool] = False

    def __init__(self, law, lo):
        super().__init__(law.column)
        self.base, self.lo, self.kernels = law, int(lo), law.kernels
        self.energy_warns = law.energy_warns  # the window's energy is its law's arithmetic
        self._last = (None, None)  # (m, arguments): the step and the energy check ask for the same m

    def arguments(self, m):
        if m != self._last[0]:
            lo = self.lo
            window = tuple(
                a[lo : lo + m] if isinstance(a, np.ndarray) else a for a in self.base.arguments(lo + m)
            )
            self._last = (m, window)
        return self._last[1]

    def energy(self, w, v):
        """The window's energy: its law's :meth:`~ForceLaw.window_energy`."""
        if self.lo == 0:
            return self.base.energy(w, v)
        return self.base.window_energy(w, v, self.lo)
