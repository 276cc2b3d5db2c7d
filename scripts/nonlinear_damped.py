"""Rule nonlinear_damped: the peak track of one material's damped column at one epsilon beside
its conservative twin, until the contact losses change the peak velocity by more than
stop_change (or the peak passes stop_depth)."""

import time

from granular_column.measure.losses import DAMPED_COLUMNS
from granular_column.pipeline.io import logger_to, progress_logger, write_csv
from granular_column.scenes import losses


def main(params, output_path, log_path):
    log = logger_to(log_path)
    column = losses.damped_column(params.scene, params.material, params.epsilon)
    times = losses.loss_times(params.scene)
    settings = params.scene["losses"]
    log.info(
        "%s: alpha=%g n_grains=%d epsilon=%g tau=%.5g method=%s dt=%.5g, outputs every %g to t=%g at most",
        params.name,
        column.alpha,
        column.n_grains,
        column.epsilon,
        column.damping,
        settings["method"],
        params.dt,
        settings["interval"],
        times[-1],
    )
    start = time.perf_counter()
    track = losses.measure_checked_losses(
        column, times, params.scene, dt=params.dt, progress=progress_logger(log, every_s=2.0)
    )
    last = track.iloc[-1]
    log.info(
        "done in %.2f s: %d peaks to t=%g, z_v=%.2f, v_max=%.4g against %.4g conservative (change %.3g)",
        time.perf_counter() - start,
        len(track),
        last["t"],
        last["z_v"],
        last["v_max"],
        last["v_conservative"],
        last["change"],
    )
    log.info(
        "loss depth (change > %g beyond it): %.6g; its step check (at dt/2): %s",
        settings["tolerance"],
        track.attrs["loss_depth"],
        "none" if track.attrs["step_change"] is None else f"{track.attrs['step_change']:.3g}",
    )
    write_csv(track[list(DAMPED_COLUMNS)], output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("nonlinear_damped", material="steel", epsilon="1")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
