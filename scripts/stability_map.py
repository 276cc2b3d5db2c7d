"""Rule stability_map: the largest stable dt of each explicit method at one alpha."""

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.studies.stability import stability_map


def main(params, output_path, log_path):
    log = logger_to(log_path)
    table = stability_map(params.methods, [params.alpha], params.n_grains, params.test, log=log)
    log.info("%d limits, %d runs in %.1f s", len(table), table["runs"].sum(), table["wall_s"].sum())
    write_csv(table.assign(test="map"), output_path)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("stability_map", alpha="1.5")
    main(snakemake.params, snakemake.output[0], snakemake.log[0])
