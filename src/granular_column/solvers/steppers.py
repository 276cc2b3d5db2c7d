"""Fixed-step explicit methods: velocity Verlet, a 4th-order symplectic splitting, RK4, Gear.

Stability. Every method, applied to one oscillator x'' = -x with step h = omega*dt, is a
linear map of its state, ``step_matrix(h)`` (tests check it against the kernels). A mode of
the column of frequency omega is stable when that matrix's spectral radius rho(omega*dt)
is at most one. The stability interval is the first h at which rho exceeds 1 + STEP_GROWTH,
found on a grid of spacing 1e-3 (up to 2 per force evaluation, the most any such method
reaches, plus one) and refined by root finding; stable_dt is that h over omega_max.

STEP_GROWTH is there for the Gear methods, which have no sharp bound: their principal root
grows slowly, by C h^8 per step with corrector 3/20 at every h (weakly unstable at every dt),
and past h ~ 0.31 with 3/16. At the bound a mode at omega_max grows by at most a factor e in
10^6 steps; runs here take ~10^5 steps and seed that mode with roundoff only (1e-16), so it
stays invisible. For the other methods rho rises steeply past one and the tolerance hardly
moves the bound: by 1.4e-7 relative for rk4, by less than 1e-12 for verlet and rkn4, where
rho grows like sqrt(h - h_c). The values (``stability_interval``):

- verlet: 2 (analytic: trace 2 - h^2 of the step matrix reaches -2);
- rk4: 2*sqrt(2) = 2.8284 (analytic: |1 - h^2/2 + h^4/24 + i(h - h^3/6)| = 1);
- rkn4: 3.1635, measured. The trace of the step matrix dips to -2 - 5.7e-6 near h = 3.166:
  an unstable band h = 3.1635 .. 3.1685 (rho up to 1.0024 per step); past it the method is
  stable again up to h = 5.027. In a long column some mode falls into the band, so 3.1635
  is the bound;
- gear5, corrector 3/16: 0.3274, measured (the principal root crosses one at 0.3130);
- gear5, corrector 3/20: 0.2483, measured (C h^8 reaches STEP_GROWTH).
  With either corrector a parasitic root leaves the unit circle through -1 at h = 0.799
  (3/16) or 0.840 (3/20); from there on the growth is violent.

Nonlinear columns (granular_column.models.hertz). The steppers run the column's force law
(solvers.laws); the same intervals apply to the linearised dynamics, whose highest
frequency is bounded by ``column.omega_bound(energy)`` (2 sqrt of the largest contact
stiffness that the energy allows). stable_dt uses it at the run's initial energy times
1 + max_energy_growth, and a run refuses a dt above that bound with a ConfigError.

Damped columns (a law with ``damping`` tau, e.g. HertzColumn(..., damping=tau)). The
linearised damping is tau times the stiffness matrix, so a mode of frequency omega is the
oscillator x'' = -x - mu x' in the time omega t, mu = omega tau (damping ratio mu / 2). Its
step matrix (``step_matrix(h, damping=mu)``) is that of each method as the kernels run it
(laws.stepping): rk4 with the velocity stages, gear5 with the predicted velocity, a kick at
the velocity at its start (the merged kick of two steps included: the matrix is the cycle
drift .. kick(k_last + k_first)). The interval h_c(mu) shrinks as mu grows; measured (and
tested: tests/test_damping.py) it falls monotonically in mu, so the mode at omega_bound is
the binding one: dt <= h_c(omega_bound tau) / omega_bound (``Stepper.step_interval``). Verlet's
is analytic: trace 2 - h^2 - h mu and determinant 1 - h mu of its step matrix give
h_c = sqrt(4 + mu^2) - mu = 2 - mu + mu^2 / 4 - ..., so for omega_bound tau << 1 the bound
moves by the fraction omega_bound tau / 2.
The others first gain: the weak growth that sets rkn4's and gear5's undamped bounds (the
band at 3.1635, the C h^8 growth) is damped away, and rk4's region bulges left of the
imaginary axis; measured h_c(mu) at mu = 0, 0.1, 0.5, 1: rkn4 3.16, 5.16, 4.36, 5.23; rk4
2.83, 2.91, 2.90, 2.62; gear5 3/16 0.327, 0.627, 0.285, 0.157 (3/20: 0.248, 0.651, 0.288,
0.158). A mode below omega_bound has a smaller mu, so the bound takes the least h_c over 0 ..
mu (``Stepper.damped_interval``): rkn4 keeps 3.1635 up to mu = 1, rk4 its 2 sqrt(2) up to
mu = 0.61, gear5 0.327 (3/16) up to mu = 0.42; beyond, h_c(mu). Orders on a damped column
(tests/test_damping.py, closed contacts): verlet and rkn4 fall to first order (the kicks' lagged
velocity), rk4 keeps 4, gear5 has 5 with either corrector (3/20 loses its sixth order); with
contacts that open and clamp, rk4 2-3.5, gear5 1.5-2.5 (erratic), verlet and rkn4 stay at 1.
"""

from functools import cache
from typing import ClassVar

import numpy as np
from scipy.optimize import brentq

from granular_column.errors import ConfigError
from granular_column.solvers import dense
from granular_column.solvers.base import Solver, is_number, register
from granular_column.solvers.step_control import StepController
from granular_column.solvers.window.driver import WindowRun
from granular_column.solvers.window.wake_cone import WakeCone

# Largest growth of a mode's amplitude per step that still counts as stable (see above).
STEP_GROWTH = 1e-6
# Damped oscillators (see above): h_c(mu) has no dip below min(h_c(0), h_c(mu)) for mu up to
# MU_CHECKED (tests/test_damping.py); beyond it the least of MU_POINTS values is taken.
MU_CHECKED = 1.0
MU_POINTS = 17
# The grid points of h whose step matrices one stack takes (_stability_interval): the blocks
# after the first unstable point are skipped (it lies at 2 of 3 for verlet, 2.83 of 9 for rk4)
SCAN_BLOCK = 512

# Blanes & Moan, J. Comput. Appl. Math. 142, 313 (2002), Table 3, SRKN_6^b (order 4):
# kick b1, drift a1, kick b2, drift a2, kick b3, drift a3, kick b4, then the mirror image.
_A1, _A2 = 0.245298957184271, 0.604872665711080
_B1, _B2, _B3 = 0.0829844064174052, 0.396309801498368, -0.0390563049223486
_A3 = 0.5 - (_A1 + _A2)
_B4 = 1 - 2 * (_B1 + _B2 + _B3)
SRKN6B_KICKS = np.array([_B1, _B2, _B3, _B4, _B3, _B2, _B1])
SRKN6B_DRIFTS = np.array([_A1, _A2, _A3, _A3, _A2, _A1])
VERLET_KICKS = np.array([0.5, 0.5])
VERLET_DRIFTS = np.array([1.0])


# Every fixed-step method, with each option that changes its step matrix: what the
# benchmarks, the studies' defaults and the tests sweep over.
STEPPER_VARIANTS = (
    ("verlet", {}),
    ("rkn4", {}),
    ("rk4", {}),
    ("gear5", {"corrector": "3/16"}),
    ("gear5", {"corrector": "3/20"}),
)


class Stepper(dense.DenseStepping, Solver):
    """A fixed-step method on its own step grid, the outputs interpolated between its points
    (:mod:`granular_column.solvers.dense`); with ``pulse_steps`` > 0 the step is shorter where
    the pulse is short, and with ``forming_steps`` shorter still while the pulse forms at the
    top (:mod:`granular_column.solvers.step_control`), set at the grid's control points, every
    ``control_every`` time units.

    ``window="moving"`` also drops the grains behind the pulse that can no longer change the
    measured peaks (nor what an observer's ``protected`` declares), at the full column's dt:
    see :mod:`granular_column.solvers.window.wake_cone` for the rule, its margin ``back_margin``
    and :mod:`granular_column.solvers.window.check` for the self-check (``check_fraction``,
    ``check_tol``) recorded in ``self_check``.
    """

    explicit: ClassVar[bool] = True
    matvecs_per_step: ClassVar[int] = 1
    defaults: ClassVar[dict] = {
        "dt": 0.01,
        "max_energy_growth": 0.05,
        "pulse_steps": 0,
        "forming_steps": 0,
        "control_every": 1.0,
    }
    windows: ClassVar[tuple] = (True, False, "moving")
    cut_rule: ClassVar = WakeCone
    window_options: ClassVar[dict] = {"window_step": False}
    shape_options: ClassVar[tuple] = ()  # options that change the step matrix

    def check_options(self):
        dt = self.options["dt"]
        if not (is_number(dt) and np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0, got dt={dt!r}")
        growth = self.options["max_energy_growth"]
        if not (is_number(growth) and growth > 0):
            raise ValueError(f"max_energy_growth must be > 0, got max_energy_growth={growth!r}")
        for key in ("pulse_steps", "forming_steps"):
            steps = self.options[key]
            if not (is_number(steps) and np.isfinite(steps) and steps >= 0):
                raise ValueError(f"{key} must be a finite number >= 0, got {key}={steps!r}")
        every = self.options["control_every"]
        if not (is_number(every) and np.isfinite(every) and every > 0):
            raise ValueError(f"control_every must be a finite number > 0, got control_every={every!r}")
        self.work.update(steps=0, grain_steps=0, dt_min=float(dt))
        self.stable_dt = None  # the whole column's stable step (prepare: a nonlinear column)
        self.self_check = {}

    def stream(self, w0, v0, times, observers=()):
        if self.options["window"] != "moving":
            yield from super().stream(w0, v0, times, observers)
            return
        self._start_run(w0, v0)
        run = WindowRun(self, self.cut_rule, times, observers)
        self.self_check = run.report
        outputs = run.stream(w0, v0)
        try:
            for out in outputs:
                yield out
                self.progress(out[0], times[-1])
        finally:
            outputs.close()  # stopped early: the window's checks still judge what was seen

    def _start_run(self, w0, v0):
        super()._start_run(w0, v0)
        opts = self.options
        self.controller = StepController(
            self.column,
            opts["dt"],
            self.energy_bound(),
            opts["pulse_steps"],
            opts["forming_steps"],
            self.step_interval,
            self.stable_dt,
        )

    def follow_window(self, depth):
        """The moving window's ``window_step``: :meth:`.StepController.follow_window` (the next
        :meth:`advance` re-anchors the grid where it changes the step)."""
        self.controller.follow_window(depth)

    def omega_bound(self, w0, v0):
        """The column's frequency bound at the energy of (w0, v0) times 1 + max_energy_growth
        (the most a run may reach before :meth:`check` stops it)."""
        energy = self.energy_bound(self.law.energy(w0, v0))
        return self.column.omega_bound(energy)

    def step_interval(self, omega):
        """The largest omega*dt that is stable for every mode up to frequency ``omega``: the
        undamped oscillator's, or with the law's damping tau :meth:`damped_interval` at
        mu = omega tau."""
        if self.law.damping:
            return self.damped_interval(omega * self.law.damping, **self.options)
        return self.stability_interval(**self.options)

    @classmethod
    def damped_interval(cls, mu, **options) -> float:
        """The smallest stability interval over the damped oscillators with damping 0 .. ``mu``
        (every mode up to omega has mu = omega tau or less): the lesser of the two ends for mu up
        to MU_CHECKED, where h_c was checked not to dip below both (module docstring), else the
        least over MU_POINTS values from 0 to mu."""
        mus = (0.0, mu) if mu <= MU_CHECKED else np.linspace(0.0, mu, MU_POINTS)
        return min(cls.stability_interval(damping=m, **options) for m in mus)

    def stable_step(self, w0, v0):
        """The largest stable dt of a run from (w0, v0) (see :func:`stable_dt`)."""
        omega = self.omega_bound(w0, v0)
        return self.step_interval(omega) / omega

    def prepare(self):
        """A nonlinear column: refuse a dt above the stability bound at the run's energy."""
        if self.law.linear:
            return
        energy = self.energy_bound()
        omega = self.column.omega_bound(energy)
        interval = self.step_interval(omega)
        self.stable_dt = interval / omega  # the whole column's, at the run's energy bound
        dt = self.options["dt"]
        if dt > interval / omega:
            damped = f", damping tau={self.law.damping:g}: mu = omega tau = {omega * self.law.damping:.4g}"
            raise ConfigError(
                f"dt={dt:g} is above the stability bound of {self.name!r} for this "
                f"{type(self.column).__name__}: dt <= {interval / omega:.6g} (interval {interval:.4g} over "
                f"omega_bound={omega:.6g}, the highest linearised frequency at energy {energy:.4g}"
                f"{damped if self.law.damping else ''}); see stable_dt"
            )

    def step(self, state, dt, n_steps, law):
        """Advance ``state`` by ``n_steps`` of ``dt`` under ``law``; return it and the forces it took."""
        raise NotImplementedError

    @classmethod
    def stability_interval(cls, damping=0.0, **options) -> float:
        """Largest omega*dt that is stable for every mode (see the module docstring);
        ``damping``: mu = omega tau of the damped oscillator x'' = -x - mu x'."""
        shape = tuple((k, options[k]) for k in cls.shape_options if k in options)
        if damping:
            shape += (("damping", float(damping)),)
        return _stability_interval(cls, shape)

    @classmethod
    def spectral_radius(cls, h, **options) -> float:
        return float(np.max(np.abs(np.linalg.eigvals(cls.step_matrix(h, **options)))))


@cache
def _stability_interval(cls, options, spacing=1e-3):
    """First h = omega*dt where the one-step spectral radius exceeds 1 + STEP_GROWTH: the grid
    of h in blocks of SCAN_BLOCK, each a stack of step matrices (one batch of eigvals), brackets
    the first unstable point, and brentq finds it from the single matrix's radius."""
    options = dict(options)
    if options.get("damping", 0.0) < 0:
        raise ConfigError(f"damping must be >= 0 (mu = omega tau), got damping={options['damping']!r}")

    def excess(h):
        return cls.spectral_radius(h, **options) - 1 - STEP_GROWTH

    n_grid = int(round((2 * cls.matvecs_per_step + 1) / spacing))
    grid, first = spacing * np.arange(1, n_grid + 1), []
    for lo in range(0, n_grid, SCAN_BLOCK):  # the step matrices a block at a time, as a stack
        radii = np.abs(np.linalg.eigvals(cls.step_matrix(grid[lo : lo + SCAN_BLOCK], **options)))
        unstable = np.flatnonzero(radii.max(axis=-1) > 1 + STEP_GROWTH)
        if unstable.size:  # (the blocks after the first unstable one are not needed)
            first = [lo + int(unstable[0]) + 1]
            break
    for i in first:
        if i == 1:
            return 0.0
        return brentq(excess, (i - 1) * spacing, i * spacing, xtol=1e-13)
    raise RuntimeError(f"{cls.name}: no instability found up to omega*dt = {n_grid * spacing}")


def _two_by_two(a, b, c, d):
    """[[a, b], [c, d]], each entry a number or an array of one shape (then a stack)."""
    a, b, c, d = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (a, b, c, d)))
    return np.stack([np.stack([a, b], axis=-1), np.stack([c, d], axis=-1)], axis=-2)


class _KickDrift(Stepper):
    """A symmetric kick-drift splitting on the plain state (w, v), see ``laws.stepping.make_kernels``."""

    kicks: ClassVar[np.ndarray]
    drifts: ClassVar[np.ndarray]

    samples_inside_steps: ClassVar[bool] = True  # its kernel records grains in a call (solvers.sub_samples)

    def step(self, state, dt, n_steps, law, taps=None):
        """``n_steps`` steps; ``taps`` (index, tw, tv, ta): record those grains at each step end."""
        if taps is None:
            law.kick_drift(*state, dt, n_steps, self.kicks, self.drifts)
        else:
            law.kick_drift_taps(*state, dt, n_steps, self.kicks, self.drifts, *taps)
        return state, n_steps * len(self.drifts) + 1

    @classmethod
    def step_matrix(cls, h, damping=0.0):
        """One step of kick(k0) drift(d0) kick(k1) ... on (w, v) for w'' = -w, h = dt.

        ``damping`` mu: w'' = -w - mu v, each kick at the velocity at its start, the closing
        kick merged with the next step's opening one as the kernels merge them; the matrix is
        the cycle drift(d0) kick(k1) ... drift(d_last) kick(k_last + k0), whose powers are the
        run (an undamped kick is exact, and this cycle is the step above, conjugated)."""
        if damping or np.ndim(h):  # h may be an array: a stack of matrices
            kicks = [*cls.kicks[1:-1], cls.kicks[-1] + cls.kicks[0]]
            matrix = np.eye(2)
            for drift, kick in zip(cls.drifts, kicks, strict=True):
                matrix = _two_by_two(1, 0, -kick * h, 1 - kick * h * damping) @ (
                    _two_by_two(1, drift * h, 0, 1) @ matrix
                )
            return matrix
        matrix = np.eye(2)
        for i, kick in enumerate(cls.kicks):
            matrix = np.array([[1, 0], [-kick * h, 1]]) @ matrix
            if i < len(cls.drifts):
                matrix = np.array([[1, cls.drifts[i] * h], [0, 1]]) @ matrix
        return matrix


@register
class Verlet(_KickDrift):
    """Velocity Verlet: second order, symplectic, stable for omega_max*dt < 2."""

    name = "verlet"
    kicks, drifts = VERLET_KICKS, VERLET_DRIFTS
    interpolant = staticmethod(dense.kick_drift_path)


@register
class RKN4(_KickDrift):
    """Blanes & Moan (2002) SRKN_6^b: fourth order, symplectic, six forces per step,
    stable for omega_max*dt < 3.1635 (see the module docstring)."""

    name = "rkn4"
    matvecs_per_step = len(SRKN6B_DRIFTS)
    kicks, drifts = SRKN6B_KICKS, SRKN6B_DRIFTS


@register
class RK4(Stepper):
    """Classical Runge-Kutta: fourth order, not symplectic (the energy decays), stable for
    omega_max*dt < 2*sqrt(2)."""

    name = "rk4"
    matvecs_per_step = 4

    def step(self, state, dt, n_steps, law):
        law.rk4(*state, dt, n_steps)
        return state, 4 * n_steps

    @staticmethod
    def step_matrix(h, damping=0.0):
        if damping or np.ndim(h):  # w'' = -w - mu v; h may be an array: a stack of matrices
            z = _two_by_two(0, h, -np.asarray(h), -damping * np.asarray(h))
        else:
            z = np.array([[0, 1], [-1, 0]]) * h
        return sum(np.linalg.matrix_power(z, k) / np.prod(np.arange(1, k + 1)) for k in range(5))
