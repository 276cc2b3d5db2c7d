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

* verlet, rkn4, rk4: the quintic Hermite interpolant of (w, v, a) at both ends of the step
  that holds it (:func:`hermite5`; a = the law's acceleration at each end, with the velocities
  a damped law needs): two forces per output that falls inside a step, none for one on a grid
  point. Its error is O(h^6) in w and O(h^5) in v, below the local error of the method's step
  (h^5 for the fourth-order methods, h^3 for verlet);
* gear5: its own continuous extension, the Taylor polynomial of its Nordsieck vector at the
  step's end (:func:`nordsieck`): no force at all.
"""

from dataclasses import dataclass, replace

import numpy as np

# An output within GRID_TOL steps of a grid point is that point (roundoff of anchor + k dt)
GRID_TOL = 1e-9


@dataclass
class DenseState:
    """A stepper's run state: ``grid`` the method's own state at t_grid = anchor + k dt;
    ``passage`` the step control's step from the last control point, ``next_control`` the next
    control time; ``t_out`` and ``out`` the output time and the fields there; ``ends``
    (w_a, v_a, a_a, w_b, v_b, a_b, h): the step [t_grid - h, t_grid] that holds t_out (None
    where the method interpolates from ``grid`` alone or t_out is t_grid)."""

    grid: object
    anchor: float
    dt: float
    k: int
    passage: float
    next_control: float
    t_out: float
    out: tuple
    ends: tuple | None = None

    @property
    def t_grid(self) -> float:
        return self.anchor + self.k * self.dt

    def with_arrays(self, grid, each):
        """A copy with method state ``grid`` and ``each`` applied to every array of out and ends."""
        ends = None if self.ends is None else (*(each(x) for x in self.ends[:6]), self.ends[6])
        return replace(self, grid=grid, out=tuple(each(x) for x in self.out), ends=ends)


def hermite5(ends, tau):
    """(w, v) at time ``tau`` into the step of ``ends`` = (w_a, v_a, a_a, w_b, v_b, a_b, h): the
    quintic Hermite interpolant of the position, velocity and acceleration at both ends."""
    w_a, v_a, a_a, w_b, v_b, a_b, h = ends
    s, u = tau / h, 1.0 - tau / h
    s2, s3, u2, u3 = s * s, s * s * s, u * u, u * u * u
    # basis at s (from a) and at u = 1 - s (from b): H0 = 1 - 10 s^3 + 15 s^4 - 6 s^5,
    # H1 = s - 6 s^3 + 8 s^4 - 3 s^5, H2 = (s^2 - 3 s^3 + 3 s^4 - s^5) / 2, and their derivatives
    w = (
        (1 - s3 * (10 - 15 * s + 6 * s2)) * w_a
        + (s - s3 * (6 - 8 * s + 3 * s2)) * h * v_a
        + 0.5 * s2 * (1 - 3 * s + 3 * s2 - s3) * h * h * a_a
        + (1 - u3 * (10 - 15 * u + 6 * u2)) * w_b
        - (u - u3 * (6 - 8 * u + 3 * u2)) * h * v_b
        + 0.5 * u2 * (1 - 3 * u + 3 * u2 - u3) * h * h * a_b
    )
    v = (
        -30 * s2 * (1 - 2 * s + s2) / h * w_a
        + (1 - s2 * (18 - 32 * s + 15 * s2)) * v_a
        + 0.5 * s * (2 - 9 * s + 12 * s2 - 5 * s3) * h * a_a
        + 30 * u2 * (1 - 2 * u + u2) / h * w_b
        + (1 - u2 * (18 - 32 * u + 15 * u2)) * v_b
        - 0.5 * u * (2 - 9 * u + 12 * u2 - 5 * u3) * h * a_b
    )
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


def linear_interpolant(ends, tau):
    """The straight line between the ends (w and v alike): not used by the steppers; the
    tests show that it fails where :func:`hermite5` passes (the interpolation costs accuracy)."""
    w_a, v_a, _, w_b, v_b, _, h = ends
    s = tau / h
    return (1 - s) * w_a + s * w_b, (1 - s) * v_a + s * v_b


def acceleration(law, w, v):
    """x'' at (w, v) under ``law``; the velocities are passed always (a moving window's law
    does not say whether its base depends on them)."""
    out = np.empty(len(w))
    law.acceleration(w, out, v)
    return out
