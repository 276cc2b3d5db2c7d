"""The contact losses: a damped run's peak track against the conservative one's.

* :func:`peak_change`: how much the losses change the peak velocity at the same depth;
* :func:`loss_depth`: beyond which depth they change it by more than a tolerance;
* :func:`loss_table`: one row per damped run (material, epsilon).

The runs are in :mod:`granular_column.scenes.losses`, the table for impact speeds in
:mod:`granular_column.report.impact_speeds`.
"""

import numpy as np
import pandas as pd

# A damped run's track as written: its peak velocity, and the conservative one's at the same depth
DAMPED_COLUMNS = ("t", "z_v", "v_max", "v_conservative")

# The losses are compared once the velocity peak has left the top grain (z_v > LOSS_FROM):
# while it sits there (the first time unit), its depth does not tell two runs apart.
LOSS_FROM = 1.0


def peak_change(v_max, v_reference):
    """|v_max / v_reference - 1|: how much the losses change the peak velocity (NaN where
    there is no reference)."""
    return np.abs(np.asarray(v_max, dtype=float) / np.asarray(v_reference, dtype=float) - 1)


def loss_depth(z, change, tol, loss_from=LOSS_FROM):
    """The depth beyond which the losses change the peak velocity by more than ``tol``, to
    the end of the track: of the points deeper than ``loss_from``, the last where ``change``
    (:func:`peak_change` at depths ``z``) is within ``tol``, interpolated linearly to the next;
    inf if that is the last point, 0 if there is none (the losses matter from the top). The
    last crossing, not the first: the peak of a pulse a few grains wide, read from three
    grains, wiggles by a few per cent. NaN changes (no reference there) are skipped."""
    z = np.asarray(z, dtype=float)
    change = np.asarray(change, dtype=float)
    keep = np.isfinite(change) & (z > loss_from)
    z, change = z[keep], change[keep]
    if not len(z):
        raise ValueError(
            f"no depth below {loss_from} where the damped and the conservative track have a peak"
        )
    within = np.flatnonzero(change <= tol)
    if not within.size:
        return 0.0
    i = within[-1]
    if i == len(z) - 1:
        return np.inf
    c0, c1 = change[i] - tol, change[i + 1] - tol
    return float(z[i] + (z[i + 1] - z[i]) * c0 / (c0 - c1))


def depth_deviation(depth, reference):
    """|depth / reference - 1| per cell; 0 where both are 0 or both inf (the same answer),
    inf where only one is."""
    depth, reference = np.asarray(depth, dtype=float), np.asarray(reference, dtype=float)
    same = (depth == reference) & ((depth == 0) | np.isinf(depth))
    finite = np.isfinite(depth) & np.isfinite(reference) & (reference > 0)
    out = np.full(depth.shape, np.inf)
    out[finite] = np.abs(depth[finite] / reference[finite] - 1)
    out[same] = 0.0
    return out


def loss_table(runs, tolerance, restitution=None):
    """One row per damped run: material, epsilon, tau (the damping), loss_depth_<tolerance>
    (:func:`loss_depth`) and deepest (the deepest damped peak compared); with
    ``restitution`` ({material: its value, speed and source}), the e its tau rests on beside
    (restitution, restitution_speed, restitution_source: "assumed" where it is). ``runs`` is
    a list of (material, epsilon, tau, track), ``track`` a damped run's (``DAMPED_COLUMNS``:
    :func:`granular_column.scenes.losses.measure_losses`)."""
    rows = []
    for material, epsilon, tau, track in runs:
        change = peak_change(track["v_max"], track["v_conservative"])
        rows.append(
            {
                "material": material,
                "epsilon": float(epsilon),
                "tau": float(tau),
                f"loss_depth_{tolerance:g}": loss_depth(track["z_v"], change, tolerance),
                "deepest": float(track["z_v"][np.isfinite(change)].max()),
            }
        )
        if restitution is not None:
            entry = restitution[material]
            rows[-1].update(
                restitution=entry["value"],
                restitution_speed=entry["speed"],
                restitution_source=entry["source"],
            )
    return pd.DataFrame(rows)
