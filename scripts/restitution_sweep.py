"""Rule restitution_sweep: the axis material's loss depths at one impact speed for every
restitution of the sweep, under each loss law (one twin per law for all), each cell checked
at half the step."""

import pandas as pd

from granular_column.pipeline.io import logger_to, write_csv
from granular_column.scenes import loss_map
from granular_column.scenes.losses import restitution_dampings

LAWS = ("kuwabara_kono", "dashpot")


def main(speed, epsilon, material, sweep, scene, output, log_path):
    """``material``: the axis material's constants; ``sweep``: the restitutions (``values``)
    and the speed they hold at; a dashpot runs in the column of the Kuwabara-Kono tau of the
    same e."""
    log = logger_to(log_path)
    dampings = {law: restitution_dampings(material, sweep["values"], sweep["speed"], law) for law in LAWS}
    restitutions = sorted(dampings["kuwabara_kono"])
    tiers = [dampings["kuwabara_kono"][e] for e in restitutions]
    parts = []
    for law, by_e in dampings.items():
        values = [by_e[e] for e in restitutions]
        cells = loss_map.measure_taus(scene, epsilon, values, law=law, column_taus=tiers)
        e_of = dict(zip(values, restitutions, strict=True))
        cells.insert(0, "restitution", [e_of[d] for d in cells["tau"]])
        parts.append(cells.rename(columns={"tau": "damping"}).assign(law=law))
    table = pd.concat(parts, ignore_index=True)
    table.insert(0, "speed", speed)
    log.info("speed %g m/s, epsilon %g:\n%s", speed, epsilon, table.to_string(index=False))
    write_csv(table, output)


if __name__ == "__main__":
    if "snakemake" not in globals():  # run alone: the job the workflow would run
        from granular_column.pipeline.mock import mock_snakemake

        snakemake = mock_snakemake("restitution_sweep", speed="0.001")
    p = snakemake.params
    main(p.speed, p.epsilon, p.material, p.sweep, p.scene, snakemake.output[0], snakemake.log[0])
