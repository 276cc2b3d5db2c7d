"""The entry points of a run: :func:`simulate` (the fields at given times), :func:`observe`
(one run, measured by :class:`Observer` s while it goes) and :func:`stable_dt`, over the
methods that :mod:`granular_column.solvers.base` registers."""

import time
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from granular_column.models.column import Column
from granular_column.solvers.base import METHODS, SimulationResult, get_method


def check_times(times):
    """``times`` as a float array; ValueError unless 1-d, non-empty, finite, >= 0 and sorted."""
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size == 0:
        raise ValueError(f"times must be a non-empty 1-d sequence, got shape {times.shape}")
    if not np.all(np.isfinite(times)):
        raise ValueError(f"times must be finite, got {times[~np.isfinite(times)][:3]}")
    if times[0] < 0:
        raise ValueError(f"times must be >= 0, got times[0]={times[0]:g}")
    if np.any(np.diff(times) < 0):
        raise ValueError("times must be sorted in increasing order")
    return times


def _check_state(column, name, x):
    x = np.asarray(x, dtype=float)
    if x.shape != (column.n_grains,):
        raise ValueError(f"{name} must have shape ({column.n_grains},), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} must be finite")
    return x


def simulate(column: Column, times, method: str = "chebyshev", w0=None, v0=None, progress=None, **options):
    """Integrate ``column`` from (w0, v0) at t=0 and return the fields at ``times``.

    ``column`` is a linear :class:`Column` or a nonlinear ``HertzColumn`` (which the exact
    methods refuse).

    ``w0`` and ``v0`` default to the paper's kick (w = 0, w_1' = 1). ``method`` is a key of
    :data:`METHODS`; ``options`` are the method's own (unknown ones are an error).
    ``progress(t, t_end)``, if given, is called after every output. It is :func:`observe`
    with one observer, :class:`Fields`.
    """
    times = check_times(times)
    fields = Fields(column.n_grains, len(times))
    run = observe(column, times, [fields], method, w0, v0, progress, **options)
    w, v, active = run.results[0]
    return SimulationResult(times, w, v, method, run.options, run.wall_time, run.work, active, run.self_check)


@dataclass
class ObservedRun:
    """What :func:`observe` did: the times reached, each observer's ``result()`` (in the
    order given), and, as in :class:`SimulationResult`, the options, wall time, work and
    self-check."""

    times: np.ndarray
    results: list
    method: str
    options: dict
    wall_time: float
    work: dict
    self_check: dict = field(default_factory=dict)


@runtime_checkable
class Observer(Protocol):
    """What :func:`observe` asks of an observer. ``observe(t, first, w, v)`` is called at each
    of its ``times`` (None: every time of the run; else among the run's) with the fields of the
    computed grains ``first .. first + len(w) - 1`` (0-based; every other grain is at rest, or
    dropped behind a moving window); the arrays are the solver's own, to copy if kept. If it
    returns True, the run stops once every observer has seen that time (an observer that
    finds the run invalid raises instead). ``result()`` gives what it measured. An observer
    may also declare ``protected(times)``: the shallowest grain (1-based) it needs at each
    time, which a moving window keeps (read once, or before each interval where it declares
    ``protection_moves`` True); and ``sub_samples``, samples inside the intervals
    (:mod:`granular_column.solvers.sub_samples`)."""

    times: object  # None, or the times it observes

    def observe(self, t: float, first: int, w: np.ndarray, v: np.ndarray) -> bool | None: ...

    def result(self): ...


def observe(
    column: Column, times, observers, method: str = "chebyshev", w0=None, v0=None, progress=None, **options
):
    """One run of ``column`` from (w0, v0) through ``times``, measured by ``observers``
    (:class:`Observer`) while it goes (the fields are never stored unless an observer stores
    them). Arguments otherwise as :func:`simulate`; returns an :class:`ObservedRun`.
    """
    cls = get_method(method)
    times = check_times(times)
    w0, v0 = _start(column, w0, v0)
    solver = cls(column, **options)
    if progress is not None:
        solver.progress = progress
    start = time.perf_counter()
    reached = solver.observe(w0, v0, times, observers)
    wall = time.perf_counter() - start
    check = dict(getattr(solver, "self_check", {}))
    results = [obs.result() for obs in observers]
    return ObservedRun(reached, results, method, dict(solver.options), wall, dict(solver.work), check)


class Fields:
    """Observer: the fields on the whole column at every time of the run, what :func:`simulate`
    returns; ``result()`` is (w, v, active), ``active`` the grains computed at each time."""

    times = None

    def __init__(self, n_grains, n_times):
        self.w = np.zeros((n_times, n_grains))
        self.v = np.zeros((n_times, n_grains))
        self.active = np.empty(n_times, dtype=int)
        self.count = 0

    def observe(self, t, first, w, v):
        i = self.count
        self.w[i, first : first + len(w)] = w
        self.v[i, first : first + len(v)] = v
        self.active[i] = len(w)
        self.count += 1

    def result(self):
        i = self.count
        return self.w[:i], self.v[:i], self.active[:i]


def stable_dt(column: Column, method: str, w0=None, v0=None, **options) -> float:
    """Largest stable time step of an explicit method: its stability interval over the
    column's highest mode frequency, ``column.omega_bound(energy)``: ``omega_max`` for the
    linear column; for a nonlinear one the bound on every linearised frequency at the energy
    of (w0, v0) (default: the kick) times 1 + max_energy_growth, the most the run may reach
    (see :mod:`granular_column.models.hertz`).

    The interval is the largest omega*dt at which the method's one-step matrix for a single
    oscillator has spectral radius at most 1 + ``steppers.STEP_GROWTH``; the module docstring
    of :mod:`granular_column.solvers.steppers` gives each method's value and where it comes
    from; a damped column's interval shrinks with omega tau (same docstring). ``options`` are
    the method's own (e.g. the Gear corrector) and are checked as by
    :func:`simulate`. A windowed run computes fewer grains early on, whose highest frequency
    is lower, so this bound is safe for it too.
    """
    cls = get_method(method)
    if not cls.explicit:
        raise ValueError(
            f"method={method!r} has no time step; explicit methods: "
            f"{sorted(k for k, c in METHODS.items() if c.explicit)}"
        )
    solver = cls(column, **options)
    return solver.stable_step(*_start(column, w0, v0))


def _start(column, w0, v0):
    kick_w, kick_v = column.initial_state()
    w0 = kick_w if w0 is None else _check_state(column, "w0", w0)
    v0 = kick_v if v0 is None else _check_state(column, "v0", v0)
    return w0, v0
