"""The linearized heavy column of the paper's Eq. (3)."""

from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
from scipy.linalg import eigvalsh_tridiagonal


@dataclass(frozen=True)
class Column:
    """Linearized column of ``n_grains`` grains under gravity, force law ``F = k δ^alpha``.

    In the paper's units the equations are ``w'' = -A w`` with contact n+1/2 (between
    grains n and n+1, counted from the top) of stiffness ``k_n = n^gamma``,
    ``gamma = (alpha - 1) / alpha``. The top is free and a fixed wall sits just below
    the last grain (its contact has stiffness ``N^gamma``).

    Two exact limits are accepted besides the paper's alpha > 1: ``alpha=1`` (flat contacts,
    the uniform chain k_n = 1) and ``alpha=float("inf")`` (k_n = n, gamma = 1); see
    :mod:`granular_column.models.exact_chains` for their closed-form solutions.
    """

    alpha: float
    n_grains: int

    force_law: ClassVar[str] = "linear"  # its force law for the solvers: a key of solvers.laws.LAWS

    def __post_init__(self):
        if not (is_real(self.alpha) and not np.isnan(self.alpha) and self.alpha >= 1):
            raise ValueError(f"alpha must be a number >= 1 (or float('inf')), got alpha={self.alpha!r}")
        if not (is_real(self.n_grains) and float(self.n_grains).is_integer() and self.n_grains >= 2):
            raise ValueError(f"n_grains must be an integer >= 2, got n_grains={self.n_grains!r}")
        object.__setattr__(self, "alpha", float(self.alpha))
        object.__setattr__(self, "n_grains", int(self.n_grains))

    @property
    def gamma(self) -> float:
        """(alpha - 1) / alpha: 0 at alpha = 1, and its limit 1 at alpha = inf."""
        return 1.0 if np.isinf(self.alpha) else (self.alpha - 1) / self.alpha

    @cached_property
    def springs(self) -> np.ndarray:
        """Stiffness k_n = n^gamma of the contact below grain n, n = 1..N (the last is the wall)."""
        return np.arange(1, self.n_grains + 1, dtype=float) ** self.gamma

    def tridiagonal(self, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Diagonal and off-diagonal of A for the top ``n`` grains (all grains by default).

        The leading block of A is the same matrix with the wall moved below grain ``n``.
        """
        n = self.n_grains if n is None else n
        k = self.springs[:n]
        diag = k.copy()
        diag[1:] += k[:-1]
        return diag, -k[:-1]

    @cached_property
    def omega_max(self) -> float:
        """Highest mode frequency, exact: sqrt of A's largest eigenvalue (LAPACK stebz)."""
        diag, off = self.tridiagonal()
        n = self.n_grains
        lam = eigvalsh_tridiagonal(diag, off, select="i", select_range=(n - 1, n - 1))
        return float(np.sqrt(lam[0]))

    def omega_bound(self, energy=None) -> float:
        """Highest frequency the column can have: ``omega_max``, whatever the energy (a
        nonlinear column's bound depends on it, see HertzColumn.omega_bound)."""
        return self.omega_max

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The paper's kick: every grain at rest in place, except w_1' = 1."""
        w = np.zeros(self.n_grains)
        v = np.zeros(self.n_grains)
        v[0] = 1.0
        return w, v

    def energy(self, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Kinetic plus spring energy; ``w`` and ``v`` may carry leading axes (e.g. time)."""
        w = np.asarray(w)
        v = np.asarray(v)
        stretch = w.copy()
        stretch[..., :-1] -= w[..., 1:]
        k = self.springs[: w.shape[-1]]
        return 0.5 * (np.sum(v**2, axis=-1) + np.sum(k * stretch**2, axis=-1))

    def apply(self, w: np.ndarray) -> np.ndarray:
        """A @ w for the whole column (a convenience for notebooks and tests)."""
        diag, off = self.tridiagonal(w.shape[-1])
        out = diag * w
        out[..., :-1] += off * w[..., 1:]
        out[..., 1:] += off * w[..., :-1]
        return out

    def front_reach(self, z, t, energy=None):
        """Depth reached after time ``t`` by a long wave starting at depth ``z`` (at any energy).

        Long waves travel at the local sound speed sqrt(k) = z^(gamma/2), the fastest
        group speed of the lattice, so dz/dt = z^(gamma/2).
        """
        p = 1 - self.gamma / 2
        with np.errstate(invalid="ignore"):  # backwards beyond the top: nan
            return (np.maximum(z, 1.0) ** p + p * t) ** (1 / p)


# A single real number (testing it costs far less than np.ndim(x) == 0, whose asarray costs
# about a microsecond: the run loops ask at every output)
NUMBER = (int, float, np.integer, np.floating)


def is_real(x) -> bool:
    return isinstance(x, NUMBER) and not isinstance(x, bool)
