"""The peak of a field along the column, as the paper takes it: the grain with the largest value
and a parabola through it and its two neighbours. Below the solvers, whose moving windows keep
the grains of the peaks they follow; the peak track and its checks are in
:mod:`granular_column.measure.peaks`."""

import numpy as np
from numba import njit

# The peak track: one row per time, the depth and value of the peak of w and of v.
TRACK_COLUMNS = ("t", "z_w", "w_max", "z_v", "v_max")
# The same peaks read across the nearest grain midpoint (tie_peak), beside a step check's tracks
TIE_COLUMNS = ("z_w_tie", "w_max_tie", "z_v_tie", "v_max_tie")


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


@njit(cache=True, nogil=True)
def peak(field):
    """:func:`peaks` of one row (a 1-D ``field``) as floats (z, value): the same arithmetic on
    scalars, in numba, for the run loops, which take a few peaks per output (numpy's
    per-call overhead on a few scalars costs more than the argmax)."""
    return peak_at(field, np.argmax(field))


@njit(cache=True, nogil=True)
def peak_at(field, i):
    """The reading (z, value) of :func:`peak` were grain ``i`` (0-based) the largest: the
    parabola through it and its neighbours, or the sample itself at an end of the field or
    where the three do not curve down."""
    if 1 <= i <= field.shape[0] - 2:
        left, mid, right = field[i - 1], field[i], field[i + 1]
        curvature = left - 2 * mid + right
        if curvature < 0:
            shift = 0.5 * (left - right) / curvature
            return i + 1 + shift, mid - 0.25 * (left - right) * shift
    return i + 1.0, field[i]


@njit(cache=True, nogil=True)
def tie_peak(field):
    """The other reading of :func:`peak` at a tie: :func:`peak_at` the runner-up grain next to
    the vertex (the neighbour on the vertex's side of the largest grain), which is the largest
    once the peak crosses the midpoint between the two (and the reading jumps there). A vertex
    on the largest grain itself, or no neighbour there: the reading of :func:`peak`."""
    i = np.argmax(field)
    z, value = peak_at(field, i)
    j = i + 1 if z > i + 1 else (i - 1 if z < i + 1 else i)
    if j < 0 or j >= field.shape[0] or j == i:
        return z, value
    return peak_at(field, j)


# How far the peak of a nonlinear pulse may fall back to a lobe behind it that has grown as
# high, in pulse lengths (at eps = 30, N = 10^6: 87 grains, 1.3 pulse lengths, at depth 2.9e5);
# the moving window's cut rule allows for it too (solvers.window.wake_cone)
LOBE_JUMP = 2.0


@njit(cache=True, nogil=True)
def field_peaks(w, v):
    """(z_w, w_max, z_v, v_max): :func:`peak` of ``w`` and of ``v`` in one call (a run loop
    takes both at every output)."""
    z_w, w_max = peak(w)
    z_v, v_max = peak(v)
    return z_w, w_max, z_v, v_max


@njit(cache=True, nogil=True)
def field_tie_peaks(w, v):
    """(z_w, w_max, z_v, v_max) as :func:`tie_peak` reads them: the readings across the
    nearest grain midpoint (``measure.peaks.tie_jumps``)."""
    z_w, w_max = tie_peak(w)
    z_v, v_max = tie_peak(v)
    return z_w, w_max, z_v, v_max
