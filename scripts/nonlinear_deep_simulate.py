"""Rule nonlinear_deep_simulate: the peak track of the Hertz column of 10^6 grains at one
epsilon, measured while simulating under the moving window, its step check, and in the same
run what the sensors record as the pulse passes them."""

import time

import pandas as pd

from granular_column.models.hertz import HertzColumn
from granular_column.pipeline.io import logger_to, progress_logger, write_csv
from granular_column.scenes.grid import interval_times
from granular_column.scenes.nonlinear_deep import measure_deep


def main(params, outputs, log_path, workers=1):
    """``workers``: the job's threads (2 or more: the step check's first companion runs beside
    the run, scenes.nonlinear.measure_scene; the same tables)."""
    log = logger_to(log_path)
    scene = params.scene
    column = HertzColumn(scene["alpha"], scene["n_grains"], params.epsilon)
    times = interval_times(scene["interval"], scene["stop_depth"], scene["alpha"])
    log.info(
        "alpha=%g n_grains=%d epsilon=%g method=%s %s dt=%.5g (%.2f x stable_dt), up to %d outputs to t=%g",
        scene["alpha"],
        scene["n_grains"],
        params.epsilon,
        scene["method"],
        scene["options"],
        params.dt,
        scene["dt_fraction"],
        len(times),
        times[-1],
    )
    start = time.perf_counter()
    track, maxima, trace = measure_deep(
        scene, column, params.dt, progress=progress_logger(log, every_s=10.0), workers=workers
    )
    attrs = track.attrs
    log.info(
        "done in %.1f s with its step check: %d peaks to t=%g, deepest z_v=%.1f; %d steps (the shortest "
        "%.4g), window up to %d grains, step check %.3g (peak_tol %s; its companions check the cuts); "
        "sensors at %s every %g:\n%s",
        time.perf_counter() - start,
        len(track),
        track["t"].iloc[-1],
        track["z_v"].max(),
        attrs["steps"],
        attrs["dt_min"],
        attrs["window_max"],
        attrs["step_check"],
        scene.get("peak_tol"),
        scene["sensors"],
        scene["sensor_interval"],
        maxima.to_string(index=False),
    )
    write_csv(track, outputs.peaks)
    summary = {
        "epsilon": params.epsilon,
        "method": scene["method"],
        "dt": params.dt,
        "t_end": track["t"].iloc[-1],
    }
    kept = ("steps", "dt_min", "window_max", "step_check", "step_route")  # (step_check holds the cuts)
    summary.update({key: attrs[key] for key in kept})
    write_csv(pd.DataFrame([summary]), outputs.summary)
    write_csv(maxima.assign(epsilon=params.epsilon)[["epsilon", *maxima.columns]], outputs.sensors)
    write_csv(trace, outputs.trace)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_deep_simulate", epsilon="1")
    main(snakemake.params, snakemake.output, snakemake.log[0], snakemake.threads)
