"""The options of ``window="moving"``, declared once: those of the driver and its self-check
(every cut rule takes them), each cut rule's own (``LinearCone.options``,
``WakeCone.options``) and each propagator's (``window_options`` of a solver class), and
their check. A solver class names its cut rule (``cut_rule``); its ``moving_defaults`` are
:func:`moving_defaults` of the two, the only options a run carries with the moving window.
"""

import numpy as np

from granular_column.errors import ConfigError

# The driver's and the self-check's options, the same for every cut rule: the margin K of the
# cone (grains per cube root of the travel, ``reach``), the safety on the peaks' lag behind the
# front, the self-check's tolerance (relative, the shadow window's peaks against the run's), and
# the stretch of the run's own cut rule (1; the shadow's is twice it: check.SHADOW_STRETCH, the
# rule a step check's companions run, solvers.step_check)
WINDOW_OPTIONS = {"back_margin": 8.0, "lag_safety": 1.5, "check_tol": 1e-9, "cut_stretch": 1.0}


def moving_defaults(cut_rule, window_options) -> dict:
    """The options of a moving-window run of a solver whose cut rule is ``cut_rule`` and whose
    propagator adds ``window_options`` (e.g. chebyshev's ``back_bc``, the steppers'
    ``window_step``)."""
    return {**WINDOW_OPTIONS, **cut_rule.options, **window_options}


def positive(options, *keys):
    """ValueError naming the first of ``keys`` that is not a finite number > 0."""
    for key in keys:
        value = options[key]
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ValueError(f"{key} must be a finite number > 0, got {key}={value!r}")


def check_window_options(options):
    """Validate the driver's options (:data:`WINDOW_OPTIONS`, ``check_fraction`` and, where
    the run has it, ``window_step``); ValueError (ConfigError for window_step) names the option."""
    positive(options, "back_margin", "lag_safety", "cut_stretch")
    fraction = options["check_fraction"]
    if not (isinstance(fraction, (int, float)) and 0 <= fraction <= 1):
        raise ValueError(f"check_fraction must be in [0, 1], got check_fraction={fraction!r}")
    if not (isinstance(options["check_tol"], (int, float)) and options["check_tol"] > 0):
        raise ValueError(f"check_tol must be > 0, got check_tol={options['check_tol']!r}")
    step = options.get("window_step", False)
    if not isinstance(step, (bool, np.bool_)):
        raise ConfigError(f"window_step must be true or false, got window_step={step!r}")
