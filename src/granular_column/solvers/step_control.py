"""The steppers' step control (option ``pulse_steps``): the step follows the pulse.

A fixed step near the stability bound resolves a broad pulse, but not a solitary wave a
grain or two wide: at epsilon >= 1000 rkn4 at 0.9 stable_dt puts its peak off by 5e-3 to
3e-2 (issue 15). What the step has to resolve is the time the pulse takes to pass a grain,

    passage = width / speed,

``width`` the full width at half maximum of the velocity's main lobe (in grains, between
the half-maximum crossings, interpolated linearly, so that it varies continuously), and
``speed`` the column's bound on the signal speed at the velocity peak (``front_reach`` over
one time unit at the run's energy bound: never below the pulse's speed, so the passage is
never overestimated). With ``pulse_steps = K`` the steppers' grid is stepped at

    dt_k = min(dt, passage_k / K)

from its control point k on, the passage from the fields there (the first from the kick: one
grain wide; the control points are the grid's own, every ``control_every``, solvers.dense). As the pulse
broadens with depth, the step grows back to ``dt``: the step is short only while and where
the pulse is short.

While the velocity peak lies within the top FORMING_DEPTH grains, where the pulse forms and
contacts open (the force is not smooth at an opening contact, and the steppers lose their
order), ``forming_steps`` (if larger) takes K's place (:func:`forming`). Nothing here makes
the step right: a run with a tolerance checks it at :func:`refined_options` (dt / 2 with 2 K
and twice forming_steps; ``scenes.track_check.check_step``, ``scenes.loss_map``).

:class:`StepController` holds all of it for one run, as diffrax's step-size controllers do:
the cap ``dt``, the pulse's passage, and a moving window's own stable step (``window_step``).
"""

import numpy as np
from numba import njit

# The half-maximum of the velocity's main lobe (see passage_time)
HALF = 0.5
# The depth (grains) above which the pulse is forming (see forming): at eps = 1e5 contacts
# open within the top ten grains
FORMING_DEPTH = 100
# The passage step is rounded down to a power of 2^(1/PASSAGE_LEVELS) (StepController.passage_step):
# at most 1.1 % shorter, and two runs whose fields differ by roundoff (a moving window and its
# shadow) take the same steps
PASSAGE_LEVELS = 64


def pulse_width(v):
    """Full width at half maximum (grains) of the main lobe of ``v`` around its largest value,
    interpolated linearly between grains; a lobe that reaches an end of ``v`` is cut there."""
    return _pulse_width(np.asarray(v, dtype=float), int(np.argmax(v)))


@njit(cache=True, nogil=True)
def _pulse_width(v, i):
    """pulse_width of the lobe around v[i] (the largest): one pass out from i each way."""
    half = HALF * v[i]
    if not half > 0:
        return 1.0
    x_left, x_right = -0.5, v.shape[0] - 0.5
    for lo in range(i - 1, -1, -1):  # the last grain below half before i
        if v[lo] < half:
            x_left = lo + (half - v[lo]) / (v[lo + 1] - v[lo])
            break
    for hi in range(i, v.shape[0]):  # the first from i on
        if v[hi] < half:
            x_right = hi - 1 + (v[hi - 1] - half) / (v[hi - 1] - v[hi])
            break
    return max(x_right - x_left, 1.0)


def passage_time(column, first, v, energy):
    """The time the velocity pulse in ``v`` (grains first .. first + len(v) - 1, 0-based)
    takes to pass a grain: its width over the column's signal-speed bound at its peak."""
    i = int(np.argmax(v))
    z = first + i + 1.0
    speed = float(column.front_reach(z, 1.0, energy)) - z
    return _pulse_width(np.asarray(v, dtype=float), i) / speed


def controlled_step(column, first, v, energy, dt, pulse_steps):
    """The step of the next output interval: ``dt``, or with ``pulse_steps`` > 0 the
    pulse's passage time over pulse_steps if that is shorter."""
    if not pulse_steps:
        return dt
    return min(dt, passage_time(column, first, v, energy) / pulse_steps)


def forming(first, v, pulse_steps, forming_steps):
    """The steps per passage of the next interval: ``forming_steps`` while the velocity peak
    of ``v`` (grains first, first + 1, ..., 0-based) lies above FORMING_DEPTH, if larger,
    else ``pulse_steps``."""
    if forming_steps <= pulse_steps or first + 1 >= FORMING_DEPTH:  # the peak lies deeper than first
        return pulse_steps
    if first + int(np.argmax(v)) + 1 < FORMING_DEPTH:
        return forming_steps
    return pulse_steps


class StepController:
    """The step of one run (:meth:`step`, at each control point of the steppers' grid): the
    method's ``dt`` capped by the pulse's passage over ``pulse_steps`` (``forming_steps`` while
    it forms, :meth:`passage_step`; the run state keeps it), and under a moving window with
    ``window_step`` dt scaled to the stable step of the window's grains (:meth:`follow_window`).

    ``column`` and ``energy`` (the run's energy bound) give the passage and the frequency
    bound; ``interval(omega)`` is the method's stable omega dt for every mode up to omega and
    ``stable_dt`` the whole column's stable step (needed by :meth:`follow_window` alone)."""

    def __init__(self, column, dt, energy, pulse_steps=0, forming_steps=0, interval=None, stable_dt=None):
        self.column, self.dt, self.energy = column, dt, energy
        self.pulse_steps, self.forming_steps = pulse_steps, forming_steps
        self.interval, self.stable_dt = interval, stable_dt
        self.cap = dt  # dt, or with window_step the window's (follow_window)
        self.window_depth = None  # the depth of the last follow_window

    def step(self, passage) -> float:
        """The step at the pulse's ``passage`` step (:meth:`passage_step`): the cap (dt, or the
        window's, :meth:`follow_window`) where that is shorter."""
        return min(self.cap, passage)

    def passage_step(self, first, v) -> float:
        """The pulse's passage step (option pulse_steps; inf without) from velocities ``v`` of
        grains first, first + 1, ... (0-based), rounded down to a level (PASSAGE_LEVELS): the
        steppers ask at their grid's control points (solvers.dense), so that the step does not
        depend on where the outputs fall."""
        steps = forming(first, v, self.pulse_steps, self.forming_steps)
        passage = controlled_step(self.column, first, v, self.energy, np.inf, steps)
        if not np.isfinite(passage):
            return passage
        return float(2.0 ** (np.floor(PASSAGE_LEVELS * np.log2(passage)) / PASSAGE_LEVELS))

    def follow_window(self, depth):
        """The moving window's option ``window_step``: the next interval's cap is dt times the
        ratio of the stable step of the grains 1 .. ``depth`` (the window's deepest contact,
        where the frequency bound sits) to the whole column's, at the run's energy bound. The
        window's own energy never exceeds the column's, and grains below it are at rest, so
        the window is as stable at that step as the column is at dt."""
        if depth != self.window_depth:  # (a shadow window asks again for the same depth)
            omega = self.column.omega_bound(self.energy, depth)
            self.cap = self.dt * (self.interval(omega) / omega) / self.stable_dt
            self.window_depth = depth


def refined_options(options, factor=2, shadow=True, cut_stretch=None):
    """A stepper's ``options`` for the same run at ``factor`` times finer steps, the step check
    of a run with a tolerance: dt / factor (where given) and the step control's steps per
    passage (pulse_steps, forming_steps) times factor. With a moving window, ``shadow=False``:
    without its shadow (check_fraction 0), and ``cut_stretch``: its cut rule stretched that
    much (a step check's companion runs the shadow's rule, solvers.step_check)."""
    refined = dict(options)
    if "dt" in options:
        refined["dt"] = options["dt"] / factor
    for key in ("pulse_steps", "forming_steps"):
        if options.get(key):
            refined[key] = factor * options[key]
    if options.get("window") == "moving":
        if not shadow:
            refined["check_fraction"] = 0.0
        if cut_stretch is not None:
            refined["cut_stretch"] = cut_stretch
    return refined
