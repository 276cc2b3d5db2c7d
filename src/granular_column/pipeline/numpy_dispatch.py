"""numpy's SIMD dispatch held below AVX-512, so that a CPU with AVX-512 computes the same bits
as one without.

numpy 2 sends float64 ``power``, ``exp``, ``log``, ``cbrt`` and others to its own AVX-512 code
(its dispatch target ``X86_V4``) where the CPU has it, and to the C library's functions
elsewhere. The two differ in the last bits, and the runs carry them: the Hertz column's static
overlaps are a numpy power, and a force that subtracts nearly equal overlaps, a step check
(a difference), an adaptive step's accept or reject, or a passage step's rounding to its level
turn them into visible changes (docs/reproducibility.md, "Another CPU moves the last bits").
With those targets off, numpy takes its AVX2 code, the same on every x86-64 CPU that has AVX2,
and the committed results come out byte for byte on both kinds of CPU (measured there).

numpy reads ``NPY_DISABLE_CPU_FEATURES`` once, when it is first imported; names that a machine
or a numpy build does not know are ignored (an ARM CPU, a CPU without AVX-512). So the
variable must be set before numpy loads: the Snakefile sets it for every job it starts (the
Snakemake process itself has numpy loaded already), ``tests/conftest.py`` for the tests. From
a notebook, set it before Python starts:

    NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL AVX512_SPR" jupyter lab

This module imports nothing heavy, so it can run before numpy.
"""

import os
import sys

VARIABLE = "NPY_DISABLE_CPU_FEATURES"
# numpy 2's x86 dispatch targets at and above AVX-512 (numpy.show_config(): "dispatch")
AVX512_TARGETS = "X86_V4 AVX512_ICL AVX512_SPR"


def hold_below_avx512(environ=os.environ) -> bool:
    """Set ``NPY_DISABLE_CPU_FEATURES`` in ``environ`` to the AVX-512 targets, unless the user
    set it. The processes started from then on take it; so does this one where numpy is not
    loaded yet. Returns whether this process's numpy will follow it."""
    environ.setdefault(VARIABLE, AVX512_TARGETS)
    return "numpy" not in sys.modules
