"""The peak track (one row per output time, the peaks of :mod:`granular_column.models.peak`)
and its checks: the peak advances, and stays inside the column."""

import numpy as np
import pandas as pd

from granular_column.models import theory
from granular_column.models.peak import TIE_COLUMNS, TRACK_COLUMNS, peaks


def peak_track(times, w, v, alpha=None):
    """The peak of the displacement and of the velocity at every time, as a table.

    The track must advance (see :func:`check_advancing`; with ``alpha``, also stay behind
    the front's reach), or a ValueError names the time where it does not.
    """
    z_w, w_max = peaks(w)
    z_v, v_max = peaks(v)
    track = pd.DataFrame(dict(zip(TRACK_COLUMNS, (times, z_w, w_max, z_v, v_max), strict=True)))
    check_advancing(track, alpha)
    return track


# The part of the pulse ahead of the front z0 that a measurement needs, in pulse lengths
# theory.pulse_length(z0): the precursor is down by more than 1e-3 there (Fig 7, x = 4).
PULSE_MARGIN = 4.0


def check_advancing(track, alpha=None, lobes=None):
    """Raise ValueError if a peak stops moving down (the largest value jumped to another
    feature, e.g. a reflected pulse), naming the time; with ``alpha``, also if a peak lies
    further ahead of the front z0(t) than the pulse reaches (PULSE_MARGIN pulse lengths).
    With ``lobes = (alpha, LOBE_JUMP)``, a peak may fall back to a lobe of the pulse behind
    it, no further than LOBE_JUMP pulse lengths behind the deepest it reached (a nonlinear
    pulse: its lobes trade places as they grow and decay)."""
    t = np.asarray(track["t"], dtype=float)
    for field in ("w", "v"):
        z = np.asarray(track[f"z_{field}"], dtype=float)
        if lobes is None:
            back = np.flatnonzero(np.diff(z) <= 0)
            behind = "then"
        else:
            deepest = np.maximum.accumulate(z)[:-1]
            back = np.flatnonzero(z[1:] <= deepest - lobes[1] * theory.pulse_length(deepest, lobes[0]))
            behind = f"more than {lobes[1]:g} pulse lengths behind the deepest it reached, then"
        if back.size:
            i = back[0]
            raise ValueError(
                f"the peak of {field} does not advance: z = {z[i]:.2f} at t = {t[i]:g}, {behind} "
                f"z = {z[i + 1]:.2f} at t = {t[i + 1]:g}; the largest value jumped to another feature"
            )
        if alpha is not None:
            z0 = theory.front_position(t, alpha)
            ahead = np.flatnonzero(z > z0 + PULSE_MARGIN * theory.pulse_length(z0, alpha) + 2)
            if ahead.size:
                i = ahead[0]
                raise ValueError(
                    f"the peak of {field} at t = {t[i]:g} lies at z = {z[i]:.1f}, ahead of the front "
                    f"z0 = {z0[i]:.1f} by more than the pulse reaches; it is not the pulse"
                )


def check_inside(track, n_grains, alpha, margin=PULSE_MARGIN):
    """Raise ValueError unless every peak, plus ``margin`` pulse lengths ahead of its front,
    lies inside the column: deeper, the fit would take in the wave reflected by the bottom."""
    t_last = float(track["t"].iloc[-1])
    z0 = float(theory.front_position(t_last, alpha))
    reach = z0 + margin * float(theory.pulse_length(z0, alpha))
    if reach > n_grains:
        raise ValueError(
            f"at t = {t_last:g} the front is at z0 = {z0:.0f} and the pulse reaches {reach:.0f}, beyond the "
            f"bottom of the column (n_grains = {n_grains}): the track includes the reflected wave"
        )


# The least jump (pulse lengths) of a depth between a run and its step check's companion that
# is a tie between lobes (the peak falls back to a lobe behind, models.peak.LOBE_JUMP), and the
# largest fraction of the outputs that may tie (eps = 30, N = 10^6: 3 of 10 990)
LOBE_TIE = 0.5
MAX_TIES = 0.01
# The depth columns among a track's peak columns (z_w, w_max, z_v, v_max)
DEPTH_COLUMNS = (0, 2)


def track_deviation(alpha):
    """The step check's ``compare`` for peak tracks (``solvers.step_check``): the relative
    deviation of a track's peak columns (z_w, w_max, z_v, v_max; rows x 4) from a companion's.
    Where two lobes of the pulse are as high the two runs may pick different lobes: a row where
    a depth moves by more than LOBE_TIE pulse lengths is such a tie, not a step error, and is
    NaN (the value moves too, by up to the parabola's correction, since the lobe is picked by
    its largest sample)."""

    def compare(values, companion):
        values, companion = np.asarray(values, dtype=float), np.asarray(companion, dtype=float)
        deviation = np.abs(values - companion) / np.maximum(np.abs(companion), 1e-300)
        depths = companion[:, DEPTH_COLUMNS]
        jumps = np.abs(values[:, DEPTH_COLUMNS] - depths)
        ties = np.any(jumps > LOBE_TIE * theory.pulse_length(np.abs(depths), alpha), axis=1)
        deviation[ties] = np.nan
        return deviation

    return compare


# How many times its estimated error a peak's depth may lie from a grain midpoint and still
# count as a tie there (tie_jumps), the error being the coarse route's depth estimate (SAFETY
# included) at most TIE_WINDOW outputs away (depth_error). Step doubling sees a tie within
# about the row's true depth error (where dt / 2 crosses it); that bound stayed above 0.72 of
# it at the scenes' steps (docs/solvers.md "Step check"), so 2 covers them. Larger factors
# mark more rows whose jump no smaller step would see: the deep run at N = 1e5, eps = 1e4
# took 1.2e-4 at 4, against a true error of 8.2e-6. A row's own estimate passes through zero
# where its error does not, their running maximum missed the first outputs' errors; the run's
# largest, reached late, marks early rows as ties, where a short pulse's readings differ most.
TIE_SAFETY = 2.0
TIE_WINDOW = 10


def depth_error(estimate, z):
    """A depth's error at each output, in grains: its ``estimate`` (relative) times the depth
    ``z``, the largest within TIE_WINDOW outputs either side."""
    error = np.abs(np.asarray(estimate, dtype=float) * np.asarray(z, dtype=float))
    padded = np.pad(error, TIE_WINDOW)
    return np.lib.stride_tricks.sliding_window_view(padded, 2 * TIE_WINDOW + 1).max(axis=1)


def tie_jumps(values, companion, estimate):
    """The step check's ``jumps`` for peak tracks (``solvers.step_check``, coarse route): where
    a peak's depth (z_w, z_v of ``values``, the run's rows x (z_w, w_max, z_v, v_max)) lies
    within TIE_SAFETY times its estimated error of a grain midpoint (:func:`depth_error` of
    the depth's ``estimate``), a
    run at a smaller step may read it across the midpoint, from the other parabola
    (``models.peak.tie_peak``). The jump between the two readings, relative to the smaller
    (a reference may read either), of the depth and of the value, as the ``companion`` (a
    table with ``models.peak.TIE_COLUMNS``, at the same outputs) reads them; 0 elsewhere
    (rows x 4). The step check adds it to the smooth estimate: the reference's reading across
    the tie differs from the run's by the jump plus the other reading's own step error."""
    values, estimate = np.asarray(values, dtype=float), np.asarray(estimate, dtype=float)
    n = min(len(values), len(companion), len(estimate))
    read = np.asarray(companion[list(TRACK_COLUMNS[1:])], dtype=float)[:n]
    other = np.asarray(companion[list(TIE_COLUMNS)], dtype=float)[:n]
    jump = np.zeros((len(estimate), len(TIE_COLUMNS)))
    for depth in DEPTH_COLUMNS:
        z = values[:n, depth]
        midpoint = np.abs(z - np.floor(z) - 0.5)
        error = TIE_SAFETY * depth_error(estimate[:n, depth], z)
        near = midpoint <= error
        for col in (depth, depth + 1):
            smaller = np.minimum(np.abs(read[:, col]), np.abs(other[:, col]))  # a reference reads either
            moved = np.abs(other[:, col] - read[:, col]) / np.maximum(smaller, 1e-300)
            jump[:n, col] = np.where(near, moved, 0.0)
    return jump
