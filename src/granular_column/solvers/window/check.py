"""The moving window's self-check (one for every cut rule and propagator): over the last
``check_fraction`` of the outputs a shadow window, forked from the run's state, runs beside it
with its cut rule stretched twice (twice the margin and the lag, and for the linear cone the
trailing length); the peaks (z_w, w_max, z_v, v_max) of the two must agree to ``check_tol``
(relative), else :class:`~granular_column.errors.MovingWindowError`. The record of a run is its
``self_check`` (:func:`self_check_report`, filled in by the driver)."""

import numpy as np

from granular_column.errors import MovingWindowError
from granular_column.models.peak import TRACK_COLUMNS, field_peaks

# The shadow's cut rule: the run's stretched this much (its margins, and the wake cone's speed
# safety, the linear cone's trailing length). A step check's companions run under it too
# (solvers.step_check: a run checked that way needs no shadow of its own)
SHADOW_STRETCH = 2.0


def fork_output(check_fraction, n_times):
    """The output after which the shadow window forks (``n_times``: none): the last
    ``check_fraction`` of the outputs are compared, at least two where any are and the run
    has three outputs or more."""
    n_check = int(np.ceil(check_fraction * n_times))
    enough = n_check and n_times >= 3
    return n_times - max(n_check, 2) if enough else n_times


def self_check_report(back_bc, options, times, fork):
    """The ``self_check`` record of a moving-window run, before it starts: its settings, and
    the measured entries (filled in by the run) at their initial values."""
    return {
        "back_bc": back_bc,
        "back_margin": options["back_margin"],
        "check_margin": SHADOW_STRETCH * options["cut_stretch"] * options["back_margin"],
        "check_tol": options["check_tol"],
        "check_from_t": float(times[fork]) if fork < len(times) else None,
        "check_outputs": 0,
        "check_max_dev": 0.0,
        "check_dev": {},
        "cone_worst_gap": None,
        "lag_ratio": None,
        "window_max": 0,
        "window_at_end": 0,
    }


def record_deviation(report, main, check):
    """Count one output of the self-check in ``report``: the relative deviation of each peak
    column of ``main`` (z_w, w_max, z_v, v_max) from ``check``, and the largest so far."""
    report["check_outputs"] += 1
    devs = report["check_dev"]
    for name, a, b in zip(TRACK_COLUMNS[1:], main, check, strict=True):
        dev = abs(a - b) / max(abs(b), 1e-300)
        if dev > devs.get(name, 0.0):  # (check_max_dev is the largest of devs)
            devs[name] = dev
            report["check_max_dev"] = max(report["check_max_dev"], dev)


def finish_report(report, window_at_end, lag_ratio, first_grain, rerun):
    """Complete a run's ``self_check`` record and give its verdict: MovingWindowError if the
    check's deviation exceeds check_tol (``rerun`` says what the check's window had more of)."""
    report.update(window_at_end=window_at_end, lag_ratio=lag_ratio, first_grain_at_end=first_grain)
    if report["check_max_dev"] > report["check_tol"]:
        raise MovingWindowError(
            f"moving window self-check failed: over t >= {report['check_from_t']:g} the peaks differ "
            f"from a rerun with {rerun} by {report['check_max_dev']:.3g} (relative) > "
            f"check_tol={report['check_tol']:g}; raise back_margin (now {report['back_margin']:g})"
        )


def window_peaks(lo, w, v):
    """(z_w, w_max, z_v, v_max) of the grains lo .. lo + len(w) - 1, the depths counted from
    the column's top."""
    z_w, w_max, z_v, v_max = field_peaks(w, v)
    return z_w + lo, w_max, z_v + lo, v_max
