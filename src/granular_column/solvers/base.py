"""The shared machinery of every method: options, the active window, checks and results,
and the registry of methods (:func:`register`, :func:`get_method`); the entry points of a run
are in :mod:`granular_column.solvers.run`."""

import math
from contextlib import nullcontext
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from granular_column.errors import ConfigError, UnstableIntegrationError
from granular_column.models.column import NUMBER
from granular_column.solvers import sub_samples
from granular_column.solvers.kernels import at_rest, moving_extent, padded, padded_pair
from granular_column.solvers.laws import ColumnModel, force_law
from granular_column.solvers.window import WINDOW_GUARD, window_size
from granular_column.solvers.window.options import moving_defaults


def energy_bound(energy, growth):
    """The most energy a run from ``energy`` may reach, with the explicit methods' allowed
    ``growth`` (option max_energy_growth): what their stable steps and windows are bounded at."""
    return energy * (1 + growth)


def is_number(value) -> bool:
    """A real number, not a bool: what a numeric option must be."""
    return isinstance(value, NUMBER) and not isinstance(value, bool)


@dataclass
class SimulationResult:
    """Fields at the requested times, with what it took to compute them."""

    times: np.ndarray
    w: np.ndarray  # (len(times), n_grains) displacements
    v: np.ndarray  # (len(times), n_grains) velocities
    method: str
    options: dict
    wall_time: float
    work: dict  # e.g. steps, matvecs, grain_steps
    active: np.ndarray = field(default=None)  # grains computed for each output
    self_check: dict = field(default_factory=dict)  # what a run's own check measured, if any


class Solver:
    """Base of every method. Subclasses set ``name`` and ``defaults`` and implement
    ``advance``; a method may keep a state of its own (``start``, ``fields``, ``resize``,
    ``copy``, ``drop``: Gear's derivatives, chebyshev's ``ExactState``), which the windows only
    pass back to these methods (the moving window's propagator protocol, ``window.driver``).

    The active window: grains ahead of the wave that are still at rest (below
    ``window_tol`` times the largest initial value) are not computed. Before each output
    interval the window is extended to where a long wave can travel in that interval; after
    it, the last grains of the window must still be at rest, or the interval is redone on a
    larger window. ``window=False`` computes the whole column.
    """

    name: ClassVar[str]
    defaults: ClassVar[dict] = {}
    common_defaults: ClassVar[dict] = {"window": True, "window_tol": 1e-13}
    explicit: ClassVar[bool] = False
    linear_only: ClassVar[bool] = False  # propagates w'' = -A w: refuses a nonlinear column
    windows: ClassVar[tuple] = (True, False)  # the allowed values of the ``window`` option
    # window="moving" (solvers.window): the cut rule a method's moving window uses, and the
    # options of that window that are the method's own; ``moving_defaults``, the options only a
    # run with it carries, are the window's and the rule's with these (window.options)
    cut_rule: ClassVar = None
    window_options: ClassVar[dict] = {}
    moving_defaults: ClassVar[dict] = {}

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.cut_rule is not None:
            cls.moving_defaults = moving_defaults(cls.cut_rule, cls.window_options)

    @classmethod
    def allowed_options(cls) -> dict:
        """Every option the method takes, with its default."""
        return {**cls.common_defaults, **cls.defaults, **cls.moving_defaults}

    @classmethod
    def check_option_names(cls, names, where="options"):
        """Raise ConfigError naming ``where`` and the options in ``names`` the method does not take."""
        unknown = sorted(set(names) - set(cls.allowed_options()))
        if unknown:
            raise ConfigError(
                f"{where}: method {cls.name!r} got unknown option(s) {unknown}; "
                f"it takes {sorted(cls.allowed_options())}"
            )

    def __init__(self, column: ColumnModel, **options):
        self.check_option_names(options)
        self.column = column
        self.law = force_law(column)
        if self.linear_only and not self.law.linear:
            nonlinear = sorted(k for k, c in METHODS.items() if not c.linear_only)
            raise ConfigError(
                f"method {self.name!r} propagates the linear system w'' = -A w exactly and cannot "
                f"integrate the nonlinear {type(column).__name__} (contact forces [d]_+^alpha that "
                f"open and close); use one of {nonlinear}"
            )
        moving = self.moving_defaults if options.get("window") == "moving" else {}
        stray = [] if moving else sorted(set(self.moving_defaults) & set(options))
        if stray:
            raise ConfigError(
                f"options {stray} set the moving window, but method {self.name!r} runs with window="
                f"{options.get('window', self.common_defaults['window'])!r}; add window='moving' or drop them"
            )
        self.options = {**self.common_defaults, **self.defaults, **moving, **options}
        if not self.options["window_tol"] > 0:
            raise ValueError(f"window_tol must be > 0, got window_tol={self.options['window_tol']!r}")
        window = self.options["window"]
        if not (isinstance(window, (bool, np.bool_)) or (isinstance(window, str) and window in self.windows)):
            raise ValueError(
                f"method {self.name!r} got window={window!r}; it takes one of {list(self.windows)}"
            )
        self.work = {"matvecs": 0, "grain_matvecs": 0}
        self.check_options()
        if self.linear_only:
            self._diag, self._off = column.tridiagonal()

    def check_options(self):
        """Validate method options; subclasses raise ValueError naming the option."""

    # --- state of a method; the default is the plain pair (w, v) -------------------------
    def start(self, w, v):
        return w.copy(), v.copy()

    def fields(self, state):
        return state

    def resize(self, state, m):
        """A copy of ``state`` on ``m`` grains (cut, or padded with grains at rest)."""
        return padded_pair(*state, m)  # the plain state: (w, v), 1-D float arrays

    def copy(self, state):
        return tuple(x.copy() for x in state)

    def advance(self, state, span, law=None):
        """Advance ``state`` (on its current number of grains) by time ``span`` under ``law``
        (None: the column's; a moving window passes its own, ``ForceLaw.window``)."""
        raise NotImplementedError

    def blocks(self, m, lo=0):
        """A restricted to the ``m`` grains from lo on (0-based; the top ``m`` by default), with
        the wall just below the last."""
        return self._diag[lo : lo + m], self._off[lo : lo + m - 1]

    def count(self, m, matvecs):
        self.work["matvecs"] += matvecs
        self.work["grain_matvecs"] += m * matvecs

    # --- driver ------------------------------------------------------------------------
    def observe(self, w0, v0, times, observers):
        """Run from (w0, v0) through ``times``, showing each observer the fields at its own
        times (see :func:`granular_column.solvers.run.observe`); stop after the first time at
        which an observer asks to. Returns the times the run reached."""
        wanted = [_observer_mask(obs, times) for obs in observers]
        outputs = self.stream(w0, v0, times, observers)  # a moving window asks them (``protected``)
        for i, (t, first, w, v) in enumerate(outputs):
            stop = False
            for obs, mask in zip(observers, wanted, strict=True):
                if mask[i] and obs.observe(t, first, w, v):
                    stop = True
            if stop:
                outputs.close()
                return times[: i + 1]
        return times

    def stream(self, w0, v0, times, observers=()):
        """Yield ``(t, first, w, v)`` for each output time: the fields of the computed grains
        ``first .. first + len(w) - 1`` (0-based); every other grain is at rest (w = v = 0)
        for the growing window. The arrays are the solver's own: copy them to keep them.
        ``observers`` (:class:`Observer`): a moving window keeps what they protect.
        """
        n = self.column.n_grains
        self._start_run(w0, v0)
        windowed = self.options["window"]
        sampling = sub_samples.samplers(observers)  # observers that sample inside the intervals
        if sampling:
            sub_samples.check_support(self)
        # a margin below the moving grains: a state may hold more than (w, v) (Gear's higher
        # derivatives of the kick reach two grains further down)
        m = min(n, self.edge(w0, v0) + WINDOW_GUARD) if windowed else n
        state = self.start(w0[:m], v0[:m])
        t_now = 0.0
        for t in times:
            span = t - t_now
            if span > 0:
                request = sub_samples.Request.collect(sampling, t_now, t) if sampling else None
                if windowed:
                    state = self._advance_windowed(state, span, request)
                else:
                    state = self.advance(state, span, **sub_samples.keyword(request))
                if request is not None:
                    request.deliver(*self.sampled(state))
                t_now = t
            self.check_state(state, t)
            w, v = self.fields(state)
            yield t, 0, w, v
            self.progress(t, times[-1])

    def _start_run(self, w0, v0):
        scale = max(np.abs(w0).max(), np.abs(v0).max())
        self._rest = self.options["window_tol"] * scale
        self.initial_energy = self.law.energy(w0, v0)
        self.prepare()

    def prepare(self):
        """Called by :meth:`run` once the initial energy is known (a stepper checks its dt)."""

    def progress(self, t, t_end):
        """Called after every output; replaced by :func:`simulate`'s ``progress`` callback."""

    def edge(self, w, v):
        """Number of leading grains that hold every value above the rest level."""
        return moving_extent(w, v, self._rest)

    def quiet(self, w, v):
        """Whether the last WINDOW_GUARD grains stay at the rest level."""
        return at_rest(w, v, max(0, len(w) - WINDOW_GUARD), self._rest)

    def _advance_windowed(self, state, span, request=None):
        n = self.column.n_grains
        edge = self.edge(*self.fields(state))
        m = max(int(window_size(self.column, edge, span, self.initial_energy)), len(self.fields(state)[0]))
        while True:
            new = self.advance(self.resize(state, m), span, **sub_samples.keyword(request))
            if m == n or self.quiet(*self.fields(new)):
                return new
            m = min(n, 2 * m)

    def energy_bound(self, energy=None):
        """The most energy a run may reach before :meth:`check` stops it: its initial energy
        (or ``energy``) times 1 + max_energy_growth (:func:`energy_bound`)."""
        return energy_bound(
            self.initial_energy if energy is None else energy, self.options["max_energy_growth"]
        )

    def check_state(self, state, t, law=None):
        """:meth:`check` on the fields of ``state`` that the method's recurrence carries (a
        stepper's: its grid point's, not the interpolated output's, see solvers.dense)."""
        self.check(*self.fields(state), t, law)

    def check(self, w, v, t, law=None):
        """Explicit methods: fail loudly on non-finite fields or energy growth (the energy of
        ``law``: None, the column's; a moving window's, its own)."""
        if not self.explicit:
            return
        # numpy arithmetic warns on overflow, which is the failure reported below; numba does not
        law = self.law if law is None else law
        quiet = np.errstate(over="ignore", invalid="ignore") if law.energy_warns else nullcontext()
        with quiet:
            energy = law.energy(w, v)
        bound = self.energy_bound()
        if not (math.isfinite(energy) and energy <= bound):
            dt = self.options["dt"]
            omega = self.column.omega_bound(bound)
            interval = self.step_interval(omega)
            raise UnstableIntegrationError(
                f"method {self.name!r} is unstable at t={t:g}: energy {energy:.3g} exceeds "
                f"{bound:.3g} (initial energy times 1 + max_energy_growth="
                f"{self.options['max_energy_growth']}); dt={dt:g}, omega_max={omega:.6g}, "
                f"omega_max*dt={omega * dt:.4g}, stability bound omega_max*dt < {interval:.4g} "
                f"(dt < {interval / omega:.4g})"
            )


def pad_fields(x, m):
    """``x`` cut or padded with zeros (grains at rest) along its last axis to length ``m``."""
    if x.ndim == 1 and x.dtype == np.float64:
        return padded(x, m)
    if x.shape[-1] >= m:
        return x[..., :m].copy()
    out = np.zeros(x.shape[:-1] + (m,))
    out[..., : x.shape[-1]] = x
    return out


METHODS: dict[str, type[Solver]] = {}


def register(cls):
    """Class decorator: make a method available to :func:`simulate` under ``cls.name``."""
    METHODS[cls.name] = cls
    return cls


def get_method(method: str) -> type[Solver]:
    try:
        return METHODS[method]
    except KeyError:
        raise ValueError(f"unknown method={method!r}; known methods: {sorted(METHODS)}") from None


def _observer_mask(observer, times):
    """Which of the run's ``times`` ``observer`` looks at; ConfigError if it wants others."""
    wanted = getattr(observer, "times", None)
    if wanted is None:
        return np.ones(len(times), dtype=bool)
    wanted = np.asarray(wanted, dtype=float).reshape(-1)
    missing = wanted[~np.isin(wanted, times)]
    if missing.size:
        raise ConfigError(
            f"{type(observer).__name__}: its times must be among the run's times; "
            f"not in them: {missing[:5].tolist()}"
        )
    return np.isin(times, wanted)
