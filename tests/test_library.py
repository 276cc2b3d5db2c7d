"""The library behaves in a notebook (no import side effects), and each rule's code hash
covers exactly the library code its script runs."""

import subprocess
import sys

import pytest

from conftest import ROOT
from granular_column.pipeline import provenance

PACKAGE = ROOT / "src" / "granular_column"


@pytest.mark.slow
def test_importing_every_module_changes_no_global_state():
    probe = """
import os, pkgutil, importlib, matplotlib
import matplotlib.pyplot as plt
matplotlib.use("svg")
os.umask(0o027)
before = (dict(matplotlib.rcParams), matplotlib.get_backend(), 0o027)
import granular_column
names = [m.name for m in pkgutil.walk_packages(granular_column.__path__, "granular_column.")]
for name in names:
    importlib.import_module(name)
with plt.rc_context({"lines.linewidth": 7.0}):
    from granular_column.plotting import style
    fig, ax = style.figure()
    assert len(ax.lines) == 0 and plt.rcParams["lines.linewidth"] == 7.0
after = (dict(matplotlib.rcParams), matplotlib.get_backend(), os.umask(0o027))
changed = sorted(k for k in before[0] if before[0][k] != after[0][k])
assert changed == [], changed
assert before[1:] == after[1:], (before[1:], after[1:])
print(len(names), "modules")
"""
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert int(run.stdout.split()[0]) > 15


def test_the_style_applies_to_the_figure_only():
    import matplotlib.pyplot as plt

    from granular_column.plotting import style

    before = dict(plt.rcParams)
    fig, ax = style.figure()
    assert ax.xaxis.label.get_fontsize() == style.STYLE["axes.labelsize"]
    with style.house_style():
        line = ax.plot([0, 1])[0]
    assert line.get_linewidth() == style.STYLE["lines.linewidth"] != before["lines.linewidth"]
    assert dict(plt.rcParams) == before
    plt.close(fig)


def closure(script):
    return {
        str(p.relative_to(PACKAGE)) for p in provenance.library_closure(ROOT / "scripts" / script, PACKAGE)
    }


def test_each_script_reaches_the_code_it_runs_and_no_more():
    simulate = closure("simulate.py")
    assert {
        "solvers/kernels.py",
        "solvers/exact.py",
        "solvers/steppers.py",
        "models/column.py",
        "pipeline/io.py",
    } <= simulate
    # no measurement: the peak the moving window follows sits below the solvers (models/peak.py)
    assert not {p for p in simulate if p.startswith(("plotting", "measure"))}
    assert "models/peak.py" in simulate
    peaks = closure("extract_peaks.py")
    assert "measure/peaks.py" in peaks and not {p for p in peaks if p.startswith(("solvers", "plotting"))}
    figure = closure("plot_local_exponents.py")
    assert {"plotting/style.py", "plotting/paper.py", "measure/exponents.py"} <= figure
    assert not {p for p in figure if p.startswith("solvers")}
    # names loaded lazily from the package's __init__ count as the modules they come from
    assert "solvers/base.py" in closure("simulate.py")


def test_the_hash_follows_content_not_files(tmp_path):
    import shutil

    copy = tmp_path / "granular_column"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    script = ROOT / "scripts" / "simulate.py"
    original = provenance.code_hash(script, copy)
    assert original == provenance.code_hash(script, PACKAGE)
    kernels = copy / "solvers" / "kernels.py"
    kernels.write_text(kernels.read_text() + "\n# a kernel fix\n")
    assert provenance.code_hash(script, copy) != original
    assert provenance.code_hash(ROOT / "scripts" / "extract_peaks.py", copy) == provenance.code_hash(
        ROOT / "scripts" / "extract_peaks.py", PACKAGE
    )


def test_the_module_index_finds_what_the_file_system_finds(tmp_path):
    # library_closure reads one walk of the package (module_index), not the file system per name
    import shutil

    copy = tmp_path / "granular_column"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "solvers" / "laws.py").write_text("")  # a module beside a package of its name: .py first
    index = provenance.module_index(copy)
    names = [
        ".".join(["granular_column", *p.relative_to(copy).with_suffix("").parts]).removesuffix(".__init__")
        for p in copy.rglob("*.py")
    ]
    assert len(index) == len(set(names)) > 80
    for name in [*names, "granular_column.solvers.none", "numpy", "granular_column.solvers.kernels.x"]:
        assert index.get(name) == provenance.module_file(name, copy), name
    assert index["granular_column.solvers.laws"].name == "laws.py"


# The layers, lowest first: a module imports its own layer or lower ones only, so that the rerun
# tracking, which follows imports, reruns a simulation for the code it runs and no more.
LAYERS = {
    "errors": 0,
    "reads": 0,
    "pipeline.io": 0,
    "pipeline.provenance": 0,
    "models": 1,
    "solvers": 2,
    "measure": 3,
    "scenes": 4,
    "studies": 5,
    "report": 5,
    "plotting": 5,
    "cost": 5,
    "pipeline": 6,
    "cli": 7,
}


def layer(module):
    parts = module.split(".")[1:]
    for depth in (2, 1):
        key = ".".join(parts[:depth])
        if key in LAYERS:
            return LAYERS[key]
    return None


def test_imports_point_down():
    from granular_column.pipeline.provenance import PACKAGE_DIR, imported_modules

    upward = []
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        rel = path.relative_to(PACKAGE_DIR).with_suffix("")
        name = ".".join(["granular_column", *rel.parts]).removesuffix(".__init__")
        if name == "granular_column":
            continue  # the package's lazy exports
        own = layer(name)
        # a subpackage itself: its __init__ (e.g. ``from granular_column.pipeline import io``)
        # is checked as a module of its own
        found = [m for m in imported_modules(path, name) if not (PACKAGE_DIR / m.split(".", 1)[-1]).is_dir()]
        upward += [(name, m) for m in found if (layer(m) or 0) > own]
    assert upward == []


SIMULATIONS = ("simulate", "track_deep", "nonlinear_simulate", "nonlinear_deep_simulate", "nonlinear_damped")


@pytest.mark.parametrize("script", SIMULATIONS)
def test_no_simulation_reaches_the_exponent_fit(script):
    # an edit to the fit reruns the fits, never a run (tests/test_reruns.py checks it on the DAG)
    assert not {"measure/exponents.py", "measure/extrapolation.py"} & closure(f"{script}.py")
