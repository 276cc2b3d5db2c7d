"""Measurements on simulated fields: peaks, local decay exponents, their extrapolation."""

import numpy as np
import pandas as pd

from granular_column import theory


def peaks(fields):
    """Interpolated maximum of each row of ``fields`` (times x grains), as the paper does:
    the grain with the largest value and a parabola through it and its two neighbours.

    Returns (z, value): the depth of the maximum in grain units (grain 1 is the top) and
    the maximum itself. A maximum on the first or last grain is taken as it is.
    """
    fields = np.atleast_2d(fields)
    rows = np.arange(fields.shape[0])
    i = np.argmax(fields, axis=1)
    inner = np.clip(i, 1, fields.shape[1] - 2)
    left, mid, right = (fields[rows, inner + s] for s in (-1, 0, 1))
    curvature = left - 2 * mid + right
    interior = (i == inner) & (curvature < 0)
    shift = np.where(interior, 0.5 * (left - right) / np.where(interior, curvature, -1.0), 0.0)
    value = np.where(interior, mid - 0.25 * (left - right) * shift, fields[rows, i])
    return i + 1 + shift, value


def peak_track(times, w, v, alpha=None):
    """The peak of the displacement and of the velocity at every time, as a table.

    The track must advance (see :func:`check_advancing`; with ``alpha``, also stay behind
    the front's reach), or a ValueError names the time where it does not.
    """
    z_w, w_max = peaks(w)
    z_v, v_max = peaks(v)
    track = pd.DataFrame({"t": times, "z_w": z_w, "w_max": w_max, "z_v": z_v, "v_max": v_max})
    check_advancing(track, alpha)
    return track


# The part of the pulse ahead of the front z0 that a measurement needs, in pulse lengths
# theory.pulse_length(z0): the precursor is down by more than 1e-3 there (Fig 7, x = 4).
PULSE_MARGIN = 4.0


def check_advancing(track, alpha=None):
    """Raise ValueError if a peak stops moving down (the largest value jumped to another
    feature, e.g. a reflected pulse), naming the time; with ``alpha``, also if a peak lies
    further ahead of the front z0(t) than the pulse reaches (PULSE_MARGIN pulse lengths)."""
    t = np.asarray(track["t"], dtype=float)
    for field in ("w", "v"):
        z = np.asarray(track[f"z_{field}"], dtype=float)
        back = np.flatnonzero(np.diff(z) <= 0)
        if back.size:
            i = back[0]
            raise ValueError(
                f"the peak of {field} does not advance: z = {z[i]:.2f} at t = {t[i]:g}, then "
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


def local_exponents(track, field, lag):
    """Local decay exponents ln(A(t)/A(t+lag)) / ln(z(t+lag)/z(t)) of ``field`` ('w' or 'v').

    ``lag`` is a time, a multiple of the track's sampling interval. Each exponent is placed
    at the geometric mean of its two depths. Returns a table with columns z, exponent
    (positive for a decay; the paper plots its negative).
    """
    t = track["t"].to_numpy()
    steps = int(round(lag / np.median(np.diff(t))))
    if steps < 1 or not np.allclose(t[steps:] - t[:-steps], lag):
        raise ValueError(f"lag={lag!r} is not a multiple of the sampling interval of the track")
    z = track[f"z_{field}"].to_numpy()
    amplitude = track[f"{field}_max"].to_numpy()
    z1, z2 = z[:-steps], z[steps:]
    a1, a2 = amplitude[:-steps], amplitude[steps:]
    exponent = np.log(a1 / a2) / np.log(z2 / z1)
    return pd.DataFrame({"z": np.sqrt(z1 * z2), "exponent": exponent})


def extrapolate(local, z_min):
    """Straight line through the local exponents against z^(-1/3), for z >= z_min.

    Returns (intercept, slope): the intercept at z^(-1/3) = 0 is the asymptotic exponent.
    """
    deep = local[local["z"] >= z_min]
    if len(deep) < 3:
        raise ValueError(f"only {len(deep)} local exponents lie deeper than z_min={z_min}; need 3")
    slope, intercept = np.polyfit(deep["z"] ** (-1 / 3), deep["exponent"], 1)
    return float(intercept), float(slope)


def fit_exponent(track, field, lags, z_mins):
    """Asymptotic exponent of ``field`` with an error bar from the choice of fit.

    The central value uses the first lag and the first z_min. The error is the largest
    deviation from it over every (lag, z_min) pair. Returns (beta, error, fits), ``fits``
    a table of every choice.
    """
    rows = []
    for lag in lags:
        local = local_exponents(track, field, lag)
        for z_min in z_mins:
            intercept, slope = extrapolate(local, z_min)
            rows.append({"lag": lag, "z_min": z_min, "beta": intercept, "slope": slope})
    fits = pd.DataFrame(rows)
    beta = fits["beta"].iloc[0]
    return float(beta), float((fits["beta"] - beta).abs().max()), fits


def reflection_time(column):
    """Time at which the k=0 front reaches the bottom of the column (theory's z0(t) = N)."""
    return float(theory.front_arrival_time(column.n_grains, column.alpha))


def rescaled_pulses(times, w, v, alpha, depths, x_range):
    """The snapshots taken when the front is at ``depths``, in the variables of Section IV:
    x = (z - z0)/L(z0), displacement * z0^beta1 and velocity * z0^beta2, for x in x_range.
    """
    z = np.arange(1, w.shape[1] + 1)
    rows = []
    for t, depth, w_t, v_t in zip(times, depths, w, v, strict=True):
        z0 = float(theory.front_position(t, alpha))
        x, displacement = theory.rescale_pulse(z, w_t, z0, alpha, "displacement")
        _, velocity = theory.rescale_pulse(z, v_t, z0, alpha, "velocity")
        keep = (x >= x_range[0]) & (x <= x_range[1])
        rows.append(
            pd.DataFrame(
                {
                    "alpha": alpha,
                    "depth": depth,
                    "t": t,
                    "z": z[keep],
                    "x": x[keep],
                    "displacement": displacement[keep],
                    "velocity": velocity[keep],
                }
            )
        )
    return pd.concat(rows, ignore_index=True)


TABLE_COLUMNS = [
    "alpha",
    "beta1",
    "beta1_err",
    "beta2",
    "beta2_err",
    "beta1_paper",
    "beta2_paper",
    "beta1_theory",
    "beta2_theory",
]


def table_one(exponents, paper):
    """Table I: our exponents at the paper's alphas, beside the paper's and the theory's."""
    paper = paper.rename(columns={"beta1": "beta1_paper", "beta2": "beta2_paper"})
    table = paper.merge(exponents, on="alpha", how="left", validate="one_to_one")
    missing = table.loc[table["beta1"].isna(), "alpha"].tolist()
    if missing:
        raise ValueError(f"the decay scene has no alpha={missing} of Table I; add them to decay.alpha")
    return table[TABLE_COLUMNS]


def table_one_markdown(table):
    """Table I rendered, with the deviation from the paper in units of its last digit."""
    lines = [
        "| α | β1 | β1 paper | Δβ1 | β1 theory | β2 | β2 paper | Δβ2 | β2 theory |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table.itertuples():
        lines.append(
            f"| {r.alpha:g} | {r.beta1:.4f} ± {r.beta1_err:.4f} | {r.beta1_paper:.3f} | "
            f"{r.beta1 - r.beta1_paper:+.4f} | {r.beta1_theory:.4f} | "
            f"{r.beta2:.4f} ± {r.beta2_err:.4f} | {r.beta2_paper:.3f} | "
            f"{r.beta2 - r.beta2_paper:+.4f} | {r.beta2_theory:.4f} |"
        )
    worst1 = (table["beta1"] - table["beta1_paper"]).abs().max()
    worst2 = (table["beta2"] - table["beta2_paper"]).abs().max()
    lines += [
        "",
        f"Largest deviation from the paper: |Δβ1| = {worst1:.4f}, |Δβ2| = {worst2:.4f}.",
        "The ± is the spread over the fit choices (lag, lower depth) of config.yaml.",
    ]
    return "\n".join(lines) + "\n"
