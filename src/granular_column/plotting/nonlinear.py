"""Figures of the nonlinear scene: Fig 9 (peak velocity against depth, the collapse on
n/n*), Fig 11 (what sensors record) and the work-precision chart on the Hertz column; Fig 10
(the validity map) is ``plotting.validity``'s."""

import inspect

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.lines import Line2D

from granular_column.measure import validity
from granular_column.measure.sensors import passage
from granular_column.models import theory
from granular_column.plotting.style import COLORS, figure, styled

# Fig 11's traces, one colour each (indices of COLORS), in increasing epsilon
TRACE_COLORS = [0, 2, 4, 1, 3, 5, 7]
# The stored record of a passage (measure.sensors.passage): rise times before and after the
# force maximum
PASSAGE = {k: inspect.signature(passage).parameters[k].default for k in ("before", "after")}


def _colors(epsilons):
    cmap = plt.get_cmap("viridis")
    norm = LogNorm(min(epsilons), max(epsilons))
    return {e: cmap(0.9 * norm(e)) for e in epsilons}, cmap, norm


def _guides(ax, x, y0, beta2, paper_beta2, labelled=True):
    """The decay laws y0 (x/x[0])^(-beta2): the long-wave theory's and, if given,
    Table I's (the paper's), each labelled with what it is (if ``labelled``)."""
    laws = [
        (beta2, COLORS[1], ":", r"long-wave theory: $\beta_2 = (\alpha+3)/(12\alpha)$ = " + f"{beta2:.3f}")
    ]
    if paper_beta2 is not None:
        table = rf"Table I: $\beta_2$ = {paper_beta2:.3f} (the linear run at $z \to \infty$)"
        laws.append((paper_beta2, COLORS[3], "-.", table))
    for exponent, color, ls, label in laws:
        label = r"$z^{-\beta_2}$, " + label if labelled else None
        ax.plot(x, y0 * (x / x[0]) ** -exponent, color=color, lw=1.2, ls=ls, label=label)


@styled
def peak_velocity(compared, linear, crossover, alpha, paper_beta2=None):
    """Fig 9. Left: v_max (units of V) against depth for every epsilon, the linear
    prediction, and the decay laws z^(-beta2) of the long-wave theory and (``paper_beta2``)
    of Table I, from below the linear run. Right: v_max / v_max(n*) against z / n*,
    n* = c eps^p from the fit of the decay-law depth at 10 %, for the epsilons with
    n* >= 10 grains, with the same laws."""
    epsilons = sorted(compared["epsilon"].unique())
    colors, cmap, norm = _colors(epsilons)
    fig, (left, right) = figure(ncols=2, figsize=(10.0, 4.6))
    for e in epsilons:
        d = compared[compared["epsilon"] == e]
        left.plot(d["z_v"], d["v_max"], color=colors[e], lw=1.0)
    left.plot(
        linear["z_v"],
        linear["v_max"],
        color="k",
        lw=1.6,
        ls="--",
        label=r"linear model (the same for every $\varepsilon$)",
    )
    beta2 = float(theory.beta2(alpha))
    z = np.geomspace(100, linear["z_v"].max(), 20)
    v0 = 0.8 * float(np.exp(np.interp(np.log(z[0]), np.log(linear["z_v"]), np.log(linear["v_max"]))))
    _guides(left, z, v0, beta2, paper_beta2)
    left.set(
        xscale="log",
        yscale="log",
        xlabel="depth of the velocity peak z",
        ylabel=r"peak velocity $v_{max}$ / V",
    )
    # one key for both panels: the right one draws the same laws
    handles, labels = left.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=3)
    fig.colorbar(
        plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=left, label=r"kick $\varepsilon = VT/\Delta_1$"
    )
    fit = crossover[(crossover["criterion"] == "decay") & (crossover["tolerance"] == 0.1)].iloc[0]
    p, c = float(fit["exponent"]), float(fit["prefactor"])
    shown = 0
    if np.isfinite(p):
        for e in epsilons:
            n_star = c * e**p
            d = compared[compared["epsilon"] == e]
            if n_star < 10 or n_star > 0.5 * d["z_v"].max():
                continue
            v_star = validity.linear_at(d, [n_star], "v")[0]
            right.plot(
                d["z_v"] / n_star,
                d["v_max"] / v_star,
                color=colors[e],
                lw=1.0,
                label=rf"$\varepsilon$ = {e:g}",
            )
            shown += 1
        _guides(right, np.geomspace(1, 100, 10), 0.8, beta2, paper_beta2, labelled=False)
        estimate = validity.crossover_exponent(alpha)
        right.set_title(
            rf"$n^*(\varepsilon) = {c:.3g}\,\varepsilon^{{{p:.2f}}}$: "
            + "Table I's decay law within 10 % below it\n"
            + rf"(fitted; the estimate $n^* \propto F_{{max}}/mg$ gives $\varepsilon^{{{estimate:.1f}}}$)",
            fontsize=9,
        )
    right.set(
        xscale="log", yscale="log", xlabel=r"$x = z / n^*(\varepsilon)$", ylabel=r"$v_{max} / v_{max}(n^*)$"
    )
    if shown:
        right.legend(loc="lower left", ncols=2 if shown > 8 else 1)
    else:
        right.text(0.5, 0.5, "no epsilon with n* inside the column", transform=right.transAxes, ha="center")
    return fig


@styled
def sensor_traces(traces, maxima, alpha, record_end="the record ends"):
    """Fig 11. What sensors in a few grains record as the pulse passes, one column per sensor
    depth n, one line per epsilon (``traces``: {epsilon: the table (t, n, force, v)}): the
    contact force beyond its static load over alpha epsilon m g (top; the linear model's
    force, the same for every epsilon as epsilon -> 0) and the velocity over V (bottom),
    against time; dots: the interpolated maxima (``maxima``, the sensor table). Each trace
    ends with a bar: its stored passage ends (PASSAGE's rise times after its force maximum),
    or, a cross, before that where ``record_end`` (the scene's reason, in words)."""
    epsilons = sorted(traces)
    colors = {e: COLORS[TRACE_COLORS[k % len(TRACE_COLORS)]] for k, e in enumerate(epsilons)}
    depths = sorted(maxima["n"].unique())
    fig, axes = figure(nrows=2, ncols=len(depths), figsize=(3.0 * len(depths) + 0.6, 5.8), sharey="row")
    cut = False
    for col, n in enumerate(depths):
        top, bottom = axes[0, col], axes[1, col]
        for e in epsilons:
            d = traces[e][traces[e]["n"] == n]
            peak = maxima[(maxima["epsilon"] == e) & (maxima["n"] == n)].iloc[0]
            scale = alpha * e
            early = _ends_early(d["t"].to_numpy(), float(peak["t_force"]))
            cut |= early
            for ax, y, t_max, y_max in (
                (top, d["force"] / scale, peak["t_force"], peak["force_max"] / scale),
                (bottom, d["v"], peak["t_v"], peak["v_max"]),
            ):
                ax.plot(d["t"], y, color=colors[e], lw=1.1)
                ax.plot(t_max, y_max, "o", color=colors[e], ms=3.5)
                ax.plot(d["t"].iloc[-1], y.iloc[-1], "x" if early else "|", color=colors[e], ms=6, mew=1.2)
        top.set_title(f"sensor at grain n = {n}")
        bottom.set_xlabel("time t / T")
        for ax in (top, bottom):
            ax.axhline(0.0, color="#aab7b8", lw=0.6, zorder=0)
    axes[0, 0].set_ylabel(r"force beyond static / $\alpha\varepsilon\, m g$")
    axes[1, 0].set_ylabel(r"velocity $v_n$ / V")
    fig.legend(
        [Line2D([], [], color=colors[e], lw=1.1) for e in epsilons],
        [rf"$\varepsilon$ = {e:g}" for e in epsilons],
        loc="outside upper center",
        ncols=len(epsilons),
    )
    marks = {"o": "maximum (the parabola through the largest sample and its neighbours)"}
    marks["|"] = (
        f"the trace ends {PASSAGE['after']:g} rise times (from 1 % of the maximum to it) after its force "
        "maximum: a sharper pulse ends sooner"
    )
    if cut:
        marks["x"] = f"the trace ends before that: {record_end}"
    handles = [
        Line2D([], [], color="k", ls="none", marker=m, ms=6 if m != "o" else 3.5, mew=1.2) for m in marks
    ]
    fig.legend(handles, list(marks.values()), loc="outside lower center", ncols=1)
    return fig


def _ends_early(t, t_force):
    """Whether a stored passage (``measure.sensors.passage``: PASSAGE's rise times around the
    force maximum) ends before its planned end: the record stopped first. The rise time is
    read from the passage's start, the planned end allowing two samples."""
    rise = (t_force - t[0]) / PASSAGE["before"]
    return bool(t[-1] < t_force + PASSAGE["after"] * rise - 2 * np.median(np.diff(t)))


@styled
def work_precision(table, target=1e-3):
    """Peak-velocity error (left) and field error (right) against wall time on the nonlinear
    task, one row per epsilon, with each Pareto front; the dashed line: the accuracy the
    1 % contour of Fig 10 needs (``target``); the dotted one: the reference's own error
    (estimated), below which no error can be measured."""
    epsilons = sorted(table["epsilon"].unique())
    methods = list(dict.fromkeys(table["method"]))
    fig, axes = figure(nrows=len(epsilons), ncols=2, figsize=(7.6, 2.8 * len(epsilons) + 0.8), squeeze=False)
    for row, e in zip(axes, epsilons, strict=True):
        sub = table[(table["epsilon"] == e) & (table["status"] == "ok")]
        for ax, (error, flag, label) in zip(
            row,
            [
                ("peak_err", "pareto_peak", "peak velocity error"),
                ("field_err", "pareto_field", "field error"),
            ],
            strict=True,
        ):
            floor = sub[f"reference_{error}"].iloc[0]
            ax.axhline(floor, color="#7f8c8d", ls=":", lw=1.2, label="reference error")
            front = sub[sub[flag].astype(bool)].sort_values("wall_s")
            ax.step(front["wall_s"], front[error], where="post", color="#aab7b8", lw=5, alpha=0.5)
            for i, m in enumerate(methods):
                d = sub[sub["method"] == m]
                ax.plot(
                    d["wall_s"],
                    d[error],
                    marker="osD^vX"[i % 6],
                    color=COLORS[i % len(COLORS)],
                    ms=4.5,
                    label=m,
                )
            if error == "peak_err":
                ax.axhline(target, color=COLORS[1], ls="--", lw=1.0)
            ax.set(xscale="log", yscale="log", ylabel=label)
            ax.set_title(f"ε = {e:g}, N = {int(sub['n_grains'].iloc[0])}", fontsize=9)
            ax.grid(True, color="#eaeded", lw=0.6)
    for ax in axes[-1]:
        ax.set_xlabel("wall time [s]")
    axes[0][0].legend(fontsize=7)
    return fig
