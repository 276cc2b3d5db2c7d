"""The loss map and the restitution sweep as tables a reader can read: a depth, "> N" where
the column cannot reach it, "from the top" where the losses matter at once."""

import numpy as np
import pandas as pd


def depth_cell(depth, deepest):
    """One loss depth as printed: "> deepest" beyond the column, "from the top" at 0."""
    if np.isinf(depth):
        return f"> {deepest:.0f}"
    if depth <= 0:
        return "from the top"
    return f"{depth:.3g}" if depth < 100 else f"{depth:.0f}"


def decay_cell(depth, deepest, miss=np.nan):
    """A decay-law depth as printed: "> deepest" beyond the column, with by how much the law
    misses over the deepest decade where a run at that epsilon says (``decay_error_tail``)."""
    if np.isfinite(depth):
        return f"{max(depth, 1):.0f}"
    return f"> {deepest:.0f}" + (f" (off by {100 * miss:.1f} %)" if np.isfinite(miss) else "")


def map_markdown(table, fits):
    """For each tolerance of the loss map ``table`` (``scenes.loss_map.MAP_COLUMNS``): a table
    of the loss depth, one row per epsilon and one column per tau, with the fitted exponent p
    of loss depth ~ tau^-p (``fits``: ``scenes.loss_map.fit_loss_law``) at the end of each row."""
    blocks = []
    taus = sorted(table["tau"].unique())
    for tol, cells in table.groupby("tolerance", sort=True):
        fitted = f", fitted over depths > {fits['from_depth'].iloc[0]:g}" if len(fits) else ""
        head = ["ε", *[f"τ = {tau:g}" for tau in taus], f"p (loss depth ∝ τ^−p{fitted})"]
        lines = [
            f"**The losses change the peak velocity by more than {100 * tol:g} % beyond depth**\n",
            "| " + " | ".join(head) + " |",
            "|" + "---|" * len(head),
        ]
        for epsilon, row in cells.groupby("epsilon", sort=True):
            by_tau = row.set_index("tau")
            line = [f"{epsilon:g}"]
            line += [depth_cell(by_tau.loc[tau, "loss_depth"], by_tau.loc[tau, "deepest"]) for tau in taus]
            fit = fits[(fits["epsilon"] == epsilon) & (fits["tolerance"] == tol)]
            line.append(
                f"{fit['p'].iloc[0]:.3f} ± {fit['p_stderr'].iloc[0]:.3f} ({fit['points'].iloc[0]} τ)"
                if len(fit)
                else "(fewer than 3 depths to fit)"
            )
            lines.append("| " + " | ".join(line) + " |")
        blocks.append("\n".join(lines) + "\n")
    return "\n".join(blocks)


LAW_NAMES = {"kuwabara_kono": "Kuwabara–Kono", "dashpot": "dashpot"}
DAMPING_NAMES = {"kuwabara_kono": "τ", "dashpot": "γ"}


def sweep_table(sweep, speeds, tolerance):
    """The axis material's loss depths as a function of e, under each law: one row per impact
    speed of ``speeds`` (``report.impact_speeds.speed_table``: speed_m_s, epsilon,
    decay_depth_<tol>, ...), with the loss depth at ``tolerance`` of the sweep's cells
    (speed, restitution, damping, tolerance, loss_depth, deepest, law) in columns
    ``loss_depth_<law>_e<e>``, ``deepest_<law>_e<e>`` and ``damping_<law>_e<e>``."""
    cells = sweep[np.isclose(sweep["tolerance"], tolerance)]
    out = speeds.copy()
    for (law, e), cell in cells.groupby(["law", "restitution"], sort=True):
        by_speed = cell.set_index("speed")
        for key in ("loss_depth", "deepest", "damping"):
            out[f"{key}_{law}_e{e:g}"] = [by_speed.loc[s, key] for s in out["speed_m_s"]]
    return out


def sweep_markdown(table, restitution_at, decay_tolerances, tolerance, speed, material, deepest):
    """The README's answer for ``material``'s beads as a function of e (measured at ``speed``
    m/s): for each law, a table of the impact speeds with Table I's decay-law depths
    (``decay_tolerances``; beyond the conservative column's ``deepest``: "> deepest") beside
    the loss depth at ``tolerance`` for each e (:func:`sweep_table`); then the restitution
    each law gives two beads at each impact speed once calibrated to e at ``speed``
    (``restitution_at``: {law: {e: [e at each speed of the table]}}): where they part, the
    two laws' depths do."""
    laws = [law for law in LAW_NAMES if any(c.startswith(f"loss_depth_{law}_") for c in table)]
    restitutions = sorted(restitution_at[laws[0]])
    blocks = []
    for law in laws:
        head = ["impact speed [m/s]", "ε"]
        head += [f"Table I's law within {100 * t:g} % below depth" for t in decay_tolerances]
        for e in restitutions:
            damping = table[f"damping_{law}_e{e:g}"].iloc[0]
            head.append(f"e = {e:g} ({DAMPING_NAMES[law]} = {damping:.3g})")
        lines = [
            f"**{material}, {LAW_NAMES[law]} losses**: beyond which depth they change the peak velocity "
            f"by > {100 * tolerance:g} %, for each restitution e of two beads at {speed:g} m/s\n",
            "| " + " | ".join(head) + " |",
            "|" + "---|" * len(head),
        ]
        for r in table.to_dict("records"):
            cells = [f"{r['speed_m_s']:g}", f"{r['epsilon']:.3g}"]
            miss = r.get("decay_error_tail", np.nan)
            for t in decay_tolerances:
                cells.append(decay_cell(r[f"decay_depth_{t:g}"], deepest, miss))
            cells += [
                depth_cell(r[f"loss_depth_{law}_e{e:g}"], r[f"deepest_{law}_e{e:g}"]) for e in restitutions
            ]
            lines.append("| " + " | ".join(cells) + " |")
        blocks.append("\n".join(lines) + "\n")
    head = ["impact speed [m/s]", *[f"e = {e:g} at {speed:g} m/s" for e in restitutions]]
    lines = [
        f"**The restitution each law gives two {material} beads at the impact speed** "
        f"({' / '.join(LAW_NAMES[law] for law in laws)}), calibrated to e at {speed:g} m/s\n",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for i, r in enumerate(table.to_dict("records")):
        cells = [f"{r['speed_m_s']:g}"]
        cells += [" / ".join(f"{restitution_at[law][e][i]:.3f}" for law in laws) for e in restitutions]
        lines.append("| " + " | ".join(cells) + " |")
    blocks.append("\n".join(lines) + "\n")
    return "\n".join(blocks)


def sweep_frame(parts):
    """The sweep's cells of every speed in one table (``parts``: one per speed)."""
    return pd.concat(parts, ignore_index=True).sort_values(
        ["law", "speed", "restitution", "tolerance"], ignore_index=True
    )
