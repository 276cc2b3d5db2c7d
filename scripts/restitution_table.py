"""Rule restitution_table: the axis material's loss depths as a function of its restitution,
under each loss law, beside the conservative column's decay-law depths at the same impact
speeds; and the restitution each law gives at those speeds."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv, write_text
from granular_column.report import loss_map
from granular_column.scenes.losses import restitution_at


def main(sweep_paths, speeds_path, validity_path, params, outputs, log_path):
    log = logger_to(log_path)
    sweep = loss_map.sweep_frame([pd.read_csv(path) for path in sweep_paths])
    speeds = pd.read_csv(speeds_path)
    if "material" in speeds:  # the 10^4-grain table has a block per material
        speeds = speeds[speeds["material"] == params.material].drop(columns="material")
    table = loss_map.sweep_table(sweep, speeds.reset_index(drop=True), params.tolerance)
    log.info("%s:\n%s", params.material, table.to_string(index=False))
    at = {
        law: {
            float(e): restitution_at(params.constants, e, params.speed, table["speed_m_s"], law)
            for e in sorted(cells["restitution"].unique())
        }
        for law, cells in sweep.groupby("law")
    }
    deepest = pd.read_csv(validity_path)["deepest"].min()
    write_csv(table, outputs.table)
    text = loss_map.sweep_markdown(
        table, at, params.decay_tolerances, params.tolerance, params.speed, params.material, deepest
    )
    write_text(text, outputs.markdown)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("restitution_table")
    i = snakemake.input
    main(i.sweep, i.speeds, i.validity, snakemake.params, snakemake.output, snakemake.log[0])
