"""The loss map (issue 29): the loss depth of every bead at every impact speed, on one grid.

In the paper's units the damped Hertz column (alpha = 3/2) depends on two numbers only: the
kick epsilon (the impact speed) and the damping tau = A / T (the material, the bead size and
its restitution; :func:`granular_column.models.beads.material_units`). So every bead at every
speed is a point of the (epsilon, tau) plane, and one map answers for all of them.

A cell is measured as the material runs are (:func:`granular_column.scenes.losses.measure_losses`:
the damped run beside its conservative twin, compared at the same depth), with the ``nonlinear``
scene's ``losses`` settings (method, step fraction, outputs, ``stop_change``). The twin depends
on epsilon alone: one twin per (epsilon, column) serves every tau of that column (a shared
:class:`~granular_column.scenes.losses.Twin`), at one step, the smallest any of them needs.

Each tau runs in the smallest column of ``loss_map.columns`` that holds its depth (the loss
depth grows about as tau^-2): the first whose ``min_tau`` it reaches. A cell whose losses stay
within the tolerance to the column's ``stop_depth`` has loss depth inf: "> deepest", never an
extrapolation.

* :func:`check_loss_map`: the config checks of ``nonlinear.loss_map``;
* :func:`column_of`, :func:`map_columns`: the column (n_grains, stop_depth, options) of a tau;
* :func:`measure_cells`: one epsilon's cells in one column; :func:`measure_taus`: in each;
* :func:`fit_loss_law`: loss depth = C(epsilon) tau^-p, p and its standard error per epsilon.
"""

from dataclasses import replace

import numpy as np
import pandas as pd

from granular_column.errors import ConfigError
from granular_column.measure.losses import depth_deviation, loss_depth
from granular_column.measure.validity import fit_power_law
from granular_column.models.dashpot import DashpotColumn
from granular_column.models.hertz import HertzColumn
from granular_column.reads import Keys
from granular_column.scenes.losses import Twin, loss_times, measure_losses
from granular_column.solvers import stable_dt, step_check

# What a cell of the map reads of the nonlinear block (granular_column.reads; loss_map_cells,
# restitution_sweep): the scene's alpha and loss settings (not its materials or the material
# table's tolerance), the map's taus, tolerances, step check and columns
CELLS = Keys(
    ("alpha",),
    parts={
        "losses": Keys(without=("materials", "restitution_sweep", "tolerance", "step_tol")),
        "loss_map": Keys(("tau", "tolerances", "step_tol", "columns")),
    },
)

# The contact losses a cell may have: Kuwabara-Kono's (damping tau) or a dashpot's (gamma)
LOSS_LAWS = {"kuwabara_kono": HertzColumn, "dashpot": DashpotColumn}
# The columns of loss_map.csv
MAP_COLUMNS = ("epsilon", "tau", "tolerance", "loss_depth", "n_grains", "deepest")


def check_loss_map(scene):
    """The ``loss_map`` block of the ``nonlinear`` scene: increasing epsilons and taus, every
    tau in a column (some ``min_tau`` at or below it), columns of increasing size and
    decreasing ``min_tau``, each ``stop_depth`` inside its column, and the tolerances below
    ``losses.stop_change``; else ConfigError naming the key, the value and what is allowed."""
    where = "config['nonlinear']['loss_map']"
    block = scene["loss_map"]
    for key in ("epsilon", "tau", "tolerances"):
        values = list(block[key])
        if values != sorted(set(values)):
            raise ConfigError(f"{where}[{key!r}]={values!r} must increase, each value once")
    columns = block["columns"]
    sizes, floors = [c["n_grains"] for c in columns], [c["min_tau"] for c in columns]
    if sizes != sorted(set(sizes)) or floors != sorted(set(floors), reverse=True):
        raise ConfigError(f"{where}['columns'] must grow in n_grains ({sizes}) as min_tau falls ({floors})")
    for i, c in enumerate(columns):
        if not 0 < c["stop_depth"] < c["n_grains"]:
            raise ConfigError(
                f"{where}['columns'][{i}]['stop_depth']={c['stop_depth']!r} must lie in "
                f"(0, n_grains={c['n_grains']})"
            )
    below = [tau for tau in block["tau"] if tau < floors[-1]]
    if below:
        raise ConfigError(
            f"{where}['tau'] has {below}, below every column's min_tau (the least is {floors[-1]!r})"
        )
    stop = scene["losses"]["stop_change"]
    if not max(block["tolerances"]) < stop:
        raise ConfigError(
            f"{where}['tolerances']={block['tolerances']!r} must stay below "
            f"config['nonlinear']['losses']['stop_change']={stop!r}: a run must go on past each"
        )


def column_of(scene, tau):
    """The entry of ``loss_map.columns`` that a run at ``tau`` uses: the first (smallest)
    whose ``min_tau`` it reaches; ConfigError below every one."""
    columns = scene["loss_map"]["columns"]
    for column in columns:
        if tau >= column["min_tau"]:
            return column
    raise ConfigError(
        f"tau={tau!r} is below every loss-map column's min_tau (the least is {columns[-1]['min_tau']!r}): "
        f"no column of config['nonlinear']['loss_map']['columns'] holds its depth"
    )


def map_columns(scene, taus=None):
    """[(column, taus)]: the taus of ``taus`` (default ``loss_map.tau``) grouped by the
    column each runs in (:func:`column_of`), smallest column first."""
    tiers = {}
    for tau in scene["loss_map"]["tau"] if taus is None else taus:
        column = column_of(scene, tau)
        tiers.setdefault(column["n_grains"], (column, []))[1].append(float(tau))
    return [tiers[n] for n in sorted(tiers)]


def cell_step(scene, columns):
    """One step for every run of one twin: ``losses.dt_fraction`` times the least stable step
    of ``columns`` (the twin and each damped column) for ``losses.method``."""
    losses = scene["losses"]
    options = losses.get("options", {})
    return losses["dt_fraction"] * min(stable_dt(c, losses["method"], **options) for c in columns)


def _cells(scene, epsilon, taus, n_grains, stop_depth, tolerances, dt, run_options, progress, law):
    """The rows of :func:`measure_cells` at step ``dt``."""
    losses = scene["losses"]
    twin_column = LOSS_LAWS[law](scene["alpha"], int(n_grains), float(epsilon))
    times = loss_times({**scene, "n_grains": int(n_grains), "stop_depth": stop_depth})
    options = {**run_options, "dt": dt}
    twin = Twin(twin_column, times, losses["method"], **options)
    rows = []
    try:
        for tau in sorted(taus):
            column = replace(twin_column, damping=float(tau))
            track = measure_losses(
                column,
                times,
                losses["method"],
                losses["stop_change"],
                stop_depth=stop_depth,
                progress=progress,
                twin=twin,
                **options,
            )
            deepest = float(track["z_v"][np.isfinite(track["change"])].max())
            for tol in tolerances:
                depth = loss_depth(track["z_v"], track["change"], tol)
                rows.append((float(epsilon), column.damping, float(tol), depth, int(n_grains), deepest))
    finally:
        twin.close()
    return pd.DataFrame(rows, columns=list(MAP_COLUMNS))


def measure_cells(
    scene,
    epsilon,
    taus,
    n_grains,
    stop_depth,
    options,
    tolerances,
    *,
    step_tol=None,
    law="kuwabara_kono",
    progress=None,
):
    """The loss depth of every tau of ``taus`` at ``epsilon``, in a column of ``n_grains``
    followed to ``stop_depth``, for each of ``tolerances``: one conservative twin for all
    (the smallest tau first, so that it runs once as far as any needs), with the scene's
    ``losses`` method, options (``options`` over them) and outputs, at one step
    (:func:`cell_step`). ``law``: the contact losses (a key of LOSS_LAWS; "dashpot": each tau
    is the dashpot's gamma). Returns a table of ``MAP_COLUMNS``.

    With ``step_tol``, the step check (``solvers.step_check``, route "doubling": a loss depth
    is read where the change crosses a tolerance between outputs, not a smooth function of
    dt): every cell measured again at half the step (twin and all; with twice the
    ``pulse_steps`` and ``forming_steps`` of the step control), and a loss depth that moves
    by more than ``step_tol`` (relative, :func:`depth_deviation`; a cell inside the column at
    one step and beyond it at the other moves by inf) raises StepTooCoarseError naming the
    cell; the table's ``step_change`` column holds each cell's move."""
    if law not in LOSS_LAWS:
        raise ConfigError(f"law={law!r} is not a loss law: known laws are {sorted(LOSS_LAWS)}")
    column = LOSS_LAWS[law]
    columns = [column(scene["alpha"], int(n_grains), float(epsilon), damping=float(t)) for t in taus]
    dt = cell_step(scene, [replace(columns[0], damping=0.0), *columns])
    run_options = {**scene["losses"].get("options", {}), **options}
    if step_tol is not None:  # the check's companions check a moving window's cuts (no shadow)
        run_options = step_check.checked_options(run_options)
    args = (scene, epsilon, taus, n_grains, stop_depth, tolerances)
    table = _cells(*args, dt, run_options, progress, law)
    if step_tol is not None:

        def run(options, count=None):
            stepper = {k: v for k, v in options.items() if k != "dt"}
            return _cells(*args, options["dt"], stepper, progress, law)

        def label(row):
            cell = table.iloc[row]
            return f"epsilon={epsilon:g}, tau={cell['tau']:g}, tolerance {cell['tolerance']:g}"

        check = step_check.check_step(
            run,
            table,
            {**run_options, "dt": dt},
            step_tol,
            ["loss_depth"],
            method=scene["losses"]["method"],
            compare=depth_deviation,
            route="doubling",
            label=label,
        )
        table["step_change"] = check.estimates[:, 0]
    table.attrs["dt"] = dt
    return table


# The fitted law is a statement about depths past the top grains, where the kick's pulse forms
# and the loss depth of a few grains hardly depends on tau (at epsilon = 1e-3 the local exponent
# falls from 1.98 between tau = 3e-4 and 1e-3 to 1.16 between 3e-2 and 0.1, depths 8 and 2)
FIT_FROM_DEPTH = 10.0
FIT_COLUMNS = ("epsilon", "tolerance", "p", "p_stderr", "C", "points", "tau_min", "tau_max", "from_depth")


def fit_loss_law(table, from_depth=FIT_FROM_DEPTH):
    """loss depth = C tau^-p at each (epsilon, tolerance) of a loss map (``MAP_COLUMNS``),
    fitted in log-log over its finite cells deeper than ``from_depth``: epsilon, tolerance, p,
    p_stderr, C, points, tau_min and tau_max (the taus fitted) and from_depth. Fewer than
    three such cells: no row."""
    rows = []
    for (epsilon, tol), cells in table.groupby(["epsilon", "tolerance"], sort=True):
        keep = cells[np.isfinite(cells["loss_depth"]) & (cells["loss_depth"] > from_depth)]
        if len(keep) < 3:
            continue
        slope, prefactor, stderr = fit_power_law(keep["tau"], keep["loss_depth"])
        rows.append(
            {
                "epsilon": epsilon,
                "tolerance": tol,
                "p": -slope,
                "p_stderr": stderr,
                "C": prefactor,
                "points": len(keep),
                "tau_min": keep["tau"].min(),
                "tau_max": keep["tau"].max(),
                "from_depth": from_depth,
            }
        )
    return pd.DataFrame(rows, columns=list(FIT_COLUMNS))


def measure_taus(scene, epsilon, taus=None, *, law="kuwabara_kono", column_taus=None, progress=None):
    """:func:`measure_cells` for every tau of ``taus`` (default ``loss_map.tau``) at
    ``epsilon``, each in its column (:func:`map_columns` of its ``column_taus`` entry: by
    default the tau itself; a dashpot's gamma runs in the column of the Kuwabara-Kono tau of
    the same restitution), with the map's tolerances and step check: one table, by tau."""
    block = scene["loss_map"]
    taus = block["tau"] if taus is None else [float(t) for t in taus]
    by_column = dict(zip(taus if column_taus is None else column_taus, taus, strict=True))
    tables = [
        measure_cells(
            scene,
            epsilon,
            [by_column[t] for t in column_taus_of],
            column["n_grains"],
            column["stop_depth"],
            column["options"],
            block["tolerances"],
            step_tol=block["step_tol"],
            law=law,
            progress=progress,
        )
        for column, column_taus_of in map_columns(scene, list(by_column))
    ]
    return pd.concat(tables, ignore_index=True).sort_values(["tau", "tolerance"], ignore_index=True)
