"""The nonlinear scene followed to 10^6 grains (issue 15): ``nonlinear_deep``.

The ``nonlinear`` scene's column (alpha), kick grid, method, step (dt_fraction and options:
the step that follows the pulse), output interval and tolerances (peak_tol, the contours of
Fig 10), in a column of ``n_grains`` under the steppers' moving window (``options``, added to
the scene's), each epsilon followed until its velocity peak passes ``stop_depth``:

* :func:`deep_scene`: that block, as ``scenes.nonlinear`` takes a scene;
* :func:`speed_epsilons`: the epsilons of ``speed_runs``, impact speeds (m/s) of the axis
  material's beads run at their own epsilon beside the grid (their cells of the impact-speed
  table read those runs, not an interpolation between the grid's);
* :func:`run_options`, :func:`run_route`: the options of one epsilon's run (``epsilon_options`` over
  the scene's) and its step check's route;
* :func:`linked`: whether the deep scene runs its column (else the workflow leaves this scene
  out and says so: a config that shrinks the deep scene, as .test/config.yaml does);
* :func:`check_deep`: what a schema cannot check (ConfigError naming the key and the value).

Its linear prediction is the deep scene's exact run of the same column (``deep``: the
linear Column at alpha, N = deep.n_grains, peaks every deep.interval to deep.stop_depth, one
home for that run); its opening contacts are those of the ``nonlinear`` scene's column's run
at the same epsilon (contacts open only within the top ten grains, long before either
column's bottom matters; the workflow makes that run for an epsilon of this scene alone).

One run of each epsilon (:func:`measure_deep`) measures everything: the peak track (one
sample per output, as ``scenes.nonlinear.measure_peaks``), and the sensors, each recorded
every ``sensor_interval`` only while the pulse passes it, as the run's own peak track
predicts (``measure.passages.PassageSensors``), from samples inside the output intervals
(``solvers.sub_samples``: sampling finely as outputs would cost 500 outputs per interval
over ~10^4 time units, ~1 ms each). A record that begins at its maximum, or misses the
passage, is an error. The step check reruns the peak track alone.
"""

from functools import lru_cache

import numpy as np

from granular_column.errors import ConfigError
from granular_column.measure.sensors import check_grains, passage
from granular_column.models.beads import elastic_units
from granular_column.reads import Keys
from granular_column.scenes.grid import interval_times
from granular_column.scenes.nonlinear import max_stop_depth, measure_scene, sensor_stop_depth
from granular_column.scenes.options import check_method_options
from granular_column.scenes.track_check import STEP_ROUTE

# What the deep scene's script reads of it (granular_column.reads), its options those of the
# epsilon (run_options): the run with its sensors (nonlinear_deep_simulate; another epsilon,
# tolerance or axis material reruns none)
RUN = Keys(
    ("alpha", "n_grains", "interval", "stop_depth", "method", "dt_fraction", "options")
    + ("sensors", "sensor_interval"),
    {"peak_tol": None},
)

# What the deep scene takes from the ``nonlinear`` block
SHARED = (
    "alpha",
    "interval",
    "method",
    "dt_fraction",
    "peak_tol",
    "tolerances",
    "axis_material",
    "speeds",
    "sensor_interval",
    "figure_sensors",
)
# The kicks the schema allows (config.schema.yaml: nonlinear_deep.epsilon)
MIN_EPSILON, MAX_EPSILON = 1.0e-4, 1.0e5
# The significant digits of a speed run's epsilon (its file label); the impact-speed table
# takes a run within report.impact_speeds.ON_GRID of a speed's epsilon for that speed's
SPEED_DIGITS = 6


def speed_epsilons(config):
    """The epsilon of each impact speed (m/s) of ``nonlinear_deep.speed_runs`` on the beads of
    ``nonlinear.axis_material``: speed / (Delta_1 / T), to SPEED_DIGITS significant digits.
    ConfigError if there are speed runs and the material is not in ``materials``."""
    speeds = config["nonlinear_deep"].get("speed_runs", [])
    if not speeds:
        return []
    axis = config["nonlinear"].get("axis_material")
    material = config.get("materials", {}).get(axis)
    if material is None:
        raise ConfigError(
            f"config['nonlinear_deep']['speed_runs']={speeds}: impact speeds of the axis material, but "
            f"config['nonlinear']['axis_material']={axis!r} is not in config['materials']"
        )
    velocity = elastic_units(material).velocity
    return [float(f"{float(speed) / velocity:.{SPEED_DIGITS}g}") for speed in speeds]


def deep_scene(config):
    """The ``nonlinear_deep`` block completed from the ``nonlinear`` one (SHARED keys, and
    its options under the deep block's). Its ``epsilon``: the grid and the
    :func:`speed_epsilons`, in increasing order; an ``epsilon_options`` entry given by its
    ``speed`` (one of ``speed_runs``) gets that speed's epsilon."""
    base, deep = config["nonlinear"], config["nonlinear_deep"]
    scene = {key: base[key] for key in SHARED if key in base}
    scene.update({key: deep[key] for key in ("n_grains", "epsilon", "stop_depth", "sensors")})
    scene["speed_runs"] = list(deep.get("speed_runs", []))
    by_speed = dict(zip(map(float, scene["speed_runs"]), speed_epsilons(config), strict=True))
    scene["epsilon"] = sorted({*map(float, deep["epsilon"]), *by_speed.values()})
    scene["options"] = {**base.get("options", {}), **deep.get("options", {})}
    scene["epsilon_options"] = [
        {"epsilon": by_speed.get(float(entry["speed"]), np.nan), **entry} if "speed" in entry else entry
        for entry in deep.get("epsilon_options", [])
    ]
    return scene


def run_options(scene, epsilon):
    """The options of the run at ``epsilon``: the scene's, with that epsilon's entry of
    ``epsilon_options`` (if any) over them."""
    entry = _entry(scene, epsilon)
    return {**scene["options"], **entry.get("options", {})}


# The step check's routes (solvers.step_check) an entry of epsilon_options may name
STEP_ROUTES = ("coarse", "doubling")


def run_route(scene, epsilon):
    """The route of the step check of the run at ``epsilon``: its entry's ``step_route``, else
    the scenes' (scenes.track_check.STEP_ROUTE). "doubling" where the coarse estimate is always
    above peak_tol: such a run pays for both checks (config.yaml's nonlinear_deep)."""
    return _entry(scene, epsilon).get("step_route", STEP_ROUTE)


def _entry(scene, epsilon):
    """The entry of ``epsilon_options`` for ``epsilon`` ({} if none)."""
    for entry in scene["epsilon_options"]:
        if float(entry["epsilon"]) == float(epsilon):
            return entry
    return {}


def linked(config):
    """Whether the deep scene runs this scene's column (alpha among its alpha, the same
    n_grains): its linear prediction. If not, the workflow leaves this scene out."""
    scene, deep = deep_scene(config), config["deep"]
    return float(scene["alpha"]) in map(float, deep["alpha"]) and scene["n_grains"] == deep["n_grains"]


def unlinked_reason(config):
    """Why :func:`linked` is False, naming the keys."""
    scene, deep = deep_scene(config), config["deep"]
    return (
        f"config['nonlinear_deep']: its linear prediction is the deep scene's run at "
        f"alpha={scene['alpha']:g}, n_grains={scene['n_grains']}, but config['deep'] has "
        f"alpha={deep['alpha']}, n_grains={deep['n_grains']}"
    )


@lru_cache(maxsize=16)
def _deep_limits(alpha, n_grains, epsilon, stop_depth, interval):
    """(reach, allowed): the depth the last peak of a run to ``stop_depth`` may reach, and the
    deepest stop_depth that keeps the pulse inside the column, at the fastest ``epsilon``.
    Remembered: at 10^6 grains this is the longest of the checks, and the workflow's start
    checks twice (the Snakefile's validate_config, common.smk's check_config)."""
    from granular_column.models.hertz import HertzColumn

    fastest = HertzColumn(alpha, n_grains, epsilon)
    return float(fastest.front_reach(stop_depth, interval)), max_stop_depth(fastest, interval)


def check_deep(config):
    """Every peak it measures must lie inside the linear run's track and the column, and the
    sensors above its stop_depth; else ConfigError naming the key. (Nothing to check when it
    is not :func:`linked`.)"""
    where = "config['nonlinear_deep']"
    scene, deep = deep_scene(config), config["deep"]
    for speed in scene["speed_runs"]:
        if float(speed) not in map(float, scene.get("speeds", [])) or scene["speed_runs"].count(speed) > 1:
            raise ConfigError(
                f"{where}['speed_runs']: speed={speed:g} must be one of config['nonlinear']['speeds']="
                f"{scene.get('speeds')} (the impact-speed table's rows), each listed once"
            )
    for speed, epsilon in zip(scene["speed_runs"], speed_epsilons(config), strict=True):
        if not MIN_EPSILON <= epsilon <= MAX_EPSILON:
            raise ConfigError(
                f"{where}['speed_runs']: speed={speed:g} m/s is epsilon={epsilon:g} on the "
                f"{scene['axis_material']} beads, outside [{MIN_EPSILON:g}, {MAX_EPSILON:g}]"
            )
    for entry in scene["epsilon_options"]:
        if entry.get("step_route", STEP_ROUTE) not in STEP_ROUTES:
            raise ConfigError(
                f"{where}['epsilon_options']: step_route={entry['step_route']!r} must be one of "
                f"{list(STEP_ROUTES)} (solvers.step_check)"
            )
        if "speed" in entry and float(entry["speed"]) not in map(float, scene["speed_runs"]):
            raise ConfigError(
                f"{where}['epsilon_options']: speed={entry['speed']:g} must be one of "
                f"{where}['speed_runs']={scene['speed_runs']}"
            )
    if not linked(config):
        return
    reach, allowed = _deep_limits(
        float(scene["alpha"]),
        int(scene["n_grains"]),
        max(map(float, scene["epsilon"])),
        float(scene["stop_depth"]),
        float(scene["interval"]),
    )
    if reach > deep["stop_depth"] or scene["stop_depth"] > allowed:
        raise ConfigError(
            f"{where}['stop_depth']={scene['stop_depth']}: its last peak may lie at depth {reach:.0f}, "
            f"beyond the linear track (to config['deep']['stop_depth']={deep['stop_depth']}), or the "
            f"pulse reach the bottom (stop_depth must be <= {allowed}); lower it"
        )
    listed = [float(entry["epsilon"]) for entry in scene["epsilon_options"]]
    for value in listed:
        if value not in map(float, scene["epsilon"]) or listed.count(value) > 1:
            raise ConfigError(
                f"{where}['epsilon_options']: epsilon={value:g} must be one of {where}['epsilon'] "
                f"(each listed once), got {scene['epsilon_options']}"
            )
    from granular_column.models.hertz import HertzColumn

    column = HertzColumn(scene["alpha"], scene["n_grains"], max(scene["epsilon"]))  # one column for all
    for epsilon in {max(scene["epsilon"]), *listed}:
        key = "epsilon_options" if epsilon in listed else "options"
        check_method_options(scene["method"], column, run_options(scene, epsilon), f"{where}[{key!r}]")
    grains = check_grains(scene["sensors"], scene["n_grains"], f"{where}['sensors']")
    if sensor_stop_depth(grains, scene["alpha"]) > scene["stop_depth"]:
        raise ConfigError(
            f"{where}['sensors']={scene['sensors']}: the deepest must lie above stop_depth="
            f"{scene['stop_depth']} by the sensors' margin (scenes.nonlinear.sensor_stop_depth)"
        )


def measure_deep(scene, column, dt, *, progress=None, workers=1):
    """One run of the deep scene at ``column``'s epsilon, step ``dt``: the peak track to
    stop_depth with its step check (``peak_tol``, by ``step_route``, the epsilon's
    :func:`run_route`; the check reruns the track alone) and, in the
    same run, the sensors' records around each passage (``scenes.nonlinear.measure_scene``
    with ``passages``: ``measure.passages.PassageSensors``, sampled inside the output
    intervals). Returns (track, maxima, trace): the track as ``measure_peaks`` gives it, the
    sensors' maxima, and their trace thinned to each passage (``measure.sensors.passage``).
    ``workers`` 2 or more: the check's first companion runs beside the run (measure_scene)."""
    times = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])
    track, _, (maxima, trace) = measure_scene(
        column,
        times,
        scene["method"],
        stop_depth=scene["stop_depth"],
        progress=progress,
        peak_tol=scene.get("peak_tol"),
        step_route=scene.get("step_route", STEP_ROUTE),
        sensors=(scene["sensors"], scene["interval"], scene["sensor_interval"]),
        passages=True,
        workers=workers,
        dt=dt,
        **scene["options"],
    )
    return track, maxima, passage(trace, maxima)
