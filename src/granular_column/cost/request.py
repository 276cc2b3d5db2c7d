"""The one request policy: how an estimate of a job's work becomes ``{"mem_mb", "runtime"}``.

Every work model (:mod:`~granular_column.cost.linear`, :mod:`~granular_column.cost.moving`,
:mod:`~granular_column.cost.hertz`, :mod:`~granular_column.cost.studies`) estimates the
seconds of a job's computation and the MB of the arrays it holds, from costs measured for
its solver family; :func:`request` adds what every job shares and the safety margins.

Measured (``tools/fit_resources.py --results`` on a finished run; constants.json,
docs/benchmarks.md):

* ``STARTUP_S``: a job's Python start, imports and numba cache load;
* ``BASELINE_MB``: max_rss of a job that loads numpy, scipy, numba and the solvers;
* ``LIGHT_BASELINE_MB``: max_rss of the plot, fit and table jobs.

Policy (chosen, not measured): a job asks for ``SAFETY`` times its estimated time, start-up
included, in whole minutes and at least ``MIN_RUNTIME``; and for its baseline plus
``MEM_SAFETY`` times its arrays, rounded up to 100 MB. A job that the scheduler killed and
Snakemake resubmits (``retries`` in ``profiles/slurm``) asks, at its ``attempt``-th try, for
``attempt`` times its first request, time and memory alike (:func:`at_attempt`).

No function here imports snakemake: the rules call them from ``resources:``.
"""

import math

from granular_column.cost.constants import section

STARTUP_S = section("request")["startup_s"]
BASELINE_MB = section("request")["baseline_mb"]
LIGHT_BASELINE_MB = section("request")["light_baseline_mb"]

SAFETY = 3.0
MEM_SAFETY = 1.5
MIN_RUNTIME = 2  # minutes: SLURM's granularity, and room for a job's start on a busy node


def request(seconds: float, arrays_mb: float = 0.0, *, baseline_mb=BASELINE_MB, safety=SAFETY) -> dict:
    """``{"mem_mb", "runtime"}`` of a job whose computation is estimated at ``seconds``
    (start-up excluded) holding ``arrays_mb`` of arrays above ``baseline_mb``. ``safety``
    is the time margin: 1 for a job whose own config bounds its time (the timing studies)."""
    return {
        "mem_mb": int(100 * math.ceil((baseline_mb + MEM_SAFETY * arrays_mb) / 100)),
        "runtime": max(MIN_RUNTIME, math.ceil(safety * (STARTUP_S + seconds) / 60)),
    }


def light_job() -> dict:
    """A job that reads small tables and writes a table or a figure."""
    return request(0.0, baseline_mb=LIGHT_BASELINE_MB)


def at_attempt(first: dict, attempt: int) -> dict:
    """What a job whose first request is ``first`` asks for at its ``attempt``-th try
    (Snakemake counts from 1): ``attempt`` times ``first``, ``mem_mb`` and ``runtime`` alike,
    since Snakemake does not tell a resubmitted job whether it ran out of time or of memory.
    Linear, not doubling: at ``retries: 2`` the last try asks for 3 times the first."""
    return {key: attempt * value for key, value in first.items()}
