"""Fig 10: the validity map of the conservative Hertz column, every region labelled on the
plot (the contact losses have a figure of their own)."""

import numpy as np
from matplotlib.text import Annotation

from granular_column.plotting.style import COLORS, figure, styled

# The decay law is checked from this depth on (measure.validity.compare_with_linear)
DECAY_FROM = 100.0
# The shades of the linear model's error from the kick: within the first tolerance, between
# the two, beyond the last
SHADES = ("#d5f5e3", "#fcf3cf", "#f5b7b1")
NOT_MEASURED = "#e5e7e9"
# The decay-law lines, one per tolerance (the tightest dash-dotted)
DECAY_STYLES = ("-.", "--", ":")
LABEL = {"fontsize": 7.5, "ha": "center", "va": "center", "zorder": 5}
# The words of the regions and lines that are not shades
NOT_MEASURED_TEXT = "\n".join(
    [
        "not measured:",
        "above the peak's",
        "depth at the first",
        "output, t = {t:g}",
        "(the deeper the",
        "stronger the kick)",
    ]
)
DECAY_FROM_TEXT = "\n".join(
    [
        "Table I's decay law checked",
        "from depth {depth:g} on (a line runs",
        "down it where the law",
        "holds from there on)",
    ]
)
NOT_IN_COLUMN = "▸ at the right edge: Table I's decay law does not hold within that tolerance in the column"


def kick_error(compared, z):
    """The error of the linear model from the kick, abs(v_max / v_lin - 1), of every epsilon
    (rows, increasing) on the depths ``z`` (columns), interpolated in log-log along each
    track; NaN above a track's first peak (its first output). Returns (epsilons, error,
    first), ``first`` each track's first depth."""
    epsilons = np.array(sorted(compared["epsilon"].unique()))
    error = np.full((len(epsilons), len(z)), np.nan)
    first = np.empty(len(epsilons))
    for i, e in enumerate(epsilons):
        d = compared[compared["epsilon"] == e].dropna(subset=["error"]).sort_values("z_v")
        first[i] = d["z_v"].iloc[0]
        inside = (z >= first[i]) & (z <= d["z_v"].iloc[-1])
        log_error = np.interp(np.log(z), np.log(d["z_v"]), np.log(np.maximum(d["error"], 1e-12)))
        error[i, inside] = np.exp(log_error[inside])
    return epsilons, error, first


def unmeasured_edge(z, first):
    """The depth of the grid ``z`` to which a contour plot of :func:`kick_error` leaves each
    band between neighbouring epsilons blank: a cell is drawn only if all four corners lie
    at or below both tracks' first peaks. One depth per band."""
    k = np.searchsorted(z, first)
    return z[np.minimum(np.maximum(k[:-1], k[1:]), len(z) - 1)]


@styled
def validity_map(compared, validity, tolerances, velocity_unit, beads="beads"):
    """Fig 10. The kick's epsilon against depth for the conservative column: where the linear
    model started from the kick predicts the peak velocity within each of ``tolerances``
    (shades), the depth below which Table I's decay law holds within each tolerance (lines;
    at the right edge where it does not within the column), the contacts that open
    (hatched), and the depths above each track's first peak (grey, not measured). Every
    region is labelled on the plot. Right axis: the impact speed V = epsilon * velocity_unit
    of the ``beads`` (its label)."""
    validity = validity.sort_values("epsilon")
    z_lo = float(compared.groupby("epsilon")["z_v"].min().min())
    z_hi = float(validity["deepest"].min())
    z = np.geomspace(z_lo, z_hi, 200)
    epsilons, error, first = kick_error(compared, z)
    fig, ax = figure(figsize=(7.0, 5.4))
    ax.set(xscale="log", yscale="log", xlim=(1.0, z_hi), ylim=(epsilons[0], epsilons[-1]))
    # not measured: above each track's first peak, as far as the shades leave it blank
    edge = unmeasured_edge(z, first)
    bands = np.repeat(epsilons, 2)[1:-1]
    ax.fill_betweenx(bands, 1.0, np.repeat(edge, 2), color=NOT_MEASURED, lw=0, zorder=0)
    _text(ax, np.sqrt(z_lo), _up(ax, 0.25), NOT_MEASURED_TEXT.format(t=float(compared["t"].min())))
    levels = [1e-12, *tolerances, 1e6]
    ax.contourf(z, epsilons, error, levels=levels, colors=SHADES[: len(levels) - 1], zorder=1)
    ax.contour(z, epsilons, error, levels=list(tolerances), colors="k", linewidths=1.0, zorder=2)
    _label_shades(ax, z, epsilons, error, tolerances, validity, edge)
    _opening(ax, validity)
    ax.axvline(DECAY_FROM, color="#7b7d7d", lw=0.8, ls=":", zorder=2)
    text = DECAY_FROM_TEXT.format(depth=DECAY_FROM)
    ax.text(DECAY_FROM * 1.08, epsilons[0] * 1.4, text, fontsize=6.5, color="#626567", va="bottom")
    for tol, ls in zip(tolerances, DECAY_STYLES, strict=False):
        _decay_line(ax, validity, tol, ls, z_hi)
    fig.suptitle("Where does the linear model describe the Hertz column?", fontsize=10)
    if not np.isfinite(validity[[f"decay_depth_{t:g}" for t in tolerances]].to_numpy(dtype=float)).all():
        ax.set_title(NOT_IN_COLUMN, fontsize=7.5, color=COLORS[0])
    ax.set_xlabel("depth n (grains from the top)")
    ax.set_ylabel(r"kick $\varepsilon = VT/\Delta_1$")
    speed = ax.secondary_yaxis("right", functions=(lambda e: e * velocity_unit, lambda v: v / velocity_unit))
    speed.set_ylabel(f"impact speed [m/s], {beads}")
    return fig


def _text(ax, x, y, text, **kwargs):
    """A label centred on (x, y), data coordinates."""
    return ax.text(x, y, text, **{**LABEL, **kwargs})


def _up(ax, fraction):
    """The epsilon ``fraction`` of the way up the axis (in log)."""
    lo, hi = np.log(ax.get_ylim())
    return np.exp(lo + fraction * (hi - lo))


def _label_shades(ax, z, epsilons, error, tolerances, validity, edge):
    """Each shade's words. The first shades' deep in the column (at the depth half way, in
    log, between the decay law's check and the bottom), near the middle of the epsilons they
    cover there; the last's near the top, half way between the unmeasured depths and the
    depth of the loosest decay law."""
    names = [f"linear model within {100 * tolerances[0]:g} % of the\nHertz run, from the kick on"]
    pairs = zip(tolerances[:-1], tolerances[1:], strict=True)
    names += [f"linear model from the kick within {100 * a:g}–{100 * b:g} %" for a, b in pairs]
    bounds = [0.0, *tolerances]
    column = min(np.searchsorted(z, np.sqrt(z[-1] * DECAY_FROM)), len(z) - 1)
    for k, name in enumerate(names):
        inside = (error[:, column] >= bounds[k]) & (error[:, column] < bounds[k + 1])
        if inside.any():
            # the first shade's a little above its middle, clear of the decay law's note
            lo, hi = epsilons[inside].min(), epsilons[inside].max()
            eps = lo**0.4 * hi**0.6 if k == 0 else np.sqrt(lo * hi)
            _text(ax, z[column], eps, name)
    if not (error[-1] >= tolerances[-1]).any():
        return
    eps = epsilons[-1] / 2.2
    depth = validity[f"decay_depth_{tolerances[-1]:g}"].to_numpy(dtype=float)
    log_eps = np.log(validity["epsilon"].to_numpy(dtype=float))
    right = np.exp(np.interp(np.log(eps), log_eps, np.log(np.minimum(depth, z[-1]))))
    left = np.interp(np.log(eps), np.log(epsilons[:-1]), edge)
    text = f"linear model from the kick\noff by more than {100 * tolerances[-1]:g} %"
    _text(ax, np.sqrt(left * right), eps, text)


def _opening(ax, validity):
    """The contacts that open: each epsilon's band (half way to its neighbours in log
    epsilon), hatched from the top down to the deepest contact that opened; labelled."""
    opening = validity["opening_depth"].to_numpy(dtype=float)
    eps = validity["epsilon"].to_numpy(dtype=float)
    log_eps = np.log(eps)
    edges = np.exp(np.concatenate([[log_eps[0]], 0.5 * (log_eps[1:] + log_eps[:-1]), [log_eps[-1]]]))
    for depth, lo, hi in zip(opening, edges[:-1], edges[1:], strict=True):
        if depth > 0:
            hatch = {"facecolor": "none", "hatch": "////", "edgecolor": COLORS[1], "lw": 0.0, "zorder": 3}
            ax.fill_between([1.0, depth + 0.5], lo, hi, **hatch)
    opened = opening > 0
    if opened.any():
        y = np.sqrt(eps[opened].min() * eps[opened].max())
        ax.text(
            1.15,
            y,
            "contacts open\n(to the deepest\nthat opened)",
            fontsize=7,
            va="center",
            zorder=6,
            bbox={"boxstyle": "square,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85},
        )


def _decay_line(ax, validity, tol, ls, z_hi):
    """The depth below which Table I's decay law holds within ``tol``, against epsilon: a
    line, with dots where it lies deeper than the depth the law is checked from (and at the
    largest epsilon of each run where it holds from there on); a triangle at the right edge
    where it does not hold within the column. Labelled along the line, half way along it
    (in log-log), below it."""
    depth = validity[f"decay_depth_{tol:g}"].to_numpy(dtype=float)
    eps = validity["epsilon"].to_numpy(dtype=float)
    finite = np.isfinite(depth)
    line = np.where(finite, depth, np.nan)
    dots = finite & ((depth > DECAY_FROM) | (np.append(depth[1:], np.inf) > DECAY_FROM))
    color = COLORS[0]
    ax.plot(line, eps, ls, color=color, lw=1.2, zorder=4)
    ax.plot(depth[dots], eps[dots], "o", color=color, ms=3, zorder=4)
    beyond = ~finite
    ax.plot(np.full(beyond.sum(), z_hi), eps[beyond], ">", color=color, ms=5, clip_on=False, zorder=4)
    runs = np.flatnonzero(np.diff(np.concatenate([[0], beyond.astype(int), [0]])))
    for lo, hi in zip(runs[::2], runs[1::2], strict=True):
        if hi < len(eps):  # a run that ends at the top is the line label's
            middle = np.sqrt(eps[lo] * eps[hi - 1])
            text = f"{100 * tol:g} %: not\nin the column"
            _text(ax, z_hi / 1.25, middle, text, color=color, fontsize=6.5, ha="right")
    # the label: on the stretch half way along the line's parts off depth DECAY_FROM (log-log)
    x, y = np.log(np.where(finite, depth, 1.0)), np.log(eps)
    parts = finite[:-1] & finite[1:] & (np.maximum(depth[:-1], depth[1:]) > DECAY_FROM)
    if not parts.any():
        return
    length = np.where(parts, np.hypot(np.diff(x), np.diff(y)), 0.0)
    along = np.cumsum(length)
    i = int(np.searchsorted(along, 0.5 * along[-1]))
    text = f"Table I's decay law within {100 * tol:g} %\nbelow this depth"
    ends = [(depth[i], eps[i]), (depth[i + 1], eps[i + 1])]
    ax.add_artist(AlongLine(text, *ends, offset=-4.0, fontsize=6.5, color=color, zorder=5))


class AlongLine(Annotation):
    """A label along the segment from ``p0`` to ``p1`` (data coordinates) at its middle on
    the screen, ``offset`` points to its left (> 0) or right (< 0): its angle is taken from
    the axes' transform when drawn, after the layout."""

    def __init__(self, text, p0, p1, offset=4.0, **kwargs):
        self._ends, self._offset = (p0, p1), offset
        kwargs.update(ha="center", va="bottom" if offset > 0 else "top", rotation_mode="anchor")
        super().__init__(text, p0, xytext=(0.0, 0.0), textcoords="offset points", **kwargs)

    def draw(self, renderer):
        (x0, y0), (x1, y1) = self.axes.transData.transform(self._ends)
        self.xy = self.axes.transData.inverted().transform((0.5 * (x0 + x1), 0.5 * (y0 + y1)))
        angle = np.arctan2(y1 - y0, x1 - x0)
        self.set_rotation(np.degrees(angle))
        self.xyann = (-self._offset * np.sin(angle), self._offset * np.cos(angle))
        super().draw(renderer)
