"""The one driver of the moving window (``window="moving"``): :class:`WindowRun`, over a
propagator (:class:`Propagator`: the solver, chebyshev or a stepper) and a cut rule
(:class:`CutRule`: the solver's ``cut_rule``, :class:`.linear_cone.LinearCone` or
:class:`.wake_cone.WakeCone`).

Before each output interval the rule (when it is ``due``) gives the deepest first grain the
window may keep (``back_edge``); the grains above it are dropped (``drop``), at most down to
2 WINDOW_GUARD grains above the window's end. Ahead, the window ends where the rule's
``ahead`` says (the reach of the last moving grain, with a lead); the interval is redone with
twice the span ahead until its last WINDOW_GUARD grains stay at rest (``quiet``), as the
growing window does. The propagator steps the window's grains under the law's restriction
to them (``law.window(lo)``, made again once lo has moved). Its state is opaque: the driver
only passes it back to the propagator's methods. With ``window_step`` (the steppers) the
step follows the window's deepest contact (``follow_window``).

After each output the rule learns from it (``measure``, ``observe``: the lag of the peaks,
the wake) and the check of every cut made (``CutRule.check()``) compares their cones with
what the output measures: the peaks and what the rule and the observers protect (an
observer's ``protected(times)``: the shallowest grain, 1-based, it needs at each time); a
cut inside the measured span raises :class:`~granular_column.errors.MovingWindowError`. The
self-check (:mod:`.check`): over the last ``check_fraction`` of the outputs a shadow window
forked from the run's state runs beside it, under the rule stretched twice and with the run's
window end (the same front: under ``window_step`` the same step), and the peaks of the two
must agree to ``check_tol``. The report is the run's ``self_check``.
"""

from typing import Protocol

import numpy as np

from granular_column.errors import ConfigError, MovingWindowError
from granular_column.solvers import sub_samples
from granular_column.solvers.window import PEAK_SPAN, WINDOW_GUARD
from granular_column.solvers.window.check import (
    SHADOW_STRETCH,
    finish_report,
    fork_output,
    record_deviation,
    self_check_report,
    window_peaks,
)
from granular_column.solvers.window.options import check_window_options


class Propagator(Protocol):
    """What the driver asks of a solver (``Solver`` and ``Stepper`` give the defaults)."""

    column: object  # the column (its n_grains; the rule reads the rest)
    law: object  # the column's force law: ``law.window(lo)`` is its restriction to grains lo ..
    options: dict  # the run's options (the window's among them)
    name: str

    def start(self, w, v): ...  # the state of the fields (w, v) on their grains
    def fields(self, state): ...  # (w, v) of a state: the solver's own arrays
    def resize(self, state, m): ...  # a copy on m grains (padded with grains at rest)
    def copy(self, state): ...
    def drop(self, state, k): ...  # the state without its first k grains
    def advance(self, state, span, law): ...  # the state after span, under the window's law
    def blocks(self, m, lo): ...  # A on the m grains from lo (the exact propagators')
    def edge(self, w, v) -> int: ...  # the leading grains above the rest level
    def quiet(self, w, v) -> bool: ...  # the last WINDOW_GUARD grains at rest
    def check_state(self, state, t, law): ...  # the run's check of the window's state (its energy)

    # with sub-samples (solvers.sub_samples, the kick-drift steppers): advance(..., samples=request)
    # and sampled(state), the (w, v) it sampled

    # with the option window_step (the steppers): follow_window(depth), the step of the window


class CutRule(Protocol):
    """What the driver asks of a cut rule (one per window: the shadow's is stretched twice)."""

    options: dict  # the rule's own options of window="moving" (class attribute)
    protect: np.ndarray  # the shallowest depth measured at each output besides the peaks
    lag_ratio: float
    shadow_note: str  # what the shadow has more of (for the self-check's message)

    @classmethod
    def check_options(cls, options, n_grains): ...
    @classmethod
    def for_run(cls, solver, times, options, protect, stretch=1.0): ...
    def due(self, i, span) -> bool: ...  # evaluate the rule before output i?
    def back_edge(self, i, t_c) -> float: ...  # the deepest first grain (1-based) from t_c
    def ahead(self, edge, span, widen) -> float: ...  # where the window ends over span
    def measure(self, lo, w, needed): ...  # what the rule learns from an output (or None)
    def observe(self, j, z_peak, seen): ...
    def check(self): ...  # the check of its cuts: cut(z_b, t_c), step(...), report()
    def reprotect(self, protect): ...  # the observers' protection, read again (a sampler's)
    def advice(self) -> str: ...  # what to raise when the check fails


class Window:
    """The computed grains lo .. lo + m - 1 (0-based) and the propagator's state on them."""

    def __init__(self, lo, state):
        self.lo, self.state = lo, state
        self._law = None

    def law(self, base):
        """``base`` on these grains (``base.window``, made again once lo has moved)."""
        if self._law is None or self._law.lo != self.lo:
            self._law = base.window(self.lo)
        return self._law


def observer_protection(observers, times):
    """The shallowest grain (1-based) the observers' ``protected(times)`` declare at each
    output (inf: none)."""
    protect = np.full(len(times), np.inf)
    for obs in observers:
        if hasattr(obs, "protected"):
            protect = np.minimum(protect, np.asarray(obs.protected(times), dtype=float))
    return protect


class WindowRun:
    """The moving window of one run of ``solver`` (a :class:`Propagator`) under ``rule`` (a
    :class:`CutRule` class) through ``times``, keeping what ``observers`` protect."""

    def __init__(self, solver, rule, times, observers=()):
        self.solver, self.column = solver, solver.column
        self.times = np.asarray(times, dtype=float)
        opts = solver.options
        check_window_options(opts)
        rule.check_options(opts, self.column.n_grains)
        self.window_step = opts.get("window_step", False)
        if self.window_step and solver.law.linear:
            raise ConfigError("window_step needs a nonlinear column (its frequency bound by depth)")
        self.observers = observers
        self.sampling = sub_samples.samplers(observers)
        if self.sampling:
            sub_samples.check_support(solver)
        # an observer whose protection changes as the run goes (a sampler's ends with its record)
        self.refresh = any(getattr(obs, "protection_moves", False) for obs in observers)
        protect = self.protect = observer_protection(observers, self.times)
        stretch = opts["cut_stretch"]
        self.cone = rule.for_run(solver, self.times, opts, protect, stretch=stretch)
        self.shadow_cone = rule.for_run(solver, self.times, opts, protect, stretch=SHADOW_STRETCH * stretch)
        self.cuts = self.cone.check()
        self.fork = fork_output(opts["check_fraction"], len(self.times))
        self.report = self_check_report(opts.get("back_bc", "free"), opts, self.times, self.fork)

    def advance(self, win, span, cone, end=None, request=None):
        """Advance ``win`` over ``span``; it ends where ``cone.ahead`` says, or first at ``end``
        where given (the shadow takes the main window's), redone with twice the span ahead
        until its guard stays at rest; ``request``: the sub-samples (``sub_samples.Request``)
        of the interval. Returns where it ended."""
        solver, n = self.solver, self.column.n_grains
        w, v = solver.fields(win.state)
        law = win.law(solver.law)
        widen = 1.0
        while True:
            if end is None:
                end = cone.ahead(win.lo + solver.edge(w, v), span, widen)
            m = max(int(end) - win.lo, len(w))
            if self.window_step:  # the step of the window's deepest contact (a shadow: the same)
                solver.follow_window(win.lo + m)
            new = solver.advance(solver.resize(win.state, m), span, law, **sub_samples.keyword(request))
            if win.lo + m >= n or solver.quiet(*solver.fields(new)):
                break
            widen, end = 2 * widen, None
        win.state = new
        return win.lo + m

    def reprotect(self):
        """The observers' protection read again before each interval, where one declares
        ``protection_moves`` (a sampler's ends with its record, which the run decides as it
        goes): both rules protect it from now on. Most intervals move no output's protection
        (a record's predicted end moves within an interval): the rules keep theirs then."""
        protect = observer_protection(self.observers, self.times)
        if np.array_equal(protect, self.protect):
            return
        self.protect = protect
        self.cone.reprotect(protect)
        self.shadow_cone.reprotect(protect)

    def cut(self, win, cone, i, t_c):
        """Drop the grains above the rule's back edge; the new first grain (1-based), or None."""
        z_b = cone.back_edge(i, t_c)
        m = len(self.solver.fields(win.state)[0])
        lo = min(max(win.lo, int(np.floor(z_b)) - 1), win.lo + m - 2 * WINDOW_GUARD)
        if lo <= win.lo:
            return None
        win.state = self.solver.drop(win.state, lo - win.lo)
        win.lo = lo
        return lo + 1

    def stream(self, w0, v0):
        """Yield ``(t, first, w, v)`` at each output (``Solver.stream``)."""
        solver, times = self.solver, self.times
        m = min(self.column.n_grains, solver.edge(w0, v0) + WINDOW_GUARD)
        win = Window(0, solver.start(w0[:m], v0[:m]))
        shadow = None
        t_now = 0.0
        for i, t in enumerate(times):
            span = t - t_now
            if i == self.fork + 1 and self.fork < len(times) - 1:
                shadow = Window(win.lo, solver.copy(win.state))
            if span > 0:
                request = sub_samples.Request.collect(self.sampling, t_now, t) if self.sampling else None
                if self.refresh:  # what the observers protect from now on
                    self.reprotect()
                if self.cone.due(i, span):  # both windows' rules, while the tables are in cache
                    z_b = self.cut(win, self.cone, i, t_now)
                    if z_b is not None:
                        self.cuts.cut(z_b, t_now)
                    if shadow is not None:
                        self.cut(shadow, self.shadow_cone, i, t_now)
                end = self.advance(win, span, self.cone, request=request)
                if request is not None:
                    request.deliver(*solver.sampled(win.state))
                if shadow is not None:
                    self.advance(shadow, span, self.shadow_cone, end)
                t_now = t
            solver.check_state(win.state, t, win.law(solver.law))
            w, v = solver.fields(win.state)
            track = window_peaks(win.lo, w, v)
            self.check_cuts(i, span, win.lo, w, min(track[0], track[2]))
            if shadow is not None:
                record_deviation(self.report, track, window_peaks(shadow.lo, *solver.fields(shadow.state)))
            self.report["window_max"] = max(self.report["window_max"], len(w))
            try:
                yield t, win.lo, w, v
            except GeneratorExit:  # an observer stopped the run: check what it saw
                self.finish(win)
                raise
        self.finish(win)

    def finish(self, win):
        """The checks' verdict on the outputs so far (at the end, or when the run is stopped)."""
        self.report.update(self.cuts.report())
        window = len(self.solver.fields(win.state)[0])
        finish_report(self.report, window, self.cone.lag_ratio, win.lo, self.cone.shadow_note)

    def check_cuts(self, j, span, lo, w, z_peak):
        """The check of output j: the reach of every cut against the span measured from depth
        ``needed`` on; the rules then learn from the output."""
        needed = min(z_peak - PEAK_SPAN, self.cone.protect[j])
        seen = self.cone.measure(lo, w, needed)  # (the wake behind the span)
        gap = self.cuts.step(j, max(span, 0.0), lo + 1, needed, seen)
        self.cone.observe(j, z_peak, seen)
        self.shadow_cone.observe(j, z_peak, seen)
        if gap is not None and gap < 0:
            raise MovingWindowError(
                f"moving window ({self.solver.name}): at t={self.times[j]:g} the measured span starts at "
                f"depth {needed:.1f}, {-gap:.1f} grains inside the cone of a cut made earlier "
                f"({self.cone.advice()})"
            )
