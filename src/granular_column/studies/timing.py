"""The timing studies' two files: what they measured of accuracy, and what of wall time.

A study's table splits into its accuracy (the settings run and every error: deterministic,
the same bytes on every rerun on one machine, so CI diffs it) and its timing (the wall times
and what is derived from them, such as the Pareto flags, which move from run to run). Both
keep the ``keys`` that name a point, and :func:`join` puts them back together for a chart.
"""

import pandas as pd


def split(table: pd.DataFrame, keys, timing) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(accuracy, timing): ``table`` without its ``timing`` columns, and ``keys`` + ``timing``.
    The keys must name each row once (ValueError otherwise)."""
    keys, timing = list(keys), list(timing)
    if table.duplicated(keys).any():
        twice = table[table.duplicated(keys, keep=False)][keys].drop_duplicates()
        raise ValueError(f"rows with the same {keys}: {twice.to_dict('records')[:3]}")
    accuracy = table[[c for c in table.columns if c not in timing]]
    return accuracy.reset_index(drop=True), table[keys + timing].reset_index(drop=True)


def join(accuracy: pd.DataFrame, timing: pd.DataFrame, keys) -> pd.DataFrame:
    """The accuracy table with the timing columns of each of its rows, in its own order;
    ValueError if a row of either has no partner in the other."""
    keys = list(keys)
    merged = accuracy.merge(timing, on=keys, how="left", validate="one_to_one", indicator=True)
    extra = timing.merge(accuracy[keys], on=keys, how="left", indicator=True)
    alone = [(r, "accuracy") for r in merged[merged["_merge"] != "both"][keys].values]
    alone += [(r, "timing") for r in extra[extra["_merge"] != "both"][keys].values]
    if alone:
        rows = [f"{dict(zip(keys, r, strict=True))} only in the {where} file" for r, where in alone]
        raise ValueError("the accuracy and timing files do not match: " + "; ".join(rows[:3]))
    return merged.drop(columns="_merge")
