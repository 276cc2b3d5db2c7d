"""Compare two pipeline results directories (e.g. a reference run and a fresh run).

Usage::

    python -m granular_column.pipeline.compare OLD NEW [--diff-dir DIR] [--rms-tol X] [--rtol Y] [--atol Z]
                                              [--scale-tol S] [--ignore GLOB ...]

Both trees are walked recursively and files are matched by their path relative to OLD / NEW.

* ``*.png`` -- compared with :func:`matplotlib.testing.compare.compare_images`, which measures the RMS
  of the per-pixel difference on the 0-255 scale.  The default tolerance ``--rms-tol 2.0`` is the
  default of pytest-mpl: it absorbs anti-aliasing and font-hinting noise from a different
  FreeType / matplotlib build (typically well below 1), while a moved curve or a changed tick label
  in a 640x480 figure gives an RMS of several units to tens.  An image of a different pixel size is
  reported as a difference.  For every differing image a panel ``old | new | difference`` (the
  difference amplified tenfold, as matplotlib does) is written to the diff directory, at the same
  relative path; the default diff directory is ``compare-diff`` next to NEW (``NEW/../compare-diff``).
* ``*.csv`` -- read with pandas; the column names (in order) and the shape must agree, non-numeric
  columns must agree exactly, and numeric columns must satisfy
  ``|new - old| <= atol + rtol * |old| + scale_tol * max|old|`` (OLD as reference, the maximum
  over the column's finite values) with NaN equal to NaN in the same place.  The pipeline is
  deterministic: on one machine a rerun gives the same bytes.  Another CPU moves the last bits
  (numpy dispatches its float64 ``power``, ``cbrt``, ``exp``, ``log`` to other code where the CPU
  has AVX-512), and quantities that are differences or ratios of nearly equal numbers carry that
  further: on an AVX2-only CPU the committed baselines came out with an extrapolation's error bar
  ``beta1_err`` off by 1.6e-6 relative and a sensor's force 4e-7 (the force beyond a static load
  of 10^4, in a column whose peak is 1) by 1.1e-11, while every peak track of the CI-size scenes
  stayed within 1e-9 (docs/reproducibility.md; the 10^6-grain Hertz runs at small epsilon
  differ by more, 2.6e-8 / epsilon, and are not diffed).  Defaults: ``--rtol 1e-5``, above that, while any
  change of physics or parameters is far larger; ``--atol 1e-12`` so that exact zeros next to
  round-off residues do not count as differences; ``--scale-tol 1e-9``, the round-off of a
  column's small entries beside its large ones.  COLUMN_ATOL gives a column its own absolute
  tolerance: ``window_max``, a moving window's largest size in grains, moved by a grain there
  (where a value crosses the rest level), and ``step_check``, the step error estimated from a
  windowed run and a rerun (at half the step, or at 1.11 times it, the difference then times
  SAFETY / (1.11^4 - 1), about 3.8), by 2e-10 (3e-5 relative) when it was doubling's: each of
  the two runs is within the window's check_tol of 1e-9 of its full column, so their
  difference is known to that, not better, and the coarse route's to 3.8 times that.
  The worst relative difference ``|new - old| / |old|`` is reported with its column and row
  (0-based data row, header excluded).
* Every other file (``*.md``, ``*.pdf``, ``*.html``, logs, ...) is ignored: PDFs embed creation dates
  and are not byte-stable across machines, and the Markdown/HTML reports are rendered from the CSVs
  and figures that are compared here.

A png or csv present on only one side is a difference ("only in OLD" / "only in NEW").
Exit status: 0 when everything matches, 1 when something differs (one line per file), 2 for usage
errors such as a missing directory.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from dataclasses import dataclass
from fnmatch import fnmatch
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
from matplotlib.testing.compare import compare_images
from matplotlib.testing.exceptions import ImageComparisonFailure

RMS_TOL = 2.0
RTOL = 1e-5
ATOL = 1e-12
SCALE_TOL = 1e-9
# columns with their own absolute tolerance (module docstring): a moving window's size in
# grains, and a run's step-check estimate, from the difference of two windowed runs, each
# within the window's check_tol (1e-9) of its full column, times up to 3.8 (the coarse route)
COLUMN_ATOL = {"window_max": 1.0, "step_check": 4e-9}
COMPARED = (".png", ".csv")


@dataclass(frozen=True)
class Difference:
    path: str  # relative to OLD / NEW
    kind: str  # "only in OLD", "only in NEW", "image", "image size", "csv"
    detail: str

    def __str__(self) -> str:
        return f"{self.path}: {self.kind}: {self.detail}"


def _files(root: Path, exclude: Path | None, ignore: tuple[str, ...] = ()) -> set[str]:
    out = set()
    for p in root.rglob("*"):
        if p.is_file() and p.suffix.lower() in COMPARED:
            if exclude is not None and p.resolve().is_relative_to(exclude):
                continue
            rel = p.relative_to(root).as_posix()
            if not any(fnmatch(rel, pattern) for pattern in ignore):
                out.add(rel)
    return out


def _rgb(path: Path) -> np.ndarray:
    """PNG as float RGB in [0, 1], alpha composited over white."""
    img = mpimg.imread(path)
    if img.dtype.kind in "ui":  # imread gives floats for PNG, but be safe
        img = img / np.iinfo(img.dtype).max
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    if img.shape[2] == 4:
        img = img[..., :3] * img[..., 3:] + (1 - img[..., 3:])
    return img[..., :3]


def _diff_panel(old: Path, new: Path, out: Path) -> None:
    """Write ``old | new | 10 * |new - old|``; images of different sizes are padded with white."""
    a, b = _rgb(old), _rgb(new)
    h, w = max(a.shape[0], b.shape[0]), max(a.shape[1], b.shape[1])
    a, b = (np.pad(x, ((0, h - x.shape[0]), (0, w - x.shape[1]), (0, 0)), constant_values=1) for x in (a, b))
    diff = np.clip(10 * np.abs(b - a), 0, 1)
    gap = np.full((h, 4, 3), 0.5)
    out.parent.mkdir(parents=True, exist_ok=True)
    mpimg.imsave(out, np.concatenate([a, gap, b, gap, diff], axis=1))


def compare_png(old: Path, new: Path, rms_tol: float = RMS_TOL) -> tuple[str, str] | None:
    """Return ``(kind, detail)`` if the images differ beyond *rms_tol*, else None."""
    # compare_images writes a "*-failed-diff.png" next to the actual image: work on copies.
    with tempfile.TemporaryDirectory() as tmp:
        expected, actual = Path(tmp, "expected.png"), Path(tmp, "actual.png")
        shutil.copyfile(old, expected)
        shutil.copyfile(new, actual)
        try:
            res = compare_images(str(expected), str(actual), rms_tol, in_decorator=True)
        except ImageComparisonFailure as exc:
            return "image size", str(exc)
    if res is None:
        return None
    return "image", f"RMS {res['rms']:.3g} > tol {rms_tol:g}"


def _read_csv(path: Path) -> pd.DataFrame:
    try:
        return pd.read_csv(path)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()


def compare_csv(
    old: Path, new: Path, rtol: float = RTOL, atol: float = ATOL, scale_tol: float = SCALE_TOL
) -> str | None:
    """Return a description of the first structural or the worst numeric difference, else None."""
    a, b = _read_csv(old), _read_csv(new)
    if list(a.columns) != list(b.columns):
        return (
            f"columns differ: only in OLD {sorted(set(a.columns) - set(b.columns))}, "
            f"only in NEW {sorted(set(b.columns) - set(a.columns))}"
            + (", order differs" if set(a.columns) == set(b.columns) else "")
        )
    if a.shape != b.shape:
        return f"shape differs: OLD {a.shape}, NEW {b.shape}"
    worst = None  # (relative difference, column, row, old, new)
    n_bad = 0
    for col in a.columns:
        x, y = a[col], b[col]
        if pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y):
            xv, yv = x.to_numpy(float), y.to_numpy(float)
            finite = np.abs(xv[np.isfinite(xv)])
            floor = COLUMN_ATOL.get(col, atol) + scale_tol * (finite.max() if finite.size else 0.0)
            bad = ~np.isclose(yv, xv, rtol=rtol, atol=floor, equal_nan=True)
            if not bad.any():
                continue
            with np.errstate(divide="ignore", invalid="ignore"):
                rel = np.abs(yv - xv) / np.abs(xv)
            rel = np.where(bad, np.nan_to_num(rel, nan=np.inf), -1.0)
            i = int(np.argmax(rel))
            n_bad += int(bad.sum())
            if worst is None or rel[i] > worst[0]:
                worst = (float(rel[i]), col, i, float(xv[i]), float(yv[i]))
        else:
            bad = ~((x.astype(str) == y.astype(str)) | (x.isna() & y.isna())).to_numpy()
            if bad.any():
                i = int(np.argmax(bad))
                return f"non-numeric column {col!r} differs at row {i}: OLD {x.iloc[i]!r}, NEW {y.iloc[i]!r}"
    if worst is None:
        return None
    rel, col, i, xo, yn = worst
    return (
        f"worst relative difference {rel:.3g} in column {col!r}, row {i} "
        f"(OLD {xo!r}, NEW {yn!r}); {n_bad} value(s) beyond rtol {rtol:g} / atol {atol:g} / "
        f"scale_tol {scale_tol:g}"
    )


def default_diff_dir(new: str | Path) -> Path:
    return Path(new).resolve().parent / "compare-diff"


def compare_dirs(
    old: str | Path,
    new: str | Path,
    diff_dir: str | Path | None = None,
    rms_tol: float = RMS_TOL,
    rtol: float = RTOL,
    atol: float = ATOL,
    ignore: tuple[str, ...] = (),
    scale_tol: float = SCALE_TOL,
) -> list[Difference]:
    """Compare the png and csv files of two results trees; see the module docstring.

    Side-by-side panels of differing images go to *diff_dir* (default ``NEW/../compare-diff``);
    files inside *diff_dir* are never compared themselves, nor those whose relative path matches
    a glob of *ignore* (e.g. timing studies, whose wall times differ from run to run).
    """
    old, new = Path(old), Path(new)
    for d in (old, new):
        if not d.is_dir():
            raise NotADirectoryError(f"not a directory: {d}")
    diff_dir = Path(diff_dir) if diff_dir is not None else default_diff_dir(new)
    in_old, in_new = (_files(d, diff_dir.resolve(), tuple(ignore)) for d in (old, new))
    diffs = [Difference(p, "only in OLD", "missing in NEW") for p in sorted(in_old - in_new)]
    diffs += [Difference(p, "only in NEW", "missing in OLD") for p in sorted(in_new - in_old)]
    for rel in sorted(in_old & in_new):
        po, pn = old / rel, new / rel
        if rel.lower().endswith(".png"):
            res = compare_png(po, pn, rms_tol)
            if res is not None:
                _diff_panel(po, pn, diff_dir / rel)
                diffs.append(Difference(rel, res[0], f"{res[1]}; diff image {diff_dir / rel}"))
        else:
            detail = compare_csv(po, pn, rtol, atol, scale_tol)
            if detail is not None:
                diffs.append(Difference(rel, "csv", detail))
    diffs.sort(key=lambda d: d.path)
    return diffs


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m granular_column.pipeline.compare",
        description="Compare the png figures and csv tables of two results directories.",
    )
    ap.add_argument("old", type=Path, help="reference results directory")
    ap.add_argument("new", type=Path, help="results directory to check")
    ap.add_argument("--diff-dir", type=Path, help="where diff images go (default: NEW/../compare-diff)")
    ap.add_argument(
        "--rms-tol", type=float, default=RMS_TOL, help=f"image RMS tolerance, 0-255 (default {RMS_TOL})"
    )
    ap.add_argument("--rtol", type=float, default=RTOL, help=f"csv relative tolerance (default {RTOL:g})")
    ap.add_argument("--atol", type=float, default=ATOL, help=f"csv absolute tolerance (default {ATOL:g})")
    ap.add_argument(
        "--scale-tol",
        type=float,
        default=SCALE_TOL,
        help=f"csv tolerance relative to a column's largest value (default {SCALE_TOL:g})",
    )
    ap.add_argument(
        "--ignore",
        action="append",
        default=[],
        metavar="GLOB",
        help="skip files whose relative path matches GLOB (repeatable)",
    )
    args = ap.parse_args(argv)
    for d in (args.old, args.new):
        if not d.is_dir():
            print(f"error: results directory not found: {d}", file=sys.stderr)
            return 2
    diff_dir = args.diff_dir if args.diff_dir is not None else default_diff_dir(args.new)
    ignore = tuple(args.ignore)
    diffs = compare_dirs(
        args.old, args.new, diff_dir, args.rms_tol, args.rtol, args.atol, ignore, args.scale_tol
    )
    n = len(_files(args.old, diff_dir.resolve(), ignore) | _files(args.new, diff_dir.resolve(), ignore))
    if not diffs:
        print(f"{n} files compared, all match")
        return 0
    for d in diffs:
        print(d)
    print(f"{len(diffs)} of {n} files differ")
    if any(d.kind.startswith("image") for d in diffs):
        print(f"side-by-side diff images (old | new | difference) in {diff_dir}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
