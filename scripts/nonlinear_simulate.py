"""Rule nonlinear_simulate: the peak track of the Hertz column at one epsilon, measured while
simulating, the deepest contact that opened, and, sampled finely in the same run, what sensors
in a few grains record (their maxima, and the pulse's passage)."""

import time

from granular_column.measure import validity
from granular_column.measure.sensors import passage
from granular_column.models.hertz import HertzColumn
from granular_column.pipeline.io import logger_to, progress_logger, write_csv
from granular_column.scenes import nonlinear
from granular_column.scenes.grid import interval_times


def main(scene, epsilon, dt, outputs, log_path, workers=1):
    """``scene``: what the run reads of the nonlinear block (scenes.nonlinear.RUN); ``dt``:
    scenes.nonlinear.scene_step at ``epsilon``, computed once for the run and its request;
    ``workers``: the job's threads (2 or more: the step check's first companion runs beside
    the run, scenes.nonlinear.measure_scene; the same tables)."""
    log = logger_to(log_path)
    column = HertzColumn(scene["alpha"], scene["n_grains"], epsilon)
    times = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])
    log.info(
        "alpha=%g n_grains=%d epsilon=%g method=%s dt=%.5g (%.2f x stable_dt), up to %d outputs to t=%g",
        scene["alpha"],
        scene["n_grains"],
        epsilon,
        scene["method"],
        dt,
        scene["dt_fraction"],
        len(times),
        times[-1],
    )

    start = time.perf_counter()
    track, min_overlap, (maxima, trace) = nonlinear.measure_scene(
        column,
        times,
        scene["method"],
        stop_depth=scene["stop_depth"],
        samples=scene["samples"],
        progress=progress_logger(log, every_s=2.0),
        peak_tol=scene["peak_tol"],
        sensors=(scene["sensors"], scene["interval"], scene["sensor_interval"]),
        workers=workers,
        dt=dt,
        **scene["options"],
    )
    wall = time.perf_counter() - start
    log.info(
        "done in %.2f s (%s steps, the shortest %.4g; step check: %s against peak_tol=%s): %d peaks "
        "to t=%g, deepest z_v=%.1f; deepest opening contact %d, min overlap of the top contact %.4g",
        wall,
        track.attrs["steps"],
        track.attrs["dt_min"],
        track.attrs["step_check"],
        scene["peak_tol"],
        len(track),
        track["t"].iloc[-1],
        track["z_v"].max(),
        validity.opening_depth(min_overlap),
        min_overlap[0],
    )
    write_csv(track, outputs.peaks)
    summary = nonlinear.run_summary(track, min_overlap, epsilon, scene["method"], dt, scene["peak_tol"])
    write_csv(summary, outputs.summary)

    log.info(
        "sensors at grains %s, sampled every %g to t=%g\n%s",
        scene["sensors"],
        scene["sensor_interval"],
        trace["t"].iloc[-1],
        maxima.to_string(index=False),
    )
    write_csv(maxima.assign(epsilon=epsilon)[["epsilon", *maxima.columns]], outputs.sensors)
    write_csv(passage(trace, maxima), outputs.trace)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_simulate", epsilon="1")
    p = snakemake.params
    main(p.scene, p.epsilon, p.dt, snakemake.output, snakemake.log[0], snakemake.threads)
