"""Rule loss_map: every epsilon's cells in one map, the law loss depth = C tau^-p fitted at each
epsilon and tolerance, and the map as tables."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report.loss_map import map_markdown
from granular_column.scenes.loss_map import MAP_COLUMNS, fit_loss_law


def main(cells, outputs, log_path):
    log = logger_to(log_path)
    table = pd.concat([pd.read_csv(path) for path in cells], ignore_index=True)
    table = table.sort_values(["epsilon", "tau", "tolerance"], ignore_index=True)
    fits = fit_loss_law(table)
    log.info("loss depth = C tau^-p:\n%s", fits.to_string(index=False))
    write_csv(table[list(MAP_COLUMNS)], outputs.table)
    write_csv(fits, outputs.fit)
    write_text(map_markdown(table, fits), outputs.markdown)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("loss_map")
    main(list(snakemake.input), snakemake.output, snakemake.log[0])
