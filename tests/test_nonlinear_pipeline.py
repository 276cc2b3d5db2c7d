"""The nonlinear scene end to end at CI size, diffed like the paper's figures.

``snakemake`` makes Figs 9-11 and the nonlinear tables from .test/nonlinear_small.yaml
(N = 2000, two epsilons; the damped runs of steel and PTFE at both) into a scratch
results_dir; ``granular_column.pipeline.compare`` diffs them with the committed
tests/baselines/nonlinear_small/. To regenerate the baseline on purpose:

    snakemake --cores 2 --configfile .test/nonlinear_small.yaml \\
        --config results_dir=tests/baselines/nonlinear_small -- $(python tests/test_nonlinear_pipeline.py)
    rm -r tests/baselines/nonlinear_small/{logs,benchmarks,nonlinear/work_precision/timing}
"""

import subprocess
import sys

import pytest

from conftest import ROOT, shell_env
from granular_column.pipeline.compare import compare_dirs

pytestmark = [pytest.mark.pipeline, pytest.mark.slow]

CONFIG = ROOT / ".test/nonlinear_small.yaml"
BASELINE = ROOT / "tests/baselines/nonlinear_small"
TARGETS = [
    "figures/fig9.png",
    "figures/fig10.png",
    "nonlinear/validity.csv",
    "nonlinear/crossover.csv",
    "nonlinear/impact_speeds.csv",
    "nonlinear/losses.csv",
    "nonlinear/impact_speeds.md",
    "nonlinear/loss_map.csv",
    "nonlinear/loss_map_fit.csv",
    "nonlinear/loss_map.md",
    "figures/loss_map.png",
    "nonlinear/restitution_sweep.csv",
    "nonlinear/restitution_sweep.md",
    "figures/fig11.png",
    "nonlinear/sensors.csv",
    "nonlinear/sensor_exponents.csv",
    "figures/fig9_deep.png",
    "figures/fig10_deep.png",
    "figures/fig11_deep.png",
    "nonlinear_deep/sensors.csv",
    "nonlinear_deep/sensor_exponents.csv",
    "nonlinear_deep/validity.csv",
    "nonlinear_deep/crossover.csv",
    "nonlinear_deep/impact_speeds.md",
    "nonlinear_deep/runs/eps_1.csv",
    "nonlinear_deep/runs/eps_100.csv",
    "nonlinear_deep/runs/eps_14.7964.csv",
    # the work-precision study's accuracy file (deterministic); its timing file is not diffed
    "nonlinear/work_precision/eps_1.csv",
]
TIMING_OUTPUTS = ("nonlinear/work_precision/timing/*",)


def test_small_nonlinear_scene_reproduces_its_baseline(tmp_path):
    results = tmp_path / "results"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--cores",
            "2",
            "--configfile",
            str(CONFIG),
            "--config",
            f"results_dir={results}",
            "--",
            *(str(results / t) for t in TARGETS),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=shell_env(),  # numpy's dispatch as the shell has it: the Snakefile holds it for the jobs
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    differences = compare_dirs(BASELINE, results, diff_dir=tmp_path / "diff", ignore=TIMING_OUTPUTS)
    assert differences == [], "\n".join(map(str, differences))
    # the speed run's epsilon: a run of the 10^4 scene's column too (its opening contacts)
    peaks = sorted(p.name for p in (results / "nonlinear/peaks").iterdir())
    assert peaks == ["eps_1.csv", "eps_100.csv", "eps_14.7964.csv"]
    sensors = sorted(p.name for p in (results / "nonlinear/sensors").iterdir())
    labels = ["1", "100", "14.7964"]
    assert sensors == [f"eps_{e}.csv" for e in labels] + [f"trace_eps_{e}.csv" for e in labels]
    damped = sorted(
        str(p.relative_to(results / "nonlinear/damped")) for p in results.glob("nonlinear/damped/*/*")
    )
    assert damped == ["ptfe/eps_1.csv", "ptfe/eps_100.csv", "steel/eps_1.csv", "steel/eps_100.csv"]


if __name__ == "__main__":
    print(" ".join(f"tests/baselines/nonlinear_small/{t}" for t in TARGETS))
