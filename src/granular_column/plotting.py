"""The house style and the paper's figures. Every function takes data, not files."""

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from granular_column import theory  # noqa: E402
from granular_column.io import atomic_write  # noqa: E402

STYLE = {
    "backend": "Agg",
    "font.family": "DejaVu Sans",
    "font.size": 9,
    "axes.labelsize": 10,
    "legend.fontsize": 8,
    "legend.frameon": False,
    "lines.linewidth": 1.2,
    "axes.grid": False,
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "figure.figsize": (6.0, 4.0),
    "svg.hashsalt": "granular-column",
    "pdf.fonttype": 42,
    "path.simplify": False,
}
COLORS = ["#1b4f72", "#c0392b", "#1e8449", "#7d3c98", "#b9770e", "#117a65", "#5d6d7e", "#a04000", "#2e4053"]

# Matplotlib otherwise stamps the version and the creation date into every file.
PNG_METADATA = {"Software": None}
PDF_METADATA = {"Creator": None, "Producer": None, "CreationDate": None}


def figure(**kwargs):
    """A new figure in the house style."""
    plt.rcParams.update(STYLE)
    plt.rcParams["axes.prop_cycle"] = matplotlib.cycler(color=COLORS)
    return plt.subplots(layout="constrained", **kwargs)


def save(fig, png_path):
    """Save ``fig`` as PNG and as PDF beside it, atomically and without volatile metadata.

    The PDF has no creation date, unless SOURCE_DATE_EPOCH is set: matplotlib then dates it
    from that variable, as reproducible builds expect.
    """
    png_path = Path(png_path)
    pdf_metadata = dict(PDF_METADATA)
    if "SOURCE_DATE_EPOCH" in os.environ:
        del pdf_metadata["CreationDate"]
    for path, fmt, metadata in (
        (png_path, "png", PNG_METADATA),
        (png_path.with_suffix(".pdf"), "pdf", pdf_metadata),
    ):
        with atomic_write(path) as handle:
            fig.savefig(handle, format=fmt, metadata=metadata)
    plt.close(fig)


def profiles(n, snapshots, ylabel, note=None):
    """Figs 1-2: one field against grain number at several times, ``snapshots`` {t: field}."""
    fig, ax = figure()
    for t, field in snapshots.items():
        ax.plot(n, field, label=f"t = {t:g}")
    ax.set_xlim(0, n[-1])
    ax.set_xlabel("n")
    ax.set_ylabel(ylabel)
    ax.legend(loc="upper right")
    if note:
        fig.text(0.5, 0.0, note, ha="center", va="bottom", fontsize=7, color="#555555", wrap=True)
        fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))
    return fig


def local_exponents(local, fit, label, z_min):
    """Figs 3-4: local exponents (paper's sign: negative) against z^(-1/3), and the line
    fitted for z >= z_min extended to the axis, where its intercept is the exponent."""
    fig, ax = figure()
    x = local["z"] ** (-1 / 3)
    deep = local["z"] >= z_min
    ax.plot(x[deep], -local["exponent"][deep], "+", ms=4, color=COLORS[0], label="local exponent (fitted)")
    ax.plot(
        x[~deep],
        -local["exponent"][~deep],
        "+",
        ms=4,
        color="#aab7b8",
        label=f"local exponent, z < {z_min:g}",
    )
    line_x = np.array([0.0, 0.25])
    ax.plot(line_x, -(fit["beta"] + fit["slope"] * line_x), "--", color=COLORS[1], label="extrapolated line")
    ax.plot([0], [-fit["beta"]], "o", color=COLORS[1], ms=5)
    ax.annotate(
        f"{label} = {fit['beta']:.3f}",
        (0, -fit["beta"]),
        xytext=(12, 0),
        textcoords="offset points",
        va="center",
        color=COLORS[1],
    )
    ax.set_xlim(0, 0.25)
    ax.set_xlabel(r"$z_{\max}^{-1/3}$")
    ax.set_ylabel(r"local exponent $\ln(A_2/A_1)/\ln(z_2/z_1)$")
    ax.legend(loc="lower right")
    return fig


def exponent_against_alpha(table, column, label, branches):
    """Figs 5-6: numerical exponents (crosses, with error bars), the paper's table and
    the analytic branches ``branches`` [(label, alpha range, function)]."""
    fig, ax = figure()
    alpha = np.linspace(1.05, 5.5, 400)
    for i, (name, (lo, hi), func) in enumerate(branches):
        inside = (alpha >= lo) & (alpha <= hi)
        ax.plot(alpha[inside], func(alpha[inside]), "--", color=COLORS[1 + i], label=name)
        ax.plot(alpha[~inside], func(alpha[~inside]), ":", color=COLORS[1 + i], lw=0.8)
    ax.errorbar(
        table["alpha"],
        table[column],
        yerr=table[f"{column}_err"],
        fmt="x",
        ms=6,
        color=COLORS[0],
        capsize=2,
        label="this pipeline",
    )
    paper = table.dropna(subset=[f"{column}_paper"]) if f"{column}_paper" in table else None
    if paper is not None and len(paper):
        ax.plot(
            paper["alpha"], paper[f"{column}_paper"], "o", mfc="none", color="#555555", label="paper, Table I"
        )
    ax.set_xlim(1, 5.5)
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(label)
    ax.legend(loc="lower right")
    return fig


def collapse(pulses):
    """Fig 7: rescaled pulses overlaid; ``pulses`` is a table with columns alpha, depth,
    x, displacement, velocity (already rescaled). Rows: alpha; columns: w and v."""
    alphas = sorted(pulses["alpha"].unique())
    fig, axes = figure(nrows=len(alphas), ncols=2, figsize=(7.0, 2.3 * len(alphas)), squeeze=False)
    for row, alpha in zip(axes, alphas, strict=True):
        sub = pulses[pulses["alpha"] == alpha]
        for i, (depth, pulse) in enumerate(sub.groupby("depth")):
            color = plt.cm.viridis(i / max(1, sub["depth"].nunique() - 1))
            row[0].plot(pulse["x"], pulse["displacement"], color=color, lw=0.8, label=f"{depth:g}")
            row[1].plot(pulse["x"], pulse["velocity"], color=color, lw=0.8)
        small = alpha <= 3
        row[0].set_ylabel(rf"$w\,z_0^{{{float(theory.beta1(alpha)):.3f}}}$")
        row[1].set_ylabel(rf"$w'\,z_0^{{{float(theory.beta2(alpha)):.3f}}}$")
        length = r"z_0^{1/3}" if small else rf"z_0^{{{(alpha - 1) / (2 * alpha):.3f}}}"
        for ax in row:
            ax.set_title(rf"$\alpha = {alpha:g}$", fontsize=9)
            ax.set_xlabel(rf"$(z - z_0)/{length}$")
            ax.set_xlim(pulses["x"].min(), pulses["x"].max())
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        title="front depth z0",
        ncol=len(labels),
        loc="outside upper center",
        fontsize=7,
        title_fontsize=7,
    )
    return fig


# --- studies --------------------------------------------------------------------------------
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


def _log_ticks(ax, axis="y", step=2):
    """Decade ticks every ``step`` decades, labelled 1e-n."""
    lo, hi = ax.get_ylim() if axis == "y" else ax.get_xlim()
    exps = np.arange(np.ceil(np.log10(lo)), np.floor(np.log10(hi)) + 1)
    exps = exps[(exps % step) == 0]
    ticks = 10.0**exps
    labels = [f"$10^{{{int(e)}}}$" for e in exps]
    (ax.set_yticks if axis == "y" else ax.set_xticks)(ticks, labels)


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
            _log_ticks(ax, "y", 2)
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
    for method, text, y in (
        ("gear5 3/16", "3/16: levels off at 0.313", 0.37),
        ("gear5 3/20", "3/20: weakly unstable\nat every dt", 0.15),
    ):
        if method in styles:
            right.text(3e5, y, text, color=styles[method][0], fontsize=7, ha="left", va="bottom")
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
