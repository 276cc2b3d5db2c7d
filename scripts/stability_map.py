"""Rule stability_map: the largest stable dt of each explicit method at one alpha."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import split, stability_map


def main(inputs, params, output, log_path):
    log = logger_to(log_path)
    p = params
    table = stability_map(p.methods, [p.alpha], p.n_grains, p.test, log=log)
    log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
    accuracy, timing = split(table.assign(test="map"))
    write_csv(accuracy, output.accuracy)
    write_csv(timing, output.timing)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("stability_map", alpha="1.5")
    main(snakemake.input, snakemake.params, snakemake.output, snakemake.log[0])
