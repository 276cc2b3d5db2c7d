"""The deep path (Fig 8, table1_deep) at CI size, diffed with its committed baseline.

``.test/config.yaml`` shrinks the deep scene to N = 10^5, alpha = 2, front to 9e4, and the
decay scene it compares with to N = 2000, alpha = 2 and 3. ``snakemake deep`` runs into an
empty scratch results_dir, so it makes its inputs itself: the decay scene's exponents and
Table I come from the paper's rules at that size, not from the committed results/ (a test
that copied in the baselines it compares against could not catch a regression in them).
The same run makes the timing studies' accuracy files at that size (``STUDY_OUTPUTS``).
The deep rules' outputs and those are compared with ``tests/baselines/deep_small/`` by
granular_column.pipeline.compare; the decay scene's own outputs reach the diff through
table1_deep.csv (its beta, ± and distance from beta_inf) and Fig 8 (its points).

To update the baseline (deliberately, from the final code)::

    python tests/test_deep_pipeline.py
"""

import re
import shutil
import struct
import subprocess
import sys
from fnmatch import fnmatch
from pathlib import Path

import pandas as pd
import pytest

from conftest import ROOT, shell_env
from granular_column.pipeline.compare import compare_dirs
from granular_column.plotting.style import STYLE

pytestmark = [pytest.mark.pipeline, pytest.mark.slow]

BASELINE = ROOT / "tests/baselines/deep_small"
SNAKEMAKE_DEEP = [sys.executable, "-m", "snakemake", "deep", "--configfile", ".test/config.yaml"]
# The timing studies at the same size (.test/config.yaml's studies block), made by this run too:
# their accuracy files (every setting run and its errors, no wall time) are deterministic and
# diffed with the deep outputs; their timing files and the work-precision chart are not.
STUDY_OUTPUTS = ("work_precision.csv", "stability.csv")
DEEP_OUTPUTS = ("deep/*", "figures/fig8.png", "table1_deep.csv", *STUDY_OUTPUTS)  # what the baseline holds


def run_deep(results: Path):
    studies = [str(results / path) for path in STUDY_OUTPUTS]  # targets beside `deep`
    command = [*SNAKEMAKE_DEEP[:4], *studies, *SNAKEMAKE_DEEP[4:], "--cores", "2"]
    command += ["--config", f"results_dir={results}"]
    run = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=shell_env())
    if run.returncode != 0:
        raise AssertionError(f"snakemake deep failed:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}")
    return results


def upstream_files(results: Path):
    """The compared files (csv, png) of the paper's rules: made here as inputs, not diffed."""
    files = (p.relative_to(results).as_posix() for p in results.rglob("*") if p.suffix in (".csv", ".png"))
    return tuple(f for f in files if not any(fnmatch(f, pattern) for pattern in DEEP_OUTPUTS))


@pytest.fixture(scope="module")
def deep_run(tmp_path_factory):
    return run_deep(tmp_path_factory.mktemp("deep") / "results")


def test_deep_path_reproduces_its_baseline(deep_run):
    upstream = upstream_files(deep_run)
    assert "table1.csv" in upstream and "exponents.csv" in upstream  # made by the run, not copied
    differences = compare_dirs(BASELINE, deep_run, diff_dir=deep_run.parent / "diff", ignore=upstream)
    assert differences == [], "\n".join(map(str, differences))


def test_deep_outputs_follow_the_contract(deep_run):
    peaks = pd.read_csv(deep_run / "deep/peaks/alpha_2.csv")
    assert list(peaks.columns) == ["t", "z_w", "w_max", "z_v", "v_max"]
    assert peaks["z_w"].iloc[-1] > 8e4 and peaks["t"].diff().iloc[1:].eq(10).all()
    exponents = pd.read_csv(deep_run / "deep/exponents.csv")
    assert list(exponents.columns[:5]) == ["alpha", "beta1", "beta1_err", "beta2", "beta2_err"]
    # the PDF is not diffed (the PNG is): it must be one page of the diffed PNG's size
    png = (deep_run / "figures/fig8.png").read_bytes()
    width_px, height_px = struct.unpack(">II", png[16:24])  # the IHDR chunk
    dpi = STYLE["savefig.dpi"]
    pdf = (deep_run / "figures/fig8.pdf").read_bytes()
    assert re.findall(rb"/Type /Pages[^>]*/Count (\d+)", pdf) == [b"1"]
    (box,) = re.findall(rb"/MediaBox \[ 0 0 ([\d.]+) ([\d.]+) \]", pdf)
    assert [float(x) for x in box] == pytest.approx([width_px / dpi * 72, height_px / dpi * 72], abs=0.5)
    # what the deep runs are for: at alpha = 2 the decay stays above the long-wave theory
    row = exponents.iloc[0]
    assert row["beta1"] - row["beta1_err"] > row["beta1_theory"]


def test_noop_rerun_does_nothing(deep_run):
    command = [*SNAKEMAKE_DEEP, "-n", "--cores", "1", "--config", f"results_dir={deep_run}"]
    assert "Nothing to be done" in subprocess.run(command, cwd=ROOT, capture_output=True, text=True).stdout


if __name__ == "__main__":  # regenerate the baseline
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        results = run_deep(Path(tmp) / "results")
        upstream = upstream_files(results)
        shutil.rmtree(BASELINE, ignore_errors=True)
        for path in results.rglob("*"):
            rel = path.relative_to(results)
            if path.suffix in (".csv", ".png") and rel.as_posix() not in upstream:
                (BASELINE / rel).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(path, BASELINE / rel)
    print(f"baseline written to {BASELINE}")
