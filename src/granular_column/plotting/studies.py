"""Figures of the method studies: the work-precision chart and the stability map."""

import numpy as np
from matplotlib.lines import Line2D

from granular_column.plotting.style import COLORS, figure, log_ticks, styled

METHOD_MARKERS = {
    "verlet": "o",
    "rkn4": "s",
    "rk4": "D",
    "gear5 3/16": "v",
    "gear5 3/20": "^",
    "chebyshev": "*",
    "modal": "P",
    "dop853": "X",
}


def _method_styles(methods):
    """A colour and a marker for each method label, stable across figures."""
    order = list(METHOD_MARKERS)
    styles = {}
    for m in methods:
        i = order.index(m) if m in order else len(order) + len(styles)
        styles[m] = (COLORS[i % len(COLORS)], METHOD_MARKERS.get(m, "o"))
    return styles


@styled
def work_precision(table, beta_target, floor=1e-13, fail_level=10.0):
    """Work-precision chart: per alpha (rows), field error and exponent error (columns)
    against wall time. Filled markers: runs within the stability bound; open markers: runs
    above it (they ran, but the config would reject that dt); crosses: unstable runs, at the
    time they were stopped, in the band at the top. The grey line is the Pareto front."""
    alphas = sorted(table["alpha"].unique())
    methods = list(dict.fromkeys(table["method"]))
    styles = _method_styles(methods)
    fig, axes = figure(
        nrows=len(alphas), ncols=2, figsize=(7.6, 2.9 * len(alphas) + 0.9), squeeze=False, sharex=True
    )
    panels = [
        ("field_err", "pareto_field", r"field error  $\max|w-w_{exact}|\,/\,\max|w_{exact}|$"),
        ("beta_err", "pareto_beta", r"exponent error  $\max(|\Delta\beta_1|, |\Delta\beta_2|)$"),
    ]
    x_lo = 0.5 * table["wall_s"].min()
    x_hi = 2.0 * table["wall_s"].max()
    for row, alpha in zip(axes, alphas, strict=True):
        sub = table[table["alpha"] == alpha]
        for ax, (error, flag, ylabel) in zip(row, panels, strict=True):
            ax.axhspan(3.0, 40.0, color="#f2f3f4", zorder=0)
            ax.text(
                x_hi / 1.15,
                10.0,
                "unstable: x at the time it was stopped",
                fontsize=6.5,
                color="#7b7d7d",
                va="center",
                ha="right",
            )
            front = sub[sub[flag].astype(bool)].sort_values("wall_s")
            ax.step(
                front["wall_s"],
                front[error].clip(lower=floor),
                where="post",
                color="#aab7b8",
                lw=5,
                alpha=0.5,
                zorder=1,
                solid_capstyle="round",
            )
            for method in methods:
                color, marker = styles[method]
                d = sub[sub["method"] == method]
                ok = d[(d["status"] == "ok") & d[error].notna()]  # in the order of the sweep
                ax.plot(
                    ok["wall_s"],
                    ok[error].clip(lower=floor),
                    marker=marker,
                    color=color,
                    ms=4.5,
                    lw=1.0,
                    zorder=3,
                )
                above = d[(d["status"] == "above_bound") & d[error].notna()]
                ax.plot(
                    above["wall_s"],
                    above[error].clip(lower=floor),
                    marker=marker,
                    color=color,
                    mfc="white",
                    ms=5,
                    ls="none",
                    zorder=3,
                )
                bad = d[d["status"] == "unstable"]
                ax.plot(
                    bad["wall_s"], np.full(len(bad), fail_level), "x", color=color, ms=7, mew=1.6, zorder=3
                )
            if error == "beta_err":
                ax.axhline(beta_target, color=COLORS[1], ls="--", lw=1.0, zorder=2)
                ax.text(
                    x_hi / 1.15,
                    beta_target * 1.6,
                    f"Table I: 3 digits ({beta_target:g})",
                    color=COLORS[1],
                    fontsize=7,
                    ha="right",
                    va="bottom",
                )
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlim(x_lo, x_hi)
            ax.set_ylim(floor / 2, 40.0)
            log_ticks(ax, "y", 2)
            ax.set_ylabel(ylabel, fontsize=8)
            ax.set_title(rf"$\alpha = {alpha:g}$, N = {int(sub['n_grains'].iloc[0])}", fontsize=9)
        for ax in row:
            ax.grid(True, which="major", color="#eaeded", lw=0.6)
    for ax in axes[-1]:
        ax.set_xlabel("wall time [s]")
    handles = [
        Line2D([], [], color=styles[m][0], marker=styles[m][1], ms=4.5, lw=1.0, label=m) for m in methods
    ]
    handles += [
        Line2D([], [], color="#555555", marker="o", mfc="white", ls="none", label="dt above bound"),
        Line2D([], [], color="#555555", marker="x", mew=1.6, ls="none", label="unstable"),
        Line2D([], [], color="#aab7b8", lw=5, alpha=0.5, label="Pareto front"),
    ]
    fig.legend(handles=handles, loc="outside upper center", ncol=6, fontsize=7)
    return fig


@styled
def stability(table, theory, map_periods, task_periods=None):
    """Stability map. Left: measured omega_max*dt_max against N (markers: alpha) with each
    method's bound (dashed) and what a test of ``map_periods`` periods can detect (dotted).
    Right: measured against the test's length on one column, with the prediction from the
    one-step matrix (solid); ``task_periods`` {alpha: periods} marks the decay runs."""
    methods = list(dict.fromkeys(theory["method"]))
    styles = _method_styles(methods)
    fig, (left, right) = figure(ncols=2, figsize=(8.6, 4.2), sharey=True)
    maps = table[table["test"] == "map"]
    alphas = sorted(maps["alpha"].unique())
    alpha_markers = ["o", "s", "^", "D", "v"]
    jitter = np.linspace(-0.08, 0.08, max(len(alphas), 2)) if len(alphas) > 1 else [0.0]
    sizes = sorted(maps["n_grains"].unique())
    for method in methods:
        color, _ = styles[method]
        th = theory[theory["method"] == method]
        bound = float(th["h_bound"].iloc[0])
        for ax in (left, right):
            ax.axhline(bound, color=color, ls="--", lw=0.9, zorder=1)
        crowded = any(1 < b / bound < 1.2 for b in theory["h_bound"].unique())  # a bound just above
        left.text(
            0.01,
            bound / 1.015 if crowded else bound * 1.015,
            f"{bound:.4g}",
            transform=left.get_yaxis_transform(),
            color=color,
            fontsize=6.5,
            ha="left",
            va="top" if crowded else "bottom",
        )
        predicted = float(np.interp(np.log(map_periods), np.log(th["periods"]), th["h_predicted"]))
        if abs(predicted / bound - 1) > 0.01:
            left.axhline(predicted, color=color, ls=":", lw=1.2, zorder=1)
        for i, alpha in enumerate(alphas):
            d = maps[(maps["method"] == method) & (maps["alpha"] == alpha)].sort_values("n_grains")
            left.plot(
                d["n_grains"] * 10 ** jitter[i],
                d["h_max"],
                marker=alpha_markers[i % 5],
                color=color,
                ms=4.5,
                ls="none",
                mfc=color if i == 0 else "white",
                zorder=3,
            )
        right.plot(th["periods"], th["h_predicted"], color=color, lw=1.0, zorder=2)
        scan = table[(table["test"] == "run_length") & (table["method"] == method)].sort_values("periods")
        right.plot(
            scan["periods"], scan["h_max"], marker=styles[method][1], color=color, ms=4.5, ls="none", zorder=3
        )
    left.set_xscale("log")
    left.set_xlim(sizes[0] / 2.5, sizes[-1] * 2.5)
    left.set_yscale("log")
    left.set_ylim(0.06, 8.0)
    ticks = [0.1, 0.25, 0.5, 1, 2, 3, 5]
    left.set_yticks(ticks, [f"{t:g}" for t in ticks])
    left.minorticks_off()
    left.set_xlabel("number of grains N")
    left.set_ylabel(r"largest stable step  $\omega_{\max}\,\Delta t_{\max}$")
    left.set_title(
        f"measured: energy below x{maps['energy_growth'].iloc[0]:g} for {map_periods:g} periods", fontsize=8
    )
    alpha_handles = [
        Line2D(
            [],
            [],
            color="#555555",
            marker=alpha_markers[i % 5],
            ls="none",
            mfc="#555555" if i == 0 else "white",
            label=rf"$\alpha$ = {a:g}",
        )
        for i, a in enumerate(alphas)
    ]
    alpha_handles += [
        Line2D([], [], color="#555555", ls="--", lw=0.9, label="bound (stable_dt)"),
        Line2D([], [], color="#555555", ls=":", lw=1.2, label=f"detectable in {map_periods:g} periods"),
    ]
    left.legend(handles=alpha_handles, loc="lower left", fontsize=7, ncol=2)
    scan = table[table["test"] == "run_length"]
    right.set_xscale("log")
    right.set_xlim(3, 1e8)
    right.axvline(map_periods, color="#7b7d7d", ls=":", lw=1.0)
    right.text(map_periods * 1.15, 6.5, "map", fontsize=7, color="#7b7d7d")
    if task_periods:
        lo, hi = min(task_periods.values()), max(task_periods.values())
        right.axvspan(lo / 1.1, hi * 1.1, color="#f2f3f4", zorder=0)
        right.text(hi * 1.3, 6.5, "decay runs", fontsize=7, color="#7b7d7d")
    for method, text, x, y, va in run_length_notes(theory):
        right.text(x, y, text, color=styles[method][0], fontsize=7, ha="left", va=va)
    right.set_xlabel(r"length of the test run  [periods of $\omega_{\max}$]")
    if len(scan):
        alpha, n = scan["alpha"].iloc[0], int(scan["n_grains"].iloc[0])
        right.set_title(
            rf"one column: $\alpha$ = {alpha:g}, N = {n}; lines: from the step matrix", fontsize=8
        )
    for ax in (left, right):
        ax.grid(True, which="major", color="#eaeded", lw=0.6)
    handles = [
        Line2D([], [], color=styles[m][0], marker=styles[m][1], ms=4.5, lw=1.0, label=m) for m in methods
    ]
    fig.legend(handles=handles, loc="outside upper center", ncol=len(methods), fontsize=7.5)
    return fig


def run_length_notes(theory, at=3e5, settled=0.01):
    """Notes for the methods whose detectable limit falls below their bound in long runs:
    (method, text, x, y, va). The text says where the limit levels off (it changes by less
    than ``settled`` over the last two decades of ``theory``'s periods; placed above the
    curve) or that it keeps falling (placed below it)."""
    notes = []
    for method, th in theory.groupby("method", sort=False):
        th = th.sort_values("periods")
        periods, h = th["periods"].to_numpy(), th["h_predicted"].to_numpy()
        if not h[-1] < 0.99 * th["h_bound"].iloc[0]:
            continue
        before = np.interp(np.log(periods[-1] / 100), np.log(periods), h)
        curve = np.interp(np.log(at), np.log(periods), h)
        if abs(before / h[-1] - 1) < settled:
            notes.append((method, f"{method}: levels off at {h[-1]:.3g}", at, 1.15 * curve, "bottom"))
        else:
            text = f"{method}: still falling at\n{periods[-1]:.0e} periods: weakly\nunstable at every dt"
            notes.append((method, text, at / 3, curve / 1.5, "top"))
    return notes
