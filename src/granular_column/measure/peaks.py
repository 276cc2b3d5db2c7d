"""Peaks of the pulse, as the paper takes them, and the peak track (one row per output time)."""

import numpy as np
import pandas as pd
from numba import njit

from granular_column.models import theory

# The peak track: one row per time, the depth and value of the peak of w and of v.
TRACK_COLUMNS = ("t", "z_w", "w_max", "z_v", "v_max")


def peaks(fields):
    """Interpolated maximum of each row of ``fields`` (times x grains), as the paper does:
    the grain with the largest value and a parabola through it and its two neighbours.

    Returns (z, value): the depth of the maximum in grain units (grain 1 is the top) and
    the maximum itself. A maximum on the first or last grain is taken as it is.
    """
    fields = np.atleast_2d(fields)
    rows = np.arange(fields.shape[0])
    i = np.argmax(fields, axis=1)
    if fields.shape[1] < 3:  # no grain has two neighbours
        return i + 1.0, fields[rows, i]
    inner = np.clip(i, 1, fields.shape[1] - 2)
    left, mid, right = (fields[rows, inner + s] for s in (-1, 0, 1))
    curvature = left - 2 * mid + right
    interior = (i == inner) & (curvature < 0)
    shift = np.where(interior, 0.5 * (left - right) / np.where(interior, curvature, -1.0), 0.0)
    value = np.where(interior, mid - 0.25 * (left - right) * shift, fields[rows, i])
    return i + 1 + shift, value


@njit(cache=True)
def peak(field):
    """:func:`peaks` of one row (a 1-D ``field``) as floats (z, value): the same arithmetic on
    scalars, in numba, for the run loops, which take a few peaks per output (numpy's
    per-call overhead on a few scalars costs more than the argmax)."""
    i = np.argmax(field)
    if 1 <= i <= field.shape[0] - 2:
        left, mid, right = field[i - 1], field[i], field[i + 1]
        curvature = left - 2 * mid + right
        if curvature < 0:
            shift = 0.5 * (left - right) / curvature
            return i + 1 + shift, mid - 0.25 * (left - right) * shift
    return i + 1.0, field[i]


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


# How far the peak of a nonlinear pulse may fall back to a lobe behind it that has grown as
# high, in pulse lengths (at eps = 30, N = 10^6: 87 grains, 1.3 pulse lengths, at depth 2.9e5);
# the moving window's cut rule allows for it too (solvers.step_cone)
LOBE_JUMP = 2.0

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


@njit(cache=True)
def field_peaks(w, v):
    """(z_w, w_max, z_v, v_max): :func:`peak` of ``w`` and of ``v`` in one call (a run loop
    takes both at every output)."""
    z_w, w_max = peak(w)
    z_v, v_max = peak(v)
    return z_w, w_max, z_v, v_max
