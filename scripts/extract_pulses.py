"""Rule extract_pulses: the collapse scene's snapshots in the self-similar variables."""

from granular_column.measure.pulses import rescaled_pulses
from granular_column.pipeline.io import load_fields, logger_to, write_csv


def main(input_path, params, output_path, log_path):
    log = logger_to(log_path)
    times, w, v, meta = load_fields(input_path)
    pulses = rescaled_pulses(times, w, v, params.alpha, params.scene["depths"], params.scene["x_range"])
    log.info("%d pulses, %d points", pulses["depth"].nunique(), len(pulses))
    write_csv(pulses, output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("extract_pulses", alpha="3")
    main(snakemake.input[0], snakemake.params, snakemake.output[0], snakemake.log[0])
