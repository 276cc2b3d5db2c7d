"""One bead run directly (``granular-column bead --verify``; :mod:`granular_column.report.bead`).

Two runs check what the maps say of a bead at (epsilon, tau):

* the losses: the damped column beside its conservative twin, measured as the loss map's
  cells are (:func:`granular_column.scenes.loss_map.measure_cells`: the ``nonlinear.losses``
  settings, the column of ``nonlinear.loss_map.columns`` that holds its tau), to the depth
  beyond which the losses change the peak velocity by more than each tolerance;
* the decay law: the conservative Hertz column against the exact linear one at the scene's N
  (:func:`granular_column.scenes.nonlinear.measure_peaks` with the scene's method, step and
  step check; :func:`granular_column.measure.validity.compare_with_linear`), to the depth
  below which Table I's decay law holds within each tolerance.

:func:`run_bead` runs both and returns a :class:`Direct`.
"""

import time
from dataclasses import dataclass, field, replace

import numpy as np

from granular_column.measure import validity as val
from granular_column.measure.observers import PeakTrack
from granular_column.models.column import Column
from granular_column.models.hertz import HertzColumn
from granular_column.scenes import nonlinear
from granular_column.scenes.grid import interval_times
from granular_column.scenes.loss_map import column_of, measure_cells
from granular_column.solvers import observe


@dataclass(frozen=True)
class Direct:
    """A bead run directly (:func:`run_bead`): ``loss`` {tolerance: loss depth} of the damped
    column beside its twin (``loss_grains`` grains, compared to ``loss_deepest``), ``decay``
    {tolerance: decay depth} of the conservative column against the exact linear one
    (``decay_grains`` grains, compared to ``decay_deepest``, missing by up to ``decay_tail``
    over its deepest decade; empty where not run, ``decay_note`` why), and the wall time of each."""

    loss: dict
    loss_grains: int
    loss_deepest: float
    loss_wall_s: float
    decay: dict = field(default_factory=dict)
    decay_grains: int = 0
    decay_deepest: float = np.nan
    decay_tail: float = np.nan
    decay_wall_s: float = 0.0
    decay_note: str = ""


def loss_column(scene, tau):
    """The column {n_grains, stop_depth, options} a damped run at ``tau`` takes: the loss map's
    (:func:`granular_column.scenes.loss_map.column_of`), the largest for a tau below every
    column's ``min_tau``; without a ``loss_map`` block, the scene's own column."""
    block = scene.get("loss_map")
    if not block:
        return {"n_grains": scene["n_grains"], "stop_depth": scene["stop_depth"], "options": {}}
    columns = block["columns"]
    return column_of(scene, tau) if tau >= columns[-1]["min_tau"] else columns[-1]


def direct_losses(scene, epsilon, tau, tolerances, *, law="kuwabara_kono", column_tau=None, progress=None):
    """The loss depth at each of ``tolerances`` of the damped column at (``epsilon``, ``tau``)
    beside its conservative twin, a cell of the loss map (``law`` a key of
    ``scenes.loss_map.LOSS_LAWS``; for the dashpot ``tau`` is its gamma), in the column of
    ``column_tau`` (default ``tau``; a dashpot's: the Kuwabara-Kono tau of the same
    restitution), checked at half the step as the map's cells are (``loss_map.step_tol``):
    ({tol: depth}, n_grains, deepest)."""
    column = loss_column(scene, tau if column_tau is None else column_tau)
    n_grains = int(column["n_grains"])
    table = measure_cells(
        scene,
        epsilon,
        [tau],
        n_grains,
        float(column["stop_depth"]),
        dict(column.get("options", {})),
        sorted({float(t) for t in tolerances}),
        step_tol=(scene.get("loss_map") or {}).get("step_tol"),  # the map's half-step check
        law=law,
        progress=progress,
    )
    depths = dict(zip(table["tolerance"].astype(float), table["loss_depth"].astype(float), strict=True))
    return depths, n_grains, float(table["deepest"].max())


def direct_decay(scene, epsilon, tolerances, linear=None, progress=None):
    """The decay law's depths at each of ``tolerances`` of the conservative Hertz column at
    ``epsilon`` in the ``scene`` (config.yaml's ``nonlinear`` block: its column, method, step,
    step check and outputs) against the exact linear run of the same column (``linear``, its
    peak track, or run here with the scene's ``linear`` method): the row of
    :func:`granular_column.measure.validity.validity_table`, as a dict."""
    if linear is None:
        times = nonlinear.linear_times(scene)
        settings = scene["linear"]
        linear = observe(
            Column(scene["alpha"], scene["n_grains"]),
            times,
            [PeakTrack(times)],
            settings["method"],
            progress=progress,
            **settings.get("options", {}),
        ).results[0]
    column = HertzColumn(scene["alpha"], scene["n_grains"], float(epsilon))
    track, min_overlap = nonlinear.measure_peaks(
        column,
        interval_times(scene["interval"], scene["stop_depth"], scene["alpha"]),
        scene["method"],
        stop_depth=scene["stop_depth"],
        samples=scene["samples"],
        peak_tol=scene.get("peak_tol"),
        progress=progress,
        dt=nonlinear.scene_step(scene, epsilon),
        **scene.get("options", {}),
    )
    compared = val.compare_with_linear(track, linear)
    row = val.validity_table([(epsilon, compared, val.opening_depth(min_overlap))], tolerances)
    return row.iloc[0].to_dict()


def decay_reachable(scene, epsilon):
    """Why the scene's column cannot run ``epsilon`` to its stop_depth ("" if it can): the
    pulse would reach the bottom (:func:`granular_column.scenes.nonlinear.max_stop_depth`)."""
    column = HertzColumn(scene["alpha"], scene["n_grains"], float(epsilon))
    allowed = nonlinear.max_stop_depth(column, scene["interval"])
    if scene["stop_depth"] > allowed:
        return (
            f"at epsilon = {epsilon:.4g} the pulse would reach the bottom of the {scene['n_grains']}-grain "
            f"column before depth {scene['stop_depth']:g} (at most {allowed})"
        )
    return ""


def run_bead(
    scene,
    epsilon,
    tau,
    loss_tolerances,
    decay_tolerances,
    *,
    law="kuwabara_kono",
    column_tau=None,
    decay=True,
    linear=None,
    progress=None,
) -> Direct:
    """The bead at (``epsilon``, ``tau``) run directly in the ``scene`` (module docstring): its
    loss depths at ``loss_tolerances`` (:func:`direct_losses`, ``law`` and ``column_tau`` as
    there) and, with ``decay``, the decay law's depths at ``decay_tolerances`` at the scene's N
    (:func:`direct_decay`), unless the pulse would reach the bottom first."""
    start = time.perf_counter()
    loss, grains, deepest = direct_losses(
        scene, epsilon, tau, loss_tolerances, law=law, column_tau=column_tau, progress=progress
    )
    result = Direct(loss, grains, deepest, time.perf_counter() - start)
    if not decay:
        return replace(result, decay_note="not asked")
    why = decay_reachable(scene, epsilon)
    if why:
        return replace(result, decay_note=why)
    start = time.perf_counter()
    row = direct_decay(scene, epsilon, decay_tolerances, linear=linear, progress=progress)
    return replace(
        result,
        decay={t: float(row[f"decay_depth_{t:g}"]) for t in decay_tolerances},
        decay_grains=int(scene["n_grains"]),
        decay_deepest=float(row["deepest"]),
        decay_tail=float(row["decay_error_tail"]),
        decay_wall_s=time.perf_counter() - start,
    )
