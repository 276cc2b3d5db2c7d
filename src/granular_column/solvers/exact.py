"""Exact propagation of the linear system w'' = -A w: Chebyshev series and normal modes.

Chebyshev's moving window (``window="moving"``): the driver of :mod:`.window.driver` with the
linear cone (:mod:`.window.linear_cone`) as its cut rule; chebyshev is its propagator, on an
:class:`ExactState` (the fields, the time and the ghost grain above the window). The boundary
condition at the back edge (``back_bc``): the grain above the window is a ghost that is

* ``"free"`` (the default): absent, the window's top grain is a free end;
* ``"frozen"``: held at its displacement when it was dropped, with v = 0;
* ``"coast"``: moving on at its velocity when it was dropped (w = w_b + v_b (t - t_b)).

Frozen and coast add the spring to the ghost as a force k_b G(t) on the window's top grain,
G linear in t over each interval, which the propagator takes exactly (Duhamel: series of
(1 - cos)/A and (t - sin/sqrt(A))/A applied to the top grain, see :func:`ghost_coefficients`).
Which reflects least: behind the pulse the displacement is a smooth tail (0.16 .. 0.24 at
alpha = 2) with a small, oscillating velocity, so the free end's error (the strain force
k (w_b - w_lo)) and the frozen ghost's (k times the drift of w_b) are alike: measured, frozen
is 5-20 % smaller at every margin but costs twice the time (the source series); the
coasting ghost extrapolates the oscillating velocity over many intervals (until the next
cut) and its error grows until a spurious peak trips the cone check at every margin at
alpha = 2; at alpha = 5, whose tail is smoother, it is the best (5-70x below the others at
K <= 2). At K = 8 all three are at the rounding level (7.5e-13 at alpha = 5). So "free" is
the default: what decides the error is the margin, not the ghost.
"""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.fft import dct
from scipy.linalg import eigh_tridiagonal

from granular_column.solvers import kernels
from granular_column.solvers.base import Solver, is_number, pad_fields, register
from granular_column.solvers.window import window_size
from granular_column.solvers.window.driver import WindowRun
from granular_column.solvers.window.linear_cone import LinearCone

BACK_BCS = ("frozen", "coast", "free")

# Errors made in v grow in w on the way to later outputs (sin(sqrt(l) t)/sqrt(l) <= t): with
# the budget tol * S / n per interval alone, the decay task's error came out at 1.6-1.9 tol
# (alpha = 2); this factor leaves it at about 0.2 tol, for about 2 % more degree.
TOL_SAFETY = 10.0
# Double precision cannot resolve a truncation below this, whatever the degree.
_TOL_FLOOR = 1e-15


def _check_tol(tol):
    if not (is_number(tol) and np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be a finite number > 0, got tol={tol!r}")
    if tol < _TOL_FLOOR:
        raise ValueError(f"tol={tol!r} is below what double precision can deliver; use tol >= {_TOL_FLOOR:g}")


def gershgorin_bound(diag, off):
    """Upper bound on the largest eigenvalue of a symmetric tridiagonal matrix."""
    radius = np.abs(diag)
    radius[:-1] += np.abs(off)
    radius[1:] += np.abs(off)
    return float(radius.max())


def quantized_bound(lam_max):
    """``lam_max`` rounded up to the grid 2^(j/64): the series for nearby windows are then the
    same (computed once per run), at the cost of at most 0.6 % more degree."""
    return float(2.0 ** (np.ceil(64 * np.log2(lam_max)) / 64))


def propagator_coefficients(span, lam_max, cut):
    """Chebyshev coefficients on [0, lam_max] of cos(sqrt(l) t), sin(sqrt(l) t)/sqrt(l) and
    sqrt(l) sin(sqrt(l) t), t = ``span``, cut where each tail sum drops below ``cut``: the
    error of each series applied to a vector x is then below cut * |x|_2.

    They are Bessel functions of a = sqrt(lam_max) t (Jacobi-Anger, with x = cos(theta) and
    sqrt(l) = sqrt(lam_max) cos(theta/2)): cos -> 2 (-1)^k J_2k(a); sqrt(l) sin ->
    sqrt(lam_max) (-1)^k (J_2k+1 - J_2k-1); sin/sqrt(l), the time integral of cos, ->
    (4/sqrt(lam_max)) (-1)^k sum_j J_2k+1+2j(a). The k=0 terms take half the factor.
    The Bessel values come from Miller's backward recurrence (``kernels.bessel_sequence``:
    1e-16 absolute against mpmath at a = 2000, where scipy's ``jv`` is off by 3e-14).
    """
    omega = np.sqrt(lam_max)
    a = omega * span
    n_terms = int(a / 2 + 10 * np.cbrt(a) + 30)  # J_n(a) is far below 1e-16 for n > 2 n_terms
    bessel = kernels.bessel_sequence(a, 2 * n_terms + 2)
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
    tails = [np.cumsum(np.abs(c[::-1]))[::-1] for c in series]
    keep = max(int(np.argmax(t < cut)) if t[-1] < cut else len(t) for t in tails)
    return tuple(c[: max(keep, 1)] for c in series)


def ghost_coefficients(span, lam_max, n):
    """Chebyshev coefficients on [0, lam_max], degree < n, of phi(l) = (1 - cos(sqrt(l) s))/l
    and psi(l) = (s - sin(sqrt(l) s)/sqrt(l))/l, s = ``span``: the displacement answers
    (Duhamel) to a force that is constant, resp. grows as t, from t = 0 on. From the values
    at the n Chebyshev points (DCT-II); n must exceed the degree where they fall below 1e-17.
    """
    nodes = np.cos(np.pi * (np.arange(n) + 0.5) / n)
    lam = 0.5 * lam_max * (nodes + 1.0)
    x = np.sqrt(lam) * span
    phi = 0.5 * span**2 * np.sinc(x / (2 * np.pi)) ** 2
    # (x - sin x)/x^3, by its series where the difference would cancel
    small = x < 1.0
    xs = x[small] ** 2
    series = np.zeros_like(xs)
    term = np.full_like(xs, 1.0 / 6.0)
    for j in range(12):
        series += term
        term = -term * xs / ((2 * j + 4) * (2 * j + 5))
    ratio = np.empty_like(x)
    ratio[small] = series
    big = x[~small]
    ratio[~small] = (big - np.sin(big)) / big**3
    psi = span**3 * ratio
    out = []
    for f in (phi, psi):
        c = dct(f, type=2) / n
        c[0] *= 0.5
        out.append(c)
    return tuple(out)


@dataclass
class ExactState:
    """chebyshev's state: the fields on the computed grains, the time they are at, and the
    ghost grain above a moving window (w_b, v_b, t_b: its displacement and velocity when it was
    dropped, at t_b; see ``back_bc`` in the module docstring)."""

    w: np.ndarray
    v: np.ndarray
    t: float = 0.0
    ghost: tuple = (0.0, 0.0, 0.0)


@register
class Chebyshev(Solver):
    """Exact up to ``tol``: (w, v) are propagated over each output interval by Chebyshev
    series of the propagator in A. The degree follows from the Gershgorin bound on the
    active window's spectrum and from ``tol``; the cost is two products with A per degree.

    What ``tol`` means: the series of each interval are cut so that the truncation error
    of the interval, in the 2-norm (a bound on every grain), is at most tol * S / (10 n), with n
    the number of output intervals of the run and S the largest |w| seen so far (at the
    outputs and the current state; from w = 0, 1e-3 max |v| for the first interval). The
    run's max over outputs and grains of |w - w_exact| / max |w_exact| is then below tol
    (tested at tol = 1e-4 .. 1e-12 on the decay task, N = 10^4, alpha = 2 and 5; 10 is
    ``TOL_SAFETY``, see there). Below tol = 1e-12 the rounding errors (5e-13 on that task)
    take over, and the promise does not hold.
    ``window="moving"`` also drops the grains behind the pulse that can no longer change the
    measured peaks (nor the span ``trail`` behind the front at ``trail_times``, default every
    output): see :mod:`granular_column.solvers.window.linear_cone` for the rule and its margin
    ``back_margin``, the module docstring for its boundary condition ``back_bc``, and
    :mod:`granular_column.solvers.window.check` for the self-check (``check_fraction``,
    ``check_tol``) that every such run makes and records in ``SimulationResult.self_check``.
    """

    name = "chebyshev"
    linear_only = True
    defaults: ClassVar[dict] = {"tol": 1e-12}
    windows: ClassVar[tuple] = (True, False, "moving")
    cut_rule: ClassVar = LinearCone
    window_options: ClassVar[dict] = {"back_bc": "free"}

    def check_options(self):
        _check_tol(self.options["tol"])
        bc = self.options.get("back_bc", "free")
        if bc not in BACK_BCS:
            raise ValueError(f"back_bc must be one of {list(BACK_BCS)}, got back_bc={bc!r}")
        self.work["degree_max"] = 0
        self.self_check = {}
        # the series of this run, by (span, lam_max): computed once per run (and timed with it)
        self._series = {}
        self._n_intervals, self._w_scale = 1, 0.0  # set by each run (see ``truncation``)

    def stream(self, w0, v0, times, observers=()):
        self._n_intervals = max(1, int(np.count_nonzero(np.diff(np.concatenate([[0.0], times])) > 0)))
        self._w_scale = 0.0
        if self.options["window"] == "moving":
            self._start_run(w0, v0)
            run = WindowRun(self, self.cut_rule, times, observers)
            self.self_check = run.report
            outputs = run.stream(w0, v0)
        else:
            outputs = super().stream(w0, v0, times, observers)
        try:
            for out in outputs:
                self._w_scale = max(self._w_scale, float(np.abs(out[2]).max()))
                yield out
                if self.options["window"] == "moving":
                    self.progress(out[0], times[-1])
        finally:
            outputs.close()  # stopped early: the moving window's checks still judge what was seen

    # --- the propagator's state (ExactState; the moving window's driver: window.driver) ----
    def start(self, w, v):
        return ExactState(w.copy(), v.copy())

    def fields(self, state):
        return state.w, state.v

    def resize(self, state, m):
        return ExactState(pad_fields(state.w, m), pad_fields(state.v, m), state.t, state.ghost)

    def copy(self, state):
        return ExactState(state.w.copy(), state.v.copy(), state.t, state.ghost)

    def drop(self, state, k):
        """``state`` without its first ``k`` grains; the last of them is the ghost (``back_bc``)."""
        coast = self.options["back_bc"] == "coast"
        ghost = (float(state.w[k - 1]), float(state.v[k - 1]) if coast else 0.0, state.t)
        return ExactState(state.w[k:].copy(), state.v[k:].copy(), state.t, ghost)

    def advance(self, state, span, law=None):
        """``state`` after ``span`` on the grains of ``law`` (a window's restriction, from its
        ``lo`` on; None: from the top), the ghost above them as ``back_bc`` says."""
        lo = 0 if law is None else law.lo
        diag, off = self.blocks(len(state.w), lo)
        ghost = None
        if lo > 0:
            bc, k = self.options["back_bc"], self.column.springs[lo - 1]
            if bc == "free":
                diag = diag.copy()
                diag[0] -= k
            else:
                w_b, v_b, t_b = state.ghost
                ghost = (k * (w_b + v_b * (state.t - t_b)), k * v_b)
        w, v = self.propagate(state.w, state.v, diag, off, span, ghost)
        return ExactState(w, v, state.t + span, state.ghost)

    def series(self, span, lam_max, cut=0.0, ghost=0):
        """The run's Chebyshev coefficients for (span, lam_max): the propagator's cut at
        ``cut``, or with ``ghost`` = n those of :func:`ghost_coefficients`."""
        key = (span, lam_max, cut, ghost)
        if key not in self._series:
            if ghost:
                self._series[key] = ghost_coefficients(span, lam_max, ghost)
            else:
                self._series[key] = propagator_coefficients(span, lam_max, cut)
        return self._series[key]

    def truncation(self, w, v):
        """The tail-sum cut of the next interval (see the class docstring), on a grid 10^(j/4)."""
        norm = float(np.linalg.norm(w) + np.linalg.norm(v))
        scale = max(self._w_scale, float(np.abs(w).max()) if len(w) else 0.0)
        if scale == 0.0:
            scale = 1e-3 * float(np.abs(v).max())
        cut = self.options["tol"] * scale / (TOL_SAFETY * self._n_intervals * max(norm, 1e-300))
        return float(10.0 ** (np.floor(4 * np.log10(max(cut, 1e-300))) / 4))

    def propagate(self, w, v, diag, off, span, ghost=None):
        """(w, v) after ``span`` under w'' = -A w + f, A the tridiagonal (diag, off).

        ``ghost`` = (f0, f1): a force f0 + f1 t on the top grain (the spring to a ghost grain
        above, see the module docstring); None: no force.
        """
        lam_max = quantized_bound(gershgorin_bound(diag, off))
        coefficients = self.series(span, lam_max, self.truncation(w, v))
        degree = len(coefficients[0]) - 1
        self.count(len(w), 2 * degree)
        self.work["degree_max"] = max(self.work["degree_max"], degree)
        w, v = kernels.chebyshev(w, v, diag, off, lam_max, *coefficients)
        if ghost is not None and (ghost[0] or ghost[1]):
            f0, f1 = ghost
            n = degree + 41
            phi, psi = self.series(span, lam_max, ghost=n)
            sinc = np.zeros(n)
            sinc[: degree + 1] = coefficients[1]
            reach = min(len(w), n + 1)
            series_w, series_v = f0 * phi + f1 * psi, f0 * sinc + f1 * phi
            dw, dv = kernels.chebyshev_top(diag, off, lam_max, series_w, series_v, reach)
            self.count(reach // 2, n)
            w[:reach] += dw
            v[:reach] += dv
        return w, v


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

    def stream(self, w0, v0, times, observers=()):
        n = self.column.n_grains
        self._rest = self.options["window_tol"] * max(np.abs(w0).max(), np.abs(v0).max())
        m = n
        if self.options["window"]:
            m = int(window_size(self.column, self.edge(w0, v0), times[-1]))
        while True:
            w, v = self._solve(w0[:m], v0[:m], times)
            if m == n or self.quiet(w[-1], v[-1]):
                break
            m = min(n, 2 * m)
        for i, t in enumerate(times):
            yield t, 0, w[i], v[i]
            self.progress(t, times[-1])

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
