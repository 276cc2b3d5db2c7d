"""Rule extract_peaks: the interpolated maxima of w and v at every output time."""

from granular_column.measure.peaks import peak_track
from granular_column.pipeline.io import load_fields, logger_to, write_csv


def main(input_path, output_path, log_path):
    log = logger_to(log_path)
    times, w, v, meta = load_fields(input_path)
    track = peak_track(times, w, v, alpha=meta["alpha"])
    log.info("%d peaks; deepest z_w=%.1f at t=%g", len(track), track["z_w"].iloc[-1], times[-1])
    write_csv(track, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("extract_peaks", alpha="2")
    main(snakemake.input[0], snakemake.output[0], snakemake.log[0])
