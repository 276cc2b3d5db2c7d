"""Dense output of the fixed-step steppers: their step grid is their own, the outputs are
interpolated (as scipy's ``t_eval`` and diffrax's ``SaveAt`` are).

A stepper's run state (:class:`DenseState`, opaque to the drivers) holds the method's own state
at the latest point of its step grid, t_grid >= the output time t_out, and the fields at t_out.
The grid is anchor + k dt: the step dt is set by the step control alone
(:class:`~granular_column.solvers.step_control.StepController`), at control points of the grid
(the first grid point at or after each multiple of the option ``control_every``), where it sees
the grid's own fields; a moving window's ``window_step`` cap (the window's depth, known at the
outputs) re-anchors the grid at its latest point when it changes the step. Everything else
about the grid is independent of where the outputs fall.

An output inside a step is interpolated:

* rkn4, rk4: the quintic Hermite interpolant of (w, v, a) at both ends of the step that holds
  it (:func:`hermite5`; a = the law's acceleration at each end, with the velocities a damped
  law needs). Its error is O(h^6) in w and O(h^5) in v, below the local error h^5 of the
  fourth-order methods;
* verlet: its own path through the step (:func:`kick_drift_path`, from the same ends);
* the steppers above pay two forces for an output that falls inside a new step (none for
  one inside the last step or on a grid point), and the kick-drift methods one more (the
  kernel call splits at the step's start, so the merged kick there is two);
* gear5: its own continuous extension, the Taylor polynomial of its Nordsieck vector at the
  step's end (:func:`nordsieck`): no force at all.
"""

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit

from granular_column.solvers.kernels import padded, padded_pair
from granular_column.solvers.sub_samples import Taps

# An output within GRID_TOL steps of a grid point is that point (roundoff of anchor + k dt)
GRID_TOL = 1e-9


@dataclass
class DenseState:
    """A stepper's run state: ``grid`` the method's own state at t_grid = anchor + k dt;
    ``passage`` the step control's step from the last control point, ``next_control`` the next
    control time; ``t_out`` and ``out`` the output time and the fields there; ``ends``
    (w_a, v_a, a_a, w_b, v_b, a_b, h): the step [t_grid - h, t_grid] that holds t_out (None
    where the method interpolates from ``grid`` alone or t_out is t_grid); ``sampled`` the
    sub-samples the last ``advance`` was asked for (a copy has none)."""

    grid: object
    anchor: float
    dt: float
    k: int
    passage: float
    next_control: float
    t_out: float
    out: tuple
    ends: tuple | None = None
    sampled: tuple | None = None  # (w, v) at the last advance's sub-samples (solvers.sub_samples)

    @property
    def t_grid(self) -> float:
        return self.anchor + self.k * self.dt

    def with_arrays(self, grid, each):
        """A copy with method state ``grid`` and ``each`` applied to every array of out and ends."""
        ends = None if self.ends is None else (*map(each, self.ends[:6]), self.ends[6])
        out = (each(self.out[0]), each(self.out[1]))
        return DenseState(
            grid, self.anchor, self.dt, self.k, self.passage, self.next_control, self.t_out, out, ends
        )


def hermite5(ends, tau):
    """(w, v) at time ``tau`` into the step of ``ends`` = (w_a, v_a, a_a, w_b, v_b, a_b, h): the
    quintic Hermite interpolant of the position, velocity and acceleration at both ends."""
    h = ends[6]
    s, u = tau / h, 1.0 - tau / h
    s2, s3, u2, u3 = s * s, s * s * s, u * u, u * u * u
    # basis at s (from a) and at u = 1 - s (from b): H0 = 1 - 10 s^3 + 15 s^4 - 6 s^5,
    # H1 = s - 6 s^3 + 8 s^4 - 3 s^5, H2 = (s^2 - 3 s^3 + 3 s^4 - s^5) / 2, and their derivatives
    to_w = (
        1 - s3 * (10 - 15 * s + 6 * s2),
        (s - s3 * (6 - 8 * s + 3 * s2)) * h,
        0.5 * s2 * (1 - 3 * s + 3 * s2 - s3) * h * h,
        1 - u3 * (10 - 15 * u + 6 * u2),
        -(u - u3 * (6 - 8 * u + 3 * u2)) * h,
        0.5 * u2 * (1 - 3 * u + 3 * u2 - u3) * h * h,
    )
    to_v = (
        -30 * s2 * (1 - 2 * s + s2) / h,
        1 - s2 * (18 - 32 * s + 15 * s2),
        0.5 * s * (2 - 9 * s + 12 * s2 - 5 * s3) * h,
        30 * u2 * (1 - 2 * u + u2) / h,
        1 - u2 * (18 - 32 * u + 15 * u2),
        -0.5 * u * (2 - 9 * u + 12 * u2 - 5 * u3) * h,
    )
    return combine(ends, to_w, to_v)


def combine(ends, to_w, to_v):
    """(sum_j to_w[j] x_j, sum_j to_v[j] x_j) over x = the six arrays of ``ends``, in one pass
    over the grains (numpy's expression makes a temporary array per term)."""
    return _combine(*ends[:6], np.array(to_w), np.array(to_v))


@njit(cache=True, nogil=True)
def _combine(w_a, v_a, a_a, w_b, v_b, a_b, to_w, to_v):
    w = np.empty(w_a.shape[0])
    v = np.empty(w_a.shape[0])
    for i in range(w_a.shape[0]):
        w[i] = to_w[0] * w_a[i] + to_w[1] * v_a[i] + to_w[2] * a_a[i]
        w[i] += to_w[3] * w_b[i] + to_w[4] * v_b[i] + to_w[5] * a_b[i]
        v[i] = to_v[0] * w_a[i] + to_v[1] * v_a[i] + to_v[2] * a_a[i]
        v[i] += to_v[3] * w_b[i] + to_v[4] * v_b[i] + to_v[5] * a_b[i]
    return w, v


def nordsieck(r, dt, back):
    """(w, v) at time ``back`` before the point of the Nordsieck vector ``r`` (r[j] = dt^j
    x^(j) / j!): its Taylor polynomial, Horner's scheme in -back / dt."""
    x = -back / dt
    w = r[5]
    for j in range(4, -1, -1):
        w = w * x + r[j]
    v = 5 * r[5]
    for j in range(4, 0, -1):
        v = v * x + j * r[j]
    return w, v / dt


def kick_drift_path(ends, tau):
    """(w, v) at time ``tau`` into a velocity Verlet step of ``ends``: the position its opening
    kick and drift follow, w_a + tau v_a + tau^2 a_a / 2 (which ends at w_b), and the velocity
    of the acceleration linear between the ends (which ends at v_b). Verlet's velocities are
    second order and do not match the slope of its positions: through them, the quintic
    interpolant is 3-5 times worse than the grid points mid-step (tests/test_dense_output.py)."""
    h = ends[6]
    to_w = (1.0, tau, 0.5 * tau * tau, 0.0, 0.0, 0.0)
    return combine(ends, to_w, (0.0, 1.0, tau - 0.5 * tau * tau / h, 0.0, 0.0, 0.5 * tau * tau / h))


def linear_interpolant(ends, tau):
    """The straight line between the ends (w and v alike): not used by the steppers; the
    tests show that it fails where :func:`hermite5` passes (the interpolation costs accuracy)."""
    s = tau / ends[6]
    return combine(ends, (1 - s, 0.0, 0.0, s, 0.0, 0.0), (0.0, 1 - s, 0.0, 0.0, s, 0.0))


def acceleration(law, w, v):
    """x'' at (w, v) under ``law``; the velocities are passed always (a moving window's law
    does not say whether its base depends on them)."""
    out = np.empty(len(w))
    law.acceleration(w, out, v)
    return out


class DenseStepping:
    """The run state protocol of the steppers on :class:`DenseState` (``start``, ``fields``,
    ``resize``, ``copy``, ``drop``, ``advance``, ``check_state``; the drivers treat the state as
    opaque), over the method's own state at a grid point (``grid_start``, ``grid_fields``,
    ``grid_resize``, ``grid_copy``, ``grid_drop``: the plain pair (w, v) by default) and its
    ``step(grid, dt, n_steps, law)``. A mixin of ``steppers.Stepper``, which gives ``options``,
    ``law``, ``controller`` (set when a run starts), ``work``, ``count`` and ``check``."""

    def start(self, w, v):
        grid = self.grid_start(w, v)
        state = DenseState(grid, 0.0, self.options["dt"], 0, np.inf, 0.0, 0.0, self.grid_fields(grid))
        self._control(state, self.law)
        return state

    def fields(self, state):
        return state.out

    def resize(self, state, m):
        """The state to advance on ``m`` grains: its grid padded (a copy: the grid steps in
        place), its fields and ends shared, never written in place: ``advance`` replaces the
        fields, and ``interpolate`` pads the ends it reads (the same arithmetic as padding them
        here, without the copies of the many intervals whose ends are replaced)."""
        grid = self.grid_resize(state.grid, m)
        return DenseState(
            grid, state.anchor, state.dt, state.k, state.passage, state.next_control, state.t_out, state.out,
            state.ends,
        )  # fmt: skip

    def copy(self, state):
        return state.with_arrays(self.grid_copy(state.grid), np.copy)

    def drop(self, state, k):
        """``state`` without its first ``k`` grains (behind a moving window): the grid copied,
        the fields and ends as views (never written in place, as in ``resize``)."""
        return state.with_arrays(self.grid_drop(state.grid, k), lambda x: x[k:])

    # the method's own state at a grid point; the default is the plain pair (w, v)
    own_extension: ClassVar[bool] = False  # interpolates from its grid state alone (gear5)
    interpolant = staticmethod(hermite5)  # (ends, tau) -> (w, v) inside a step

    def grid_start(self, w, v):
        return w.copy(), v.copy()

    def grid_fields(self, grid):
        return grid

    def grid_resize(self, grid, m):
        return padded_pair(*grid, m)

    def grid_copy(self, grid):
        return tuple(x.copy() for x in grid)

    def grid_drop(self, grid, k):
        return tuple(x[k:].copy() for x in grid)

    def check_state(self, state, t, law=None):
        """The energy check on the grid point's fields: the interpolant of a mode near the
        stability bound overshoots its energy (by as much as the method's own grid values
        oscillate: docs/solvers.md) without any growth of the recurrence."""
        self.check(*self.grid_fields(state.grid), t, law)

    def interpolate(self, state, back):
        """The fields ``back`` before the grid point (inside the last step): ``interpolant``, on
        the ends padded to the grid's grains (``resize`` leaves them on theirs)."""
        ends, m = state.ends, len(self.grid_fields(state.grid)[0])
        if len(ends[0]) != m:
            ends = (*(padded(x, m) for x in ends[:6]), ends[6])
        return self.interpolant(ends, ends[6] - back)

    def advance(self, state, span, law=None, samples=None):
        """Step the grid on until it passes t_out + ``span`` (the step control's step, set at
        its control points; dense), and interpolate the fields there; with ``samples`` (a
        ``sub_samples.Request``) also its grains at its times (``state.sampled``), the steps
        and their kernel calls the same."""
        law = self.law if law is None else law
        t_out = state.t_out + span
        taps = None
        if samples is not None:
            taps = Taps(samples, law.lo, len(self.grid_fields(state.grid)[0]))
            if state.ends is not None and state.t_grid > state.t_out:
                taps.add_ends(state.ends, state.t_grid - state.ends[6])
        dt = self.controller.step(state.passage)
        if dt != state.dt:  # the window's cap moved the step: the grid re-anchors here
            state.anchor, state.k, state.dt = state.t_grid, 0, dt
            self._record_step(dt)
        while t_out - state.t_grid > GRID_TOL * state.dt:
            if state.t_grid >= state.next_control - GRID_TOL * state.dt:
                self._control(state, law)
            target = min(t_out, state.next_control)
            n = max(1, math.ceil((target - state.t_grid) / state.dt - GRID_TOL))
            ends = state.anchor + (state.k + n) * state.dt > t_out + GRID_TOL * state.dt
            self._steps(state, n, law, ends and not self.own_extension, taps)
        state.t_out = t_out
        state.sampled = None if taps is None else taps.interpolate(self.interpolant, GRID_TOL)
        back = state.t_grid - t_out
        if back <= GRID_TOL * state.dt:
            state.out = self.grid_fields(state.grid)
        else:
            state.out = self.interpolate(state, back)
        return state

    def _steps(self, state, n, law, ends, taps=None):
        """``n`` steps of the grid; ``ends``: keep (w, v, a) at both ends of the last; ``taps``
        (``sub_samples.Taps``): record its grains at every step end."""
        m = self.grid_fields(state.grid)[0].shape[-1]
        matvecs = 0
        if ends:
            if n > 1:
                state.grid, forces = self._step(state, 0, n - 1, law, taps)
                matvecs += forces
            w_a, v_a = (x.copy() for x in self.grid_fields(state.grid))
            state.grid, forces = self._step(state, n - 1, 1, law, taps)
            w_b, v_b = (x.copy() for x in self.grid_fields(state.grid))
            a_a, a_b = acceleration(law, w_a, v_a), acceleration(law, w_b, v_b)
            state.ends = (w_a, v_a, a_a, w_b, v_b, a_b, state.dt)
            matvecs += forces + 2
        else:
            state.grid, forces = self._step(state, 0, n, law, taps)
            state.ends = None
            matvecs += forces
        state.k += n
        self.work["steps"] += n
        self.work["grain_steps"] += m * n
        self.count(m, matvecs)

    def _step(self, state, offset, n, law, taps):
        """``self.step`` of ``n`` steps from grid point k + ``offset``; with ``taps``, recording them."""
        if taps is None:
            return self.step(state.grid, state.dt, n, law)
        t0 = state.anchor + (state.k + offset) * state.dt
        return self.step(state.grid, state.dt, n, law, taps.call(t0, state.dt, n))

    def sampled(self, state):
        """The sub-samples of the last :meth:`advance` (``state.sampled``: None if none asked)."""
        return state.sampled

    def _control(self, state, law):
        """A control point of the grid: the pulse's passage step from the grid's own fields
        (:class:`.StepController`), the grid re-anchored at it, the next control point."""
        opts = self.options
        if not (opts["pulse_steps"] or opts["forming_steps"]):
            state.next_control = np.inf  # nothing to control: dt alone
            return
        t_grid = state.t_grid
        state.passage = self.controller.passage_step(law.lo, self.grid_fields(state.grid)[1])
        dt = self.controller.step(state.passage)
        state.anchor, state.k, state.dt = t_grid, 0, dt
        every = opts["control_every"]
        state.next_control = (math.floor(t_grid / every * (1 + 1e-12)) + 1) * every
        self._record_step(dt)

    def _record_step(self, dt):
        self.work["dt_min"] = min(self.work["dt_min"], dt)
