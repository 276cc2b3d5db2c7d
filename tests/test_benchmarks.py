"""The benchmarks' records (benchmarks/records.py): a record round-trips through its file, and
the comparison flags a slowdown beyond the records' own noise and not a change within it."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# loaded from its file: benchmarks/ is not a package the library or the tests install
_spec = importlib.util.spec_from_file_location("bench_records", ROOT / "benchmarks" / "records.py")
records = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(records)

MACHINE = {"id": "test-machine-2cpu", "cpu_model": "test", "cpu_count": 2, "load_average": [1.0, 1.0, 1.0]}


def run(walls, count=1000, settings=None, results=None):
    record = records.Record("toy", settings or {"n": 10}, MACHINE, {"hash": "0" * 40, "dirty": False})
    record.time("solve/wall", walls)
    record.value("solve/grain_steps", count)
    if results is not None:
        record.save(results)
    return record.data


def verdicts(previous, latest):
    return {key: verdict for key, *_, verdict in records.compare_figures(previous, latest)}


def test_figure_holds_its_samples_median_and_range():
    fig = records.figure([3.0, 1.0, 2.0, 10.0], "s", "time")
    assert (fig["median"], fig["min"], fig["max"], fig["n"]) == (2.5, 1.0, 10.0, 4)
    assert fig["values"] == [3.0, 1.0, 2.0, 10.0]
    with pytest.raises(ValueError):
        records.figure([1.0], kind="speed")


def test_record_round_trips_through_its_file(tmp_path):
    first = run([1.0, 1.1, 0.9], results=tmp_path)
    second = run([1.2, 1.0, 1.1], results=tmp_path)
    path = tmp_path / "toy" / "test-machine-2cpu.json"
    runs = records.load(path)
    assert [json.dumps(r, sort_keys=True) for r in runs] == [
        json.dumps(r, sort_keys=True) for r in (first, second)
    ]
    assert set(runs[0]) >= {
        "benchmark",
        "date",
        "commit",
        "machine",
        "settings",
        "figures",
        "load_average_end",
    }


def test_a_slowdown_beyond_the_noise_is_flagged():
    previous = run([1.00, 1.02, 0.98])
    assert verdicts(previous, run([1.50, 1.52, 1.48]))["solve/wall"] == "slower"
    assert verdicts(previous, run([0.50, 0.51, 0.49]))["solve/wall"] == "faster"


def test_a_change_within_the_noise_is_not_flagged():
    previous = run([1.0, 1.3, 0.8])  # a spread of 50 %
    assert verdicts(previous, run([1.3, 1.25, 1.35]))["solve/wall"] == ""  # 30 % slower: noise


def test_a_single_sample_gets_the_unmeasured_noise():
    rows = records.compare_figures(run([1.0]), run([1.2]))
    (_, _, _, ratio, noise, verdict) = next(r for r in rows if r[0] == "solve/wall")
    assert ratio == pytest.approx(1.2) and noise == records.UNMEASURED_NOISE and verdict == ""
    assert verdicts(run([1.0]), run([1.3]))["solve/wall"] == "slower"


def test_a_deterministic_value_that_moves_is_reported():
    previous = run([1.0, 1.0, 1.0])
    assert verdicts(previous, run([1.0, 1.0, 1.0], count=1000))["solve/grain_steps"] == ""
    assert verdicts(previous, run([1.0, 1.0, 1.0], count=1001))["solve/grain_steps"] == "changed"


def test_compare_pairs_the_latest_run_with_the_previous_of_the_same_settings(tmp_path):
    run([1.0, 1.01, 0.99], results=tmp_path)
    run([9.0, 9.0, 9.0], settings={"n": 99}, results=tmp_path)  # other settings: not compared
    run([2.0, 2.01, 1.99], results=tmp_path)
    text, slower = records.compare_latest(tmp_path)
    assert slower == 1
    assert "SLOWER" in text and '{"n": 10}' in text and '{"n": 99}' not in text
    text, slower = records.compare_latest(tmp_path, machine="another-machine")
    assert slower == 0 and text.startswith("no benchmark")


def test_fit_resources_writes_the_constants_that_cost_reads(tmp_path):
    """tools/fit_resources.py --write's format is constants.json's: the current values written
    back give the same file, and cost.linear reads what it wrote."""
    import subprocess
    import sys

    from granular_column.cost import constants, linear

    source = Path(constants.__file__).with_name(constants.FILE)
    copy = tmp_path / "constants.json"
    copy.write_text(source.read_text())
    changed = {**linear.SECONDS_PER_UPDATE, "verlet": 9.9e-9}
    code = (
        "import json, sys; from tools.fit_resources import write_constants; "
        "write_constants(json.loads(sys.argv[1]), sys.argv[2])"
    )
    for values in (changed, linear.SECONDS_PER_UPDATE):
        subprocess.run([sys.executable, "-c", code, json.dumps(values), str(copy)], cwd=ROOT, check=True)
        assert json.loads(copy.read_text())["linear"]["seconds_per_update"] == values
    assert copy.read_text() == source.read_text()


def test_a_memory_is_noisy_and_no_slowdown():
    def with_rss(rss):
        data = run([1.0, 1.0, 1.0])
        data["figures"]["rss"] = records.figure(rss, "MB", "memory")
        return data

    assert verdicts(with_rss([200.0]), with_rss([210.0]))["rss"] == ""  # within the unmeasured 25 %
    assert verdicts(with_rss([200.0]), with_rss([400.0]))["rss"] == "larger"
    _, slower = records.report(with_rss([200.0]), with_rss([400.0]))
    assert slower == 0


@pytest.fixture
def against(monkeypatch):
    """benchmarks/against.py (it imports benchmarks.records: the root on the path)."""
    monkeypatch.syspath_prepend(str(ROOT))
    return importlib.import_module("benchmarks.against")


def test_against_finds_the_runs_a_benchmark_appended(tmp_path, against):
    run([1.0], results=tmp_path)
    before = against.record_lengths(tmp_path)
    latest = run([2.0], results=tmp_path)
    assert against.new_runs(tmp_path, before) == [(Path("toy") / "test-machine-2cpu.json", latest)]
    assert against.new_runs(tmp_path, against.record_lengths(tmp_path)) == []


def test_against_quotes_the_median_of_the_rounds_ratios(against):
    rounds = [(run([1.0, 1.0]), run([2.0, 2.0])), (run([1.0]), run([0.5])), (run([2.0]), run([3.0]))]
    text = against.summary(rounds)
    row = next(line for line in text.splitlines() if line.startswith("| solve/wall"))
    assert row == "| solve/wall | 1 | 2 | 1.500 |"  # ratios 2, 0.5, 1.5: median 1.5
    assert "grain_steps" not in text  # values are not times


def test_against_refuses_a_run_without_records(against):
    with pytest.raises(ValueError, match="--no-record"):
        against.main("HEAD", "bench_solvers", ["--quick", "--no-record"])
