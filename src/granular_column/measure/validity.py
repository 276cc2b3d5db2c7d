"""Where the linearization holds: the nonlinear scene against the exact linear run.

* :func:`compare_with_linear`: the linear peak velocity at the same depth, the ratio, and
  the error of the linear model started from the kick and from the pulse at half the depth
  (the decay law of Table I);
* :func:`validity_depth`, :func:`opening_depth`, :func:`validity_table`: below which depth
  the linear model holds to a tolerance, and how deep contacts open;
* :func:`fit_power_law`, :func:`crossover_fits`: the exponent of n*(epsilon), the depth at
  which the pulse turns linear, against the estimate n* ~ F_max/(m g) ~ epsilon^(2 alpha/(alpha+1));
(The table for real beads and impact speeds is in :mod:`granular_column.report.impact_speeds`.)
"""

import numpy as np
import pandas as pd


def linear_at(linear, z, field="v"):
    """The linear peak of ``field`` at depths ``z``, interpolated in log-log along the
    linear track; NaN outside the depths it covers."""
    depth = linear[f"z_{field}"].to_numpy()
    amplitude = linear[f"{field}_max"].to_numpy()
    order = np.argsort(depth)
    depth, amplitude = depth[order], amplitude[order]
    z = np.asarray(z, dtype=float)
    out = np.exp(np.interp(np.log(z), np.log(depth), np.log(amplitude)))
    return np.where((z >= depth[0]) & (z <= depth[-1]), out, np.nan)


def compare_with_linear(track, linear, decay_from=100.0):
    """The track with the linear peak velocity at the same depth (v_lin), the ratio
    v_max / v_lin and the relative error |ratio - 1| of the linear model started from the
    kick; and ``decay_error``, that of the linear model started from the pulse itself at
    half the depth: |(v(z)/v(z/2)) / (v_lin(z)/v_lin(z/2)) - 1| (the decay law of Table I),
    for z >= ``decay_from`` only: nearer the top, ten time units between peaks are too coarse
    for interpolating v(z/2) to 1 %. NaN where a track does not cover a depth."""
    out = track.copy()
    out["v_lin"] = linear_at(linear, track["z_v"], "v")
    out["ratio"] = out["v_max"] / out["v_lin"]
    out["error"] = (out["ratio"] - 1).abs()
    # the linear model started from the pulse itself at half the depth: the decay law
    half = linear_at(track, 0.5 * track["z_v"], "v")
    decay_nl = out["v_max"] / half
    decay_lin = out["v_lin"] / linear_at(linear, 0.5 * track["z_v"], "v")
    out["decay_error"] = (decay_nl / decay_lin - 1).abs().where(track["z_v"] >= decay_from)
    return out


def validity_depth(z, error, tol):
    """The depth below which the linear model's error stays within ``tol``: the deepest
    depth where it exceeds ``tol`` (0 if it never does; inf if the last point does).
    NaN errors (no linear point there) are skipped."""
    z = np.asarray(z, dtype=float)
    error = np.asarray(error, dtype=float)
    keep = np.isfinite(error)
    z, error = z[keep], error[keep]
    if not len(z):
        raise ValueError("no depth where both the nonlinear and the linear track have a peak")
    bad = np.flatnonzero(error > tol)
    if not bad.size:
        return 0.0
    if bad[-1] == len(z) - 1:
        return np.inf
    i = bad[-1]
    # linear interpolation of the crossing between the last bad and the first good point
    e0, e1 = error[i] - tol, error[i + 1] - tol
    return float(z[i] + (z[i + 1] - z[i]) * e0 / (e0 - e1))


def opening_depth(min_overlap):
    """The deepest contact (1-based, counted from the top) that opened during the run
    (its overlap went to or below zero); 0 if none did."""
    opened = np.flatnonzero(np.asarray(min_overlap) <= 0)
    return int(opened[-1]) + 1 if opened.size else 0


def compare_runs(epsilons, tracks, openings, linear):
    """Each epsilon's peak track against the ``linear`` one (:func:`compare_with_linear`):
    (runs, compared), the (epsilon, compared, opening_depth) list of :func:`validity_table`,
    and every compared track with its epsilon in one table."""
    runs = [
        (epsilon, compare_with_linear(track, linear), int(opening))
        for epsilon, track, opening in zip(epsilons, tracks, openings, strict=True)
    ]
    return runs, pd.concat([c.assign(epsilon=e) for e, c, _ in runs], ignore_index=True)


# decay_error_tail: the decay law's largest error over the deepest decade of a track
TAIL_FRACTION = 0.1


def validity_table(runs, tolerances=(0.01, 0.1), decay_from=100.0):
    """One row per epsilon: where the linear model holds, and how deep contacts open.

    ``runs`` is a list of (epsilon, compared, opening_depth), ``compared`` from
    :func:`compare_with_linear`. Columns: epsilon; depth_<tol>, the depth below which the
    linear model started from the kick predicts the peak velocity within tol; decay_depth_<tol>,
    the same for the linear model started from the pulse at half the depth (the decay law;
    at least ``decay_from``, the shallowest depth where it is checked);
    deepest (the deepest peak compared); decay_error_tail, the decay law's largest error
    below TAIL_FRACTION of that depth (by how much it misses where it never holds);
    opening_depth; v_max_end and ratio_end (the peak velocity and its ratio to the linear one
    at the deepest point).
    """
    rows = []
    for epsilon, compared, opening in sorted(runs, key=lambda r: r[0]):
        row = {"epsilon": float(epsilon)}
        for tol in tolerances:
            row[f"depth_{tol:g}"] = validity_depth(compared["z_v"], compared["error"], tol)
            decay = validity_depth(compared["z_v"], compared["decay_error"], tol)
            row[f"decay_depth_{tol:g}"] = max(decay, decay_from)  # not checked above decay_from
        last = compared.dropna(subset=["ratio"]).iloc[-1]
        row["deepest"] = float(last["z_v"])
        tail = compared["z_v"] >= TAIL_FRACTION * row["deepest"]
        row["decay_error_tail"] = float(compared["decay_error"][tail].max())
        row["opening_depth"] = int(opening)
        row["v_max_end"] = float(last["v_max"])
        row["ratio_end"] = float(last["ratio"])
        rows.append(row)
    return pd.DataFrame(rows)


def fit_power_law(x, y):
    """Least-squares line through (ln x, ln y): y = prefactor * x^exponent.

    Returns (exponent, prefactor, stderr), stderr the standard error of the exponent
    (NaN with two points). Needs at least two finite, positive points.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if keep.sum() < 2:
        raise ValueError(f"a power law needs at least 2 finite positive points, got {int(keep.sum())}")
    lx, ly = np.log(x[keep]), np.log(y[keep])
    A = np.vstack([lx, np.ones_like(lx)]).T
    (slope, intercept), *_ = np.linalg.lstsq(A, ly, rcond=None)
    if keep.sum() > 2:
        residual = ly - (slope * lx + intercept)
        s2 = residual @ residual / (keep.sum() - 2)
        stderr = float(np.sqrt(s2 / np.sum((lx - lx.mean()) ** 2)))
    else:
        stderr = np.nan
    return float(slope), float(np.exp(intercept)), stderr


def crossover_exponent(alpha):
    """The estimate n* ~ F_max/(m g) ~ epsilon^(2 alpha/(alpha+1)) (Nesterenko's solitary
    wave carries a force ~ v^(2 alpha/(alpha+1)); it turns linear where the static load n m g
    reaches it)."""
    return 2 * float(alpha) / (float(alpha) + 1)


def fit_crossover(table, column, deepest_fraction=0.9, min_depth=100.0):
    """Fit n*(epsilon) = c epsilon^p to the depths in ``column`` of a :func:`validity_table`,
    over the epsilons whose depth lies inside the measured range (above ``min_depth`` and
    below ``deepest_fraction`` of the deepest peak). Returns (p, c, stderr, used epsilons)."""
    depth = table[column].to_numpy(dtype=float)
    inside = (depth > min_depth) & (depth < deepest_fraction * table["deepest"].to_numpy())
    eps = table["epsilon"].to_numpy()[inside]
    p, c, stderr = fit_power_law(eps, depth[inside])
    return p, c, stderr, eps


def crossover_fits(table, tolerances, alpha):
    """The fitted exponent of n*(epsilon) for each criterion (kick, decay) and tolerance,
    beside the estimate 2 alpha/(alpha+1); a criterion with fewer than 2 usable epsilons
    gets NaN."""
    rows = []
    for criterion, prefix in (("kick", "depth"), ("decay", "decay_depth")):
        for tol in tolerances:
            try:
                p, c, stderr, eps = fit_crossover(table, f"{prefix}_{tol:g}")
            except ValueError:
                p, c, stderr, eps = np.nan, np.nan, np.nan, np.array([])
            rows.append(
                {
                    "criterion": criterion,
                    "tolerance": tol,
                    "exponent": p,
                    "stderr": stderr,
                    "prefactor": c,
                    "estimate": crossover_exponent(alpha),
                    "n_epsilon": len(eps),
                    "epsilon_min": eps.min() if len(eps) else np.nan,
                    "epsilon_max": eps.max() if len(eps) else np.nan,
                }
            )
    return pd.DataFrame(rows)
