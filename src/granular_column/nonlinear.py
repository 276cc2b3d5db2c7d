"""The nonlinear Hertz column under gravity against its linearization (issue 10).

The scene ``nonlinear`` kicks the top of a Hertz column (``HertzColumn``) at several
strengths epsilon = V T / Delta_1 and follows the peak of the pulse down the column. The
functions here measure what the figures need, while the column is simulated (the fields
are never stored), and compare it with the exact linear run:

* :func:`measure_peaks`: the peak track (t, z_w, w_max, z_v, v_max) every output interval,
  and the smallest overlap each contact reached (sampled ``samples`` times per interval);
* :func:`compare_with_linear`: the linear peak velocity at the same depth, and the ratio;
* :func:`validity_depth`, :func:`opening_depth`, :func:`validity_table`: where the linear
  model holds to a tolerance, and how deep contacts open;
* :func:`fit_power_law`: the exponent of n*(epsilon), the depth at which the pulse turns
  linear, against the estimate n* ~ F_max/(m g) ~ epsilon^(2 alpha/(alpha+1)).

Units: w is in units of V T and w' in units of V, so v_max is the peak velocity over the
impact speed, directly comparable with the linear model's (which is the same for every
epsilon).
"""

import numpy as np
import pandas as pd

from granular_column import analysis, theory

TRACK_COLUMNS = ["t", "z_w", "w_max", "z_v", "v_max"]


def overlaps(alpha, epsilon, w):
    """Overlap d_n = n^(1/alpha) + epsilon (w_n - w_{n+1}) of every contact, in units of
    Delta_1; contact n lies below grain n, the last one on the wall (w_{N+1} = 0).
    ``w`` may carry leading axes (e.g. time)."""
    w = np.asarray(w, dtype=float)
    stretch = w.copy()
    stretch[..., :-1] -= w[..., 1:]
    static = np.arange(1, w.shape[-1] + 1, dtype=float) ** (1.0 / alpha)
    return static + epsilon * stretch


def max_stop_depth(n_grains, interval, alpha, margin=4.0):
    """The deepest ``stop_depth`` whose run keeps the pulse inside the column.

    The run stops at the first output after the velocity peak has passed ``stop_depth``;
    by then the pulse may have gone on for one ``interval`` at the local sound speed
    z^(gamma/2), and its front leads the peak by a few widths z^(1/3) (``margin`` of them).
    """
    alpha = float(alpha)
    gamma = (alpha - 1) / alpha

    def reach(z):
        return z + interval * z ** (gamma / 2) + margin * z ** (1 / 3)

    lo, hi = 1.0, float(n_grains)
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if reach(mid) < n_grains else (lo, mid)
    return int(np.floor(lo))


def output_times(interval, stop_depth, alpha):
    """Every ``interval`` until the linear front z0(t) passes ``stop_depth`` (as the decay scene)."""
    t_stop = float(theory.front_arrival_time(stop_depth, alpha))
    return interval * np.arange(1, int(np.ceil(t_stop / interval)) + 1)


def measure_peaks(
    column, times, method, *, stop_depth=None, samples=1, rest=1e-8, simulate=None, progress=None, **options
):
    """Simulate ``column`` from the paper's kick and keep only what the scene measures.

    The run goes from output to output (one call of ``simulate`` per interval, restarted
    from the last (w, v): exact for the one-step methods), with ``samples`` evenly spaced
    samples per interval, the last at the output time. At each output the peaks of w and v
    are taken (:func:`analysis.peak_track`); at each sample the overlap of every contact.
    The run stops at the first output at which the velocity peak lies deeper than
    ``stop_depth``. The last 16 grains must still be at rest there (velocity below ``rest``
    times the largest), or the pulse has reached the wall and a ValueError says so.

    Returns (track, min_overlap): the peak table (t, z_w, w_max, z_v, v_max) and the
    smallest sampled overlap of each contact over the run.
    """
    if simulate is None:
        from granular_column.solvers import simulate
    if int(samples) < 1:
        raise ValueError(f"samples must be an integer >= 1, got samples={samples!r}")
    n = column.n_grains
    w = np.zeros(n)
    v = np.zeros(n)
    v[0] = 1.0
    min_overlap = overlaps(column.alpha, column.epsilon, w)
    rows = []
    t_now = 0.0
    for t in np.asarray(times, dtype=float):
        sub = (t - t_now) * np.arange(1, int(samples) + 1) / int(samples)
        result = simulate(column, sub, method, w0=w, v0=v, **options)
        d = overlaps(column.alpha, column.epsilon, result.w)
        np.minimum(min_overlap, d.min(axis=0), out=min_overlap)
        w, v = result.w[-1].copy(), result.v[-1].copy()
        t_now = t
        peak = analysis.peak_track([t], w[None], v[None]).iloc[0]
        rows.append(peak.to_dict())
        if np.abs(v[-16:]).max() > rest * np.abs(v).max():
            raise ValueError(
                f"the pulse reached the bottom of the column (n_grains={n}) at t={t:g}; "
                f"lower stop_depth={stop_depth} or lengthen the column"
            )
        if progress is not None:
            progress(t, float(times[-1]))
        if stop_depth is not None and peak["z_v"] > stop_depth:
            break
    return pd.DataFrame(rows, columns=TRACK_COLUMNS), min_overlap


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


def compare_with_linear(track, linear):
    """The track with the linear peak velocity at the same depth (v_lin), the ratio
    v_max / v_lin and the relative error |ratio - 1| of the linear model."""
    out = track.copy()
    out["v_lin"] = linear_at(linear, track["z_v"], "v")
    out["ratio"] = out["v_max"] / out["v_lin"]
    out["error"] = (out["ratio"] - 1).abs()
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


def validity_table(runs, tolerances=(0.01, 0.1)):
    """One row per epsilon: the depth of validity at each tolerance and the opening depth.

    ``runs`` is a list of (epsilon, compared, min_overlap), ``compared`` from
    :func:`compare_with_linear`. Columns: epsilon, depth_<tol> (the depth below which the
    linear peak velocity is within tol), deepest (the deepest peak measured), opening_depth,
    v_max_end and ratio_end (the peak velocity and its ratio to the linear one at the end).
    """
    rows = []
    for epsilon, compared, min_overlap in sorted(runs, key=lambda r: r[0]):
        row = {"epsilon": float(epsilon)}
        for tol in tolerances:
            row[f"depth_{tol:g}"] = validity_depth(compared["z_v"], compared["error"], tol)
        row["deepest"] = float(compared["z_v"].max())
        row["opening_depth"] = opening_depth(min_overlap)
        last = compared.dropna(subset=["ratio"]).iloc[-1]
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


def fit_crossover(table, tol=0.1, deepest_fraction=0.9, min_depth=20.0):
    """Fit n*(epsilon) = c epsilon^p to the depths of validity at ``tol``, over the epsilons
    whose depth lies inside the measured range (above ``min_depth`` and below
    ``deepest_fraction`` of the deepest peak). Returns (p, c, stderr, used epsilons)."""
    depth = table[f"depth_{tol:g}"].to_numpy(dtype=float)
    inside = (depth > min_depth) & (depth < deepest_fraction * table["deepest"].to_numpy())
    eps = table["epsilon"].to_numpy()[inside]
    p, c, stderr = fit_power_law(eps, depth[inside])
    return p, c, stderr, eps


def speed_table(table, velocity_unit, speeds, tolerances=(0.01, 0.1)):
    """For impact speeds ``speeds`` (m/s) on beads of ``velocity_unit`` (Delta_1/T, m/s):
    epsilon = speed / velocity_unit and the depth below which the linear model holds at
    each tolerance, interpolated in (ln epsilon, ln depth) between the simulated epsilons.
    A speed outside the simulated range, or a depth beyond the deepest measured, is NaN."""
    eps_grid = table["epsilon"].to_numpy(dtype=float)
    rows = []
    for speed in speeds:
        epsilon = float(speed) / velocity_unit
        row = {"speed_m_s": float(speed), "epsilon": epsilon}
        for tol in tolerances:
            depth = table[f"depth_{tol:g}"].to_numpy(dtype=float)
            ok = np.isfinite(depth) & (depth > 0)
            if eps_grid[0] <= epsilon <= eps_grid[-1] and ok.sum() >= 2:
                value = np.exp(np.interp(np.log(epsilon), np.log(eps_grid[ok]), np.log(depth[ok])))
                bracket = np.searchsorted(eps_grid, epsilon)
                lo, hi = max(bracket - 1, 0), min(bracket, len(eps_grid) - 1)
                if not (np.isfinite(depth[lo]) and np.isfinite(depth[hi])):
                    value = np.nan
            else:
                value = np.nan
            row[f"depth_{tol:g}"] = value
        rows.append(row)
    return pd.DataFrame(rows)
