JOB = job("make_table")


rule make_table:
    """Table I: the paper's alphas, with the paper's values and the theory beside ours."""
    input:
        f"{RESULTS}/exponents.csv",
    output:
        csv=report(
            f"{RESULTS}/table1.csv",
            caption="../report/table1.rst",
            category="Table I",
        ),
        md=f"{RESULTS}/table1.md",
        html=report(
            f"{RESULTS}/table1.html",
            caption="../report/table1.rst",
            category="Table I",
        ),
    log:
        JOB.log,
    benchmark:
        JOB.benchmark
    resources:
        **LIGHT,
    params:
        code=JOB.code,
        paper=config["table"]["paper"],
    script:
        "../../scripts/make_table.py"
