"""The one moving-window driver (solvers/window/driver.py) over its two protocols: a cut rule
and a propagator written here run through it, the propagator's state is opaque to it, and the
options of the window are declared once (solvers/window/options.py)."""

import numpy as np
import pytest

from granular_column import Column, HertzColumn, stable_dt
from granular_column.errors import ConfigError, MovingWindowError
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.scenes.deep import peak_deviation
from granular_column.solvers.exact import Chebyshev
from granular_column.solvers.gear import Gear5
from granular_column.solvers.run import observe
from granular_column.solvers.steppers import RKN4
from granular_column.solvers.window import window_size
from granular_column.solvers.window.linear_cone import LinearCone
from granular_column.solvers.window.options import WINDOW_OPTIONS
from granular_column.solvers.window.wake_cone import WakeCone


class SpanCheck:
    """A check of the span rule's cuts: the cut must lie ``span`` behind what is measured (a
    ``strict`` span also asks for one more than its own, so it always fails)."""

    def __init__(self, rule):
        self.rule, self.cuts, self.worst_gap = rule, [], None

    def cut(self, z_b, t_c):
        self.cuts.append(z_b)

    def step(self, j, span, first, needed, seen):
        if not self.cuts:
            return None
        gap = needed - self.cuts[-1] - (self.rule.span + 1.0 if self.rule.strict else 0.0)
        self.worst_gap = gap if self.worst_gap is None else min(gap, self.worst_gap)
        return gap

    def report(self):
        return {"cone_worst_gap": self.worst_gap, "cuts": len(self.cuts)}


class SpanRule:
    """A third cut rule: keep ``span`` grains behind the linear front z0 of the next output."""

    options = {"check_fraction": 0.5, "span": 800.0, "strict": False}
    shadow_note = "twice the span"

    def __init__(self, column, times, span, strict, stretch):
        self.column, self.span, self.strict = column, span * stretch, strict
        self.z0 = np.maximum(theory.front_position(times, column.alpha), 1.0)
        self.protect = np.full(len(times), np.inf)
        self.lag_ratio = 0.0

    @classmethod
    def check_options(cls, options, n_grains):
        if not options["span"] > 0:
            raise ValueError(f"span must be > 0, got span={options['span']!r}")

    @classmethod
    def for_run(cls, solver, times, options, protect, stretch=1.0):
        return cls(solver.column, times, options["span"], options["strict"], stretch)

    def due(self, i, span):
        return i % 3 == 0

    def back_edge(self, i, t_c):
        return float(self.z0[i] - self.span)

    def ahead(self, edge, span, widen):
        return window_size(self.column, edge, span, airy=8.0, widen=widen)

    def measure(self, lo, w, needed):
        return None

    def observe(self, j, z_peak, seen):
        self.lag_ratio = max(self.lag_ratio, float(self.z0[j] - z_peak))

    def check(self):
        return SpanCheck(self)

    def advice(self):
        return f"raise span (now {self.span:g})"


class SpanChebyshev(Chebyshev):
    cut_rule = SpanRule


class SpanRKN4(RKN4):
    cut_rule = SpanRule


def run(solver, column, times):
    w0, v0 = column.initial_state()
    track = PeakTrack(times)
    solver.observe(w0, v0, times, [track])
    return track.result()


def times_to(column, depth):
    return np.arange(10.0, float(theory.front_arrival_time(depth, column.alpha)), 10.0)


@pytest.mark.parametrize("cls", [SpanChebyshev, SpanRKN4])
def test_a_cut_rule_written_here_runs_through_the_one_driver(cls):
    column = HertzColumn(1.5, 6000, 1.0) if cls is SpanRKN4 else Column(2.0, 6000)
    times = times_to(column, 5000)
    options = {"dt": 0.5 * stable_dt(column, "rkn4")} if cls is SpanRKN4 else {}
    growing = run(cls(column, window=True, **options), column, times)
    solver = cls(column, window="moving", **options)
    assert set(cls.moving_defaults) == {*WINDOW_OPTIONS, "check_fraction", "span", "strict"} | (
        {"back_bc"} if cls is SpanChebyshev else {"window_step"}
    )
    moving = run(solver, column, times)
    check = solver.self_check
    assert peak_deviation(moving, growing) < 1e-8  # 800 grains behind the front: far behind the peaks
    assert check["first_grain_at_end"] > 3000 and check["window_max"] < 2000
    assert check["cuts"] > 10 and check["cone_worst_gap"] > 0  # the rule's own check, its report
    assert check["check_outputs"] == np.ceil(len(times) / 2) - 1 and check["check_max_dev"] < 1e-9
    with pytest.raises(ValueError, match="span=-1"):
        run(cls(column, window="moving", span=-1.0, **options), column, times)


def test_the_driver_raises_where_the_rules_check_fails():
    column = Column(2.0, 6000)
    times = times_to(column, 3000)
    with pytest.raises(MovingWindowError, match=r"moving window \(chebyshev\).*raise span \(now 800\)"):
        run(SpanChebyshev(column, window="moving", strict=True), column, times)


class Boxed:
    """A state the driver cannot read: the propagator's, with a part of its own (the time)."""

    def __init__(self, inner, elapsed):
        self.inner, self.elapsed = inner, elapsed


def boxed(cls):
    """``cls`` on Boxed states: the driver's calls get and give Boxed ones; the solver's own
    inner calls (a stepper's advance reads its fields) pass its own state through."""

    def inner(state):
        return state.inner if isinstance(state, Boxed) else state

    def box(state, new, span=0.0):
        return Boxed(new, state.elapsed + span) if isinstance(state, Boxed) else new

    class BoxedSolver(cls):
        def start(self, w, v):
            return Boxed(super().start(w, v), 0.0)

        def fields(self, state):
            return super().fields(inner(state))

        def resize(self, state, m):
            return box(state, super().resize(inner(state), m))

        def copy(self, state):
            return box(state, super().copy(inner(state)))

        def drop(self, state, k):
            return box(state, super().drop(inner(state), k))

        def check_state(self, state, t, law=None):
            super().check_state(inner(state), t, law)

        def advance(self, state, span, law=None):
            new = box(state, super().advance(inner(state), span, law), span)
            if isinstance(new, Boxed):
                self.advanced = max(getattr(self, "advanced", 0.0), new.elapsed)
            return new

    return BoxedSolver


@pytest.mark.parametrize(
    "cls, column, options",
    [
        (Chebyshev, Column(5.0, 4000), {"back_bc": "coast", "back_margin": 2.0}),  # the ghost: its time
        (RKN4, HertzColumn(1.5, 4000, 100.0), {"window_step": True}),
        (Gear5, HertzColumn(1.5, 3000, 1.0), {}),
    ],
)
def test_the_propagators_state_is_opaque_to_the_driver(cls, column, options):
    """A propagator whose state the driver cannot read (as dense output would grow it) runs
    the same window bit for bit: the driver only passes its state back to its methods."""
    times = times_to(column, 2500)
    if cls is not Chebyshev:
        options = {"dt": 0.5 * stable_dt(column, cls.name), **options}
    plain, box = cls(column, window="moving", **options), boxed(cls)(column, window="moving", **options)
    reference, track = run(plain, column, times), run(box, column, times)
    assert np.array_equal(track.to_numpy(), reference.to_numpy())
    assert box.self_check == plain.self_check and box.work == plain.work
    assert box.self_check["first_grain_at_end"] > 500 and box.advanced == pytest.approx(times[-1])


def test_the_window_options_are_declared_once():
    """The driver's options and defaults are the same for both solvers; each adds its rule's
    and its propagator's own; a moving option outside window='moving' is refused."""
    for cls, rule, own in (
        (Chebyshev, LinearCone, {"back_bc": "free"}),
        (RKN4, WakeCone, {"window_step": False}),
    ):
        assert cls.cut_rule is rule
        assert cls.moving_defaults == {**WINDOW_OPTIONS, **rule.options, **own}
    assert LinearCone.options["check_fraction"] == 0.1 and WakeCone.options["check_fraction"] == 1.0
    with pytest.raises(ConfigError, match=r"\['back_margin'\]"):
        Chebyshev(Column(2.0, 100), back_margin=4.0)
    assert "back_margin" not in Chebyshev(Column(2.0, 100)).options


class Keep:
    """An observer that needs grain 1000 on (1-based) at every time."""

    times = None

    def observe(self, t, first, w, v):
        self.first = first

    def protected(self, times):
        return np.full(len(times), 1000.0)

    def result(self):
        return self.first


@pytest.mark.parametrize("method", ["chebyshev", "rkn4"])
def test_both_cones_keep_what_an_observer_protects(method):
    column = Column(2.0, 6000)
    times = times_to(column, 5000)
    options = {} if method == "chebyshev" else {"dt": 0.5 * stable_dt(column, method)}
    free = observe(column, times, [PeakTrack(times)], method, window="moving", **options)
    kept = observe(column, times, [PeakTrack(times), Keep()], method, window="moving", **options)
    assert free.self_check["first_grain_at_end"] > 3000
    assert kept.results[1] == kept.self_check["first_grain_at_end"] <= 999  # grain 1000 is index 999
    assert peak_deviation(kept.results[0], free.results[0]) < 1e-10
