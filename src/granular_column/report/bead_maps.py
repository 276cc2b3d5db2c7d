"""The committed maps a bead's answer reads, and their interpolation with its uncertainty.

* the loss map in (epsilon, tau) (``results/nonlinear/loss_map.csv``,
  :mod:`granular_column.scenes.loss_map`): the depth beyond which the losses change the peak
  velocity by more than a tolerance (inf: beyond the column's ``deepest``; 0: from the top);
* the conservative column's validity in epsilon (``results/nonlinear_deep/validity.csv``,
  10^6 grains; ``results/nonlinear/validity.csv``, 10^4): ``decay_depth_<tol>``, the depth
  below which Table I's decay law holds within tol (at least DECAY_FROM, the shallowest depth
  it is checked at; inf: never within the column, ``decay_error_tail`` by how much it misses
  over the deepest decade).

:func:`read_table` reads a CSV as columns of numpy arrays, without pandas (DataFrames are
accepted as well). :func:`loss_at` and :func:`decay_at` return a :class:`Depth`. On a point of
a map (within ON_GRID) it is that run's own value, uncertainty 0. Between points:

* the loss depth is bilinear in (ln epsilon, ln tau) of ln depth over the cells around the
  point. A corner at inf or 0 is never extrapolated: the same interpolation of each corner's
  lowest and highest possible depth (inf: its ``deepest`` .. inf; 0: 0 .. LOSS_FROM) gives the
  bound the map can state, "> N" or "< N". Its uncertainty adds in quadrature the
  interpolation's along each axis (INTERP_SAFETY times its curvature) and the map's resolution
  (:func:`resolution`) at each corner, carried with the interpolation weights, and at the point;
* the decay law's depths are linear in (ln epsilon, ln depth) between the two neighbouring
  runs (as :func:`granular_column.report.impact_speeds.depth_at`; "> deepest" if a neighbour
  never holds within its column), their uncertainty the interpolation's in quadrature with
  the depth's jitter between the map's epsilons (:func:`decay_resolution`), reaching down to
  DECAY_FROM where a neighbour holds from there.

The constants were set against direct runs between the maps' points (docs/beads.md).
"""

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from granular_column.errors import ConfigError

# the contact-loss law the committed loss map is of
MAP_LAW = "kuwabara_kono"
# the tolerances of the decay law's depths in the validity maps
DECAY_TOLERANCES = (0.01, 0.1)
# Kept here, not imported: their homes import pandas, which the map path does not load
# (tests/test_bead.py asserts each equals its home's value).
# the shallowest depth the decay law is checked at (measure.validity.validity_table's decay_from)
DECAY_FROM = 100.0
# the depth the losses are compared from (measure.losses.LOSS_FROM): a cell at 0 lies above it
LOSS_FROM = 1.0
# a grid point within this relative distance of epsilon or tau is that point
# (report.impact_speeds.ON_GRID: a run at a speed's epsilon, to 6 significant digits)
ON_GRID = 1e-5
# the interpolation's error: this many times the largest |quadratic - linear| (_curvature_term)
INTERP_SAFETY = 3.0
# the resolution of a loss depth, grains: max(1, RESOLUTION_GRAINS / tolerance)
RESOLUTION_GRAINS = 0.03
# the jitter of the decay law's depth from one epsilon to the next, relative, at each tolerance
# (docs/beads.md: direct runs between the 10^6 map's epsilons)
DECAY_RESOLUTION = {0.01: 0.06, 0.1: 0.4}

# the files of the maps under the results folder
MAP_FILES = {
    "loss_map": ("nonlinear", "loss_map.csv"),
    "validity": ("nonlinear_deep", "validity.csv"),
    "shallow_validity": ("nonlinear", "validity.csv"),
}


def read_table(path):
    """A CSV of numbers as {column: float array} (``inf`` read as inf), without pandas."""
    path = Path(path)
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    if len(rows) < 2:
        raise ConfigError(f"{path}: no rows")
    head, body = rows[0], rows[1:]
    table = {}
    for i, name in enumerate(head):
        try:
            table[name] = np.array([float(row[i]) if row[i] != "" else np.nan for row in body])
        except ValueError:
            table[name] = np.array([row[i] for row in body], dtype=object)
    return table


def load_maps(results_dir="results"):
    """The maps under ``results_dir``: {"loss_map", "validity" (10^6 grains), "shallow_validity"
    (10^4)}, each {column: array} (:func:`read_table`); a missing file is None."""
    root = Path(results_dir)
    maps = {}
    for key, parts in MAP_FILES.items():
        path = root.joinpath(*parts)
        maps[key] = read_table(path) if path.exists() else None
    return maps


def _column(table, name):
    return np.asarray(table[name], dtype=float)


# --- interpolation ------------------------------------------------------------------------


def _weights(grid, x):
    """[(index, weight)] of ``x`` on the increasing ``grid``, linear in ln: one node within
    ON_GRID of a grid point, else the two around it; None outside the grid."""
    grid = np.asarray(grid, dtype=float)
    near = np.flatnonzero(np.isclose(grid, x, rtol=ON_GRID, atol=0.0))
    if near.size:
        return [(int(near[0]), 1.0)]
    if not grid[0] < x < grid[-1]:
        return None
    i = int(np.searchsorted(grid, x)) - 1
    w = (math.log(x) - math.log(grid[i])) / (math.log(grid[i + 1]) - math.log(grid[i]))
    return [(i, 1.0 - w), (i + 1, w)]


def _curvature_term(lx, ly, i, x):
    """How far the linear interpolation between nodes i and i + 1 may lie from the function at
    ``x``, in the logs ``lx`` (nodes) and ``ly`` (values; NaN where not usable): INTERP_SAFETY
    times the largest |quadratic - linear| of the 3-point Lagrange interpolations through the
    bracket and the next node on either side; with neither, the bracket's spread |ly1 - ly0|
    times w (1 - w) (w the point's weight on node i + 1)."""
    x0, x1 = lx[i], lx[i + 1]
    d01 = (ly[i + 1] - ly[i]) / (x1 - x0)
    terms = []
    for k in (i - 1, i + 2):
        if 0 <= k < len(lx) and np.isfinite(ly[k]):
            xk = lx[k]
            if k > i:
                second = ((ly[k] - ly[i + 1]) / (xk - x1) - d01) / (xk - x0)
            else:
                second = (d01 - (ly[i] - ly[k]) / (x0 - xk)) / (x1 - xk)
            terms.append(abs(second * (x - x0) * (x - x1)))
    if terms:
        return INTERP_SAFETY * max(terms)
    w = (x - x0) / (x1 - x0)
    return abs(ly[i + 1] - ly[i]) * w * (1 - w)


@dataclass(frozen=True)
class Depth:
    """A depth (grains) read from a map: ``kind`` "value" (``value`` ± ``uncertainty``),
    "beyond" (> ``low``: beyond what the column reached), "above" (< ``high``: shallower),
    "from the top" (at every depth compared), "unknown" (the map cannot say), "outside" (the
    point lies outside the map). ``low`` .. ``high``: what is known (the value ± its
    uncertainty for a value); ``deepest``: the deepest depth compared around it; ``miss``:
    for a decay law that never holds, by how much it misses over the deepest decade."""

    kind: str
    value: float = np.nan
    uncertainty: float = np.nan
    low: float = np.nan
    high: float = np.nan
    deepest: float = np.nan
    miss: float = np.nan

    def text(self, diameter=None):
        """In words: "13 ± 1.5 (0.13 m)", "> 9000", "from the top"..., with the depth in
        metres below the top for a bead ``diameter`` (m)."""

        def metres(depth):
            return "" if diameter is None or not np.isfinite(depth) else f" ({length_text(depth * diameter)})"

        if self.kind == "value":
            unc = f" ± {_spread(self.uncertainty)}" if self.uncertainty > 0 else ""
            return f"{grains_text(self.value)}{unc}{metres(self.value)}"
        if self.kind == "beyond":
            miss = f", off by up to {100 * self.miss:.1f} %" if np.isfinite(self.miss) else ""
            return f"> {grains_text(self.low)}{metres(self.low)}{miss}"
        if self.kind == "above":
            return f"< {grains_text(self.high)}{metres(self.high)}"
        if self.kind == "from the top":
            return "from the top"
        if self.kind == "outside":
            return "outside the map"
        return f"unknown (between from the top and > {grains_text(self.deepest)})"


def grains_text(depth):
    """A depth in grains for the text: 3 significant digits below 100, whole grains above."""
    if not np.isfinite(depth):
        return "inf"
    return f"{depth:.0f}" if depth >= 100 else f"{depth:.3g}"


def length_text(metres):
    """A length for the text: mm below a metre, m below a km, km above (3 significant digits)."""
    mm = float(f"{1e3 * metres:.3g}")
    if mm < 1000:
        return f"{mm:g} mm"
    return f"{float(f'{metres:.3g}'):g} m" if metres < 999.5 else f"{float(f'{metres / 1e3:.3g}'):g} km"


def _spread(uncertainty):
    """An uncertainty for the text: 2 significant digits below 10, whole grains above."""
    return f"{uncertainty:.0f}" if uncertainty >= 10 else f"{uncertainty:.2g}"


def resolution(tolerance):
    """The jitter of a loss depth at ``tolerance``, grains: a loss depth is the last crossing of
    the tolerance by the peak velocity's change, which the peak read from three grains makes
    jump as the pulse passes from grain to grain."""
    return max(1.0, RESOLUTION_GRAINS / float(tolerance))


def loss_grid(loss_map, tolerance):
    """(epsilons, taus, depth, deepest): the cells of ``loss_map`` at ``tolerance`` on the
    grid of its epsilons and taus (NaN where a cell is missing)."""
    tol = _column(loss_map, "tolerance")
    at = np.isclose(tol, tolerance, rtol=1e-9, atol=0.0)
    if not at.any():
        raise ConfigError(
            f"tolerance={tolerance!r} is not a tolerance of the loss map: allowed {sorted(set(tol.tolist()))}"
        )
    eps, tau = _column(loss_map, "epsilon")[at], _column(loss_map, "tau")[at]
    epsilons, taus = np.unique(eps), np.unique(tau)
    depth = np.full((len(epsilons), len(taus)), np.nan)
    deepest = np.full_like(depth, np.nan)
    i, j = np.searchsorted(epsilons, eps), np.searchsorted(taus, tau)
    depth[i, j] = _column(loss_map, "loss_depth")[at]
    deepest[i, j] = _column(loss_map, "deepest")[at]
    return epsilons, taus, depth, deepest


def loss_at(loss_map, epsilon, tau, tolerance):
    """The loss depth at (``epsilon``, ``tau``) and ``tolerance`` from the loss map, a
    :class:`Depth` (module docstring: bilinear in the logs, bounds where a corner is inf or 0,
    the uncertainty); kind "outside" outside the map."""
    epsilons, taus, depth, deepest = loss_grid(loss_map, tolerance)
    we, wt = _weights(epsilons, epsilon), _weights(taus, tau)
    if we is None or wt is None:
        return Depth("outside")
    corners = [(i, j, a * b) for i, a in we for j, b in wt]
    cells = np.array([depth[i, j] for i, j, _ in corners])
    reach = np.array([deepest[i, j] for i, j, _ in corners])
    weights = np.array([w for _, _, w in corners])
    nearest = float(np.nanmax(reach)) if np.isfinite(reach).any() else np.nan
    if np.isnan(cells).any():
        return Depth("unknown", deepest=nearest)
    if len(cells) == 1:  # a cell of the map: its own run's answer
        return direct_depth(float(cells[0]), float(reach[0]))
    low = np.where(np.isinf(cells), reach, cells)
    high = np.where(cells == 0, LOSS_FROM, cells)
    with np.errstate(divide="ignore"):
        log_low = float(np.sum(weights * np.log(low)))
        log_high = float(np.sum(weights * np.log(high)))
    if np.all(np.isfinite(cells) & (cells > 0)):
        value = math.exp(log_low)
        unc = _loss_uncertainty(epsilons, taus, depth, epsilon, tau, we, wt, value, cells, weights, tolerance)
        return Depth("value", value, unc, value - unc, value + unc, deepest=nearest)
    if np.all(cells == 0):
        return Depth("from the top", 0.0, low=0.0, high=LOSS_FROM, deepest=nearest)
    lo, hi = math.exp(log_low), math.exp(log_high)
    if np.isfinite(log_low) and not np.isfinite(log_high):
        return Depth("beyond", low=lo, high=np.inf, deepest=nearest)
    if np.isfinite(log_high) and not np.isfinite(log_low):
        return Depth("above", low=0.0, high=hi, deepest=nearest)
    return Depth("unknown", deepest=nearest)


def _loss_uncertainty(epsilons, taus, depth, epsilon, tau, we, wt, value, cells, weights, tolerance):
    """± grains of a bilinear loss depth ``value`` (module docstring)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        logs = np.where(np.isfinite(depth) & (depth > 0), np.log(depth), np.nan)
    terms = []
    if len(we) == 2:  # along epsilon, at each tau node of the point
        lx = np.log(epsilons)
        i = we[0][0]
        terms.append(sum(b * _curvature_term(lx, logs[:, j], i, math.log(epsilon)) for j, b in wt))
    if len(wt) == 2:  # along tau, at each epsilon node
        lx = np.log(taus)
        j = wt[0][0]
        terms.append(sum(a * _curvature_term(lx, logs[i, :], j, math.log(tau)) for i, a in we))
    interp = value * math.sqrt(sum(t * t for t in terms))
    grain = resolution(tolerance)
    corners = value * grain * math.sqrt(float(np.sum((weights / cells) ** 2)))
    return math.sqrt(interp**2 + corners**2 + grain**2)


def decay_resolution(tolerance):
    """The decay law's depth's jitter between the map's epsilons, relative (module docstring):
    DECAY_RESOLUTION at the nearest tolerance measured."""
    known = np.array(sorted(DECAY_RESOLUTION))
    return DECAY_RESOLUTION[float(known[np.argmin(np.abs(np.log(known / tolerance)))])]


def decay_at(validity, epsilon, tolerance):
    """The depth below which Table I's decay law holds within ``tolerance``, at ``epsilon``,
    from a validity map: a :class:`Depth` ("value": on a run's epsilon its own value, between
    two, linear in the logs, its uncertainty the interpolation's along epsilon in quadrature
    with the jitter :func:`decay_resolution`, reaching down to DECAY_FROM where a neighbour holds
    from there; "beyond" the column's deepest where a neighbour never holds within it, ``miss``
    the neighbours' largest decay_error_tail; "outside" outside the map)."""
    eps = _column(validity, "epsilon")
    order = np.argsort(eps)
    eps = eps[order]
    depth = _column(validity, f"decay_depth_{tolerance:g}")[order]
    deepest = _column(validity, "deepest")[order]
    tail = (
        _column(validity, "decay_error_tail")[order]
        if "decay_error_tail" in validity
        else np.full_like(eps, np.nan)
    )
    we = _weights(eps, epsilon)
    if we is None:
        return Depth("outside")
    nodes = [i for i, _ in we]
    reach = float(np.min(deepest[nodes]))
    never = [i for i in nodes if not np.isfinite(depth[i]) or depth[i] >= deepest[i]]
    if never:
        miss = float(np.nanmax(tail[never])) if np.isfinite(tail[never]).any() else np.nan
        return Depth("beyond", low=reach, high=np.inf, deepest=reach, miss=miss)
    d = np.maximum(depth, DECAY_FROM)
    if len(we) == 1:
        value = float(d[nodes[0]])
        return Depth("value", value, 0.0, value, value, deepest=reach)
    value = math.exp(sum(w * math.log(d[i]) for i, w in we))
    floor = d <= DECAY_FROM * (1 + ON_GRID)
    with np.errstate(invalid="ignore"):
        # the third node: a value inside its column and not at the floor (a kink, not a curvature)
        logs = np.where(np.isfinite(d) & (d < deepest) & ~floor, np.log(d), np.nan)
    logs[nodes] = np.log(d[nodes])
    interp = _curvature_term(np.log(eps), logs, nodes[0], math.log(epsilon))
    if floor[nodes].all():  # it holds from where it is first checked on either side
        return Depth("value", DECAY_FROM, 0.0, DECAY_FROM, DECAY_FROM, deepest=reach)
    unc = value * math.hypot(interp, decay_resolution(tolerance))
    if floor[nodes].any():
        unc = max(unc, value - DECAY_FROM)
    return Depth("value", value, unc, max(value - unc, DECAY_FROM), value + unc, deepest=reach)


def direct_depth(depth, deepest, miss=np.nan):
    """A run's own depth (a map's cell, or a direct run) as a :class:`Depth` (no uncertainty
    stated): inf "beyond" its deepest, 0 "from the top"."""
    if depth is None or np.isnan(depth):
        return Depth("unknown", deepest=deepest)
    if np.isinf(depth) or depth >= deepest:
        return Depth("beyond", low=deepest, high=np.inf, deepest=deepest, miss=miss)
    if depth == 0:
        return Depth("from the top", 0.0, low=0.0, high=LOSS_FROM, deepest=deepest)
    return Depth("value", float(depth), 0.0, float(depth), float(depth), deepest=deepest)
