# One bead's answer (granular-column bead; granular_column.report.bead, docs/beads.md): below
# which depth Table I's decay law holds for the user's beads, beyond which the contact losses
# take over, from the committed maps. Asked for on the command line, never part of `all`:
#   snakemake bead --cores 1 --config 'bead={youngs_modulus: 2e11, poisson_ratio: 0.3,
#     density: 7800, diameter: 0.01, restitution: 0.85, restitution_speed: 1, impact_speed: 0.001}'
# (optional: tolerance, law, verify). Without a bead block the rule refuses to run, naming it.
# BEAD, BEAD_VALIDITY, BEAD_VERIFY_S and bead_block are in common.smk.


JOB = job("bead", script="bead_answer")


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
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **(
            per_job(lambda: job_request(BEAD_VERIFY_S))
            if BEAD and BEAD["verify"]
            else LIGHT
        ),
    params:
        code=JOB.code,
        bead=bead_block("inputs"),
        tolerance=bead_block("tolerance"),
        law=bead_block("law"),
        verify=bead_block("verify"),
        scene=NONLINEAR,
    script:
        "../../scripts/bead_answer.py"
