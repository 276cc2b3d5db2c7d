"""The moving window of the explicit steppers (``window="moving"`` for verlet, rkn4, rk4 and
gear5), on any column with a force law: the linear ``Column`` and the ``HertzColumn``.

It mirrors :mod:`granular_column.solvers.moving` (chebyshev's moving window); what differs:

* The cut rule and its check (:mod:`.step_cone`): an error made at a cut travels no faster
  than the sound speed of the contacts it crosses, bounded by the run's energy (rigorous,
  the only bound of the linear column) and, for the Hertz column, by the wake the run
  measures behind the pulse (``speed_safety`` times its excess over the static speed in the
  rule); an Airy tail of ``back_margin`` (default 8) grains per cube root of its travel
  rides ahead. What is measured at each later output lies ahead of the linear k=0 front, or
  of the static front from the peak of now, less a lag (``lag_safety``), and of the depth
  every observer with a ``protected(times)`` method declares (the shallowest grain, 1-based,
  it needs at each time; e.g. ``measure.sensors.Sensors``).
* The back boundary: free. The window's kernels see the law's per-contact arrays from the
  first computed grain on (the law's own restriction, ``ForceLaw.window``, passed to the
  stepper), so the top grain of the window has no force from above beyond the static load
  (G_{-1} = 0: for the Hertz law the contact above keeps its static overlap; for the linear
  law the spring above is gone, moving.py's free end).
  The window's own energy is conserved and never exceeds the column's, so the frequency
  bound, the step and the energy check of the full column stay valid.
* The time step is the full column's (fixed): safe everywhere, and the windowed run takes
  exactly the steps of the full run, so they differ only by the cut.

The rule is evaluated only when it pays (``RULE_COST``): cutting later keeps more grains and
is always safe. Two checks run with every run, as in moving.py (``MovingWindowError`` on
failure): the cone of every cut made so far, carried through the measured wake, must lie
ahead of nothing measured at each output (``step_cone.ConeCheck``), and over the last
``check_fraction`` of the outputs a second window with twice the margin and twice
the lag runs beside the first, from its state; their peaks (z_w, w_max, z_v, v_max) must
agree to ``check_tol`` (relative). The report is ``self_check`` of the result.
"""

import numpy as np

from granular_column.errors import ConfigError, MovingWindowError
from granular_column.solvers.moving import (
    PEAK_SPAN,
    check_moving_options,
    finish_report,
    record_deviation,
    self_check_report,
    window_peaks,
)
from granular_column.solvers.step_cone import SPEED_SAFETY, ConeCheck, StepCone, Wake
from granular_column.solvers.window import WINDOW_GUARD, window_size

# The options of the stepper's moving window (only in a run's options when it uses it).
# The cut rule costs about as much as this many forces on one grain (StepCone.back_edge, a few
# flows over ~200 later outputs, against one force of rkn4; docs/benchmarks.md). It is
# evaluated once the forces it could have saved since it last was (the linear front's
# advance since then, which the back edge follows, times the forces taken) reach that cost:
# a few more grains kept a few outputs longer, which is safe (the cone check tests the cuts
# made) and at most doubles the sum of both costs.
RULE_COST = 1e5

# The window ahead: grains of Airy tail per cube root of the reach beyond the reach itself
# (moving.py's AHEAD_AIRY is 8). Here none: the energy bound's reach over one interval outruns
# the tail (it bounds every contact's speed), and the guard redoes an interval over which the
# window's end did not stay at the rest level, so the window stays exact to that level
# (a lead against none: bench_window_cut's ``ahead`` table, docs/benchmarks.md). With
# window_step the lead also moves the step (the window's deepest contact sets it): the track
# then changes within the step tolerance.
AHEAD_AIRY = 0.0

MOVING_DEFAULTS: dict = {
    "back_margin": 8.0,
    "lag_safety": 1.5,
    "check_fraction": 1.0,
    "check_tol": 1e-9,
    "window_step": False,
    "speed_safety": SPEED_SAFETY,
}


class _Window:
    """The computed grains lo .. lo + m - 1 (0-based) and the stepper's state on them."""

    def __init__(self, lo, state):
        self.lo, self.state = lo, state
        self._law = None

    def law(self, base):
        """``base`` on these grains (``base.window``, made again once lo has moved)."""
        if self._law is None or self._law.lo != self.lo:
            self._law = base.window(self.lo)
        return self._law


class SteppingRun:
    """The moving-window driver of a stepper (module docstring)."""

    def __init__(self, solver, times, observers):
        self.solver, self.column = solver, solver.column
        self.times = np.asarray(times, dtype=float)
        opts = solver.options
        check_moving_options(opts, self.column.n_grains)
        self.window_step = opts["window_step"]
        if not isinstance(self.window_step, (bool, np.bool_)):
            raise ConfigError(f"window_step must be true or false, got window_step={self.window_step!r}")
        if self.window_step and self.solver.law.linear:
            raise ConfigError("window_step needs a nonlinear column (its frequency bound by depth)")
        self.energy = solver.energy_bound()
        protect = np.full(len(self.times), np.inf)
        for obs in observers:
            if hasattr(obs, "protected"):
                protect = np.minimum(protect, np.asarray(obs.protected(self.times), dtype=float))
        self.protect = protect
        safety = opts["speed_safety"]
        if not (isinstance(safety, (int, float)) and np.isfinite(safety) and safety >= 0):
            raise ConfigError(f"speed_safety must be a finite number >= 0, got speed_safety={safety!r}")
        args = (self.column, self.times, self.energy, opts["back_margin"], opts["lag_safety"], protect)
        self.cone = StepCone(*args, speed_safety=safety)
        self.shadow_cone = StepCone(*args, stretch=2.0, speed_safety=safety)
        self.cone_check = ConeCheck(self.cone)
        self.measures_wake = hasattr(self.column, "sound_speed_suffix")
        n_check = int(np.ceil(opts["check_fraction"] * len(self.times)))
        enough = n_check and len(self.times) >= 3
        self.fork = len(self.times) - max(n_check, 2) if enough else len(self.times)
        self.report = self_check_report("free", opts, self.times, self.fork)

    def _advance(self, win, span, end=None):
        """Advance over ``span``; ahead, the window ends as moving.py's does: the reach of the
        last moving grain, AHEAD_AIRY of its Airy tail (here none) and the guard (the interval
        redone with twice the span ahead until the guard stays at rest), or first at ``end``
        where given (the shadow takes the main window's: the same front). Returns where it
        ended."""
        solver, n = self.solver, self.column.n_grains
        w, v = solver.fields(win.state)
        law = win.law(solver.law)
        widen = 1.0
        while True:
            if end is None:
                edge = win.lo + solver.edge(w, v)
                end = window_size(
                    self.column, edge, span, solver.initial_energy, airy=AHEAD_AIRY, widen=widen
                )
            m = max(int(end) - win.lo, len(w))
            if self.window_step:  # the step of the window's deepest contact (a shadow: the same)
                solver.follow_window(win.lo + m)
            new = solver.advance(solver.resize(win.state, m), span, law)  # resize copies
            if win.lo + m >= n or solver.quiet(*solver.fields(new)):
                break
            widen, end = 2 * widen, None
        win.state = new
        return win.lo + m

    def _cut(self, win, cone, i, t_c):
        z_b = cone.back_edge(i, t_c)
        m = len(self.solver.fields(win.state)[0])
        lo = min(max(win.lo, int(np.floor(z_b)) - 1), win.lo + m - 2 * WINDOW_GUARD)
        if lo <= win.lo:
            return None
        win.state = self.solver.drop(win.state, lo - win.lo)
        win.lo = lo
        return lo + 1

    def _check(self, win, t):
        """The driver's energy check on the window's own energy."""
        self.solver.check_state(win.state, t, win.law(self.solver.law))

    def stream(self, w0, v0):
        solver, times = self.solver, self.times
        m = min(self.column.n_grains, solver.edge(w0, v0) + WINDOW_GUARD)
        win = _Window(0, solver.start(w0[:m], v0[:m]))
        shadow = None
        t_now = 0.0
        last_cut, waste = 0, 0.0  # the output at which the cut rule was last evaluated, since then
        for i, t in enumerate(times):
            span = t - t_now
            if i == self.fork + 1 and self.fork < len(times) - 1:
                shadow = _Window(win.lo, solver.copy(win.state))
            if span > 0:
                forces = span / solver.options["dt"] * solver.matvecs_per_step
                waste += (self.cone.z0[i] - self.cone.z0[last_cut]) * forces
                cut = waste >= RULE_COST
                if cut:  # both windows' rules one after the other, while the tables are in cache
                    last_cut, waste = i, 0.0
                    z_b = self._cut(win, self.cone, i, t_now)
                    if z_b is not None:
                        self.cone_check.cut(z_b)
                    if shadow is not None:
                        self._cut(shadow, self.shadow_cone, i, t_now)
                end = self._advance(win, span)
                if shadow is not None:
                    self._advance(shadow, span, end)
                t_now = t
            w, v = solver.fields(win.state)
            self._check(win, t)
            track = window_peaks(win.lo, w, v)
            self._check_cone(i, span, win.lo, w, min(track[0], track[2]))
            if shadow is not None:
                record_deviation(self.report, track, window_peaks(shadow.lo, *solver.fields(shadow.state)))
            self.report["window_max"] = max(self.report["window_max"], len(w))
            try:
                yield t, win.lo, w, v
            except GeneratorExit:  # an observer stopped the run: check what it saw
                self._finish(win)
                raise
        self._finish(win)

    def _finish(self, win):
        """The checks' verdict on the outputs so far (at the end, or when the run is stopped)."""
        self.report.update(cone_worst_gap=self.cone_check.worst_gap, wake_ratio_max=self.cone_check.rho_max)
        window = len(self.solver.fields(win.state)[0])
        finish_report(
            self.report, window, self.cone.lag_ratio, win.lo, f"twice the margin ({self.solver.name})"
        )

    def _check_cone(self, j, span, lo, w, z_peak):
        """The cone check of output j (step_cone.ConeCheck: the reach of every live cut against
        the measured span, from depth ``needed`` on); the cones see its wake and its peak."""
        needed = min(z_peak - PEAK_SPAN, self.protect[j])
        wake = None
        if self.measures_wake:  # the ratios of the contacts behind the span alone
            wake = Wake.measured(self.column, lo, w, needed)
        gap = self.cone_check.step(max(span, 0.0), lo + 1, needed, wake)
        self.cone.observe(j, z_peak, wake)
        self.shadow_cone.observe(j, z_peak, wake)
        if gap is not None and gap < 0:
            raise MovingWindowError(
                f"moving window ({self.solver.name}): at t={self.times[j]:g} the measured span starts at "
                f"depth {needed:.1f}, {-gap:.1f} grains inside the cone of a cut made earlier (the peaks "
                f"lag the front more than predicted, or the wake is faster); raise lag_safety (now "
                f"{self.cone.lag_safety:g}) or speed_safety (now {self.cone.speed_safety:g})"
            )
