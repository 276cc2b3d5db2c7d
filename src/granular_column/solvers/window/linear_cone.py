"""The linear cone: the cut rule of the moving window on the linear column (chebyshev's,
``cut_rule = LinearCone``), one of the two implementations of the driver's cut-rule protocol
(:mod:`.driver`; the other is :mod:`.wake_cone`).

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
  behind the k=0 front z0 that a snapshot needs (and what an observer's ``protected``
  declares). The future peak positions are predicted as z0 - c L(z0), with L the pulse length
  of ``theory.pulse_length`` and c ``lag_safety`` times the largest lag ratio (z0 - z_peak) / L
  seen so far (LINEAR_FIRST_LAG before any).
* Before each output interval the back edge moves to the deepest z_b with R(z_b, t_j - t_c)
  <= P_j for every later output j (for 1 < alpha < 3 the last output decides: the window is
  then constant in u). At the last output the window is a few tens of z^(1/3) grains, not z
  (``python -m benchmarks.bench_deep`` records its size).
* Ahead, the window reaches LONG_WAVE_LEAD grains per cube root of the depth beyond the
  long-wave reach of its last moving grain: the Airy tail runs ahead of that reach.

The cut check (:class:`LinearCheck`): at every output the cone of every cut made so far is
ahead of nothing that is measured now (this tests the prediction of the peak positions,
exactly). The self-check's shadow (:mod:`.check`) has twice the margin and twice the trailing
length.
"""

import numpy as np

from granular_column.models import theory
from granular_column.solvers.window import LATER_OFFSETS, PEAK_SPAN, window_size

# Grains per cube root of the depth kept ahead of the long-wave reach of the last moving grain
# (the Airy tail of the front falls below the rest level 1e-13 within about 6 of them). The
# wake cone's lead is ENERGY_BOUND_LEAD (0): its reach is the energy bound's.
LONG_WAVE_LEAD = 8.0
# The lag ratio (z0 - z_peak) / L the rule assumes before any peak is seen (the wake cone's is
# WAKE_FIRST_LAG: a solitary wave lags z0 less, or leads it)
LINEAR_FIRST_LAG = 2.0


def check_trail(options, n_grains):
    """ValueError naming ``trail`` unless it is None, a number of grains or a function."""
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


class LinearCone:
    """The causal rule of the back edge (see the module docstring), for one run."""

    # the rule's own options (the driver's: options.WINDOW_OPTIONS). The self-check's shadow
    # runs over the last tenth: the rule is a closed form of the column, the same at every
    # output (for 1 < alpha < 3 the last output decides), and the shadow doubles the cost
    options = {"check_fraction": 0.1, "trail": None, "trail_times": None}
    shadow_note = "twice the trailing length"

    def __init__(self, column, times, margin, lag_safety, trail, trail_mask, stretch=1.0, protect=None):
        self.column = column
        self.times = times
        self.margin = float(margin)
        self.lag_safety = float(lag_safety)
        self.p = 1 - column.gamma / 2
        self.z0 = np.maximum(theory.front_position(times, column.alpha), 1.0)
        self.length = theory.pulse_length(self.z0, column.alpha)
        trail_z = np.where(trail_mask, trail_lengths(trail, self.z0), 0.0)
        self.trail = trail_z * stretch
        self.stretch = stretch
        self.lag_ratio = LINEAR_FIRST_LAG  # (z0 - z_peak) / L, the largest seen so far
        self.snapshots = np.flatnonzero(trail_mask & (self.trail > 0))
        # the shallowest depth measured at each output besides the peaks (inf: none): the
        # trailing span's start and the observers' (the check's, unstretched)
        observers = np.full(len(times), np.inf) if protect is None else protect
        self.protect = np.minimum(np.where(trail_z > 0, self.z0 - trail_z, np.inf), observers)
        self.observers = observers

    @classmethod
    def check_options(cls, options, n_grains):
        check_trail(options, n_grains)

    @classmethod
    def for_run(cls, solver, times, options, protect, stretch=1.0):
        """The rule of a run of ``solver`` (its column) through ``times``; ``protect``: the
        observers' shallowest grain at each output; ``stretch`` 2: the shadow's."""
        column = solver.column
        n = column.n_grains
        arrival = float(theory.front_arrival_time(n, column.alpha))
        if times[-1] > arrival:
            raise ValueError(
                f"window='moving' follows a pulse inside the column, but at the last time "
                f"t={times[-1]:g} the front is beyond the bottom (n_grains={n}, reached at "
                f"t={arrival:.6g}); end the times before it or use window=True"
            )
        if options["trail_times"] is None:
            mask = np.ones(len(times), dtype=bool)
        else:
            mask = np.isin(times, np.asarray(options["trail_times"], dtype=float))
        margin = stretch * options["back_margin"]
        return cls(column, times, margin, options["lag_safety"], options["trail"], mask, stretch, protect)

    def due(self, i, span):
        """Whether the rule is evaluated before output i: always (it costs little beside the
        propagator's series)."""
        return True

    def ahead(self, edge, span, widen):
        """Where the window ends over ``span`` when grain ``edge`` is the last one moving."""
        return window_size(self.column, edge, span, airy=LONG_WAVE_LEAD, widen=widen)

    def reach(self, z_b, tau):
        """Depth beyond which an error made at depth z_b is negligible after time tau."""
        front = self.column.front_reach(z_b, tau)
        return front + self.margin * np.cbrt(np.maximum(front - z_b, 0.0)) + 2 * self.margin

    def protected(self, idx):
        """P_j: the shallowest depth measured at the outputs ``idx`` (predicted)."""
        lag = self.stretch * (self.lag_safety * self.lag_ratio * self.length[idx] + PEAK_SPAN)
        return np.minimum(self.z0[idx] - np.maximum(lag, self.trail[idx]), self.observers[idx])

    def measure(self, lo, w, needed):
        """What the rule learns from an output besides its peak: nothing."""
        return None

    def observe(self, j, z_peak, seen=None):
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

    def check(self):
        return LinearCheck(self)

    def advice(self):
        return f"the peaks lag the front more than predicted); raise lag_safety (now {self.lag_safety:g}"


class LinearCheck:
    """The check of every cut (module docstring): the cone of each cut made, from its time on."""

    def __init__(self, cone):
        self.cone = cone
        self.cuts = np.empty((2, len(cone.times)))  # (z_b, t_c) of the run's cuts, in order
        self.n_cuts = 0
        self.worst_gap = None

    def cut(self, z_b, t_c):
        self.cuts[:, self.n_cuts] = z_b, t_c
        self.n_cuts += 1

    def step(self, j, span, first, needed, seen):
        """The gap between what output j measures from depth ``needed`` on and the farthest
        reach of the cuts made before it (None: none yet)."""
        z_b, t_c = self.cuts[:, : self.n_cuts]
        if not len(z_b):
            return None
        keep = t_c < self.cone.times[j]
        if not keep.any():
            return None
        gap = -float(np.max(self.cone.reach(z_b[keep], self.cone.times[j] - t_c[keep])) - needed)
        self.worst_gap = gap if self.worst_gap is None else min(self.worst_gap, gap)
        return gap

    def report(self):
        return {"cone_worst_gap": self.worst_gap}
