"""Exact propagation of the linear system w'' = -A w: Chebyshev series and normal modes."""

from functools import lru_cache
from typing import ClassVar

import numpy as np
from scipy.linalg import eigh_tridiagonal
from scipy.special import jv

from granular_column.solvers import kernels
from granular_column.solvers.base import Solver, register

# Double precision cannot resolve a truncation below this, whatever the degree.
_TOL_FLOOR = 1e-15


def _check_tol(tol):
    if not (np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be a finite number > 0, got tol={tol!r}")
    if tol < _TOL_FLOOR:
        raise ValueError(f"tol={tol!r} is below what double precision can deliver; use tol >= {_TOL_FLOOR:g}")


def gershgorin_bound(diag, off):
    """Upper bound on the largest eigenvalue of a symmetric tridiagonal matrix."""
    radius = np.abs(diag)
    radius[:-1] += np.abs(off)
    radius[1:] += np.abs(off)
    return float(radius.max())


@lru_cache(maxsize=256)
def propagator_coefficients(span, lam_max, tol):
    """Chebyshev coefficients on [0, lam_max] of cos(sqrt(l) t), sin(sqrt(l) t)/sqrt(l) and
    sqrt(l) sin(sqrt(l) t), t = ``span``, cut where each tail sum drops below tol/100.

    They are Bessel functions of a = sqrt(lam_max) t (Jacobi-Anger, with x = cos(theta) and
    sqrt(l) = sqrt(lam_max) cos(theta/2)): cos -> 2 (-1)^k J_2k(a); sqrt(l) sin ->
    sqrt(lam_max) (-1)^k (J_2k+1 - J_2k-1); sin/sqrt(l), the time integral of cos, ->
    (4/sqrt(lam_max)) (-1)^k sum_j J_2k+1+2j(a). The k=0 terms take half the factor.
    """
    omega = np.sqrt(lam_max)
    a = omega * span
    n_terms = int(a / 2 + 10 * np.cbrt(a) + 30)  # J_n(a) is far below 1e-16 for n > 2 n_terms
    bessel = jv(np.arange(2 * n_terms + 2), a)
    k = np.arange(n_terms)
    sign = (-1.0) ** k
    odd_tails = np.cumsum(bessel[1::2][::-1])[::-1][:n_terms]
    series = (
        2 * sign * bessel[2 * k],
        (4 / omega) * sign * odd_tails,
        omega * sign * (bessel[2 * k + 1] - bessel[np.abs(2 * k - 1)]),
    )
    for c in series:
        c[0] *= 0.5
    series[2][0] = omega * bessel[1]
    cut = 0.01 * tol  # the margin keeps the error accumulated over many intervals below tol
    tails = [np.cumsum(np.abs(c[::-1]))[::-1] for c in series]
    keep = max(int(np.argmax(t < cut)) if t[-1] < cut else len(t) for t in tails)
    return tuple(c[: max(keep, 1)] for c in series)


@register
class Chebyshev(Solver):
    """Exact up to ``tol``: (w, v) are propagated over each output interval by Chebyshev
    series of the propagator in A. The degree follows from the Gershgorin bound on the
    active window's spectrum and from ``tol``; the cost is two products with A per degree.
    """

    name = "chebyshev"
    linear_only = True
    defaults: ClassVar[dict] = {"tol": 1e-12}

    def check_options(self):
        _check_tol(self.options["tol"])
        self.work["degree_max"] = 0

    def advance(self, state, span):
        w, v = state
        diag, off = self.blocks(len(w))
        lam_max = gershgorin_bound(diag, off)
        coefficients = propagator_coefficients(span, lam_max, self.options["tol"])
        degree = len(coefficients[0]) - 1
        self.count(len(w), 2 * degree)
        self.work["degree_max"] = max(self.work["degree_max"], degree)
        return kernels.chebyshev(w, v, diag, off, lam_max, *coefficients)


@register
class Modal(Solver):
    """Exact up to ``tol``: a sum over normal modes from ``eigh_tridiagonal`` (MRRR, stemr).

    Only the low modes that the initial state excites are computed: the cutoff frequency
    is raised until the initial state's part outside the kept modes is below ``tol``
    (relative to its norm). The window is the whole span's: set once for the last output.
    """

    name = "modal"
    linear_only = True
    defaults: ClassVar[dict] = {"tol": 1e-10, "omega_cut": 6.0}
    # The eigenvectors (stemr) carry errors of ~1e-10 at N = 10^4 (measured against
    # chebyshev in the work-precision study); a smaller tol would be silently missed.
    tol_floor: ClassVar[float] = 1e-10

    def check_options(self):
        _check_tol(self.options["tol"])
        if self.options["tol"] < self.tol_floor:
            raise ValueError(
                f"tol={self.options['tol']!r} is below what modal delivers (about {self.tol_floor:g}: "
                "the accuracy of its eigenvectors); use tol >= 1e-10, or chebyshev for more digits"
            )
        if not self.options["omega_cut"] > 0:
            raise ValueError(f"omega_cut must be > 0, got omega_cut={self.options['omega_cut']!r}")
        self.work.update(modes=0, eigensolves=0)

    def run(self, w0, v0, times):
        n = self.column.n_grains
        self._rest = self.options["window_tol"] * max(np.abs(w0).max(), np.abs(v0).max())
        m = n
        if self.options["window"]:
            edge = self._edge(w0, v0)
            m = min(n, int(np.ceil(1.25 * self.column.front_reach(edge, times[-1]))) + 2 * self.guard)
        while True:
            w, v = self._solve(w0[:m], v0[:m], times)
            if m == n or self._quiet(w[-1], v[-1]):
                break
            m = min(n, 2 * m)
        w_out = np.zeros((len(times), n))
        v_out = np.zeros((len(times), n))
        w_out[:, :m], v_out[:, :m] = w, v
        for t in times:
            self.progress(t, times[-1])
        return w_out, v_out, np.full(len(times), m)

    def _solve(self, w0, v0, times):
        diag, off = self.blocks(len(w0))
        lam_max = gershgorin_bound(diag, off)
        lam_cut = self.options["omega_cut"] ** 2
        tol = self.options["tol"]
        while True:
            lam, modes = eigh_tridiagonal(
                diag, off, select="v", select_range=(0.0, min(lam_cut, lam_max)), lapack_driver="stemr"
            )
            self.work["eigensolves"] += 1
            missed = [
                np.linalg.norm(x - modes @ (modes.T @ x)) / max(np.linalg.norm(x), 1e-300) for x in (w0, v0)
            ]
            if max(missed) <= tol or lam_cut >= lam_max:
                break
            lam_cut *= 4
        self.work["modes"] = modes.shape[1]
        omega = np.sqrt(lam)
        a = modes.T @ w0
        b = (modes.T @ v0) / omega
        phase = np.outer(times, omega)
        cos, sin = np.cos(phase), np.sin(phase)
        w = (cos * a + sin * b) @ modes.T
        v = (cos * (b * omega) - sin * (a * omega)) @ modes.T
        return w, v
