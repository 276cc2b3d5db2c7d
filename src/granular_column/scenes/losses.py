"""The nonlinear scene with contact losses (issue 16): real beads' damped columns against the
conservative one.

A material of the config's ``materials`` block has its own units (Delta_1, T: its own
epsilon = V T / Delta_1 for an impact speed V) and its damping tau = A / T
(:func:`granular_column.models.beads.material_units`). The conservative runs depend on epsilon
alone; a damped one on (material, epsilon):

* :func:`loss_epsilons`, :func:`loss_runs`: the scene's epsilons whose runs cover a
  material's impact speeds, for every material of ``nonlinear.losses.materials``;
* :func:`check_losses`: the config checks of ``nonlinear.losses`` and ``axis_material`` (a
  material not in ``materials`` is named);
* :func:`damped_column`, :func:`loss_step`: the damped column of a (material, epsilon) and
  its time step;
* :func:`measure_losses`: the damped run beside its conservative twin, from the kick until
  the losses change the peak velocity by more than ``losses.stop_change`` (above the
  tolerance of the loss depth, ``measure.losses.loss_depth``, so that it is crossed for good).

The twin (the same column without damping, the same method and step) is run here, at the
damped run's output times, not read from the scene's peak track: the losses take over a few
grains below the top, where that track (every 10 time units) has no point yet, and a pulse a
few grains wide is compared at the same depth only if both tracks sample it finely (the
parabola through three grains reads its peak a few per cent off, depending on where it sits
between grains).
"""

from dataclasses import replace

import numpy as np
import pandas as pd

from granular_column.errors import ConfigError
from granular_column.measure.losses import LOSS_FROM, depth_deviation, loss_depth, peak_change
from granular_column.measure.observers import BottomAtRest, PeakTrack
from granular_column.measure.peaks import check_advancing
from granular_column.measure.validity import linear_at
from granular_column.models import theory
from granular_column.models.beads import bead, elastic_units, material_units
from granular_column.models.dashpot import dashpot_restitution, eta_for_restitution, material_gamma
from granular_column.models.hertz import HertzColumn
from granular_column.models.peak import TRACK_COLUMNS
from granular_column.models.restitution import damping_for_restitution, restitution
from granular_column.reads import Keys
from granular_column.scenes.grid import interval_times
from granular_column.solvers import get_method, observe, stable_dt, step_check

# What a damped run reads of the nonlinear block (granular_column.reads; nonlinear_damped): a
# new material or speed adds runs, it reruns none
DAMPED_RUN = Keys(
    ("alpha", "n_grains", "stop_depth"), parts={"losses": Keys(without=("materials", "restitution_sweep"))}
)


def loss_epsilons(epsilons, units, speeds):
    """The epsilons among ``epsilons`` (increasing) that cover the impact ``speeds`` (m/s) of
    beads of ``units``: from the largest at or below the slowest speed's epsilon to the
    smallest at or above the fastest's (as far as ``epsilons`` reach)."""
    eps = np.asarray(epsilons, dtype=float)
    lowest, highest = units.epsilon(min(speeds)), units.epsilon(max(speeds))
    first = max(int(np.searchsorted(eps, lowest, side="right")) - 1, 0)
    last = min(int(np.searchsorted(eps, highest, side="left")), len(eps) - 1)
    return [float(e) for e in eps[first : last + 1]]


def loss_runs(scene, materials, restitution):
    """Every damped run of the scene: (material, epsilon) for each material of
    ``scene['losses']['materials']`` (its constants in ``materials``, its e in
    ``restitution``), its :func:`loss_epsilons` among ``scene['epsilon']`` for
    ``scene['speeds']``."""
    return [
        (name, epsilon)
        for name in scene["losses"]["materials"]
        for epsilon in loss_epsilons(
            scene["epsilon"], material_units(bead(materials[name], restitution[name])), scene["speeds"]
        )
    ]


def sweep_dampings(scene, materials, restitution, law="kuwabara_kono"):
    """The damping of the axis material's beads for each e of ``losses.restitution_sweep`` (at
    its ``speed``), by e (:func:`restitution_dampings`)."""
    sweep = scene["losses"]["restitution_sweep"]
    return restitution_dampings(materials[scene["axis_material"]], sweep["values"], sweep["speed"], law)


def restitution_dampings(material, values, speed, law="kuwabara_kono", exact=True):
    """The damping of beads of ``material`` (a ``materials`` entry) whose e at ``speed`` (m/s)
    is each of ``values``, by e: {e: tau} (Kuwabara-Kono; ``exact=False``: the tabulated
    inverse, for a cost estimate), or with ``law="dashpot"`` the dashpot's {e: gamma}
    (``models.dashpot.material_gamma``) that gives two beads the same e there."""
    beads = {float(e): bead(material, {"value": e, "speed": speed}) for e in values}
    if law == "dashpot":
        return {e: material_gamma(b) for e, b in beads.items()}
    return {e: material_units(b, exact=exact).tau for e, b in beads.items()}


def restitution_at(material, e, speed, speeds, law="kuwabara_kono"):
    """The restitution two beads of ``material`` (a ``materials`` entry) part with at each of
    ``speeds`` (m/s), under ``law`` calibrated to ``e`` at ``speed``: Kuwabara-Kono's 1 - e
    grows with the speed, a dashpot's falls (``models.restitution``, ``models.dashpot``)."""
    units = elastic_units(material)
    args = (units.stiffness, units.mass / 2)
    if law == "dashpot":
        eta = eta_for_restitution(e, speed, *args)
        return [dashpot_restitution(v, eta, *args) for v in speeds]
    damping = damping_for_restitution(e, speed, *args)
    return [restitution(v, damping, *args) for v in speeds]


def check_losses(scene, materials):
    """The ``losses`` block of the config's ``nonlinear`` block: its materials must be entries
    of the config's ``materials`` block, each once, ``stop_change`` above ``tolerance``, and
    ``step_tol`` only with a fixed-step method; else ConfigError naming the key, the value and
    what is allowed. (Their restitution: :func:`granular_column.models.beads.check_restitution`.)"""
    where = "config['nonlinear']['losses']"
    losses = scene["losses"]
    known = sorted(materials or {})
    names = losses["materials"]
    unknown = [name for name in names if name not in known]
    if unknown:
        raise ConfigError(
            f"{where}['materials'] names {unknown}, not in config['materials']: known materials are {known}"
        )
    if len(set(names)) != len(names):
        raise ConfigError(f"{where}['materials'] must name each material once, got {names}")
    if not losses["stop_change"] > losses["tolerance"]:
        raise ConfigError(
            f"{where}['stop_change']={losses['stop_change']!r} must be > {where}['tolerance']="
            f"{losses['tolerance']!r}: a run must go on past the loss depth"
        )
    if losses.get("step_tol") is not None and "dt" not in get_method(losses["method"]).defaults:
        raise ConfigError(
            f"{where}['step_tol']={losses['step_tol']!r} checks a fixed step, but {where}['method']="
            f"{losses['method']!r} is adaptive: leave step_tol out or take a stepper"
        )
    axis = scene.get("axis_material")
    if axis is not None and axis not in known:
        raise ConfigError(
            f"config['nonlinear']['axis_material']={axis!r} is not in config['materials']: "
            f"known materials are {known}"
        )
    sweep = losses.get("restitution_sweep")
    if sweep and axis is not None:
        try:
            restitution_dampings(materials[axis], sweep["values"], sweep["speed"], exact=False)
        except ConfigError as error:
            raise ConfigError(
                f"{where}['restitution_sweep'] on the beads of config['materials'][{axis!r}]: {error}"
            ) from None


def damped_column(scene, material, epsilon):
    """The scene's column kicked at ``epsilon`` with the contact losses of ``material`` (a
    bead, ``models.beads.bead``): damping tau = A / T of its units."""
    tau = material_units(material).tau
    return HertzColumn(scene["alpha"], scene["n_grains"], float(epsilon), damping=tau)


def loss_step(scene, column):
    """The step of a damped run and of its twin: ``losses.dt_fraction`` times the smaller of
    the two columns' stable steps for ``losses.method``."""
    losses = scene["losses"]
    options = losses.get("options", {})
    bound = min(stable_dt(c, losses["method"], **options) for c in (column, replace(column, damping=0.0)))
    return losses["dt_fraction"] * bound


def loss_times(scene):
    """The output times of a damped run: every ``losses.interval`` up to interval / growth,
    then every ``losses.growth`` times the time (the pulse broadens as it goes), up to the
    first output at or after the linear front reaches the scene's ``stop_depth``."""
    interval, growth = scene["losses"]["interval"], scene["losses"]["growth"]
    t_stop = float(theory.front_arrival_time(scene["stop_depth"], scene["alpha"]))
    switch = interval * max(1, int(round(1 / growth)))
    if t_stop <= switch:
        return interval_times(interval, scene["stop_depth"], scene["alpha"])
    fine = interval * np.arange(1, int(round(switch / interval)) + 1)
    coarse = switch * (1 + growth) ** np.arange(
        1, int(np.ceil(np.log(t_stop / switch) / np.log1p(growth))) + 1
    )
    return np.concatenate([fine, coarse])


class Twin:
    """The peak track of the conservative ``column`` through ``times``, run only as far as
    asked: one ``Solver.stream`` of ``method``, ``options`` its own. Several damped runs of
    the same column and step may share it (the loss map's every tau), each through its own
    :meth:`reader`; :meth:`velocity_at` is the first reader's."""

    def __init__(self, column, times, method, **options):
        w0, v0 = column.initial_state()
        self._outputs = get_method(method)(column, **options).stream(w0, v0, np.asarray(times, dtype=float))
        self._bottom = BottomAtRest(column)
        self.track = PeakTrack(times)
        self._first = self.reader()

    def extend(self):
        """Run to the next output and add it to the track; False once the times end."""
        output = next(self._outputs, None)
        if output is None:
            return False
        self.track.observe(*output)
        self._bottom.observe(*output)
        return True

    def reader(self):
        return TwinReader(self)

    def velocity_at(self, z):
        return self._first.velocity_at(z)

    def close(self):
        self._outputs.close()


class TwinReader:
    """One damped run's view of a :class:`Twin`: the outputs it has read so far."""

    def __init__(self, twin):
        self.twin = twin
        self.count = 0

    def velocity_at(self, z):
        """The twin's peak velocity at depth ``z``, interpolated in log-log
        (``validity.linear_at``) between the last two points read, read on (and the twin run
        on) until the peak lies deeper than ``z``; NaN if its times end before, or if ``z``
        lies above its last two points. Asked at increasing depths, as a run's peak advances,
        those two points bracket ``z``; every reader reads the same outputs in the same order,
        so it sees what a twin of its own would."""
        track = self.twin.track
        while self.count == 0 or track.rows[self.count - 1, 3] <= z:
            if self.count == track.count and not self.twin.extend():
                return np.nan
            self.count += 1
        last = pd.DataFrame(track.rows[max(self.count - 2, 0) : self.count], columns=list(TRACK_COLUMNS))
        return float(linear_at(last, [z], "v")[0])


class LossTrack(PeakTrack):
    """The damped run's peak track (``PeakTrack``) beside its ``twin`` at the same depth:
    the run stops at the first output, once its velocity peak has left the top grain
    (``measure.losses.LOSS_FROM``), at which the peak velocity differs from the twin's by more
    than ``stop_change`` (``measure.losses.peak_change``), or at which it lies deeper than
    ``stop_depth``.
    ``twin``: a :class:`Twin` or a :class:`TwinReader` (``velocity_at``).
    ``result()``: the track with the twin's peak velocity (``v_conservative``) and ``change``."""

    def __init__(self, times, twin, stop_change, stop_depth=None):
        super().__init__(times, stop_depth)
        self.twin = twin
        self.stop_change = stop_change
        self.reference = np.full(len(self.times), np.nan)

    def observe(self, t, first, w, v):
        deeper = super().observe(t, first, w, v)
        i = self.count - 1
        z, v_max = self.rows[i, 3], self.rows[i, 4]
        if z > LOSS_FROM:
            self.reference[i] = self.twin.velocity_at(z)
        return deeper or bool(peak_change(v_max, self.reference[i]) > self.stop_change)

    def result(self):
        track = super().result()
        track["v_conservative"] = self.reference[: self.count]
        track["change"] = peak_change(track["v_max"], track["v_conservative"])
        return track


def measure_losses(
    column, times, method, stop_change, *, stop_depth=None, progress=None, twin=None, **options
):
    """The peak track of the damped ``column`` from the kick beside its conservative twin
    (the same column with damping 0, the same ``method`` and ``options``), both output at
    ``times``: one run with a :class:`LossTrack`, which stops once the losses change the peak
    velocity by more than ``stop_change`` against the twin's at the same depth (or the peak
    passes ``stop_depth``), and ``BottomAtRest``. ``twin``: a :class:`Twin` of that column,
    times and step, shared with other damped runs (default: one of its own). Returns the track
    (t, z_w, w_max, z_v, v_max, v_conservative, change), which must advance
    (``check_advancing``) once both peaks have left the top grain (outputs come often enough
    to find them there several times)."""
    times = np.asarray(times, dtype=float)
    own = twin is None
    if own:
        twin = Twin(replace(column, damping=0.0), times, method, **options)
    losses = LossTrack(times, twin.reader(), stop_change, stop_depth)
    try:
        observe(column, times, [losses, BottomAtRest(column)], method, progress=progress, **options)
    finally:
        if own:
            twin.close()
    track = losses.result()
    check_advancing(track[(track["z_w"] > LOSS_FROM) & (track["z_v"] > LOSS_FROM)])
    return track


def measure_checked_losses(column, times, scene, *, dt, progress=None):
    """:func:`measure_losses` of the damped ``column`` with the scene's ``losses`` settings
    (method, options, ``stop_change``, the scene's ``stop_depth``) at step ``dt``, its step
    checked where ``losses.step_tol`` is given: the run again at dt / 2 (twice the steps per
    passage; ``solvers.step_check``, route "doubling") must move the loss depth at
    ``losses.tolerance`` by less than step_tol (relative, ``depth_deviation``), else
    StepTooCoarseError. Returns the track; its ``attrs`` hold ``loss_depth`` and
    ``step_change`` (None unchecked)."""
    losses = scene["losses"]
    method, tolerance = losses["method"], losses["tolerance"]

    def run(options, count=None):
        stepper = {k: v for k, v in options.items() if k != "dt"}
        track = measure_losses(
            column,
            times,
            method,
            losses["stop_change"],
            stop_depth=scene["stop_depth"],
            progress=progress,
            dt=options["dt"],
            **stepper,
        )
        depth = loss_depth(track["z_v"], track["change"], tolerance)
        return track, pd.DataFrame({"loss_depth": [depth]})

    options = {**losses.get("options", {}), "dt": dt}
    track, depth = run(options)
    track.attrs.update(loss_depth=float(depth["loss_depth"].iloc[0]), step_change=None)
    if losses.get("step_tol") is not None:
        check = step_check.check_step(
            lambda opts, count=None: run(opts)[1],
            depth,
            options,
            losses["step_tol"],
            ["loss_depth"],
            method=method,
            compare=depth_deviation,
            route="doubling",
            label=lambda row: f"the loss depth of {column.epsilon:g} (tau={column.damping:g})",
        )
        track.attrs["step_change"] = float(check.estimate)
    return track
