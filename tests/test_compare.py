"""Tests for granular_column.pipeline.compare on small synthetic results directories."""

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure  # a bare Figure renders PNGs with Agg, whatever the backend

from granular_column.pipeline.compare import compare_dirs, main


def _figure(path, shift=0.0, size=(4, 3)):
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = Figure(figsize=size, dpi=80)
    ax = fig.subplots()
    x = np.linspace(0, 2 * np.pi, 200)
    ax.plot(x, np.sin(x + shift))
    ax.set_xlabel("t")
    fig.savefig(path)


def _table(path, factor=1.0):
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(
        {
            "grain": np.arange(5),
            "speed": np.array([0.0, 1.5, 2.25, np.nan, 1e-3]) * factor,
            "label": ["a", "b", "c", "d", "e"],
        }
    ).to_csv(path, index=False)


def _results(root, shift=0.0, factor=1.0, size=(4, 3)):
    _figure(root / "figures" / "wave.png", shift, size)
    _table(root / "peaks" / "peaks.csv", factor)
    (root / "report.md").write_text(f"shift {shift}\n")  # not compared
    return root


@pytest.fixture
def old(tmp_path):
    return _results(tmp_path / "old")


def test_identical_dirs_match(old, tmp_path, capsys):
    new = _results(tmp_path / "new")
    (new / "report.md").write_text("different text, ignored\n")
    assert compare_dirs(old, new) == []
    assert main([str(old), str(new)]) == 0
    assert "2 files compared, all match" in capsys.readouterr().out
    assert not (tmp_path / "compare-diff").exists()


def test_moved_curve_differs_and_writes_diff_image(old, tmp_path, capsys):
    new = _results(tmp_path / "new", shift=0.5)
    diff_dir = tmp_path / "diffs"
    assert main([str(old), str(new), "--diff-dir", str(diff_dir)]) == 1
    out = capsys.readouterr().out
    assert "figures/wave.png" in out and "RMS" in out
    assert "peaks.csv" not in out
    panel = mpimg.imread(diff_dir / "figures" / "wave.png")
    h, w = mpimg.imread(old / "figures" / "wave.png").shape[:2]
    assert panel.shape[0] == h and panel.shape[1] == 3 * w + 8
    # compare_images must not leave "*-failed-diff.png" files in the results tree
    assert not list(new.rglob("*failed-diff*"))


def test_default_diff_dir_is_next_to_new(old, tmp_path, capsys):
    new = _results(tmp_path / "new", shift=0.5)
    assert main([str(old), str(new)]) == 1
    assert (tmp_path / "compare-diff" / "figures" / "wave.png").is_file()
    assert str(tmp_path / "compare-diff") in capsys.readouterr().out


def test_csv_beyond_rtol_names_file_and_column(old, tmp_path, capsys):
    new = _results(tmp_path / "new", factor=1 + 1e-4)
    assert main([str(old), str(new)]) == 1
    out = capsys.readouterr().out
    assert "peaks/peaks.csv" in out and "'speed'" in out
    assert "wave.png" not in out


def test_csv_below_rtol_matches(old, tmp_path):
    new = _results(tmp_path / "new", factor=1 + 1e-9)
    assert main([str(old), str(new)]) == 0
    assert main([str(old), str(tmp_path / "new"), "--rtol", "1e-12"]) == 0  # within scale_tol
    assert main([str(old), str(tmp_path / "new"), "--rtol", "1e-12", "--scale-tol", "0"]) == 1


def test_csv_small_entries_are_compared_on_their_column_scale(old, tmp_path):
    new = _results(tmp_path / "new")
    df = pd.read_csv(new / "peaks" / "peaks.csv")
    df.loc[0, "speed"] = 2e-9  # a zero moved by less than 1e-9 of the column's largest (2.25)
    df.to_csv(new / "peaks" / "peaks.csv", index=False)
    assert compare_dirs(old, new) == []
    assert len(compare_dirs(old, new, scale_tol=0.0)) == 1
    df.loc[0, "speed"] = 3e-9
    df.to_csv(new / "peaks" / "peaks.csv", index=False)
    (d,) = compare_dirs(old, new)
    assert "'speed'" in d.detail and "row 0" in d.detail


def test_csv_nan_against_number_and_text_change(old, tmp_path):
    new = _results(tmp_path / "new")
    df = pd.read_csv(new / "peaks" / "peaks.csv")
    df.loc[3, "speed"] = 7.0
    df.loc[1, "label"] = "z"
    df.to_csv(new / "peaks" / "peaks.csv", index=False)
    (d,) = compare_dirs(old, new)
    assert d.kind == "csv" and "'label'" in d.detail
    df.loc[1, "label"] = "b"
    df.to_csv(new / "peaks" / "peaks.csv", index=False)
    (d,) = compare_dirs(old, new)
    assert "'speed'" in d.detail and "row 3" in d.detail


def test_csv_column_and_shape_changes(old, tmp_path):
    new = _results(tmp_path / "new")
    df = pd.read_csv(new / "peaks" / "peaks.csv")
    df.rename(columns={"speed": "velocity"}).to_csv(new / "peaks" / "peaks.csv", index=False)
    (d,) = compare_dirs(old, new)
    assert "columns differ" in d.detail
    df.iloc[:3].to_csv(new / "peaks" / "peaks.csv", index=False)
    (d,) = compare_dirs(old, new)
    assert "shape differs" in d.detail


def test_file_on_one_side_only(old, tmp_path, capsys):
    new = _results(tmp_path / "new")
    (new / "peaks" / "peaks.csv").unlink()
    _table(new / "extra.csv")
    (new / "notes.log").write_text("not compared\n")
    diffs = {d.path: d.kind for d in compare_dirs(old, new)}
    assert diffs == {"peaks/peaks.csv": "only in OLD", "extra.csv": "only in NEW"}
    assert main([str(old), str(new)]) == 1
    out = capsys.readouterr().out
    assert "only in OLD" in out and "only in NEW" in out and "notes.log" not in out


def test_image_size_mismatch_is_a_difference(old, tmp_path, capsys):
    new = _results(tmp_path / "new", size=(5, 3))
    assert main([str(old), str(new), "--diff-dir", str(tmp_path / "d")]) == 1
    out = capsys.readouterr().out
    assert "wave.png" in out and "image size" in out
    assert (tmp_path / "d" / "figures" / "wave.png").is_file()


def test_missing_directory_is_usage_error(old, tmp_path, capsys):
    assert main([str(old), str(tmp_path / "nope")]) == 2
    assert "not found" in capsys.readouterr().err
    with pytest.raises(NotADirectoryError):
        compare_dirs(tmp_path / "nope", old)


def test_ignored_files_are_not_compared(tmp_path):
    old, new = tmp_path / "old", tmp_path / "new"
    for d in (old, new):
        d.mkdir()
    (old / "work_precision.csv").write_text("wall_s\n1.0\n")
    (new / "work_precision.csv").write_text("wall_s\n2.0\n")
    (old / "timing_only_here.csv").write_text("a\n1\n")
    assert len(compare_dirs(old, new)) == 2
    assert compare_dirs(old, new, ignore=("work_precision.csv", "timing_*")) == []


def test_a_window_size_may_move_by_a_grain_and_no_more(tmp_path):
    old, new = tmp_path / "old", tmp_path / "new"
    for d, window, check in ((old, 663, 6.8542e-06), (new, 664, 6.8544e-06)):
        d.mkdir()
        pd.DataFrame({"epsilon": [1.0], "window_max": [window], "step_check": [check]}).to_csv(
            d / "run.csv", index=False
        )
    assert compare_dirs(old, new) == []  # a grain, and 2e-10 of a step check
    pd.DataFrame({"epsilon": [1.0], "window_max": [665], "step_check": [6.8544e-06]}).to_csv(
        new / "run.csv", index=False
    )
    (d,) = compare_dirs(old, new)
    assert "'window_max'" in d.detail
