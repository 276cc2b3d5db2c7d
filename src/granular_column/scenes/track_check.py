"""The step check of a peak track (``solvers.step_check`` on the peaks z_w, w_max, z_v,
v_max): the nonlinear and the deep scene's runs (``scenes.nonlinear.measure_scene``) and any
run's track given alone (:func:`check_step`), its companions run by :func:`companion_run`."""

from granular_column.errors import ConfigError
from granular_column.measure.observers import PeakTrack
from granular_column.measure.peaks import MAX_TIES, tie_jumps, track_deviation
from granular_column.solvers import step_check
from granular_column.solvers.run import observe, stable_dt

# The route of the scenes' step checks (solvers.step_check): Richardson against 1.11 dt, a
# peak's jump at a grain-midpoint tie added (measure.peaks.tie_jumps), with the run at dt / 2
# deciding where that estimate is above peak_tol (solvers.step_check.check_step). Richardson's
# SAFETY and the ties read most runs above their error; doubling reads 15/16 of it, and
# alone costs twice a run (docs/solvers.md "Step check").
STEP_ROUTE = "coarse"


def check_step(column, track, method, peak_tol, *, route=STEP_ROUTE, run=None, stable=None, **options):
    """The step check of a fixed-step run's peak ``track`` (``solvers.step_check``): its
    columns z_w, w_max, z_v, v_max, rerun over the track's times (from the kick, no shadow
    window) by ``route``, compared row by row (``measure.peaks.track_deviation``: a peak on
    another lobe is a tie, at most MAX_TIES of the outputs; the coarse route adds the jump
    of a peak read within its error of a grain midpoint, ``measure.peaks.tie_jumps``);
    StepTooCoarseError above
    ``peak_tol`` (relative). Returns the ``solvers.step_check.StepCheck``.

    The whole run is checked: two stretches of 10 % (from t = 0, and restarted at the last
    10 %) were measured too weak (rkn4, N = 2000, alpha = 3/2, t <= 110, against dt/40): at
    0.225 stable_dt they passed 1e-4 while the track was off by 2.1e-4 (eps = 1e3) and 4.1e-4
    (eps = 1e4), the error being global (built up over the whole run, largest late) and of
    low order where contacts open.

    ``run``: the companions' (default :func:`companion_run` over the track's times; the
    scene's runs give theirs, :func:`measure_scene`); ``stable``: the run's stable step
    (default: computed where the route needs it).
    """
    if "dt" not in options:
        raise ConfigError(f"peak_tol needs a fixed-step method with a dt option, got method={method!r}")
    if stable is None and route == "coarse":
        stable = stable_dt(column, method, **options)
    return step_check.check_step(
        companion_run(column, track["t"].to_numpy(), method) if run is None else run,
        track,
        options,
        peak_tol,
        list(track.columns[1:]),
        method=method,
        stable_dt=stable,
        compare=track_deviation(column.alpha),
        max_ties=MAX_TIES,
        route=route,
        jumps=tie_jumps,
    )


def companion_run(column, times, method, stop_depth=None, stop=None):
    """The ``run(options, count)`` of a peak track's step check (``solvers.step_check``): the
    track through the first ``count`` of ``times`` (all with None), to ``stop_depth`` as the
    run, with each peak's reading across a tie (``PeakTrack(ties=True)``). Once ``stop`` (an
    event) is set it raises CompanionStopped at its next output."""

    def progress(t, t_end):
        if stop is not None and stop.is_set():
            raise step_check.CompanionStopped(f"a step check's companion, stopped at t={t:g}")

    def run(opts, count):
        head = times if count is None else times[:count]
        tracker = PeakTrack(head, stop_depth, ties=True)
        return observe(column, head, [tracker], method, progress=progress, **opts).results[0]

    return run
