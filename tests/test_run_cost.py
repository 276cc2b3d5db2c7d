"""granular_column.pipeline.run_cost: a run's cost from its jobs' benchmark records."""

import re
from pathlib import Path

import pytest

from granular_column.pipeline import run_cost

ROOT = Path(__file__).resolve().parents[1]
HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def record(path, s, cpu):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + f"{s}\t0:00:00\t1\t1\t1\t1\t0\t0\t50\t{cpu}\n")


def test_the_timing_studies_are_the_rules_that_hold_the_whole_machine():
    holding = set()
    for rules in (ROOT / "workflow/rules").glob("*.smk"):
        for name, body in re.findall(r"^rule (\w+):\n(.*?)(?=^\S|\Z)", rules.read_text(), flags=re.M | re.S):
            if "machine_share=1000" in body:
                holding.add(name)
    assert holding == set(run_cost.TIMING_STUDIES)


def test_studies_run_alone_and_the_rest_shares_the_cores(tmp_path):
    record(tmp_path / "simulate/decay/alpha_2.tsv", 10.0, 6.0)
    record(tmp_path / "simulate/decay/alpha_3.tsv", 30.0, 20.0)
    record(tmp_path / "make_table.tsv", 2.0, 2.0)
    record(tmp_path / "stability_map/alpha_3.tsv", 8.0, 7.0)
    jobs = run_cost.records(tmp_path)
    assert sorted(j["rule"] for j in jobs) == ["make_table", "simulate", "simulate", "stability_map"]
    total = run_cost.estimate(jobs, cores=2)
    assert total["jobs"] == 4 and total["wall_s"] == 50.0 and total["cpu_s"] == 35.0
    assert total["estimate_s"] == pytest.approx(8.0 + 42.0 / 2)
    assert total["floor_s"] == pytest.approx(8.0 + 28.0 / 2)


def test_a_rerun_job_counts_once_with_its_last_row(tmp_path, capsys):
    path = tmp_path / "simulate/alpha_2.tsv"
    record(path, 10.0, 6.0)
    path.write_text(path.read_text() + "4.0\t0:00:04\t1\t1\t1\t1\t0\t0\t50\tNA\n")
    assert run_cost.records(tmp_path) == [{"rule": "simulate", "s": 4.0, "cpu_s": 0.0}]
    run_cost.main([str(tmp_path), "--cores", "1"])
    assert "1 jobs: 4 s wall" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="no benchmark records"):
        run_cost.main([str(tmp_path / "empty")])
