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


def max_stop_depth(column, span, guard=16):
    """The deepest ``stop_depth`` whose run keeps the pulse inside ``column``.

    The run stops at the first output after the velocity peak passes ``stop_depth``; in the
    worst case the pulse has then gone on for ``span`` (one output interval) from there.
    A wave starting at stop_depth must not reach the last ``guard`` grains within ``span``
    (``column.front_reach``: the fastest sound speed each contact can reach at the kick's
    energy). Returns 0 if no depth is safe.
    """
    z = np.arange(1, column.n_grains + 1, dtype=float)
    safe = np.flatnonzero(np.asarray(column.front_reach(z, span)) < column.n_grains - guard)
    return int(z[safe[-1]]) if safe.size else 0


def epsilon_label(epsilon):
    """The label of an epsilon in file names: 1.0 -> '1', 0.001 -> '0.001', 1e4 -> '10000'."""
    return np.format_float_positional(float(epsilon), trim="-")


def check_scene(scene):
    """Checks of the config's ``nonlinear`` block that a JSON schema cannot express; raise
    ValueError naming the key and the allowed value."""
    from granular_column.hertz import HertzColumn

    where = "config['nonlinear']"
    eps = [float(e) for e in scene["epsilon"]]
    if np.any(np.diff(eps) <= 0):
        raise ValueError(f"{where}['epsilon'] must be strictly increasing, got {scene['epsilon']}")
    for key in ("tolerances", "speeds"):
        if np.any(np.diff(scene[key]) <= 0):
            raise ValueError(f"{where}[{key!r}] must be strictly increasing, got {scene[key]}")
    n = scene["n_grains"]
    span = scene["interval"]
    fastest = HertzColumn(scene["alpha"], n, max(eps))
    allowed = max_stop_depth(fastest, span)
    if scene["stop_depth"] > allowed:
        raise ValueError(
            f"{where}['stop_depth']={scene['stop_depth']} lets the pulse reach the bottom of the "
            f"column (n_grains={n}) at epsilon={max(eps):g}: stop_depth must be <= {allowed} "
            f"(or lower interval={scene['interval']})"
        )
    wp = scene["work_precision"]
    if wp["stop_depth"] > scene["stop_depth"]:
        raise ValueError(
            f"{where}['work_precision']['stop_depth']={wp['stop_depth']} must be <= "
            f"{where}['stop_depth']={scene['stop_depth']}"
        )
    missing = sorted(set(map(float, wp["epsilon"])) - set(eps))
    if missing:
        raise ValueError(f"{where}['work_precision']['epsilon'] has {missing}, not in {where}['epsilon']")


def linear_times(scene):
    """Output times of the linear prediction: every interval until the linear front is
    halfway between stop_depth and the bottom, so that it covers every nonlinear peak."""
    depth = 0.5 * (scene["stop_depth"] + scene["n_grains"])
    return output_times(scene["interval"], depth, scene["alpha"])


def output_times(interval, stop_depth, alpha):
    """Every ``interval`` until the linear front z0(t) passes ``stop_depth`` (as the decay scene)."""
    t_stop = float(theory.front_arrival_time(stop_depth, alpha))
    return interval * np.arange(1, int(np.ceil(t_stop / interval)) + 1)


def measure_peaks(
    column,
    times,
    method,
    *,
    stop_depth=None,
    samples=1,
    block=10,
    rest=1e-8,
    simulate=None,
    progress=None,
    **options,
):
    """Simulate ``column`` from the paper's kick and keep only what the scene measures.

    The run goes up to ``block`` outputs at a time (one call of ``simulate`` each, restarted
    from the last (w, v): exact for the one-step methods), with ``samples`` evenly spaced
    samples per output interval, the last at the output time, so that at most
    ``block * samples`` fields are held at once. A block is shortened so that a wave from
    the deepest peak so far cannot reach the last 16 grains within it
    (``column.front_reach``). At each output the peaks of w and v are taken
    (:func:`analysis.peak_track`); at each sample the overlap of every contact. The run stops
    at the first output at which the velocity peak lies deeper than ``stop_depth``. At the
    end of each block the last 16 grains must still be at rest (velocity below ``rest``
    times the largest), or the pulse has reached the wall and a ValueError says so.

    Returns (track, min_overlap): the peak table (t, z_w, w_max, z_v, v_max) and the
    smallest sampled overlap of each contact over the run.
    """
    if simulate is None:
        from granular_column.solvers import simulate
    samples, block = int(samples), int(block)
    if samples < 1 or block < 1:
        raise ValueError(f"samples and block must be integers >= 1, got samples={samples}, block={block}")
    times = np.asarray(times, dtype=float)
    n = column.n_grains
    w = np.zeros(n)
    v = np.zeros(n)
    v[0] = 1.0
    min_overlap = overlaps(column.alpha, column.epsilon, w)
    tracks = []
    t_now = 0.0
    first, z_peak = 0, 1.0
    while first < len(times):
        # no longer a block than the pulse can travel without reaching the last grains
        k = block
        while k > 1 and column.front_reach(z_peak, times[min(first + k, len(times)) - 1] - t_now) >= n - 16:
            k -= 1
        outputs = times[first : first + k]
        first += k
        edges = np.concatenate([[t_now], outputs])
        fraction = np.arange(1, samples + 1) / samples
        sub = (edges[:-1, None] + np.diff(edges)[:, None] * fraction).ravel()
        result = simulate(column, sub - t_now, method, w0=w, v0=v, **options)
        d = overlaps(column.alpha, column.epsilon, result.w)
        at_outputs = slice(samples - 1, None, samples)
        track = analysis.peak_track(outputs, result.w[at_outputs], result.v[at_outputs])
        w, v = result.w[-1].copy(), result.v[-1].copy()
        t_now = outputs[-1]
        if np.abs(v[-16:]).max() > rest * np.abs(v).max():
            raise ValueError(
                f"the pulse reached the bottom of the column (n_grains={n}) by t={t_now:g}; "
                f"lower stop_depth={stop_depth} or block={block}, or lengthen the column"
            )
        deep = np.flatnonzero(track["z_v"].to_numpy() > stop_depth) if stop_depth is not None else []
        if len(deep):
            last = deep[0]
            track = track.iloc[: last + 1]
            d = d[: (last + 1) * samples]
        np.minimum(min_overlap, d.min(axis=0), out=min_overlap)
        tracks.append(track)
        z_peak = max(float(track["z_v"].max()), float(track["z_w"].max()))
        if progress is not None:
            progress(float(track["t"].iloc[-1]), float(times[-1]))
        if len(deep):
            break
    return pd.concat(tracks, ignore_index=True)[TRACK_COLUMNS], min_overlap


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
    v_max / v_lin and the relative error |ratio - 1| of the linear model started from the
    kick; and ``decay_error``, that of the linear model started from the pulse itself at
    half the depth: |(v(z)/v(z/2)) / (v_lin(z)/v_lin(z/2)) - 1| (the decay law of Table I).
    NaN where a track does not cover a depth."""
    out = track.copy()
    out["v_lin"] = linear_at(linear, track["z_v"], "v")
    out["ratio"] = out["v_max"] / out["v_lin"]
    out["error"] = (out["ratio"] - 1).abs()
    # the linear model started from the pulse itself at half the depth: the decay law
    half = linear_at(track, 0.5 * track["z_v"], "v")
    decay_nl = out["v_max"] / half
    decay_lin = out["v_lin"] / linear_at(linear, 0.5 * track["z_v"], "v")
    out["decay_error"] = (decay_nl / decay_lin - 1).abs()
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
    """One row per epsilon: where the linear model holds, and how deep contacts open.

    ``runs`` is a list of (epsilon, compared, opening_depth), ``compared`` from
    :func:`compare_with_linear`. Columns: epsilon; depth_<tol>, the depth below which the
    linear model started from the kick predicts the peak velocity within tol; decay_depth_<tol>,
    the same for the linear model started from the pulse at half the depth (the decay law);
    deepest (the deepest peak compared); opening_depth; v_max_end and ratio_end (the peak
    velocity and its ratio to the linear one at the deepest point).
    """
    rows = []
    for epsilon, compared, opening in sorted(runs, key=lambda r: r[0]):
        row = {"epsilon": float(epsilon)}
        for tol in tolerances:
            row[f"depth_{tol:g}"] = validity_depth(compared["z_v"], compared["error"], tol)
            row[f"decay_depth_{tol:g}"] = validity_depth(compared["z_v"], compared["decay_error"], tol)
        last = compared.dropna(subset=["ratio"]).iloc[-1]
        row["deepest"] = float(last["z_v"])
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


def speed_table(table, velocity_unit, speeds, tolerances=(0.01, 0.1)):
    """For impact speeds ``speeds`` (m/s) on beads of ``velocity_unit`` (Delta_1/T, m/s):
    epsilon = speed / velocity_unit and, for each criterion and tolerance of
    :func:`validity_table`, the depth below which the linear model holds, interpolated in
    (ln epsilon, ln depth) between the simulated epsilons (a depth of 0, valid everywhere,
    counts as 1 grain). NaN outside the simulated epsilons, inf where the deeper neighbour
    never turned linear within the column."""
    eps_grid = table["epsilon"].to_numpy(dtype=float)
    rows = []
    for speed in speeds:
        epsilon = float(speed) / velocity_unit
        row = {"speed_m_s": float(speed), "epsilon": epsilon}
        inside = eps_grid[0] <= epsilon <= eps_grid[-1]
        for prefix in ("depth", "decay_depth"):
            for tol in tolerances:
                depth = np.maximum(table[f"{prefix}_{tol:g}"].to_numpy(dtype=float), 1.0)
                if not inside:
                    value = np.nan
                else:
                    i = min(max(int(np.searchsorted(eps_grid, epsilon)), 1), len(eps_grid) - 1)
                    pair = depth[i - 1 : i + 1]
                    if not np.all(np.isfinite(pair)):
                        value = np.inf
                    else:
                        x = (np.log(epsilon) - np.log(eps_grid[i - 1])) / np.log(
                            eps_grid[i] / eps_grid[i - 1]
                        )
                        value = float(np.exp((1 - x) * np.log(pair[0]) + x * np.log(pair[1])))
                row[f"{prefix}_{tol:g}"] = value
        rows.append(row)
    return pd.DataFrame(rows)


def speed_markdown(speeds, tolerances, deepest):
    """The README's table: for each impact speed, epsilon and the depth below which the
    linear decay law (Table I) holds, and below which the linear model from the kick holds,
    at each tolerance. ``deepest``: the depth the scene reached (beyond it: "> deepest")."""

    def depth(x):
        if not np.isfinite(x):
            return f"> {deepest:.0f}" if np.isinf(x) else "outside the ε range"
        return "everywhere" if x <= 1 else f"{x:.0f}"

    head = ["impact speed [m/s]", "ε"]
    head += [f"Table I's decay law within {100 * t:g} % below depth" for t in tolerances]
    head += [f"linear model from the kick within {100 * t:g} % below depth" for t in tolerances]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in speeds.to_dict("records"):
        cells = [f"{r['speed_m_s']:g}", f"{r['epsilon']:.3g}"]
        cells += [depth(r[f"decay_depth_{t:g}"]) for t in tolerances]
        cells += [depth(r[f"depth_{t:g}"]) for t in tolerances]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def scene_resources(scene, epsilon, dt):
    """(mem_mb, runtime_min) of one run of :func:`measure_peaks` for the rule's ``resources``,
    from the work model of :func:`granular_column.hertz_resources.estimate_resources`: the
    runtime of the windowed run with an output at every sample, the memory of one block of
    samples (w, v and the overlaps: 1.5 times the fields the estimator counts)."""
    from granular_column.hertz_resources import estimate_resources

    every = scene["interval"] / scene["samples"]
    t_end = output_times(scene["interval"], scene["stop_depth"], scene["alpha"])[-1]
    args = (scene["alpha"], scene["n_grains"])
    runtime, _ = estimate_resources(*args, t_end, epsilon, scene["method"], dt=dt, output_every=every)
    block_end = min(t_end, scene["block"] * scene["interval"])
    _, mem = estimate_resources(*args, block_end, epsilon, scene["method"], dt=dt, output_every=every)
    return int(np.ceil(1.5 * mem)), int(np.ceil(runtime))
