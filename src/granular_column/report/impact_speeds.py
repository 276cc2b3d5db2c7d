"""Real beads and impact speeds: below which depth the linear model and Table I's decay law
hold, and beyond which the contact losses change the peak velocity (one block per material)."""

import numpy as np
import pandas as pd

from granular_column.models.beads import restitution_note

# A grid point within this relative distance of an epsilon is that epsilon's run: a run at a
# speed's epsilon, given to 6 significant digits (scenes.nonlinear_deep.SPEED_DIGITS)
ON_GRID = 1e-5


def grid_index(eps_grid, epsilon):
    """The index of the point of ``eps_grid`` within ON_GRID of ``epsilon``, or None."""
    near = np.flatnonzero(np.isclose(np.asarray(eps_grid, dtype=float), epsilon, rtol=ON_GRID, atol=0.0))
    return int(near[0]) if near.size else None


def depth_at(eps_grid, depth, epsilon):
    """A depth given at the increasing ``eps_grid``, at ``epsilon``: interpolated in
    (ln epsilon, ln depth) between the two neighbours (a depth of 0 counts as 1 grain); NaN
    outside the grid, inf where a neighbour's depth is not finite (beyond the column); on a
    grid point (within ON_GRID), its own depth."""
    eps_grid = np.asarray(eps_grid, dtype=float)
    depth = np.maximum(np.asarray(depth, dtype=float), 1.0)
    at = grid_index(eps_grid, epsilon)
    if at is not None:
        return float(depth[at])
    if not eps_grid[0] <= epsilon <= eps_grid[-1]:
        return np.nan
    i = min(max(int(np.searchsorted(eps_grid, epsilon)), 1), len(eps_grid) - 1)
    pair = depth[i - 1 : i + 1]
    x = (np.log(epsilon) - np.log(eps_grid[i - 1])) / np.log(eps_grid[i] / eps_grid[i - 1])
    if not np.all(np.isfinite(pair)):
        return np.inf
    return float(np.exp((1 - x) * np.log(pair[0]) + x * np.log(pair[1])))


def speed_table(table, velocity_unit, speeds, tolerances=(0.01, 0.1)):
    """For impact speeds ``speeds`` (m/s) on beads of ``velocity_unit`` (Delta_1/T, m/s):
    epsilon = speed / velocity_unit and, for each criterion and tolerance of
    :func:`validity_table`, the depth below which the linear model holds (:func:`depth_at`
    between the simulated epsilons); where a run is at that epsilon and the table has it,
    its decay_error_tail (else NaN)."""
    eps_grid = table["epsilon"].to_numpy(dtype=float)
    rows = []
    for speed in speeds:
        epsilon = float(speed) / velocity_unit
        row = {"speed_m_s": float(speed), "epsilon": epsilon}
        for prefix in ("depth", "decay_depth"):
            for tol in tolerances:
                row[f"{prefix}_{tol:g}"] = depth_at(eps_grid, table[f"{prefix}_{tol:g}"], epsilon)
        at = grid_index(eps_grid, epsilon)
        if "decay_error_tail" in table:
            row["decay_error_tail"] = np.nan if at is None else float(table["decay_error_tail"].iloc[at])
        rows.append(row)
    return pd.DataFrame(rows)


def material_table(table, losses, units, speeds, tolerances, loss_tolerance):
    """One block per material of ``units`` ({name: BeadUnits}, in order): its
    :func:`speed_table` for ``speeds`` from the conservative ``table`` at its own epsilons,
    and ``loss_depth_<loss_tolerance>`` from the damped runs of that material in ``losses``
    (``validity.loss_table``), interpolated alike. A ``material`` column first."""
    column = f"loss_depth_{loss_tolerance:g}"
    blocks = []
    for name, bead in units.items():
        block = speed_table(table, bead.velocity, speeds, tolerances)
        runs = losses[losses["material"] == name].sort_values("epsilon")
        block[column] = [
            depth_at(runs["epsilon"], runs[column], e) if len(runs) else np.nan for e in block["epsilon"]
        ]
        blocks.append(block.assign(material=name)[["material", *block.columns]])
    return pd.concat(blocks, ignore_index=True)


def speed_markdown(speeds, tolerances, deepest, loss_tolerance=None, loss_note=None):
    """The README's table: for each impact speed, epsilon and the depth below which the
    linear decay law (Table I) holds, and below which the linear model from the kick holds,
    at each tolerance; with ``loss_tolerance``, the depth beyond which the losses change the
    peak velocity by more than it (``loss_depth_<tol>``; "from the top": at every depth
    compared). ``deepest``: the depth the scene reached (beyond it: "> deepest"; for the
    decay law, with the ``decay_error_tail`` of a speed's own run where there is one: by how
    much the law misses over the deepest decade). ``loss_note``: the restitution the loss
    depths rest on (``models.beads.restitution_note``), printed in their column's head."""

    def depth(x, shallow="everywhere", miss=np.nan):
        if not np.isfinite(x):
            if not np.isinf(x):
                return "outside the ε range"
            return f"> {deepest:.0f}" + (f" (off by {100 * miss:.1f} %)" if np.isfinite(miss) else "")
        return shallow if x <= 1 else f"{x:.0f}"

    head = ["impact speed [m/s]", "ε"]
    head += [f"Table I's decay law within {100 * t:g} % below depth" for t in tolerances]
    head += [f"linear model from the kick within {100 * t:g} % below depth" for t in tolerances]
    if loss_tolerance is not None:
        note = f" ({loss_note})" if loss_note else ""
        head.append(f"losses change the peak velocity by > {100 * loss_tolerance:g} % beyond depth{note}")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in speeds.to_dict("records"):
        cells = [f"{r['speed_m_s']:g}", f"{r['epsilon']:.3g}"]
        miss = r.get("decay_error_tail", np.nan)
        cells += [depth(r[f"decay_depth_{t:g}"], miss=miss) for t in tolerances]
        cells += [depth(r[f"depth_{t:g}"]) for t in tolerances]
        if loss_tolerance is not None:
            cells.append(depth(r[f"loss_depth_{loss_tolerance:g}"], "from the top"))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def material_heading(name, bead, units, restitution):
    """The line above a material's table: its beads, velocity unit and tau, with the
    restitution that tau rests on (``models.beads.restitution_note``: "assumed" where it is)."""
    return (
        f"**{name}** ({1000 * bead['diameter']:g} mm beads; Δ₁/T = {1000 * units.velocity:.3g} mm/s; "
        f"τ = A/T = {units.tau:#.3g} from {restitution_note(restitution)})"
    )


def material_markdown(speeds, tolerances, deepest, loss_tolerance, headings, notes=None):
    """One :func:`speed_markdown` per material of the :func:`material_table` ``speeds``, each
    under its line of ``headings`` ({material: text}), its loss column headed with its
    ``notes`` entry ({material: restitution note})."""
    blocks = []
    notes = notes or {}
    for name, text in headings.items():
        block = speeds[speeds["material"] == name]
        table = speed_markdown(block, tolerances, deepest, loss_tolerance, notes.get(name))
        blocks.append(f"{text}\n\n" + table)
    return "\n".join(blocks)


def materials_markdown(speeds, tolerances, deepest, loss_tolerance, beads, units, restitution):
    """The impact-speed tables of every material (nonlinear_validity's markdown): one
    :func:`material_markdown` block per material under its :func:`material_heading`, from
    ``beads``, ``units`` and ``restitution`` ({material: its bead entry, its
    ``models.beads`` units, its restitution entry})."""
    headings = {
        name: material_heading(name, beads[name], unit, restitution[name]) for name, unit in units.items()
    }
    notes = {name: restitution_note(entry) for name, entry in restitution.items()}
    return material_markdown(speeds, tolerances, deepest, loss_tolerance, headings, notes)


def deep_markdown(speeds, tolerances, deepest, material, bead, units, speed_runs):
    """The impact-speed table of the axis ``material``'s beads in the 10^6-grain conservative
    column (nonlinear_deep_validity's markdown), under the line that says how deep the column
    went, which speeds ran at their own epsilon (``speed_runs``, m/s) and where the losses are."""
    own = f"runs at their own ε: {', '.join(f'{s:g}' for s in speed_runs)} m/s; " if speed_runs else ""
    heading = (
        f"**{material}** ({1000 * bead['diameter']:g} mm beads; Δ₁/T = {1000 * units.velocity:.3g} "
        f"mm/s): the conservative column followed to depth {deepest:.0f} ({own}the other "
        "speeds interpolated between the runs at the ε around them; where the decay law does not hold "
        "within the column, by how much it misses over the deepest decade. The contact losses, near the "
        "top: results/nonlinear/impact_speeds.md)\n\n"
    )
    return heading + speed_markdown(speeds, tolerances, deepest)
