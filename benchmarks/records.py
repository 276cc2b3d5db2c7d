"""The benchmarks' records, and the comparison of a run with the one before it.

A record is one run of one benchmark: its name, the machine (``_common.machine``), the commit,
the date, its settings and every figure it measured. A figure holds all its samples
(``values``: one per repeat) with their median, min and max. Its ``kind`` says how two runs
compare: a ``time`` is noisy (its ratio is judged against the spread of the samples), and so
is a ``memory`` (a peak RSS); a ``value`` (a count, an error, a deviation) is deterministic
(any change is reported).

Records go to ``benchmarks/results/<benchmark>/<machine id>.json``, a list of runs, oldest
first. :func:`compare_latest` pairs, for each benchmark, machine and settings, the latest run
with the one before it.
"""

import datetime
import json
import math
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"
# A time's noise is the larger relative spread, (max - min) / median, of its two runs' samples,
# at least MIN_NOISE; where neither run repeated it, there is no spread to measure: UNMEASURED
MIN_NOISE = 0.02
UNMEASURED_NOISE = 0.25
VALUE_TOLERANCE = 1e-9  # a value (deterministic) that moves by more than this has changed
KINDS = ("time", "memory", "value")


def figure(values, unit="", kind="value") -> dict:
    """A figure from its samples (a number, a sequence, or a ``Timing``'s ``walls``)."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    values = [float(v) for v in np.atleast_1d(getattr(values, "walls", values))]
    if not values:
        raise ValueError("a figure needs at least one sample")
    finite = [v for v in values if math.isfinite(v)]
    stats = (float(np.median(finite)), min(finite), max(finite)) if finite else (math.nan,) * 3
    return {
        "kind": kind,
        "unit": unit,
        "median": stats[0],
        "min": stats[1],
        "max": stats[2],
        "n": len(values),
        "values": values,
    }


class Record:
    """One run of benchmark ``name`` with ``settings`` (what it was asked to do)."""

    def __init__(self, name: str, settings: dict, machine: dict, commit: dict):
        self.data = {
            "benchmark": name,
            "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            "commit": commit,
            "machine": machine,
            "settings": settings,
            "figures": {},
        }

    def time(self, key: str, walls, unit="s"):
        """A wall time (or a time per unit of work) from its samples."""
        self._add(key, figure(walls, unit, "time"))

    def memory(self, key: str, samples, unit="MB"):
        """A memory use (noisy, as a time is)."""
        self._add(key, figure(samples, unit, "memory"))

    def value(self, key: str, value, unit=""):
        """A deterministic figure: a count, an error, a deviation."""
        self._add(key, figure(value, unit, "value"))

    def _add(self, key, fig):
        if key in self.data["figures"]:
            raise KeyError(f"figure {key!r} recorded twice")
        self.data["figures"][key] = fig

    def save(self, results: Path = RESULTS) -> Path:
        """Append the record to its benchmark's file for this machine; returns the file."""
        import os

        self.data["load_average_end"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
        path = Path(results) / self.data["benchmark"] / f"{self.data['machine']['id']}.json"
        append(path, self.data)
        return path


def append(path: Path, run: dict) -> None:
    """Append ``run`` to the record file ``path`` (made if missing)."""
    runs = load(path)
    runs.append(run)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(runs, indent=1, allow_nan=True) + "\n")


def load(path: Path) -> list:
    """The runs of one benchmark on one machine, oldest first ([] if none)."""
    path = Path(path)
    return json.loads(path.read_text()) if path.exists() else []


def _spread(fig) -> float | None:
    if fig["n"] < 2 or not fig["median"] > 0:
        return None
    return (fig["max"] - fig["min"]) / fig["median"]


def compare_figures(previous: dict, latest: dict) -> list:
    """One row per figure of ``latest``: (key, previous median, latest median, ratio, noise,
    verdict). A time is "slower" where the ratio exceeds 1 + noise, "faster" below
    1 / (1 + noise) (a memory: "larger", "smaller"); a value is "changed" where it moved at
    all; "new" where ``previous`` lacks it."""
    rows = []
    for key, fig in latest["figures"].items():
        old = previous["figures"].get(key)
        if old is None:
            rows.append((key, math.nan, fig["median"], math.nan, math.nan, "new"))
            continue
        a, b = old["median"], fig["median"]
        ratio = b / a if a not in (0.0,) and math.isfinite(a) and math.isfinite(b) else math.nan
        if fig["kind"] in ("time", "memory"):
            spreads = [s for s in (_spread(old), _spread(fig)) if s is not None]
            noise = max([MIN_NOISE, *spreads]) if spreads else UNMEASURED_NOISE
            up, down = ("slower", "faster") if fig["kind"] == "time" else ("larger", "smaller")
            verdict = up if ratio > 1 + noise else down if ratio < 1 / (1 + noise) else ""
        else:
            noise = math.nan
            same = a == b or (math.isnan(a) and math.isnan(b))
            moved = not same and not (math.isfinite(ratio) and abs(ratio - 1) <= VALUE_TOLERANCE)
            verdict = "changed" if moved else ""
        rows.append((key, a, b, ratio, noise, verdict))
    return rows


def pairs(runs: list):
    """(previous, latest) of each group of ``runs`` with the same settings, latest group last."""
    groups = {}
    for run in runs:
        groups.setdefault(json.dumps(run["settings"], sort_keys=True), []).append(run)
    return [(group[-2], group[-1]) for group in groups.values() if len(group) >= 2]


def _number(x, unit):
    return "-" if not math.isfinite(x) else f"{x:.4g}{' ' + unit if unit else ''}"


def report(previous: dict, latest: dict, everything=False) -> tuple[str, int]:
    """The comparison as markdown, and how many times were slower than their noise."""

    def who(run):
        load = run["machine"].get("load_average") or [math.nan]
        return f"{run['date']}, commit {str(run['commit'].get('hash'))[:10]}, load {load[0]:.2f}"

    rows = compare_figures(previous, latest)
    lines = [
        f"## {latest['benchmark']} on {latest['machine']['id']}, settings {json.dumps(latest['settings'])}",
        f"previous: {who(previous)}; latest: {who(latest)}",
        "",
        "| figure | previous | latest | ratio | noise | |",
        "|---|---:|---:|---:|---:|---|",
    ]
    units = {key: fig["unit"] for key, fig in latest["figures"].items()}
    for key, a, b, ratio, noise, verdict in rows:
        if verdict or everything or latest["figures"][key]["kind"] != "value":
            noise_text = "" if not math.isfinite(noise) else f"±{100 * noise:.0f} %"
            lines.append(
                f"| {key} | {_number(a, units[key])} | {_number(b, units[key])} | "
                f"{_number(ratio, '')} | {noise_text} | {verdict.upper()} |"
            )
    slower = sum(verdict == "slower" for *_, verdict in rows)
    lines.append(f"\n{slower} slower beyond the noise, of {len(rows)} figures\n")
    return "\n".join(lines), slower


def compare_latest(results: Path = RESULTS, benchmark=None, machine=None, everything=False):
    """The report of every benchmark and machine in ``results`` (or only ``benchmark``,
    ``machine``) with two runs of the same settings; returns (text, slower count)."""
    texts, slower = [], 0
    for path in sorted(Path(results).glob("*/*.json")):
        if (benchmark and path.parent.name != benchmark) or (machine and path.stem != machine):
            continue
        for previous, latest in pairs(load(path)):
            text, n = report(previous, latest, everything)
            texts.append(text)
            slower += n
    if not texts:
        texts.append(f"no benchmark with two runs of the same settings in {results}")
    return "\n".join(texts), slower
