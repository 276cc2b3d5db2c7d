"""Shared test helpers and fixtures: the repository's root, the shipped config, the explicit
steppers, error measures, and an exact reference solution from a dense eigendecomposition of A.

Test files import the plain helpers with ``from conftest import ROOT, STEPPERS, ids, rel_error``
(pytest puts ``tests/`` on ``sys.path``); fixtures (``config``, ``exact``, ``dense``) need no import.

Tiers (markers registered in pyproject.toml): ``pytest -m "not slow and not pipeline"`` is the
fast tier to run while developing; plain ``pytest`` runs everything.
"""

import copy
import functools
import os
from pathlib import Path

from granular_column.pipeline.numpy_dispatch import VARIABLE, hold_below_avx512  # (no numpy)

_NUMPY_DISPATCH_OF_THE_SHELL = os.environ.get(VARIABLE)  # the user's, before the tests hold it

# Small dense problems only: threaded BLAS gains nothing and, on a loaded machine, loses 100x.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
# numpy's AVX2 code on any CPU, as the workflow's jobs: the baselines' bits (before numpy loads)
NUMPY_HELD = hold_below_avx512()


def shell_env() -> dict:
    """The environment with numpy's dispatch as the user's shell had it: the pipeline tests start
    Snakemake with it, so that the Snakefile's own hold (not the tests') is what its jobs get."""
    env = {k: v for k, v in os.environ.items() if k != VARIABLE}
    if _NUMPY_DISPATCH_OF_THE_SHELL is not None:
        env[VARIABLE] = _NUMPY_DISPATCH_OF_THE_SHELL
    return env


import numpy as np  # noqa: E402
import pytest  # noqa: E402
import yaml  # noqa: E402
from scipy.linalg import eigh  # noqa: E402

from granular_column.solvers.steppers import STEPPER_VARIANTS  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

# (method, options): every explicit method and corrector, as the library lists them
STEPPERS = list(STEPPER_VARIANTS)


def ids(cases):
    """Test ids of (method, options) cases: the method and its options' values, e.g. gear5-3/16."""
    return [m + "".join(f"-{v}" for v in o.values()) for m, o in cases]


def rel_error(x, ref):
    """max |x - ref| relative to max |ref|, over every element."""
    return float(np.abs(x - ref).max() / np.abs(ref).max())


@functools.cache
def _shipped_config():
    return yaml.safe_load((ROOT / "config.yaml").read_text())


def load_config():
    """The shipped config.yaml, read once per session; each call returns its own copy."""
    return copy.deepcopy(_shipped_config())


@pytest.fixture
def config():
    """The shipped config.yaml: a fresh copy for each test, which it may change."""
    return load_config()


def dense_matrix(column):
    """A as a dense matrix, built from the equations of motion grain by grain (not from
    Column.tridiagonal), so that the model itself is checked too."""
    n, gamma = column.n_grains, column.gamma
    a = np.zeros((n, n))
    for i in range(n):  # grain n = i + 1: w'' = (n-1)^g (w_{n-1} - w_n) - n^g (w_n - w_{n+1})
        above, below = float(i) ** gamma if i else 0.0, float(i + 1) ** gamma
        a[i, i] = above + below
        if i:
            a[i, i - 1] = -above
        if i + 1 < n:
            a[i, i + 1] = -below
    return a


def exact_solution(column, times, w0=None, v0=None):
    """(w, v) at ``times`` (rows) of w'' = -A w, from scipy.linalg.eigh of the dense A."""
    kick_w, kick_v = column.initial_state()
    w0 = kick_w if w0 is None else w0
    v0 = kick_v if v0 is None else v0
    lam, modes = eigh(dense_matrix(column))
    omega = np.sqrt(lam)
    a, b = modes.T @ w0, (modes.T @ v0) / omega
    phase = np.outer(np.asarray(times, dtype=float), omega)
    w = (np.cos(phase) * a + np.sin(phase) * b) @ modes.T
    v = (np.cos(phase) * b * omega - np.sin(phase) * a * omega) @ modes.T
    return w, v


@pytest.fixture(scope="session")
def exact():
    return exact_solution


@pytest.fixture(scope="session")
def dense():
    return dense_matrix


# The bead command's inputs for 10 mm steel at 1 mm/s, e = 0.85 at 1 m/s: (epsilon, tau) = (1.48, 0.020)
STEEL_BEAD = {
    "youngs_modulus": 2e11,
    "poisson_ratio": 0.3,
    "density": 7800.0,
    "diameter": 0.01,
    "restitution": 0.85,
    "restitution_speed": 1.0,
    "impact_speed": 1e-3,
}
