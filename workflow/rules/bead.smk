# One bead's answer (granular-column bead; granular_column.report.bead, docs/beads.md): below
# which depth Table I's decay law holds for the user's beads, beyond which the contact losses
# take over, from the committed maps. Asked for on the command line, never part of `all`:
#   snakemake bead --cores 1 --config 'bead={youngs_modulus: 2e11, poisson_ratio: 0.3,
#     density: 7800, diameter: 0.01, restitution: 0.85, restitution_speed: 1, impact_speed: 0.001}'
# (optional: tolerance, law, verify). Without a bead block the rule refuses to run, naming it.
from granular_column.cost.request import request as job_request
from granular_column.report import bead as bead_report

BEAD = bead_report.bead_config(config["bead"]) if config.get("bead") else None
# the conservative decay-law depths: the 10^6-grain column's where it runs, else the 10^4 one's
BEAD_VALIDITY = (
    f"{RESULTS}/nonlinear_deep/validity.csv"
    if NL_DEEP_LINKED
    else f"{RESULTS}/nonlinear/validity.csv"
)
# a direct run (verify) of a bead between 1 mm/s and 3 m/s takes under a minute (docs/beads.md)
BEAD_VERIFY_S = 60.0


def bead_block(key):
    """A param of the bead rule: ``key`` of the checked bead block, which must be given."""

    def get(wildcards):
        if BEAD is None:
            raise ValueError(
                "the bead rule needs the bead block: snakemake bead --config "
                "'bead={youngs_modulus: ..., poisson_ratio: ..., density: ..., diameter: ..., "
                "restitution: ..., restitution_speed: ..., impact_speed: ...}' (docs/beads.md)"
            )
        return BEAD[key]

    return get


rule bead:
    """One bead's answer from the maps (with verify, also from direct runs): the decay law's
    depths, the loss depth and its uncertainty, in words."""
    input:
        loss_map=f"{RESULTS}/nonlinear/loss_map.csv",
        validity=BEAD_VALIDITY,
        shallow_validity=f"{RESULTS}/nonlinear/validity.csv",
    output:
        md=f"{RESULTS}/beads/answer.md",
        csv=f"{RESULTS}/beads/answer.csv",
    log:
        f"{RESULTS}/logs/bead.log",
    benchmark:
        f"{RESULTS}/benchmarks/bead.tsv"
    resources:
        **(
            per_job(lambda: job_request(BEAD_VERIFY_S))
            if BEAD and BEAD["verify"]
            else LIGHT
        ),
    params:
        code=library_code("bead_answer"),
        bead=bead_block("inputs"),
        tolerance=bead_block("tolerance"),
        law=bead_block("law"),
        verify=bead_block("verify"),
        scene=NONLINEAR,
    script:
        "../../scripts/bead_answer.py"
