"""The wake cone: the cut rule of the steppers' moving window (``cut_rule = WakeCone``), on any
column with a force law, one of the two implementations of the driver's cut-rule protocol
(:mod:`.driver`; the other is :mod:`.linear_cone`): where the back edge may be cut, and the
check of every cut made.

An error made at depth z_b at time t_c is taken to be negligible beyond

    R(z_b, tau) = F + K (F - z_b)^(1/3) + 2 K,

K = ``back_margin``, the dispersive tail of :mod:`.linear_cone`, and F the front of the cut: the
depth the fastest wave from z_b reaches after tau. Nothing travels faster than the sound
speed of the contacts it crosses, and two bounds on that speed are taken, the smaller
wherever both hold:

* the energy bound: ``column.front_reach(z, tau, E)`` at the run's energy bound E (for the
  Hertz column the sound speed at the largest overlap that energy allows, d_max(n); for the
  linear column, which has only this one, z^(gamma/2)). Rigorous, but deep down it lets the
  whole energy sit in one contact: at eps = 1e4 it outruns the solitary wave by 3-50 %,
  so its cone catches the pulse from 5e4 grains behind over a run of 1e5 time units;
* the wake bound (a column with ``sound_speed_suffix``: the Hertz column): the contacts a
  cut's front crosses lie behind the pulse, in its wake, where the column is near its static
  state. Each output measures the ratio rho of each such contact's sound speed to its static
  one (1.0003 from 10 grains behind a solitary wave at eps = 1e4, N = 2e4; up to 1.07 in a
  slower second solitary wave far behind), and a front at F moves at most at rho times the
  static sound speed, rho the largest ratio from F - B to the measured span (B: the most the
  energy bound travels in one output interval, so nothing behind F - B reaches F sooner; a
  faster structure ahead of F counts in full). That is ``front_reach(z, rho tau, 0)``.

Two uses of the bound:

* the rule (:meth:`WakeCone.back_edge`): before each output interval, the deepest z_b whose
  cone stays behind what the later outputs will measure, P_j (:meth:`WakeCone.protected`).
  The wake of the future is taken as the wake of now, its excess over the static speed
  times ``speed_safety``; the measured span of the future lies ahead of the larger of two
  predictions, each less its lag (``lag_safety`` times the largest lag ratio seen times the
  pulse length, plus PEAK_SPAN): the linear k=0 front z0(t_j), and the static front from
  the peak of now less LOBE_JUMP pulse lengths (a solitary wave outruns the static sound
  speed; at eps = 5000 it leads z0 by 9000 grains at depth 9e5);
* the check (:class:`WakeCheck`): every cut's front, carried through the speeds measured at
  every output (the larger of those at the two outputs around each interval), must stay
  behind what each output measures. A cut whose whole reach falls behind the window's first
  grain is retired: what it disturbed is no longer computed.

On a column with travel tables (the Hertz column) both flows run in numba on its tables
(:mod:`.cone_tables`, the same arithmetic); on another (the linear column) in numpy here.

The steppers as the driver's propagator: the back boundary is free (the kernels see the law's
per-contact arrays from the first computed grain on, ``ForceLaw.window``: for the Hertz law
the contact above keeps its static overlap, for the linear law the spring above is gone), so
the window's own energy is conserved and never exceeds the column's, and the frequency bound,
the step and the energy check of the full column stay valid. The time step is the full
column's (fixed): the windowed run takes exactly the steps of the full run, so they differ
only by the cut. The rule is evaluated only when it pays (``RULE_COST``, :meth:`WakeCone.due`):
cutting later keeps more grains and is always safe. The self-check's shadow has twice the
margin, the lag and the speed safety.
"""

import math

import numpy as np

from granular_column.errors import ConfigError
from granular_column.models import theory
from granular_column.models.column import NUMBER
from granular_column.models.peak import LOBE_JUMP
from granular_column.solvers.window import LATER_OFFSETS, PEAK_SPAN, window_size
from granular_column.solvers.window.cone_tables import (
    EDGE_TRIES,
    Tables,
    later_outputs,
    merge_groups,
    suffix_max,
    wake_ratio,
)

# The wake's measured excess over the static sound speed, times this, in the rule (the check
# takes the measured speeds as they come)
SPEED_SAFETY = 2.0
# The lag ratio (z0 - z_peak) / L the rule assumes before any peak is seen: about the largest
# seen, so that the early cuts keep no more grains than they need (the cone check tests every
# cut; the grain-steps it saves: docs/benchmarks.md). The linear cone's is LINEAR_FIRST_LAG (2):
# the linear pulse lags z0 more than a solitary wave, which may lead it.
WAKE_FIRST_LAG = 1.0
# The window ahead: grains of Airy tail per cube root of the reach beyond the reach itself
# (the linear cone's LONG_WAVE_LEAD is 8: its reach is the long-wave one, which the tail
# outruns). Here none: the energy bound's reach over one interval outruns the tail (it bounds
# every contact's speed), and the guard redoes an interval over which the window's end did not
# stay at the rest level, so the window stays exact to that level (a lead against none:
# bench_window_cut's ``ahead`` table, docs/benchmarks.md). With window_step the lead also
# moves the step (the window's deepest contact sets it): the track then changes within the
# step tolerance.
ENERGY_BOUND_LEAD = 0.0
# The cut rule costs about as much as this many forces on one grain (WakeCone.back_edge, a few
# flows over ~200 later outputs, against one force of rkn4; docs/benchmarks.md). It is
# evaluated once the forces it could have saved since it last was (the linear front's
# advance since then, which the back edge follows, times the forces taken) reach that cost:
# a few more grains kept a few outputs longer, which is safe (the cone check tests the cuts
# made) and at most doubles the sum of both costs.
RULE_COST = 1e5
# The check carries cuts whose fronts lie within this many grains of each other as one group
# (WakeCheck): its reach bounds each member's, by at most this width plus the margin times its
# cube root. The live cuts of a deep run lie a fraction of a grain apart, and carrying each on
# its own was most of the check's cost (docs/benchmarks.md, "The carry in groups").
MERGE_WIDTH = 1.0


class Wake:
    """The sound-speed ratios ``ratio`` of the contacts lo, lo + 1, ... (0-based) at one output,
    behind the measured span that starts at depth ``end``: their largest from each contact on
    (a suffix maximum), at least 1. ``Wake(0, [1.0], 2)``: a wake at rest."""

    def __init__(self, lo, ratio, end):
        self.lo = lo
        self.suffix = suffix_max(np.asarray(ratio, dtype=float), self.behind(lo, len(ratio), end))

    @classmethod
    def measured(cls, column, lo, w, end):
        """The wake of a window on ``column`` whose grains lo, lo + 1, ... are displaced by
        ``w``, behind the span that starts at depth ``end``: the column's
        ``sound_speed_suffix``, the ratios and their suffix maximum in one pass."""
        wake = cls.__new__(cls)
        wake.lo = lo
        wake.suffix = column.sound_speed_suffix(w, lo, cls.behind(lo, len(w), end))
        return wake

    @staticmethod
    def behind(lo, size, end):
        """How many of the ``size`` contacts from lo on lie behind depth ``end``."""
        return min(max(math.floor(end) - 1 - lo, 0), size) if end < np.inf else size

    def ratio(self, depth):
        """The largest ratio from ``depth`` (1-based, contact n between grains n and n + 1) on;
        behind the window: the window's largest, beyond the span: the ratio just behind it."""
        if isinstance(depth, NUMBER):  # one query: without numpy's per-call cost
            return float(wake_ratio(self.suffix, self.lo, float(depth)))
        i = np.minimum(np.maximum(np.floor(depth) - 1 - self.lo, 0), len(self.suffix) - 1)  # also +-inf
        return self.suffix[i.astype(int)]


class WakeCone:
    """The cut rule of one stepper run (module docstring). ``ahead_energy``: the energy at
    which the window's end is found (None: ``energy``); ``forces_per_time``: (dt, forces per
    step) of the propagator (None: the rule is evaluated before every output interval, else
    when it pays, RULE_COST)."""

    # the rule's own options (the driver's: options.WINDOW_OPTIONS). The self-check's shadow
    # runs over the whole run: the wake bound rests on the wake each output measures, which may
    # change anywhere (a second solitary wave, contacts that open)
    options = {"check_fraction": 1.0, "speed_safety": SPEED_SAFETY}

    def __init__(
        self, column, times, energy, margin, lag_safety, protect, stretch=1.0, speed_safety=SPEED_SAFETY,
        ahead_energy=None, forces_per_time=None,
    ):  # fmt: skip
        self.column, self.times, self.energy = column, times, float(energy)
        self.margin = float(margin) * stretch
        self.lag_safety = float(lag_safety)
        self.speed_safety = float(speed_safety) * stretch
        self.stretch = stretch
        self.z0 = np.maximum(theory.front_position(times, column.alpha), 1.0)
        self.length = theory.pulse_length(self.z0, column.alpha)
        self.reprotect(protect)
        self.lag_ratio = WAKE_FIRST_LAG
        self.peak, self.t_peak = None, None  # the measured span's start at the last output
        self.wake = None  # the wake of the last output (None: the energy bound alone)
        n = column.n_grains
        self.fastest = float(column.front_reach(n, 1.0, self.energy)) - n
        # the flows on the column's travel tables in numba (the same arithmetic), if it has them
        self.tables = Tables(column, self.energy) if hasattr(column, "travel_table") else None
        self.ahead_energy = self.energy if ahead_energy is None else float(ahead_energy)
        self.forces_per_time = forces_per_time
        self.last_cut, self.waste = 0, 0.0  # the output at which the rule was last evaluated, since then
        self.shadow_note = "twice the margin"

    def reprotect(self, protect):
        """The observers' shallowest grain at each output (inf: none), and the last output of
        each protected span (the protection rises after it): where its constraint binds, the
        reach growing with time."""
        self.protect = protect
        with np.errstate(invalid="ignore"):  # inf - inf: no end
            self.span_ends = np.flatnonzero(np.diff(protect) > 0)

    @classmethod
    def check_options(cls, options, n_grains):
        safety = options["speed_safety"]
        if not (isinstance(safety, (int, float)) and np.isfinite(safety) and safety >= 0):
            raise ConfigError(f"speed_safety must be a finite number >= 0, got speed_safety={safety!r}")

    @classmethod
    def for_run(cls, solver, times, options, protect, stretch=1.0):
        """The rule of a run of ``solver`` through ``times`` (at its energy bound, its window
        ahead at its initial energy, evaluated when it pays against its forces per step at
        ``dt``); ``protect``: the observers' shallowest grain at each output; ``stretch`` 2:
        the shadow's."""
        args = (solver.column, times, solver.energy_bound(), options["back_margin"], options["lag_safety"])
        steps = (options["dt"], solver.matvecs_per_step)
        cone = cls(*args, protect, stretch, options["speed_safety"], solver.initial_energy, steps)
        cone.shadow_note = f"twice the margin ({solver.name})"
        return cone

    def due(self, i, span):
        """Whether the rule is evaluated before output i, the interval ``span`` before it: once
        the forces it could have saved since it last was reach RULE_COST."""
        if self.forces_per_time is None:
            return True
        dt, per_step = self.forces_per_time
        forces = span / dt * per_step
        self.waste += (self.z0[i] - self.z0[self.last_cut]) * forces
        if self.waste < RULE_COST:
            return False
        self.last_cut, self.waste = i, 0.0
        return True

    def ahead(self, edge, span, widen):
        """Where the window ends over ``span`` when grain ``edge`` is the last one moving."""
        return window_size(self.column, edge, span, self.ahead_energy, airy=ENERGY_BOUND_LEAD, widen=widen)

    def measure(self, lo, w, needed):
        """The wake of an output (a column with ``sound_speed_suffix``; else None: the energy
        bound alone): the ratios of the contacts behind the span measured from ``needed`` on."""
        if not hasattr(self.column, "sound_speed_suffix"):
            return None
        return Wake.measured(self.column, lo, w, needed)

    def check(self):
        return WakeCheck(self)

    def advice(self):
        return (
            f"the peaks lag the front more than predicted, or the wake is faster); raise lag_safety (now "
            f"{self.lag_safety:g}) or speed_safety (now {self.speed_safety:g}"
        )

    def front(self, z, tau, rho=None):
        """The front after ``tau`` of a wave from depth ``z``; with ``rho`` also under the wake
        bound (the static sound speed times rho), the nearer of the two."""
        front = np.asarray(self.column.front_reach(z, tau, self.energy), dtype=float)
        if rho is None:
            return front
        return np.minimum(front, self.column.front_reach(z, rho * tau, 0.0))

    def reach(self, z_b, front):
        return front + self.margin * np.cbrt(np.maximum(front - z_b, 0.0)) + 2 * self.margin

    def lookback(self, span):
        """B: the most the energy bound travels in ``span`` (at its speed beyond the last
        grain, its fastest: the speed grows with depth)."""
        return self.fastest * span

    def protected(self, idx):
        """P_j, where the measured span of each later output ``idx`` is predicted to start
        (module docstring; cone_tables._protected is the same in numba)."""
        lag = self.stretch * (self.lag_safety * self.lag_ratio * self.length[idx] + PEAK_SPAN)
        ahead = self.z0[idx]
        if self.peak is not None:  # the peak of now may be a lobe that one behind overtakes
            travel = self.column.front_reach(self.peak, self.times[idx] - self.t_peak, 0.0)
            ahead = np.maximum(ahead, travel - self.stretch * LOBE_JUMP * self.length[idx])
        return np.minimum(ahead - lag, self.protect[idx])

    def observe(self, j, z_peak, wake=None):
        self.lag_ratio = max(self.lag_ratio, float((self.z0[j] - z_peak) / self.length[j]))
        self.peak, self.t_peak, self.wake = z_peak, self.times[j], wake

    def back_edge(self, i, t_c):
        """Deepest first computed depth z_b (1-based) allowed from time t_c, next output i.
        With a wake, the cone from z_b moves at the predicted ratio of the wake from z_b - B on
        (it falls with depth), so z_b is valid if the edge found with that ratio lies no
        shallower. Tried from the ratio just behind the measured span (the deepest edge)
        down; if none of a few is valid, the window's largest ratio, valid everywhere."""
        if self.tables is not None:  # the same in one numba call
            seen = self.peak is not None
            peak = (float(self.peak), self.t_peak) if seen else (0.0, 0.0)
            args = (self.z0, self.length, self.protect, self.times, seen, *peak)
            args += (self.stretch, self.lag_safety, self.lag_ratio)
            edge = (self.margin, self.wake, self.speed_safety, self.fastest)
            return self.tables.back_edge(i, t_c, LATER_OFFSETS, self.span_ends, args, edge)
        idx = later_outputs(i, len(self.times), LATER_OFFSETS, self.span_ends)
        tau = self.times[idx] - t_c
        target = self.protected(idx)
        if self.wake is None:
            return self._edge(target, tau, None)
        span = self.times[i] - t_c
        rho = float(self.wake.ratio(np.inf))
        for _ in range(EDGE_TRIES):
            z_b = self._edge(target, tau, self.predicted(rho))
            measured = float(self.wake.ratio(z_b - self.lookback(span)))
            if measured <= rho:
                return z_b
            rho = measured
        return self._edge(target, tau, self.predicted(float(self.wake.ratio(-np.inf))))

    def predicted(self, rho):
        """The ratio the rule assumes for a wake measured at ``rho``: its excess times
        speed_safety."""
        return 1.0 + self.speed_safety * (rho - 1.0)

    def _edge(self, target, tau, rho):
        # the flow backwards (zero margin), then the margin taken off at its travel (an upper
        # bound on the travel from the shallower edge where the speed grows with depth; the
        # cone check tests the result; cone_tables._edge is the same in numba)
        z_free = self.back(target, tau, rho)
        edge = target - self.margin * np.cbrt(np.maximum(target - z_free, 0.0)) - 2 * self.margin
        z_b = np.where(edge > 1.0, self.back(edge, tau, rho), 0.0)
        return float(z_b.min())

    def back(self, z, tau, rho=None):
        """The deepest depth from which :meth:`front` reaches no further than ``z`` in time
        ``tau`` (the flow backwards: the deeper of the two bounds'); 0 where none below grain
        1 does."""
        z = np.maximum(z, 1.0)
        start = self.column.front_reach(z, -tau, self.energy)
        if rho is not None:
            start = np.maximum(start, self.column.front_reach(z, -rho * tau, 0.0))
        return np.where(start > 1.0, start, 0.0)  # also 0 where nan


class WakeCheck:
    """The check of every cut (module docstring): the fronts of the live cuts, carried from
    output to output through the measured wake, in groups. Cuts whose fronts together span no
    more than MERGE_WIDTH grains are carried as one group: its nearest front (``backs``), its
    farthest (``fronts``) and its shallowest origin (``origins``). The farthest moves at the
    largest ratio any member meets (from the nearest front on: the ratios' suffix maximum
    falls with depth), the nearest at the smallest, so every member's front stays between
    them, and the group's reach, from the farthest front and the shallowest origin, bounds
    every member's. The check is then as strict as cut by cut or stricter: the reach of a
    group lies beyond its members' by at most MERGE_WIDTH plus the margin times its cube root
    (the youngest cuts'; less as they age; a single cut's is its own)."""

    def __init__(self, cone):
        self.cone = cone
        self.origins, self.fronts, self.backs = np.empty(0), np.empty(0), np.empty(0)
        self.wake = None  # the previous output's
        self.worst_gap, self.rho_max = None, 1.0

    def cut(self, z_b, t_c=None):
        self.origins = np.append(self.origins, z_b)
        self.fronts = np.append(self.fronts, z_b)
        self.backs = np.append(self.backs, z_b)

    def report(self):
        return {"cone_worst_gap": self.worst_gap, "wake_ratio_max": self.rho_max}

    def step(self, j, span, first, needed, wake):
        """Carry the fronts over the interval of length ``span`` that ends at this output,
        whose wake is ``wake`` (None: the energy bound alone); return the gap between what is
        measured from depth ``needed`` on and the farthest reach (None: no live cut). Retires
        the cuts reaching no further than the window's ``first`` grain (1-based)."""
        cone = self.cone
        previous, self.wake = self.wake, wake
        if not self.fronts.size:
            return None
        if cone.tables is not None:
            carried = cone.tables.carry(
                self.backs, self.fronts, self.origins, span, cone.lookback(span), wake, previous, cone.margin,
                first, MERGE_WIDTH,
            )  # fmt: skip
            self.backs, self.fronts, self.origins, farthest, rho_max = carried
        else:
            backs, fronts, rho_max = self.backs, self.fronts, 1.0
            # the largest ratio from the nearest front on, the smallest from the farthest
            fastest = slowest = None
            if wake is not None:
                back = cone.lookback(span)
                fastest, slowest = (self.ratio(wake, previous, z - back) for z in (backs, fronts))
                rho_max = float(fastest.max())
            fronts, backs = cone.front(fronts, span, fastest), cone.front(backs, span, slowest)
            reach = cone.reach(self.origins, fronts)
            farthest, live = reach.max(), reach >= first
            self.backs, self.fronts, self.origins = merge_groups(
                backs[live], fronts[live], self.origins[live], MERGE_WIDTH
            )
        self.rho_max = max(self.rho_max, rho_max)
        gap = float(needed - farthest)
        self.worst_gap = gap if self.worst_gap is None else min(self.worst_gap, gap)
        return gap

    @staticmethod
    def ratio(wake, previous, depth):
        """The larger ratio of this output's wake and the previous one's (None: none) from ``depth`` on."""
        rho = wake.ratio(depth)
        return rho if previous is None else np.maximum(rho, previous.ratio(depth))
