"""The moving window of the exact propagator: only the grains that can still change what is
measured are computed (``chebyshev`` with ``window="moving"``).

Ahead of the pulse the window ends, as the growing window does, where the grains are still
at rest. Behind it, grains are dropped once an error made at the cut can no longer reach
anything measured before the run ends. The rule is causal:

* Long waves travel at most at the local sound speed z^(gamma/2) (``Column.front_reach``);
  in u = z^p / p, p = 1 - gamma/2, every characteristic moves at speed 1. Dispersion
  spreads a disturbance ahead of its characteristic by an Airy tail whose width grows as
  the cube root of the distance travelled. An error made at depth z_b at time t_c is
  taken to be negligible beyond

      R(z_b, tau) = F + K (F - z_b)^(1/3) + 2 K,   F = front_reach(z_b, tau),  tau = t - t_c,

  with K = ``back_margin`` (default 8: the peaks' deviation from the full column is then at
  the rounding level, for a window a little wider than at K = 1; the deviation against K is
  measured by ``python -m benchmarks.bench_deep --scan``, docs/benchmarks.md).
* What is measured at output t_j lies ahead of P_j = min(z0(t_j) - trail_j, z_peak(t_j)) - 3:
  the two peaks (of w and v) with the grains the parabola uses, and the span ``trail``
  behind the k=0 front z0 that a snapshot needs. The future peak positions are predicted
  as z0 - c L(z0), with L the pulse length of ``theory.pulse_length`` and c ``lag_safety``
  times the largest lag ratio (z0 - z_peak) / L seen so far.
* Before each output interval the back edge moves to the deepest z_b with R(z_b, t_j - t_c)
  <= P_j for every later output j (for 1 < alpha < 3 the last output decides: the window is
  then constant in u). At the last output the window is a few tens of z^(1/3) grains, not z
  (``python -m benchmarks.bench_deep`` records its size).

Two checks run with every run; a failure raises :class:`MovingWindowError`:

* ``cone``: at every output, the cone of every cut made so far is ahead of nothing that is
  measured now (this tests the prediction of the peak positions, exactly);
* ``rerun``: over the last ``check_fraction`` of the outputs, a second window with twice
  the margin and twice the trailing length runs beside the first, from the first's state;
  the peaks (depth and amplitude, of w and v) of the two must agree to ``check_tol``
  (relative). The difference is the error of the cuts made during that stretch.

The boundary condition at the back edge (``back_bc``): the grain above the window is a
ghost that is

* ``"free"`` (the default): absent, the window's top grain is a free end;
* ``"frozen"``: held at its displacement when it was dropped, with v = 0;
* ``"coast"``: moving on at its velocity when it was dropped (w = w_b + v_b (t - t_b)).

Frozen and coast add the spring to the ghost as a force k_b G(t) on the window's top grain,
G linear in t over each interval, which the propagator takes exactly (Duhamel: series of
(1 - cos)/A and (t - sin/sqrt(A))/A applied to the top grain, see ``exact.ghost_coefficients``).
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

import numpy as np

from granular_column.errors import MovingWindowError
from granular_column.models import theory
from granular_column.models.peak import TRACK_COLUMNS, field_peaks
from granular_column.solvers.base import pad_fields
from granular_column.solvers.window import WINDOW_GUARD, window_size

BACK_BCS = ("frozen", "coast", "free")
# Grains the measurement needs beside the peak grain: the parabola's two neighbours and one
# more, so that a shift of the argmax by one grain is still inside.
PEAK_SPAN = 3
# Grains per cube root of the depth kept ahead of the long-wave reach of the last moving grain
# (the Airy tail of the front falls below the rest level 1e-13 within about 6 of them).
AHEAD_AIRY = 8.0


# The later outputs at which the rule is evaluated, counted from the next one: all of the next
# 32, then geometrically spaced (the bound is smooth in t), plus the last and every snapshot.
LATER_OFFSETS = np.unique(np.concatenate([np.arange(32), np.geomspace(32, 1e8, 160).astype(np.int64)]))


def check_moving_options(options, n_grains):
    """Validate the options of the moving window; ValueError names the option."""
    bc = options.get("back_bc", "free")
    if bc not in BACK_BCS:
        raise ValueError(f"back_bc must be one of {list(BACK_BCS)}, got back_bc={bc!r}")
    for key in ("back_margin", "lag_safety"):
        value = options[key]
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ValueError(f"{key} must be a finite number > 0, got {key}={value!r}")
    fraction = options["check_fraction"]
    if not (isinstance(fraction, (int, float)) and 0 <= fraction <= 1):
        raise ValueError(f"check_fraction must be in [0, 1], got check_fraction={fraction!r}")
    if not (isinstance(options["check_tol"], (int, float)) and options["check_tol"] > 0):
        raise ValueError(f"check_tol must be > 0, got check_tol={options['check_tol']!r}")
    trail = options.get("trail")
    if not (trail is None or callable(trail) or (isinstance(trail, (int, float)) and 0 <= trail <= n_grains)):
        raise ValueError(
            f"trail must be None, a number of grains in [0, n_grains={n_grains}] or a function of "
            f"the front depth, got trail={trail!r}"
        )


def trail_lengths(trail, z0):
    """The span (grains) behind the front z0 that must be kept: ``trail`` as given."""
    if trail is None:
        return np.zeros_like(z0)
    if callable(trail):
        out = np.array([float(trail(z)) for z in z0])
    else:
        out = np.full_like(z0, float(trail))
    if not np.all(np.isfinite(out) & (out >= 0)):
        bad = out[~(np.isfinite(out) & (out >= 0))][:3]
        raise ValueError(f"trail must give finite lengths >= 0, got {bad}")
    return out


def self_check_report(back_bc, options, times, fork):
    """The ``self_check`` record of a moving-window run, before it starts: its settings, and
    the measured entries (filled in by the run) at their initial values."""
    return {
        "back_bc": back_bc,
        "back_margin": options["back_margin"],
        "check_margin": 2 * options["back_margin"],
        "check_tol": options["check_tol"],
        "check_from_t": float(times[fork]) if fork < len(times) else None,
        "check_outputs": 0,
        "check_max_dev": 0.0,
        "check_dev": {},
        "cone_worst_gap": None,
        "lag_ratio": None,
        "window_max": 0,
        "window_at_end": 0,
    }


def finish_report(report, window_at_end, lag_ratio, first_grain, rerun):
    """Complete a run's ``self_check`` record and give its verdict: MovingWindowError if the
    check's deviation exceeds check_tol (``rerun`` says what the check's window had more of)."""
    report.update(window_at_end=window_at_end, lag_ratio=lag_ratio, first_grain_at_end=first_grain)
    if report["check_max_dev"] > report["check_tol"]:
        raise MovingWindowError(
            f"moving window self-check failed: over t >= {report['check_from_t']:g} the peaks differ "
            f"from a rerun with {rerun} by {report['check_max_dev']:.3g} (relative) > "
            f"check_tol={report['check_tol']:g}; raise back_margin (now {report['back_margin']:g})"
        )


@dataclass
class Window:
    """The computed grains lo .. lo + len(w) - 1 (0-based) and the ghost above them."""

    lo: int
    w: np.ndarray
    v: np.ndarray
    ghost_w: float = 0.0
    ghost_v: float = 0.0
    t_ghost: float = 0.0

    def copy(self):
        ghost = (self.ghost_w, self.ghost_v, self.t_ghost)
        return Window(self.lo, self.w.copy(), self.v.copy(), *ghost)


class Cone:
    """The causal rule of the back edge (see the module docstring), for one run."""

    def __init__(self, column, times, margin, lag_safety, trail, trail_mask, stretch=1.0):
        self.column = column
        self.times = times
        self.margin = float(margin)
        self.lag_safety = float(lag_safety)
        self.p = 1 - column.gamma / 2
        self.z0 = np.maximum(theory.front_position(times, column.alpha), 1.0)
        self.length = theory.pulse_length(self.z0, column.alpha)
        self.trail = np.where(trail_mask, trail_lengths(trail, self.z0), 0.0) * stretch
        self.stretch = stretch
        self.lag_ratio = 2.0  # (z0 - z_peak) / L, the largest seen so far (2 before any)
        self.snapshots = np.flatnonzero(trail_mask & (self.trail > 0))

    def reach(self, z_b, tau):
        """Depth beyond which an error made at depth z_b is negligible after time tau."""
        front = self.column.front_reach(z_b, tau)
        return front + self.margin * np.cbrt(np.maximum(front - z_b, 0.0)) + 2 * self.margin

    def protected(self, idx):
        """P_j: the shallowest depth measured at the outputs ``idx`` (predicted)."""
        lag = self.stretch * (self.lag_safety * self.lag_ratio * self.length[idx] + PEAK_SPAN)
        return self.z0[idx] - np.maximum(lag, self.trail[idx])

    def observe(self, j, z_peak):
        """Update the lag ratio from the peaks measured at output j."""
        ratio = (self.z0[j] - z_peak) / self.length[j]
        self.lag_ratio = max(self.lag_ratio, float(ratio))

    def back_edge(self, i, t_c):
        """Deepest z_b (1-based depth of the first computed grain) allowed from time t_c, when
        the next output is i. The worst error of a cut is the one made first, at t_c."""
        n_out = len(self.times)
        idx = i + LATER_OFFSETS
        idx = np.concatenate([idx[idx < n_out], [n_out - 1], self.snapshots[self.snapshots >= i]])
        tau = self.times[idx] - t_c
        target = self.protected(idx)
        p = self.p
        # zero-margin solution and its travel (an upper bound on the travel with the margin)
        base = np.maximum(target, 1.0) ** p - p * tau
        z_free = np.where(base > 1.0, np.maximum(base, 1.0) ** (1 / p), 0.0)
        travel = np.maximum(target - z_free, 0.0)
        edge = target - self.margin * np.cbrt(travel) - 2 * self.margin
        base = np.maximum(edge, 1.0) ** p - p * tau
        z_b = np.where((base > 1.0) & (edge > 1.0), np.maximum(base, 1.0) ** (1 / p), 0.0)
        return float(z_b.min())

    def violation(self, j, z_b, t_c, z_measured):
        """Grains by which the cone of a past cut (first computed depth z_b from time t_c)
        reaches beyond what is measured at output j (None before the first cut)."""
        if not len(z_b):
            return None
        keep = t_c < self.times[j]
        if not keep.any():
            return None
        return float(np.max(self.reach(z_b[keep], self.times[j] - t_c[keep])) - z_measured)


class MovingRun:
    """The moving-window driver of a :class:`~granular_column.solvers.exact.Chebyshev` solver."""

    def __init__(self, solver, times):
        self.solver = solver
        self.column = solver.column
        self.times = np.asarray(times, dtype=float)
        opts = solver.options
        n = self.column.n_grains
        arrival = float(theory.front_arrival_time(n, self.column.alpha))
        if self.times[-1] > arrival:
            raise ValueError(
                f"window='moving' follows a pulse inside the column, but at the last time "
                f"t={self.times[-1]:g} the front is beyond the bottom (n_grains={n}, reached at "
                f"t={arrival:.6g}); end the times before it or use window=True"
            )
        self.bc = opts["back_bc"]
        trail_times = opts["trail_times"]
        if trail_times is None:
            mask = np.ones(len(self.times), dtype=bool)
        else:
            mask = np.isin(self.times, np.asarray(trail_times, dtype=float))
        args = (self.column, self.times, opts["back_margin"], opts["lag_safety"], opts["trail"], mask)
        self.cone = Cone(*args)
        doubled = (self.column, self.times, 2 * opts["back_margin"], opts["lag_safety"], opts["trail"], mask)
        self.shadow_cone = Cone(*doubled, stretch=2.0)
        self.trail_z = np.where(mask, trail_lengths(opts["trail"], self.cone.z0), 0.0)
        n_check = int(np.ceil(opts["check_fraction"] * len(self.times)))
        self._cuts = np.empty((2, len(self.times)))  # (z_b, t_c) of the run's cuts, in order
        self._n_cuts = 0
        enough = n_check and len(self.times) >= 3
        self.fork = len(self.times) - max(n_check, 2) if enough else len(self.times)
        self.report = self_check_report(self.bc, opts, self.times, self.fork)

    # --- propagation -----------------------------------------------------------------
    def _blocks(self, lo, m):
        diag, off = self.solver.blocks(m, lo)
        diag = diag.copy()
        if lo > 0 and self.bc == "free":
            diag[0] -= self.column.springs[lo - 1]
        return diag, off

    def _advance(self, win, t_now, span):
        """Advance the window over ``span``, growing it ahead as the growing window does."""
        solver, n = self.solver, self.column.n_grains
        # ahead: the long-wave reach of the last moving grain, its Airy tail (down to the rest
        # level), and the guard; where that is short, the interval is redone with more
        edge = win.lo + solver.edge(win.w, win.v)
        ghost = None
        if win.lo > 0 and self.bc != "free":
            k = self.column.springs[win.lo - 1]
            position = win.ghost_w + win.ghost_v * (t_now - win.t_ghost)
            ghost = (k * position, k * win.ghost_v)
        widen = 1.0
        while True:
            end = int(window_size(self.column, edge, span, airy=AHEAD_AIRY, widen=widen))
            m = max(end - win.lo, len(win.w))
            diag, off = self._blocks(win.lo, m)
            w, v = solver.propagate(pad_fields(win.w, m), pad_fields(win.v, m), diag, off, span, ghost)
            if win.lo + m >= n or solver.quiet(w, v):
                break
            widen *= 2
        win.w, win.v = w, v

    def _cut(self, win, cone, i, t_c):
        z_b = cone.back_edge(i, t_c)
        lo = max(win.lo, int(np.floor(z_b)) - 1)
        lo = min(lo, win.lo + len(win.w) - 2 * WINDOW_GUARD)
        if lo <= win.lo:
            return None
        drop = lo - win.lo
        win.ghost_w = float(win.w[drop - 1])
        win.ghost_v = float(win.v[drop - 1]) if self.bc == "coast" else 0.0
        win.t_ghost = t_c
        win.w, win.v = win.w[drop:].copy(), win.v[drop:].copy()
        win.lo = lo
        return lo + 1

    # --- the run -----------------------------------------------------------------------
    def stream(self, w0, v0):
        solver, times = self.solver, self.times
        m = min(self.column.n_grains, solver.edge(w0, v0) + WINDOW_GUARD)
        win = Window(0, w0[:m].copy(), v0[:m].copy())
        shadow = None
        t_now = 0.0
        for i, t in enumerate(times):
            span = t - t_now
            if i == self.fork + 1 and self.fork < len(times) - 1:
                shadow = win.copy()
            if span > 0:
                z_b = self._cut(win, self.cone, i, t_now)
                if z_b is not None:
                    self._cuts[:, self._n_cuts] = z_b, t_now
                    self._n_cuts += 1
                self._advance(win, t_now, span)
                if shadow is not None:
                    self._cut(shadow, self.shadow_cone, i, t_now)
                    self._advance(shadow, t_now, span)
                t_now = t
            z_w, w_max, z_v, v_max = _peaks(win)
            self._check_cone(i, win, min(z_w, z_v))
            if shadow is not None:
                self._compare(t, (z_w, w_max, z_v, v_max), _peaks(shadow))
            self.report["window_max"] = max(self.report["window_max"], len(win.w))
            yield t, win.lo, win.w, win.v
        finish_report(self.report, len(win.w), self.cone.lag_ratio, win.lo, "twice the trailing length")

    def _check_cone(self, j, win, z_peak):
        self.cone.observe(j, z_peak)
        self.shadow_cone.observe(j, z_peak)
        needed = z_peak - PEAK_SPAN
        if self.trail_z[j]:
            needed = min(needed, self.cone.z0[j] - self.trail_z[j])
        cuts = self._cuts[:, : self._n_cuts]
        reach = self.cone.violation(j, cuts[0], cuts[1], needed)
        if reach is None:
            return
        gap = -reach
        worst = self.report["cone_worst_gap"]
        self.report["cone_worst_gap"] = gap if worst is None else min(worst, gap)
        if gap < 0:
            raise MovingWindowError(
                f"moving window: at t={self.times[j]:g} the measured span starts at depth {needed:.1f}, "
                f"{-gap:.1f} grains inside the cone of a cut made earlier (the peaks lag the front more "
                f"than predicted); raise lag_safety (now {self.cone.lag_safety:g})"
            )

    def _compare(self, t, main, check):
        record_deviation(self.report, main, check)


def record_deviation(report, main, check):
    """Count one output of the self-check in ``report``: the relative deviation of each peak
    column of ``main`` (z_w, w_max, z_v, v_max) from ``check``, and the largest so far."""
    report["check_outputs"] += 1
    devs = report["check_dev"]
    for name, a, b in zip(TRACK_COLUMNS[1:], main, check, strict=True):
        dev = abs(a - b) / max(abs(b), 1e-300)
        if dev > devs.get(name, 0.0):  # (check_max_dev is the largest of devs)
            devs[name] = dev
            report["check_max_dev"] = max(report["check_max_dev"], dev)


def window_peaks(lo, w, v):
    """(z_w, w_max, z_v, v_max) of the grains lo .. lo + len(w) - 1, the depths counted from
    the column's top."""
    z_w, w_max, z_v, v_max = field_peaks(w, v)
    return z_w + lo, w_max, z_v + lo, v_max


def _peaks(win):
    return window_peaks(win.lo, win.w, win.v)
