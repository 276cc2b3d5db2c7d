"""The nonlinear scene (issue 10): the Hertz column under gravity, measured while simulating.

The scene ``nonlinear`` kicks the top of a Hertz column (``HertzColumn``) at several
strengths epsilon = V T / Delta_1 and follows the peak of the pulse down the column, without
storing the fields:

* :func:`measure_peaks`: the peak track (t, z_w, w_max, z_v, v_max) every output interval,
  and the smallest overlap each contact reached (sampled ``samples`` times per interval),
  from one run with observers (:mod:`granular_column.measure.observers`);
* :func:`linear_times`: the times of the linear prediction (the exact linear run of the
  same column, which covers every nonlinear peak); the scene's own are
  ``scenes.grid.interval_times(interval, stop_depth, alpha)``, as the decay scene's;
* :func:`measure_scene`: both, and what sensors in a few grains record (force and velocity,
  :mod:`granular_column.measure.sensors`), sampled finely in the same run (the steppers'
  dense output: the samples do not move the steps); :func:`measure_sensors`, the sensors'
  run alone;
* :func:`check_scene`, :func:`max_stop_depth`: the config checks (the pulse stays inside);
* :func:`scene_step`: the time step at one epsilon (the run's and its request's,
  :func:`granular_column.cost.hertz.scene_job`).

The comparison with the linear run is in :mod:`granular_column.measure.validity`.

Units: w is in units of V T and w' in units of V, so v_max is the peak velocity over the
impact speed, directly comparable with the linear model's (the same for every epsilon).
"""

import threading

import numpy as np
import pandas as pd

from granular_column.errors import ConfigError, RunError
from granular_column.measure.observers import BOTTOM_GUARD, BottomAtRest, MinOverlap, PeakTrack
from granular_column.measure.passages import PassageSensors
from granular_column.measure.peaks import PULSE_MARGIN, check_advancing
from granular_column.measure.sensors import Sensors, check_grains
from granular_column.measure.validity import opening_depth
from granular_column.models import theory
from granular_column.models.column import Column
from granular_column.models.peak import LOBE_JUMP
from granular_column.reads import Keys
from granular_column.scenes.grid import interval_times
from granular_column.scenes.options import check_method_options
from granular_column.scenes.track_check import STEP_ROUTE, check_step, companion_run
from granular_column.solvers import step_check
from granular_column.solvers.run import observe, stable_dt

# What each rule's script reads of the nonlinear block (granular_column.reads): the run of one
# epsilon and its sensors (nonlinear_simulate), the exact linear run beside it (nonlinear_linear)
RUN = Keys(
    (
        "alpha",
        "dt_fraction",
        "interval",
        "method",
        "n_grains",
        "samples",
        "sensor_interval",
        "sensors",
        "stop_depth",
    ),
    {"options": {}, "peak_tol": None},
)
LINEAR_RUN = Keys(
    ("alpha", "n_grains", "interval", "stop_depth"), parts={"linear": Keys(("method",), {"options": {}})}
)
# the task of the nonlinear work-precision study (nonlinear_work_precision)
WORK_PRECISION_TASK = Keys(("alpha", "n_grains", "interval"))


def max_stop_depth(column, span, guard=BOTTOM_GUARD):
    """The deepest ``stop_depth`` whose run keeps the pulse inside ``column``.

    The run stops at the first output after the velocity peak passes ``stop_depth``; in the
    worst case the pulse has then gone on for ``span`` (one output interval) from there.
    A wave starting at stop_depth must not reach the last ``guard`` grains within ``span``
    (``column.front_reach``: the fastest sound speed each contact can reach at the kick's
    energy). Returns 0 if no depth is safe.
    """
    z = np.arange(1, column.n_grains + 1, dtype=float)
    safe = np.flatnonzero(np.asarray(column.front_reach(z, span)) < column.n_grains - guard)
    return int(z[safe[-1]]) if safe.size else 0


def epsilon_label(epsilon):
    """The label of an epsilon in file names: 1.0 -> '1', 0.001 -> '0.001', 1e4 -> '10000'."""
    return np.format_float_positional(float(epsilon), trim="-")


def check_scene(scene):
    """Checks of the config's ``nonlinear`` block that a JSON schema cannot express; raise
    ConfigError naming the key, its value and the allowed value."""
    from granular_column.models.hertz import HertzColumn

    where = "config['nonlinear']"
    eps = [float(e) for e in scene["epsilon"]]
    if np.any(np.diff(eps) <= 0):
        raise ConfigError(f"{where}['epsilon'] must be strictly increasing, got {scene['epsilon']}")
    for key in ("tolerances", "speeds"):
        if np.any(np.diff(scene[key]) <= 0):
            raise ConfigError(f"{where}[{key!r}] must be strictly increasing, got {scene[key]}")
    n = scene["n_grains"]
    span = scene["interval"]
    fastest = HertzColumn(scene["alpha"], n, max(eps))
    check_method_options(scene["method"], fastest, scene.get("options", {}), f"{where}['options']")
    for key, column in (("linear", Column(scene["alpha"], n)), ("losses", fastest)):
        block = scene[key]
        check_method_options(
            block["method"], column, block.get("options", {}), f"{where}[{key!r}]['options']"
        )
    allowed = max_stop_depth(fastest, span)
    if scene["stop_depth"] > allowed:
        raise ConfigError(
            f"{where}['stop_depth']={scene['stop_depth']} lets the pulse reach the bottom of the "
            f"column (n_grains={n}) at epsilon={max(eps):g}: stop_depth must be <= {allowed} "
            f"(or lower interval={scene['interval']})"
        )
    wp = scene["work_precision"]
    if wp["stop_depth"] > scene["stop_depth"]:
        raise ConfigError(
            f"{where}['work_precision']['stop_depth']={wp['stop_depth']} must be <= "
            f"{where}['stop_depth']={scene['stop_depth']}"
        )
    missing = sorted(set(map(float, wp["epsilon"])) - set(eps))
    if missing:
        raise ConfigError(
            f"{where}['work_precision']['epsilon'] has {missing}, not in {where}['epsilon']={eps}"
        )
    check_sensors(scene)


def check_sensors(scene):
    """The sensor keys of the config's ``nonlinear`` block: ``sensors`` strictly increasing
    grains below n_grains whose run (:func:`sensor_stop_depth`) ends above ``stop_depth``,
    ``sensor_interval`` dividing ``interval``, ``figure_sensors`` among ``epsilon``; else
    ConfigError naming the key."""
    where = "config['nonlinear']"
    grains = check_grains(scene["sensors"], scene["n_grains"] - 1, f"{where}['sensors']")
    depth = sensor_stop_depth(grains, scene["alpha"])
    if depth > scene["stop_depth"]:
        raise ConfigError(
            f"{where}['sensors']: the deepest sensor {grains[-1]} needs the run to go on until the "
            f"pulse passes {depth}, beyond stop_depth={scene['stop_depth']}; sensors must lie above "
            f"stop_depth by {PULSE_MARGIN:g} pulse lengths"
        )
    sensor_samples(scene["interval"], scene["sensor_interval"])
    missing = sorted(set(map(float, scene["figure_sensors"])) - {float(e) for e in scene["epsilon"]})
    if missing:
        raise ConfigError(f"{where}['figure_sensors'] has {missing}, not in {where}['epsilon']")


def linear_times(scene):
    """Output times of the linear prediction: every interval until the linear front is
    halfway between stop_depth and the bottom, so that it covers every nonlinear peak."""
    depth = 0.5 * (scene["stop_depth"] + scene["n_grains"])
    return interval_times(scene["interval"], depth, scene["alpha"])


def measure_peaks(
    column, times, method, *, stop_depth=None, samples=1, rest=1e-8, progress=None, peak_tol=None, **options
):
    """Simulate ``column`` from the paper's kick and keep only what the scene measures, in
    one run (``solvers.run.observe``) through ``samples`` evenly spaced sample times per
    output interval, the last at the output time:

    * at each output, the peaks of w and v (``PeakTrack``); the run stops at the first output
      at which the velocity peak lies deeper than ``stop_depth``;
    * at each sample, the overlap of every contact (``MinOverlap``), and the last grains
      (``BottomAtRest``): their velocity must stay below ``rest`` times the largest, or the
      pulse has reached the wall and ``PulseAtBottomError`` says so.

    Returns (track, min_overlap): the peak table (t, z_w, w_max, z_v, v_max), which must
    advance (``check_advancing``: it may fall back to a lobe behind, LOBE_JUMP), and the
    smallest sampled overlap of each contact. The track's ``attrs`` hold the run's ``steps``,
    its shortest step ``dt_min`` (a stepper's), ``step_check``, the step error
    :func:`check_step` estimated (None without ``peak_tol``) and ``step_route``, the route that
    estimated it (``solvers.step_check``), and with a moving window its largest size
    ``window_max`` and its ``self_check`` deviation (None where no shadow ran).
    ``options`` are the method's.
    With ``peak_tol`` (a fixed-step method only), the run also checks its step
    (:func:`check_step`) and raises ``StepTooCoarseError`` above that tolerance; a moving
    window then runs no shadow (``solvers.step_check.checked_options``): the check's
    companions cut as the shadow does, and its estimate holds the cuts' error too.
    """
    track, min_overlap, _ = measure_scene(
        column,
        times,
        method,
        stop_depth=stop_depth,
        samples=samples,
        rest=rest,
        progress=progress,
        peak_tol=peak_tol,
        **options,
    )
    return track, min_overlap


def measure_scene(
    column,
    times,
    method,
    *,
    stop_depth=None,
    samples=1,
    rest=1e-8,
    progress=None,
    peak_tol=None,
    step_route=None,
    sensors=None,
    passages=False,
    workers=1,
    **options,
):
    """:func:`measure_peaks`, and in the same run what the sensors record: ``sensors`` = None
    or (grains, interval, sensor_interval), sampled as :func:`measure_sensors` samples them
    (every sensor_interval until the linear front passes :func:`sensor_stop_depth`; the
    steppers' dense output keeps the steps where they are, solvers.dense), or with
    ``passages`` only around each passage, inside the output intervals
    (``measure.passages.PassageSensors``: the deep scene's, a kick-drift stepper).
    ``step_route``: the step check's (None: STEP_ROUTE). With ``workers`` 2 or more the check's
    first companion runs beside the run, in a thread (``solvers.step_check.Companions``): the
    same tables, in less wall time. Returns
    (track, min_overlap, (maxima, trace) or None), as ``Sensors.result()``; RunError as
    :func:`measure_sensors` (or PassageSensors)."""
    times = np.asarray(times, dtype=float)
    samples_at = sample_times(times, samples)
    observers = [
        PeakTrack(times, stop_depth),
        MinOverlap(column, samples_at),
        BottomAtRest(column, rest, times=samples_at),
    ]
    run_times = samples_at
    if sensors is not None and passages:
        grains, interval, sensor_interval = sensors
        fine = sample_times(times, sensor_samples(interval, sensor_interval))
        observers.append(PassageSensors(column, grains, observers[0], fine, interval))
    elif sensors is not None:
        fine = _sensor_times(column, *sensors)
        observers.append(Sensors(column, sensors[0], fine, trace=True))
        run_times = np.union1d(samples_at, fine)
    route, stable, stop = step_route or STEP_ROUTE, None, threading.Event()
    companions = step_check.Companions(companion_run(column, times, method, stop_depth, stop), workers, stop)
    with companions:
        if peak_tol is not None:  # the step check's companions check the window's cuts (no shadow)
            options = step_check.checked_options(options)
            stable = stable_dt(column, method, **options) if route == "coarse" else None
            companions.start(
                step_check.first_companion(options, method=method, route=route, stable_dt=stable)
            )
        run = observe(column, run_times, observers, method, progress=progress, **options)
        track, min_overlap = run.results[:2]
        _note_run(track, run, column.alpha)
        if peak_tol is not None:
            check = check_step(
                column, track, method, peak_tol, route=route, run=companions, stable=stable, **options
            )
            track.attrs.update(step_check=check.estimate, step_route=check.route)
    if sensors is None:
        return track, min_overlap, None
    return track, min_overlap, run.results[3] if passages else _passed(observers[3])


def _note_run(track, run, alpha):
    """The track's checks and the run's record in its ``attrs`` (measure_peaks)."""
    check_advancing(track, lobes=(alpha, LOBE_JUMP))
    track.attrs.update(
        steps=run.work.get("steps"), dt_min=run.work.get("dt_min"), step_check=None, step_route=None
    )
    window = run.self_check  # empty unless the window moves
    shadow = window.get("check_max_dev") if window.get("check_outputs") else None  # (None: no shadow ran)
    track.attrs.update(window_max=window.get("window_max"), self_check=shadow)


def run_summary(track, min_overlap, epsilon, method, dt, peak_tol):
    """The one-row summary of a run of :func:`measure_peaks` at ``epsilon``: its method and
    step, the steps it took and the shortest, its step check and the route that decided it,
    its end, the deepest contact that opened (``validity.opening_depth``), how many opened,
    and the top contact's least overlap."""
    return pd.DataFrame(
        [
            {
                "epsilon": epsilon,
                "method": method,
                "dt": dt,
                "steps": track.attrs["steps"],
                "dt_min": track.attrs["dt_min"],
                "peak_tol": peak_tol,
                "step_check": track.attrs["step_check"],
                "step_route": track.attrs["step_route"],
                "t_end": track["t"].iloc[-1],
                "opening_depth": opening_depth(min_overlap),
                "opened_contacts": int((np.asarray(min_overlap) <= 0).sum()),
                "min_overlap_top": min_overlap[0],
            }
        ]
    )


def sample_times(times, samples):
    """``samples`` evenly spaced times in each interval of ``times`` (the first from 0), the
    last at each of ``times``."""
    samples = int(samples)
    if samples < 1:
        raise ConfigError(f"samples must be an integer >= 1, got samples={samples}")
    edges = np.concatenate([[0.0], np.asarray(times, dtype=float)])
    fraction = np.arange(1, samples + 1) / samples
    return (edges[:-1, None] + np.diff(edges)[:, None] * fraction).ravel()


def sensor_samples(interval, sensor_interval):
    """The sensors' samples per output interval, interval / sensor_interval, which must be a
    whole number (ConfigError naming sensor_interval otherwise)."""
    samples = interval / sensor_interval
    if not (sensor_interval > 0 and samples >= 1 and abs(samples - round(samples)) < 1e-9 * samples):
        raise ConfigError(
            f"sensor_interval={sensor_interval!r} must divide interval={interval!r} a whole number of times"
        )
    return int(round(samples))


def sensor_stop_depth(grains, alpha):
    """Where the sensors' run may stop: PULSE_MARGIN linear pulse lengths (and two grains)
    below the deepest sensor, by when its force and velocity are past their maxima."""
    deepest = float(np.max(grains))
    return int(np.ceil(deepest + PULSE_MARGIN * theory.pulse_length(deepest, alpha))) + 2


def measure_sensors(column, grains, interval, sensor_interval, method, *, progress=None, **options):
    """What sensors at ``grains`` (1-based) record (``measure.sensors.Sensors``): one run of
    ``column`` from the kick, sampled every ``sensor_interval``, that stops at the first
    output (every ``interval``) at which the velocity peak lies deeper than :func:`sensor_stop_depth`,
    or once the linear front has passed it. The scene records them in its own run
    (:func:`measure_scene`); this run alone is the reference of the tests.

    Returns (maxima, trace) as ``Sensors.result()``; RunError if a maximum lies at the last
    sample (the pulse has not passed that sensor). ``options`` are the method's.
    """
    depth = sensor_stop_depth(grains, column.alpha)
    times = interval_times(interval, depth, column.alpha)
    fine = _sensor_times(column, grains, interval, sensor_interval)
    sensors = Sensors(column, grains, fine, trace=True)
    observers = [PeakTrack(times, depth), sensors, BottomAtRest(column)]
    observe(column, fine, observers, method, progress=progress, **options)
    return _passed(sensors)


def _sensor_times(column, grains, interval, sensor_interval):
    """The sensors' samples: every sensor_interval until the linear front passes
    :func:`sensor_stop_depth`."""
    times = interval_times(interval, sensor_stop_depth(grains, column.alpha), column.alpha)
    return sample_times(times, sensor_samples(interval, sensor_interval))


def _passed(sensors):
    """``sensors.result()``, or RunError if a maximum lies at the last sample."""
    rising = ~sensors.passed()
    if rising.any():
        fields = np.array(["force", "velocity"])[rising.any(axis=1)]
        raise RunError(
            f"the sensors' run stopped before the {', '.join(fields)} maxima of grain(s) "
            f"{sensors.grains[rising.any(axis=0)].tolist()}: the pulse has not passed them"
        )
    return sensors.result()


def scene_step(scene, epsilon):
    """The scene's time step at ``epsilon``: dt_fraction times the method's stable step."""
    from granular_column.models.hertz import HertzColumn

    column = HertzColumn(scene["alpha"], scene["n_grains"], float(epsilon))
    return scene["dt_fraction"] * stable_dt(column, scene["method"], **scene.get("options", {}))
