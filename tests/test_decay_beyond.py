"""granular_column.studies.decay_beyond: the decay law followed deeper than the deep scene, on a
short column (the deep scene's settings, N = 5000)."""

from pathlib import Path

import numpy as np
import yaml

from granular_column.studies import decay_beyond

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())


def test_decay_beyond_compares_the_hertz_run_with_the_linear_one_to_the_column_end():
    n = 5000
    compared, info = decay_beyond.decay_beyond(CONFIG, 100.0, n)
    inside = compared.dropna(subset=["ratio"])
    assert len(inside) > 20
    # the runs go to the last output before 0.899 N, and a kick of epsilon = 100 is far faster
    # than the linear pulse: v_max / v_lin well above 1; the decay law's error is checked from
    # depth 100 (validity.compare_with_linear), and under 10 % there at this epsilon
    assert 0.8 * n < compared["z_v"].max() <= decay_beyond.STOP_FRACTION * n + 50
    assert np.all(inside["ratio"] > 1.4)
    checked = inside[inside["z_v"] >= 100]["decay_error"]
    assert checked.notna().all() and checked.max() < 0.1
    text = decay_beyond.report(compared, info, 100.0, n)
    assert "| 1e+03 |" in text and "within 1 % below depth" in text
