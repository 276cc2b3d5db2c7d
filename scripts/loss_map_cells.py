"""Rule loss_map_cells: the loss depth of every tau of the loss map at one epsilon (one twin
per column for every tau), each cell checked at half the step."""

import time

from granular_column.pipeline.io import logger_to, progress_logger, write_csv
from granular_column.scenes import loss_map


def main(epsilon, scene, output, log_path):
    log = logger_to(log_path)
    start = time.perf_counter()
    for column, taus in loss_map.map_columns(scene):
        log.info(
            "epsilon=%g: tau %s in %d grains to depth %g",
            epsilon,
            taus,
            column["n_grains"],
            column["stop_depth"],
        )
    cells = loss_map.measure_taus(scene, epsilon, progress=progress_logger(log, every_s=5.0))
    log.info("done in %.1f s:\n%s", time.perf_counter() - start, cells.to_string(index=False))
    write_csv(cells, output)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("loss_map_cells", map_epsilon="1")
    main(snakemake.params.epsilon, snakemake.params.scene, snakemake.output[0], snakemake.log[0])
