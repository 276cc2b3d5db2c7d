"""numba's on-disk cache across processes: two laws' kernels compiled in two jobs, then both
loaded from the cache in a third, still run their own forces.

A job numbers the functions it compiles from 1, and numba names a compiled function by its
module, qualified name, that number and its argument types. Two jobs that compiled alike
before (as two laws of the same shape do) give their inner functions the same numbers. While
every law's inner functions had the same qualified names (``make_kernels.<locals>.force``), a
process that loaded two laws' kernels from the cache linked the second law's kernels to the
first's force: in the restitution sweep the dashpot rows came out as Kuwabara-Kono ones
(e = 0.99 at 1 m/s: loss depth 3.84, not 51.9).
"""

import json
import os
import subprocess
import sys

# Two laws of one shape (their compilations number their functions alike) and different forces
LAWS = """
from granular_column.solvers.laws.stepping import make_kernels


def spring(law, i, upper, lower):
    return law[0] * (upper - lower)


def cubic(law, i, upper, lower):
    x = upper - lower
    return law[0] * x * x * x


def unit(law, x):
    return x


KERNELS = {"spring": make_kernels("cache_test_spring", spring, unit),
           "cubic": make_kernels("cache_test_cubic", cubic, unit),
           "warm": make_kernels("cache_test_warm", spring, unit)}
"""

# Each law of the command line steps a small column by rk4; prints the final displacements
RUN = """
import json, sys
import numpy as np
from cache_test_laws import KERNELS
out = {}
for name in sys.argv[1:]:
    w, v = np.zeros(20), np.zeros(20)
    v[0] = 1.0
    KERNELS[name].rk4(w, v, (1.0,), 1e-2, 500)
    out[name] = w.tolist()
print(json.dumps(out))
"""


def _run(tmp_path, *laws):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(tmp_path)}
    command = [sys.executable, "-c", RUN, *laws]
    run = subprocess.run(command, env=env, capture_output=True, text=True, check=True)
    return json.loads(run.stdout)


def test_two_laws_cached_by_two_jobs_run_their_own_forces(tmp_path):
    (tmp_path / "cache_test_laws.py").write_text(LAWS)
    _run(tmp_path, "warm")  # caches the helpers that every law calls (so both jobs load them)
    alone = {**_run(tmp_path, "spring"), **_run(tmp_path, "cubic")}  # two jobs fill the cache
    assert alone["spring"] != alone["cubic"]  # the two laws do differ here
    assert _run(tmp_path, "spring", "cubic") == alone  # a third job loads both from it
    assert _run(tmp_path, "cubic", "spring") == alone
