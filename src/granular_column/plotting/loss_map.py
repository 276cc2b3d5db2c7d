"""The loss map: the (epsilon, tau) plane with contours of the loss depth, Table I's
decay-law depths on the epsilon axis above it, and each material's beads as their line."""

import numpy as np
from matplotlib.patches import Patch

from granular_column.plotting.style import COLORS, figure

LEVELS = np.arange(0, 7)  # log10 of the contours: loss depth 1, 10, ..., 10^6 grains
CMAP = "viridis"
DECAY_FROM = 100.0  # the conservative table checks Table I's law from this depth on (measure.validity)


def map_grid(table, tolerance):
    """(epsilons, taus, depth[tau, epsilon]) of the loss map ``table`` at ``tolerance``."""
    cells = table[np.isclose(table["tolerance"], tolerance)]
    grid = cells.pivot(index="tau", columns="epsilon", values="loss_depth").sort_index().sort_index(axis=1)
    return grid.columns.to_numpy(float), grid.index.to_numpy(float), grid.to_numpy(float)


def _decay_panel(ax, validity, decay_tolerances):
    """Table I's decay-law depths against log10 epsilon; beyond the column: a marker at its end."""
    x = np.log10(validity["epsilon"].to_numpy(float))
    deepest = float(validity["deepest"].min())
    for tol, style in zip(decay_tolerances, ["-", "--", ":"], strict=False):
        depth = validity[f"decay_depth_{tol:g}"].to_numpy(float)
        label = f"Table I's decay law within {100 * tol:g} % below this depth"
        ax.plot(
            x,
            np.where(np.isfinite(depth), depth, np.nan),
            style,
            color=COLORS[0],
            marker="o",
            ms=3,
            label=label,
        )
        beyond = ~np.isfinite(depth)
        ax.plot(x[beyond], np.full(beyond.sum(), deepest), "^", color=COLORS[1], ms=5)
    ax.set_yscale("log")
    ax.set_ylim(30, 3 * deepest)
    ax.set_ylabel("depth (grains)")
    ax.axhline(deepest, color="0.6", lw=0.6, ls=":")
    ax.text(
        x[0],
        deepest,
        f" end of the column ({deepest:.0f}); ▲ not within it",
        va="bottom",
        fontsize=7,
        color="0.3",
    )
    ax.text(x[0], DECAY_FROM, f" checked from depth {DECAY_FROM:g} on", va="top", fontsize=7, color="0.3")
    ax.set_title("without losses: below which depth Table I's law holds", fontsize=9)
    ax.legend(loc="center left", fontsize=7.5)


def loss_map_figure(table, validity, materials, tolerance, decay_tolerances):
    """The figure: ``table`` the loss map (``scenes.loss_map.MAP_COLUMNS``), ``validity`` the
    conservative column's table (``measure.validity.validity_table``: decay_depth_<tol> per
    epsilon), ``materials`` a list of (label, tau, epsilons): each material's beads at the
    impact speeds, drawn as their line at their tau."""
    fig, (top, ax) = figure(nrows=2, figsize=(7.0, 7.4), sharex=True, gridspec_kw={"height_ratios": [1, 2.4]})
    _decay_panel(top, validity, decay_tolerances)
    epsilons, taus, depth = map_grid(table, tolerance)
    x, y = np.log10(epsilons), np.log10(taus)
    # log10 of the depth; "from the top" (0) below the lowest level, beyond the column masked
    z = np.log10(np.where(depth > 0, depth, 0.5))
    z = np.ma.masked_invalid(np.where(np.isinf(depth), np.nan, z))
    fill = ax.contourf(x, y, z, levels=LEVELS, cmap=CMAP, extend="both")
    lines = ax.contour(x, y, z, levels=LEVELS[1:], colors="white", linewidths=0.8)
    ax.clabel(lines, fmt=lambda v: f"{10**v:.0f}", fontsize=7, inline_spacing=2)
    handles = []
    for mask, hatch, label in (
        (np.isinf(depth), "xxx", "losses within the tolerance to the end of the column"),
        (depth == 0, "...", "losses above the tolerance from the top grain on"),
    ):
        if mask.any():
            ax.contourf(x, y, mask.astype(float), levels=[0.5, 1.5], colors="none", hatches=[hatch])
            handles.append(Patch(facecolor="white", edgecolor="0.3", hatch=hatch, label=label))
    colorbar = fig.colorbar(fill, ax=ax, ticks=LEVELS, pad=0.02)
    colorbar.ax.set_yticklabels([f"$10^{{{v}}}$" for v in LEVELS])
    colorbar.set_label(
        f"loss depth (grains): beyond it the losses change the peak velocity by > {100 * tolerance:g} %"
    )
    for i, (label, tau, eps) in enumerate(materials):
        lx = np.log10(np.asarray(eps, dtype=float))
        ax.plot(lx, np.full(lx.shape, np.log10(tau)), "-", color="white", lw=3.2, zorder=4)
        ax.plot(
            lx,
            np.full(lx.shape, np.log10(tau)),
            "-o",
            color=COLORS[(i + 1) % len(COLORS)],
            ms=3.5,
            zorder=5,
            label=label,
        )
    ax.set_xlabel("kick ε = VT/Δ₁")
    ax.set_ylabel("damping τ = A/T (Kuwabara–Kono)")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(y[0], y[-1])
    for axis, values in ((ax.set_xticks, x), (ax.set_yticks, y)):
        ticks = np.arange(np.ceil(values[0]), np.floor(values[-1]) + 1)
        axis(ticks, [f"$10^{{{int(t)}}}$" for t in ticks])
    fig.legend(
        handles=[*ax.get_legend_handles_labels()[0], *handles],
        title="10 mm beads at the table's impact speeds (dots), their e:",
        title_fontsize=7.5,
        loc="outside lower center",
        fontsize=7.5,
    )
    return fig
