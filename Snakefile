# Regenerate Figs 1-7 and Table I of Phys. Rev. E 66, 011307 (2002).
#   snakemake all --cores 2      the paper and every further study
#   snakemake paper --cores 2    the paper only

import sys

from snakemake.utils import min_version

from granular_column.pipeline.numpy_dispatch import hold_below_avx512

# every job's numpy takes its AVX2 code, on any CPU: the same bits (pipeline/numpy_dispatch.py)
hold_below_avx512()

from granular_column.errors import ConfigError
from granular_column.pipeline.config import validate_config

min_version("9.0")


configfile: "config.yaml"


# The schema and check_config: a bad config stops here with one line, the full report in the log
try:
    validate_config(
        config,
        f"{workflow.basedir}/workflow/schemas/config.schema.yaml",
        log=".snakemake/log/config_error.log",
    )
except ConfigError as error:
    sys.exit(f"ConfigError: {error}")


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/peaks.smk"
include: "workflow/rules/exponents.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/table.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/deep.smk"
include: "workflow/rules/nonlinear.smk"
include: "workflow/rules/nonlinear_deep.smk"
include: "workflow/rules/loss_map.smk"
include: "workflow/rules/bead.smk"


report: "workflow/report/workflow.rst"


localrules:
    all,
    bead,
    deep,
    paper,
    nonlinear,
    nonlinear_deep,


PAPER = [
    *expand(f"{RESULTS}/figures/fig{{i}}.{{ext}}", i=range(1, 8), ext=["png", "pdf"]),
    f"{RESULTS}/table1.csv",
    f"{RESULTS}/table1.md",
    f"{RESULTS}/table1.html",
    f"{RESULTS}/exponents.csv",
]
# Studies beyond the paper add their targets here.
STUDIES = [
    *expand(
        f"{RESULTS}/figures/{{name}}.{{ext}}",
        name=["work_precision", "stability"],
        ext=["png", "pdf"],
    ),
    f"{RESULTS}/work_precision.csv",
    f"{RESULTS}/work_precision_timing.csv",
    f"{RESULTS}/stability.csv",
    f"{RESULTS}/stability_timing.csv",
]
# The deep scene (Fig 8): does the decay reach the long-wave theory?
DEEP_TARGETS = [
    *expand(f"{RESULTS}/figures/fig8.{{ext}}", ext=["png", "pdf"]),
    f"{RESULTS}/deep/exponents.csv",
    f"{RESULTS}/table1_deep.csv",
    f"{RESULTS}/table1_deep.md",
]
# The nonlinear Hertz column against its linearization (issue 10)
NONLINEAR_TARGETS = [
    *expand(
        f"{RESULTS}/figures/{{name}}.{{ext}}",
        name=["fig9", "fig10", "fig11", "work_precision_nonlinear"],
        ext=["png", "pdf"],
    ),
    *expand(f"{RESULTS}/nonlinear/peaks/eps_{{e}}.csv", e=EPSILONS),
    f"{RESULTS}/nonlinear/validity.csv",
    f"{RESULTS}/nonlinear/crossover.csv",
    f"{RESULTS}/nonlinear/impact_speeds.csv",
    f"{RESULTS}/nonlinear/impact_speeds.md",
    f"{RESULTS}/nonlinear/work_precision.csv",
    f"{RESULTS}/nonlinear/work_precision_timing.csv",
    f"{RESULTS}/nonlinear/sensors.csv",
    f"{RESULTS}/nonlinear/sensor_exponents.csv",
    f"{RESULTS}/nonlinear/losses.csv",
]
# The loss map (issue 29) and the axis material's loss depths as a function of e
if LOSS_MAP:
    NONLINEAR_TARGETS += [
        *expand(f"{RESULTS}/figures/loss_map.{{ext}}", ext=["png", "pdf"]),
        f"{RESULTS}/nonlinear/loss_map.csv",
        f"{RESULTS}/nonlinear/loss_map_fit.csv",
        f"{RESULTS}/nonlinear/loss_map.md",
    ]
if SWEEP:
    NONLINEAR_TARGETS += [
        f"{RESULTS}/nonlinear/restitution_sweep.csv",
        f"{RESULTS}/nonlinear/restitution_sweep.md",
    ]

# The nonlinear scene followed to 10^6 grains (issue 15), where the deep scene runs its column
NONLINEAR_DEEP_TARGETS = (
    [
        *expand(
            f"{RESULTS}/figures/{{name}}.{{ext}}",
            name=["fig9_deep", "fig10_deep", "fig11_deep"],
            ext=["png", "pdf"],
        ),
        *expand(f"{RESULTS}/nonlinear_deep/peaks/eps_{{e}}.csv", e=DEEP_EPSILONS),
        f"{RESULTS}/nonlinear_deep/validity.csv",
        f"{RESULTS}/nonlinear_deep/crossover.csv",
        f"{RESULTS}/nonlinear_deep/impact_speeds.csv",
        f"{RESULTS}/nonlinear_deep/impact_speeds.md",
        f"{RESULTS}/nonlinear_deep/sensors.csv",
        f"{RESULTS}/nonlinear_deep/sensor_exponents.csv",
    ]
    if NL_DEEP_LINKED
    else []
)


rule all:
    """The paper and every further study."""
    input:
        PAPER,
        STUDIES,
        DEEP_TARGETS,
        NONLINEAR_TARGETS,
        NONLINEAR_DEEP_TARGETS,


rule deep:
    """Fig 8 and the deep extrapolation alone (with the paper's exponents it compares to)."""
    input:
        DEEP_TARGETS,


rule nonlinear:
    """The nonlinear scene alone: Figs 9-11, the validity and sensor tables, its work-precision chart."""
    input:
        NONLINEAR_TARGETS,


rule nonlinear_deep:
    """The nonlinear scene at 10^6 grains alone: Figs 9-11 redrawn, its validity and sensor tables."""
    input:
        NONLINEAR_DEEP_TARGETS,


rule paper:
    """Figs 1-7, Table I and the report's inputs."""
    input:
        PAPER,
