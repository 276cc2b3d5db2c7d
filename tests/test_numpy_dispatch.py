"""numpy's dispatch held below AVX-512 (granular_column.pipeline.numpy_dispatch): the tests'
numpy and the workflow's jobs take its AVX2 code on any CPU, so that a CPU with AVX-512
reproduces the baselines' bits.

On a CPU without AVX-512 the hold changes nothing, and these pass either way. On one with it,
the tests that need the hold are the baselines' own: test_hertz's excursion kernel against
numpy, test_beads' restitution table, and the pipeline tests, which start Snakemake with the
shell's environment (conftest.shell_env), so that only the Snakefile's hold reaches its jobs
(without it, 39 tests failed on an AMD EPYC with AVX-512)."""

import subprocess
import sys

from conftest import NUMPY_HELD
from granular_column.pipeline.numpy_dispatch import AVX512_TARGETS, VARIABLE, hold_below_avx512

FEATURES = "from numpy._core._multiarray_umath import __cpu_features__ as f; print(f.get('X86_V4', False))"


def test_the_hold_sets_the_variable_unless_the_user_did():
    environ = {}
    hold_below_avx512(environ)
    assert environ == {VARIABLE: AVX512_TARGETS}
    environ = {VARIABLE: "AVX512_SPR"}
    hold_below_avx512(environ)
    assert environ == {VARIABLE: "AVX512_SPR"}


def test_the_tests_numpy_was_held_before_it_loaded():
    from numpy._core._multiarray_umath import __cpu_features__

    assert NUMPY_HELD, "numpy was imported before tests/conftest.py could hold its dispatch"
    assert not __cpu_features__.get("X86_V4", False)


def test_a_process_started_after_the_hold_takes_it():
    held = subprocess.run([sys.executable, "-c", FEATURES], capture_output=True, text=True, check=True)
    assert held.stdout.strip() == "False"
