"""Pareto fronts of the work-precision table: the points no other point beats on time and error."""

import numpy as np
import pandas as pd


def mark_pareto(table: pd.DataFrame) -> pd.DataFrame:
    """Add beta_err = max(|dbeta1|, |dbeta2|) and the Pareto flags of both charts, per alpha."""
    table = table.copy()
    table["beta_err"] = table[["beta1_err", "beta2_err"]].max(axis=1, skipna=False)
    for error, flag in (("field_err", "pareto_field"), ("beta_err", "pareto_beta")):
        table[flag] = False
        for _, group in table.groupby("alpha"):
            ok = group[group["status"] == "ok"]
            table.loc[ok.index, flag] = pareto_front(ok, "wall_s", error)
    return table


def pareto_front(table: pd.DataFrame, cost="wall_s", error="field_err") -> pd.Series:
    """True for the rows that no other row beats on both ``cost`` and ``error`` (lower is
    better; a tie in both keeps the first). Rows with a NaN are never on the front."""
    valid = table[[cost, error]].notna().all(axis=1)
    order = table[valid].sort_values([cost, error], kind="stable")
    front = pd.Series(False, index=table.index)
    best = np.inf
    for index, value in order[error].items():
        if value < best:
            front[index] = True
            best = value
    return front


def fastest(table: pd.DataFrame, target: float, error="beta_err") -> pd.DataFrame:
    """Per alpha and method, the quickest ``ok`` point whose ``error`` is at most ``target``."""
    good = table[(table["status"] == "ok") & (table[error] <= target)]
    best = good.loc[good.groupby(["alpha", "method"])["wall_s"].idxmin()]
    return best.sort_values(["alpha", "wall_s"]).reset_index(drop=True)
