"""Scenes of the paper: what each one simulates, and the checks of their config blocks.

A scene (``profiles``, ``decay``, ``collapse``) is a dict with ``alpha``, ``n_grains``,
``method``, ``options`` and one way to give its output times: ``times`` (explicit),
``interval`` with ``stop_depth`` (every ``interval`` until the front z0(t) passes
``stop_depth``), or ``depths`` (when the front z0(t) is at each depth).

The ``deep`` scene (Fig 8) has no fields: its peaks are tracked while simulating, always
with chebyshev; it is checked by :func:`check_deep`. :func:`check_scenes` checks every
linear scene; :func:`granular_column.pipeline.config.check_config` checks the whole config.
"""

import numpy as np
from scipy.optimize import brentq

from granular_column.errors import ConfigError
from granular_column.measure.extrapolation import P_BOUNDS
from granular_column.measure.peaks import PULSE_MARGIN
from granular_column.models import theory
from granular_column.models.column import Column
from granular_column.reads import Keys
from granular_column.scenes.grid import interval_times
from granular_column.scenes.options import check_method_options
from granular_column.solvers import METHODS, stable_dt

# The most outputs an interval scene may ask for: far above any of config.yaml's (the deep
# scene's: len(scene_times(config["deep"], 1.5))), far below what an array of times can hold
MAX_OUTPUTS = 1e6
# What each rule's script reads of a linear scene's block (granular_column.reads): a run
# (simulate; its times a param of their own), the fit of the decay scene (fit_exponents), the
# collapse scene's pulses (extract_pulses), and the decay task as the studies read it: its
# column, output times and fit, not its alphas, method or figure settings
RUN = Keys(("method", "n_grains"), {"options": {}})
FIT = Keys(("n_grains",), parts={"fit": Keys(("lags", "z_min"))})
PULSES = Keys(("depths", "x_range"))
TASK = Keys(("n_grains", "interval", "stop_depth", "fit"))


def scene_names(config: dict) -> list[str]:
    """The linear scenes of a configuration: its blocks that give ``alpha``, ``n_grains`` and
    ``method`` (a nonlinear scene, with an ``epsilon``, has checks and rules of its own)."""
    return [
        name
        for name, block in config.items()
        if isinstance(block, dict)
        and {"alpha", "n_grains", "method"} <= set(block)
        and "epsilon" not in block
    ]


def scene_times(scene: dict, alpha: float) -> np.ndarray:
    """Output times of ``scene`` at force-law exponent ``alpha``."""
    if "times" in scene:
        return np.asarray(scene["times"], dtype=float)
    if "depths" in scene:
        return theory.front_arrival_time(np.asarray(scene["depths"], dtype=float), alpha)
    return interval_times(scene["interval"], scene["stop_depth"], alpha)


def alphas(scene: dict) -> list[float]:
    """The alpha values of a scene (one number or a list)."""
    return [float(a) for a in np.atleast_1d(scene["alpha"])]


def alpha_label(alpha: float) -> str:
    """The label of an alpha in file names: 2.0 -> '2', 1.75 -> '1.75'. It is the shortest
    decimal that reads back as the same float, so ``float(alpha_label(a)) == a`` exactly."""
    label = np.format_float_positional(float(alpha), trim="-")
    if float(label) != float(alpha):
        raise ConfigError(f"alpha={alpha!r} has no exact file label (got {label!r})")
    return label


def largest_front_depth(n_grains: int, alpha: float, margin: float) -> float:
    """The deepest front z0 whose pulse, ``margin`` pulse lengths ahead of it, stays inside;
    0 if even the front at the first grain has its pulse reach beyond the bottom."""

    def beyond(z):
        return z + margin * theory.pulse_length(z, alpha) - n_grains

    if beyond(1.0) >= 0:
        return 0.0
    return brentq(beyond, 1.0, n_grains)


def check_outputs(scene: dict, where: str):
    """Refuse a scene whose output grid (``interval`` up to the front's arrival at
    ``stop_depth``, at the slowest alpha) has more than MAX_OUTPUTS times."""
    if "stop_depth" not in scene:
        return
    t_stop = max(float(theory.front_arrival_time(float(scene["stop_depth"]), a)) for a in alphas(scene))
    count = t_stop / float(scene["interval"])
    if not count <= MAX_OUTPUTS:
        raise ConfigError(
            f"{where}['interval']={scene['interval']} and stop_depth={scene['stop_depth']} give "
            f"{count:.3g} outputs: at most {MAX_OUTPUTS:g} are allowed (raise interval or lower stop_depth)"
        )


def check_front_inside(scene: dict, where: str, margin: float = PULSE_MARGIN):
    """Refuse a scene whose last output has the front z0, plus ``margin`` pulse lengths
    ahead of it, beyond the bottom of the column: what it measures would include the wave
    reflected there. The error names the key and its largest allowed value."""
    n = scene["n_grains"]
    check_outputs(scene, where)
    key = "stop_depth" if "stop_depth" in scene else "depths"
    allowed = []
    for alpha in alphas(scene):
        deepest = largest_front_depth(n, alpha, margin)
        if key == "stop_depth":  # the last output falls on the interval grid past stop_depth
            interval = float(scene["interval"])
            t_last = interval * np.floor(theory.front_arrival_time(deepest, alpha) / interval)
            deepest = float(theory.front_position(t_last, alpha))
        allowed.append(deepest)
    largest = min(allowed)
    value = scene[key] if key == "stop_depth" else max(scene[key])
    if value > largest:
        times = scene_times(scene, alphas(scene)[int(np.argmin(allowed))])
        z0 = float(theory.front_position(times[-1], alphas(scene)[int(np.argmin(allowed))]))
        raise ConfigError(
            f"{where}[{key!r}]={scene[key]}: at alpha={alphas(scene)[int(np.argmin(allowed))]:g} the last "
            f"output (t={times[-1]:g}) has the front at z0={z0:.0f}, and the pulse reaches "
            f"{margin:g} pulse lengths further, beyond the bottom (n_grains={n}); the largest "
            f"allowed {key.rstrip('s')} is {np.floor(largest):.0f}"
        )


def check_deep(scene: dict):
    """The deep scene: the front plus the measured span inside the column, fits inside the run."""
    where = "config['deep']"
    stop = scene["stop_depth"]
    check_front_inside(scene, where, scene["ahead"])
    fit = scene["fit"]
    if max(fit["z_min"]) >= stop:
        raise ConfigError(
            f"{where}['fit']['z_min'] must all be < stop_depth={stop:g}, got {max(fit['z_min'])}"
        )
    lo, hi = fit.get("p_bounds", P_BOUNDS)
    if not lo < hi:
        raise ConfigError(f"{where}['fit']['p_bounds']={[lo, hi]} must be increasing")
    z_range = scene["figure"]["z_range"]
    if not z_range[0] < z_range[1]:
        raise ConfigError(f"{where}['figure']['z_range']={z_range} must be increasing")
    if fit["lag"] % scene["interval"] != 0:
        raise ConfigError(
            f"{where}['fit']['lag']={fit['lag']} must be a multiple of interval={scene['interval']}"
        )
    METHODS["chebyshev"].check_option_names(scene.get("options", {}), f"{where}['options']")
    column = Column(alphas(scene)[0], scene["n_grains"])
    check_method_options("chebyshev", column, scene.get("options", {}), f"{where}['options']")


def check_scenes(config: dict):
    """The checks of the deep scene and of every linear scene that a JSON schema cannot
    express; raise ConfigError naming the key, its value and what is allowed."""
    if "deep" in config:
        check_deep(config["deep"])
    for name in scene_names(config):
        scene = config[name]
        where = f"config[{name!r}]"
        for key in ("times", "depths"):
            if key in scene and np.any(np.diff(scene[key]) <= 0):
                raise ConfigError(f"{where}[{key!r}] must be strictly increasing, got {scene[key]}")
        if "stop_depth" in scene and scene["stop_depth"] >= scene["n_grains"]:
            raise ConfigError(
                f"{where}['stop_depth']={scene['stop_depth']} must be < n_grains={scene['n_grains']}"
            )
        if "depths" in scene and max(scene["depths"]) >= scene["n_grains"]:
            raise ConfigError(
                f"{where}['depths'] must all be < n_grains={scene['n_grains']}, got {max(scene['depths'])}"
            )
        margin = max(PULSE_MARGIN, scene["x_range"][1]) if "x_range" in scene else PULSE_MARGIN
        if "times" not in scene:  # the profiles keep the paper's times, reflection and all
            check_front_inside(scene, where, margin)
        if name == "decay" and float(scene["figure_alpha"]) not in alphas(scene):
            raise ConfigError(f"{where}['figure_alpha']={scene['figure_alpha']} is not in {where}['alpha']")
        method = scene["method"]
        if method not in METHODS:
            raise ConfigError(f"{where}['method']={method!r} is unknown; known methods: {sorted(METHODS)}")
        options = scene.get("options", {})
        solver = METHODS[method]
        solver.check_option_names(options, f"{where}['options']")
        column = Column(alphas(scene)[0], scene["n_grains"])
        check_method_options(method, column, options, f"{where}['options']")
        if solver.explicit:
            for alpha in alphas(scene):
                column = Column(alpha, scene["n_grains"])
                bound = stable_dt(column, method, **options)
                dt = options.get("dt", solver.defaults["dt"])
                if dt >= bound:
                    raise ConfigError(
                        f"{where}['options']['dt']={dt} breaks the stability bound of {method!r} at "
                        f"alpha={alpha}, n_grains={scene['n_grains']}: dt must be < {bound:.6g} "
                        f"(omega_max={column.omega_max:.6g})"
                    )
