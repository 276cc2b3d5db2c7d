"""The work model of a nonlinear (Hertz) run: grain-steps, seconds and arrays, for
:func:`~granular_column.cost.request.request` (which adds the start-up, the baseline memory
and the safety margins).

The work model follows the driver (solvers.base.Solver): before each output interval the
active window is extended to ``solvers.window.window_size`` (1.25 times the reach of a wave
from its current edge, plus 32 grains), and every step costs the window's grains. The edge
is taken at :meth:`HertzColumn.front_reach` from the top, which travels at the sound speed of the
largest overlap the energy allows, times EDGE_LEAD (fitted: at small epsilon the 1e-13 edge
of the precursor runs ahead of the front). tests/test_hertz.py checks the estimate against
the grain-steps runs count (1.0 .. 1.42 times).

The cost per grain-step of each method (``NS_PER_GRAIN_STEP``, constants.json) is measured by
``python -m benchmarks.bench_hertz --tables cost`` (docs/benchmarks.md); dop853 is counted
per grain and right-hand side, with the right-hand sides per time unit it takes at
rtol = 1e-8. Other alpha use pow (scalar), which the ALPHA_PENALTY factor covers. The
start-up and the memory baseline are those of every job (:mod:`granular_column.cost.request`).
"""

from functools import lru_cache

import numpy as np

from granular_column.cost.constants import section
from granular_column.cost.request import request
from granular_column.errors import ConfigError
from granular_column.models import theory
from granular_column.models.bregman import excursion_bound
from granular_column.models.hertz import HertzColumn
from granular_column.scenes.grid import interval_times
from granular_column.solvers.base import energy_bound
from granular_column.solvers.step_check import order_check_count
from granular_column.solvers.steppers import Stepper
from granular_column.solvers.window import window_size
from granular_column.solvers.window.check import SHADOW_STRETCH

# The kick's energy (1/2) at the bound that the steppers' default max_energy_growth allows
KICK_BOUND = energy_bound(0.5, Stepper.defaults["max_energy_growth"])

# The real edge (where the fields pass 1e-13) runs ahead of the front at small epsilon (the
# linear precursor); without this factor the model counts fewer grain-steps than a run
EDGE_LEAD = 1.1
# ns per grain-step (per grain and force for dop853), including the driver's per-output work
NS_PER_GRAIN_STEP = section("hertz")["ns_per_grain_step"]
# right-hand-side evaluations of dop853 (rtol = 1e-8) per time unit, over a whole decay run
# (fewer while the window is still short)
DOP853_RHS_PER_TIME = 500.0
ALPHA_PENALTY = 20.0  # pow instead of d sqrt(d)
# the driver's and the observers' Python work per output, which dominates a run sampled finely
OUTPUT_S = section("hertz")["output_s"]
# a sensor's sample inside an output interval (solvers.sub_samples: interpolated, few grains)
SUB_SAMPLE_S = section("hertz")["sub_sample_s"]
STATE_ARRAYS = 24  # arrays of N doubles a run holds besides its outputs: the state, its copies


# The step control (solvers.step_control, pulse_steps = K) steps an interval at the pulse's
# passage time over K, width / (K speed bound). The width is taken as this fraction of the
# linear pulse length at the front (at least one grain): the narrowest measured (the solitary
# wave at epsilon = 1e4, FWHM 16 grains at depth 8.3e5 against pulse_length 93; the linear pulse
# of epsilon = 100 has 67 there), so that the request bounds the steps from above.
NARROWEST_WIDTH = 0.17


def window_grain_steps(column: HertzColumn, t_end, output_every, steps_per_time, pulse_steps=0) -> float:
    """Grain-steps of a windowed run to ``t_end`` with outputs every ``output_every``, at
    ``steps_per_time``, or more where the step control (``pulse_steps``) asks for them."""
    n_outputs = max(1, int(np.ceil(t_end / output_every)))
    ends = np.minimum(output_every * np.arange(1, n_outputs + 1), t_end)
    starts = np.concatenate([[0.0], ends[:-1]])
    edge = column.front_reach(1.0, starts)
    window = window_size(column, edge, ends - starts)
    window = np.minimum(column.n_grains, EDGE_LEAD * np.maximum.accumulate(window))
    if pulse_steps:
        energy = KICK_BOUND
        speed = column.front_reach(edge, 1.0, energy) - edge
        width = np.maximum(1.0, NARROWEST_WIDTH * theory.pulse_length(edge, column.alpha))
        steps_per_time = np.maximum(steps_per_time, pulse_steps * speed / width)
    return float(np.sum(window * np.ceil((ends - starts) * steps_per_time)))


def run_cost(
    alpha, n_grains, t_end, epsilon, method, dt=None, output_every=10.0, gravity=True, pulse_steps=0
):
    """(seconds of computation, MB of arrays) of ``simulate(HertzColumn(alpha, n_grains,
    epsilon), times, method, dt=dt, pulse_steps=pulse_steps)`` with outputs every
    ``output_every`` up to ``t_end``: the measured work model (module docstring). ``dt`` is
    required for the steppers and ignored by dop853."""
    if method not in NS_PER_GRAIN_STEP:
        raise ConfigError(f"method={method!r} has no cost model; known: {sorted(NS_PER_GRAIN_STEP)}")
    if not (np.isfinite(t_end) and t_end > 0):
        raise ConfigError(f"t_end must be a finite number > 0, got t_end={t_end!r}")
    if not (np.isfinite(output_every) and output_every > 0):
        raise ConfigError(f"output_every must be a finite number > 0, got output_every={output_every!r}")
    if method == "dop853":
        steps_per_time = DOP853_RHS_PER_TIME
    else:
        if dt is None or not (np.isfinite(dt) and dt > 0):
            raise ConfigError(f"dt must be a finite number > 0 for method={method!r}, got dt={dt!r}")
        steps_per_time = 1.0 / dt
    column = _column(alpha, n_grains, float(epsilon), bool(gravity))
    work = window_grain_steps(column, t_end, output_every, steps_per_time, pulse_steps)
    ns = NS_PER_GRAIN_STEP[method] * (1.0 if column.three_halves else ALPHA_PENALTY)
    n_outputs = int(np.ceil(t_end / output_every)) + 1
    # w and v at every output, the state and its copies (Gear: six derivatives), the result's copy
    arrays_mb = (2 * 2 * n_outputs + STATE_ARRAYS) * n_grains * 8 / 1e6
    return work * ns * 1e-9 + n_outputs * OUTPUT_S, arrays_mb


def order_check_outputs(times):
    """The outputs that a step check (``solvers.step_check``, the scenes' coarse route) reruns
    at dt / 2 (2 K) to read the order (``step_check.order_check_count``). The check also
    reruns every output at r dt (priced at dt and K: r >= 1, a bound); where its estimate is
    above peak_tol the run at dt / 2 decides over all outputs, another two runs' work, which
    the request's SAFETY covers."""
    times = np.asarray(times, dtype=float)
    return times[: order_check_count(len(times))]


def scene_job(scene, epsilon, dt) -> dict:
    """``{"mem_mb", "runtime"}`` of one job of the nonlinear scene at step ``dt`` (the scene's
    :func:`~granular_column.scenes.nonlinear.scene_step`): the windowed run of
    :func:`~granular_column.scenes.nonlinear.measure_scene` with an output at every sample, and
    the sensors' samples in the same run (every ``sensor_interval`` until the pulse has passed
    the deepest sensor: OUTPUT_S each, the steps stay the run's, solvers.dense); the memory of the state
    and the observers' two arrays per grain (the overlaps and their minimum), no fields being
    stored (at N = 10^4 the job stays at the baseline; the sensors' samples, 2 x sensors x
    samples floats, are far less)."""
    from granular_column.scenes.nonlinear import sensor_stop_depth

    args = (scene["alpha"], scene["n_grains"])
    method, k = scene["method"], scene.get("options", {}).get("pulse_steps", 0)
    t_end = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])[-1]
    every = scene["interval"] / scene["samples"]
    seconds, _ = run_cost(*args, t_end, epsilon, method, dt=dt, output_every=every, pulse_steps=k)
    if scene.get("peak_tol") is not None:  # check_step's coarse route (order_check_outputs)
        t_head = order_check_outputs(np.arange(every, t_end + 0.5 * every, every))[-1]
        for t, step, steps in ((t_end, dt, k), (t_head, dt / 2, 2 * k)):  # r dt priced at dt; dt / 2
            seconds += run_cost(*args, t, epsilon, method, dt=step, output_every=every, pulse_steps=steps)[0]
    depth = sensor_stop_depth(scene["sensors"], scene["alpha"])
    t_sensors = interval_times(scene["interval"], depth, scene["alpha"])[-1]
    sensors = np.ceil(t_sensors / scene["sensor_interval"]) * OUTPUT_S
    return request(seconds + sensors, (STATE_ARRAYS + 2) * scene["n_grains"] * 8 / 1e6)


def damped_job(scene, epsilon, dt) -> dict:
    """``{"mem_mb", "runtime"}`` of one damped run of the nonlinear scene at step ``dt``
    (:func:`~granular_column.scenes.losses.measure_losses`): the damped run and its
    conservative twin, both output at ``loss_times``, costed to the scene's ``stop_depth``:
    a bound, since most stop far above it, where the losses take over; with ``step_tol``, both
    again at half the step. The memory: two runs' states."""
    from granular_column.scenes.losses import loss_times

    times = loss_times(scene)
    losses = scene["losses"]
    k = losses.get("options", {}).get("pulse_steps", 0)

    def cost(step, pulse_steps):
        seconds, _ = run_cost(
            scene["alpha"],
            scene["n_grains"],
            times[-1],
            epsilon,
            losses["method"],
            dt=step,
            output_every=times[-1] / len(times),  # as many outputs as the run has
            pulse_steps=pulse_steps,
        )
        return seconds

    seconds = cost(dt, k)
    if losses.get("step_tol") is not None:  # the step check: both again at dt / 2 (and 2 K)
        seconds += cost(dt / 2, 2 * k)
    return request(2 * seconds, 2 * STATE_ARRAYS * scene["n_grains"] * 8 / 1e6)


def loss_map_job(scene, epsilon) -> dict:
    """``{"mem_mb", "runtime"}`` of one epsilon of the loss map
    (:func:`granular_column.scenes.loss_map.measure_cells`): in each column, the twin and its
    damped runs, each costed as a whole-column run to the column's ``stop_depth`` at the
    least step any of them needs (a bound: most stop far above it, and a moving window keeps
    far fewer grains), three times over (the run and its rerun at half the step). Snakemake
    asks for it at every invocation, so it costs two stable steps per column, not one per tau."""
    from granular_column.scenes.loss_map import cell_step, map_columns
    from granular_column.scenes.losses import loss_times

    seconds, mb = 0.0, 0.0
    for column, taus in map_columns(scene):
        twin = HertzColumn(scene["alpha"], column["n_grains"], float(epsilon))
        # the step: the twin's and the most damped column's (a larger damping, a smaller bound)
        damped = [HertzColumn(scene["alpha"], column["n_grains"], float(epsilon), damping=max(taus))]
        times = loss_times({**scene, "n_grains": column["n_grains"], "stop_depth": column["stop_depth"]})
        run_s, run_mb = run_cost(
            scene["alpha"],
            column["n_grains"],
            times[-1],
            epsilon,
            scene["losses"]["method"],
            dt=cell_step(scene, [twin, *damped]),
            output_every=times[-1] / len(times),
        )
        seconds += 3 * (1 + len(taus)) * run_s
        mb = max(mb, 2 * STATE_ARRAYS * column["n_grains"] * 8 / 1e6)
    return request(seconds, mb)


# The steppers' moving window, replayed: the cut rule's back edge at this many outputs
# (interpolated between), in a wake at rest (wake_cone.Wake: the static sound speed) and from
# the linear front alone (no peak seen). The rule runs only when it pays and its lag ratio
# grows, so the runs keep more grains than the replay; MOVING_LEAD covers that
# (tests/test_nonlinear_deep.py checks the replay against the runs' grain-steps; the
# measurements at 10^6 grains: docs/benchmarks.md).
REPLAY_POINTS = 200
MOVING_LEAD = 1.75
# The replay's window ahead starts from the linear front z0, behind the run's (the last grain
# of the precursor above the rest level): 2 grains of Airy tail per cube root of the reach
# (window.window_size) cover the difference where the run itself needs no lead
# (wake_cone.ENERGY_BOUND_LEAD)
REPLAY_AIRY = 2.0
GUARD_GRAINS = 64  # the fewest grains a window computes (its guards)
# The depths at which a replay's column solves for its energy bound (ReplayColumn)
REPLAY_GRAINS = 2000


def moving_grain_steps(
    column, times, steps_per_time, pulse_steps=0, back_margin=8.0, lag_safety=1.5,
    stretches=(1.0, SHADOW_STRETCH),
):  # fmt: skip
    """Grain-steps of runs under the steppers' moving window (``solvers.window``, the wake cone) with
    outputs at ``times``, one for each of the cut rule's ``stretches``: by default a run and its
    self-check's shadow; a step-checked run (1.0,) and each companion (SHADOW_STRETCH,), its
    cut rule the shadow's (``solvers.step_check``). The cut rule is
    replayed without the dynamics (``WakeCone.back_edge`` at the kick's energy bound, the
    initial lag ratio, no protected observer) behind the growing window's front at the linear
    front; the steps as :func:`window_grain_steps`."""
    from granular_column.solvers.window.wake_cone import Wake, WakeCone

    times = np.asarray(times, dtype=float)
    starts = np.concatenate([[0.0], times[:-1]])
    spans = times - starts
    energy = KICK_BOUND
    z0 = np.maximum(theory.front_position(starts, column.alpha), 1.0)
    front = window_size(column, z0, spans, energy, airy=REPLAY_AIRY)
    sampled = np.unique(np.linspace(0, len(times) - 1, min(REPLAY_POINTS, len(times))).astype(int))
    if pulse_steps:
        speed = column.front_reach(z0, 1.0, energy) - z0
        width = np.maximum(1.0, NARROWEST_WIDTH * theory.pulse_length(z0, column.alpha))
        steps_per_time = np.maximum(steps_per_time, pulse_steps * speed / width)
    steps = np.ceil(spans * steps_per_time)
    total = 0.0
    for stretch in stretches:
        cone = WakeCone(column, times, energy, back_margin, lag_safety, np.full(len(times), np.inf), stretch)
        cone.wake = Wake(0, np.ones(1), 2.0)  # a wake at rest
        back = np.interp(np.arange(len(times)), sampled, [cone.back_edge(i, starts[i]) for i in sampled])
        window = np.minimum(column.n_grains, front) - np.maximum(back, 0.0)
        total += float(np.sum(MOVING_LEAD * np.maximum(window, GUARD_GRAINS) * steps))
    return total


class ReplayColumn(HertzColumn):
    """A Hertz column for the window replay of a request: its energy bound
    (:meth:`HertzColumn.max_overlap`) from the excursion at REPLAY_GRAINS depths spaced evenly in
    log depth, interpolated linearly in log-log between them (below the top's few grains, all
    of them taken, the excursion is a power of the depth). A request's estimate, not a run's
    bound: within 1e-6 of the exact one (tests/test_nonlinear_deep.py), without a root for each
    of 10^6 grains at every deep run of every Snakemake invocation (docs/solvers.md, "The energy
    bound's cost")."""

    def max_overlap(self, energy: float) -> np.ndarray:
        cache = self.__dict__.setdefault("_replay_overlap", {})  # (frozen: the instance's own dict)
        energy = float(energy)
        if not energy >= 0:
            raise ValueError(f"energy must be a number >= 0, got energy={energy!r}")
        if energy not in cache:
            static = self.static_overlap
            cache[energy] = static
            if energy > 0:
                depths = np.unique(np.rint(np.geomspace(1, self.n_grains, REPLAY_GRAINS))).astype(int)
                target = self.alpha * self.epsilon**2 * energy
                excursion = excursion_bound(static[depths - 1], target, self.alpha)
                every = np.log(np.arange(1, self.n_grains + 1))
                cache[energy] = static + np.exp(np.interp(every, np.log(depths), np.log(excursion)))
        return cache[energy]


@lru_cache(maxsize=4)
def _column(alpha, n_grains, epsilon, gravity=True) -> HertzColumn:
    """One column per (alpha, N, epsilon) across the requests of a workflow (a ReplayColumn
    under gravity), so that its energy bound is computed once for a run and its step check."""
    if gravity:
        return ReplayColumn(alpha, n_grains, epsilon)
    return HertzColumn(alpha, n_grains, epsilon, gravity=False)


def passage_samples(scene) -> float:
    """How many sub-samples the deep scene's sensors take (``measure.passages``): each records
    its passage +- (interval + PASSAGE_SPAN durations) every sensor_interval, the duration the
    pulse's length over the linear front's speed there (a nonlinear pulse is faster: shorter)."""
    from granular_column.measure.passages import PASSAGE_SPAN

    grains = np.asarray(scene["sensors"], dtype=float)
    alpha = scene["alpha"]
    arrival = theory.front_arrival_time(grains, alpha)
    speed = 0.01 * grains / (theory.front_arrival_time(1.01 * grains, alpha) - arrival)
    halves = scene["interval"] + PASSAGE_SPAN * theory.pulse_length(grains, alpha) / speed
    return float(np.sum(2 * halves) / scene["sensor_interval"])


def deep_job(scene, epsilon, dt) -> dict:
    """``{"mem_mb", "runtime"}`` of one run of the deep nonlinear scene
    (``scenes.nonlinear_deep.deep_scene``): the moving-window run, its sensors' samples inside
    the intervals (:func:`passage_samples`, SUB_SAMPLE_S each), and with ``peak_tol`` its step
    check (:func:`order_check_outputs`, or with ``step_route`` "doubling" the run at dt / 2:
    companions under the shadow's cut rule, and the run without a shadow), else the run's
    shadow."""
    column = _column(scene["alpha"], scene["n_grains"], float(epsilon))
    times = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])
    k = scene.get("options", {}).get("pulse_steps", 0)
    if scene.get("peak_tol") is None:
        work = moving_grain_steps(column, times, 1.0 / dt, k)
    else:  # the step check's companions check the cuts (the shadow's rule)
        shadow = (SHADOW_STRETCH,)
        work = moving_grain_steps(column, times, 1.0 / dt, k, stretches=(1.0,))
        if scene.get("step_route") == "doubling":
            work += moving_grain_steps(column, times, 2.0 / dt, 2 * k, stretches=shadow)
        else:  # the coarse route: the companion at r dt (priced at dt) and order_check_outputs
            work += moving_grain_steps(column, times, 1.0 / dt, k, stretches=shadow)
            work += moving_grain_steps(column, order_check_outputs(times), 2.0 / dt, 2 * k, stretches=shadow)
    seconds = work * NS_PER_GRAIN_STEP[scene["method"]] * 1e-9 + 2 * len(times) * OUTPUT_S
    seconds += passage_samples(scene) * SUB_SAMPLE_S
    return request(seconds, STATE_ARRAYS * scene["n_grains"] * 8 / 1e6)
