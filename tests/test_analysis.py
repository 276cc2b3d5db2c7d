"""Measurements and theory against exact, hand-made inputs."""

import re

import numpy as np
import pandas as pd
import pytest

from granular_column.measure.exponents import extrapolate, fit_exponent, local_exponents
from granular_column.measure.observers import PeakTrack, Snapshots
from granular_column.measure.peaks import check_advancing, check_inside, peak_track
from granular_column.measure.pulses import reflection_time
from granular_column.models import theory
from granular_column.models.column import Column
from granular_column.models.peak import LOBE_JUMP, TRACK_COLUMNS, field_peaks, peak, peaks
from granular_column.report.table_one import (
    TABLE_COLUMNS,
    table_one,
    table_one_deep,
    table_one_deep_markdown,
    table_one_markdown,
)


def test_peak_interpolation_is_exact_on_a_parabola():
    z = np.arange(1, 11, dtype=float)
    rows = np.array([3.0 - 2.0 * (z - 5.3) ** 2, 1.0 - (z - 7.9) ** 2])
    depth, value = peaks(rows)
    np.testing.assert_allclose(depth, [5.3, 7.9], rtol=1e-14)
    np.testing.assert_allclose(value, [3.0, 1.0], rtol=1e-14)


def test_the_one_row_peak_is_bitwise_the_rows_peaks():
    rng = np.random.default_rng(7)
    for k in range(3000):
        n = int(rng.integers(1, 60))  # 1 and 2 grains: no neighbours to interpolate with
        x = rng.normal(size=n) if k % 2 else np.exp(-0.5 * ((np.arange(n) - rng.uniform(0, n)) / 2.0) ** 2)
        (z,), (value,) = peaks(x)
        assert peak(x) == (z, value)


def test_peak_on_the_boundary_is_taken_as_it_is():
    depth, value = peaks(np.array([[5.0, 4.0, 1.0, 0.0]]))
    assert depth[0] == 1 and value[0] == 5.0
    depth, value = peaks(np.array([[1.0], [3.0]]))  # one grain per row
    assert list(depth) == [1.0, 1.0] and list(value) == [1.0, 3.0]
    depth, value = peaks(np.array([[1.0, 0.5], [0.5, 2.0]]))
    assert list(depth) == [1.0, 2.0] and list(value) == [1.0, 2.0]


def test_the_peak_observer_sees_windows_as_peak_track_sees_the_column():
    """Fields shown as windows (first, first + len) give the track of the whole column, and
    the observer asks to stop at the first time the velocity peak passes stop_depth."""
    times = np.arange(1.0, 7.0)
    depth = np.arange(1, 61, dtype=float)
    w = np.array([np.exp(-((depth - 8 * t) ** 2) / 20) for t in times])
    v = np.array([0.5 * np.exp(-((depth - 8 * t - 2) ** 2) / 10) for t in times])
    observer, shots = PeakTrack(times, stop_depth=35.0), Snapshots(times[[2]])
    stopped = []
    for t, w_t, v_t in zip(times, w, v, strict=True):
        first = int(4 * t)  # every window holds the pulse
        window = (w_t[first : first + 40].copy(), v_t[first : first + 40].copy())
        stopped.append(observer.observe(t, first, *window))
        if t in shots.times:
            shots.observe(t, first, *window)
            window[0][:] = -1.0  # the observer's copy is its own
    assert stopped == [False, False, False, False, True, True]  # z_v = 8 t + 2
    track = observer.result()
    assert tuple(track.columns) == TRACK_COLUMNS
    pd.testing.assert_frame_equal(track, peak_track(times, w, v), check_exact=True)
    [(t, first, w_shot, v_shot)] = shots.result()
    assert (t, first) == (3.0, 12) and np.array_equal(w_shot, w[2, 12:52])


def power_law_track(beta_w, beta_v, curvature=0.0):
    t = np.arange(10.0, 1010.0, 10.0)
    z = t**1.3
    return pd.DataFrame(
        {
            "t": t,
            "z_w": z,
            "w_max": z ** -(beta_w + curvature * z ** (-1 / 3)),
            "z_v": z,
            "v_max": z**-beta_v,
        }
    )


def test_local_exponent_of_a_power_law_is_its_exponent():
    local = local_exponents(power_law_track(0.136, 0.219), "v", lag=20)
    np.testing.assert_allclose(local["exponent"], 0.219, rtol=1e-12)
    assert len(local) == 98


def test_extrapolation_recovers_the_intercept_of_a_straight_line():
    z = np.linspace(500, 9000, 50)
    local = pd.DataFrame({"z": z, "exponent": 0.2 - 0.09 * z ** (-1 / 3)})
    intercept, slope = extrapolate(local, z_min=1000)
    assert intercept == pytest.approx(0.2, abs=1e-12)
    assert slope == pytest.approx(-0.09, abs=1e-10)


def test_fit_family_spread_is_zero_for_a_pure_power_law_and_not_otherwise():
    beta, error, fits = fit_exponent(power_law_track(0.15, 0.2), "w", [10, 20], [500, 1000])
    assert beta == pytest.approx(0.15, abs=1e-10) and error < 1e-10 and len(fits) == 4
    _, error, _ = fit_exponent(power_law_track(0.15, 0.2, curvature=0.3), "w", [10, 20], [500, 1000])
    assert error > 1e-5


def test_lag_must_be_a_multiple_of_the_sampling():
    with pytest.raises(ValueError, match="lag=15"):
        local_exponents(power_law_track(0.1, 0.2), "w", lag=15)


def test_too_few_points_for_the_fit_names_z_min():
    with pytest.raises(ValueError, match="z_min=1000000000"):
        extrapolate(pd.DataFrame({"z": [10.0, 20.0], "exponent": [0.1, 0.1]}), z_min=1e9)


def test_front_arrival_inverts_front_position():
    for alpha in (1.5, 2.0, 5.0):
        assert theory.front_position(theory.front_arrival_time(9000, alpha), alpha) == pytest.approx(9000)
    # the digest's number: the front reaches N = 1000 at t ~ 237 for alpha = 2
    assert reflection_time(Column(2.0, 1000)) == pytest.approx(237.1, abs=0.1)


def test_beta2_branches_meet_at_alpha_three_and_switch_there():
    assert theory.beta2_dispersive(3.0) == pytest.approx(theory.beta1(3.0))
    assert theory.beta2(2.0) == pytest.approx(5 / 24)
    assert theory.beta2(5.0) == pytest.approx(0.2)
    np.testing.assert_allclose(theory.beta2([1.5, 4.0]), [0.25, 0.1875])


def test_scalings_of_section_four():
    assert theory.pulse_length(1000.0, 2.0) == pytest.approx(10.0)
    assert theory.pulse_length(1000.0, 5.0) == pytest.approx(1000.0**0.4)
    x, f = theory.rescale_pulse(np.array([990.0, 1000.0]), np.array([1.0, 2.0]), 1000.0, 2.0, "velocity")
    np.testing.assert_allclose(x, [-1.0, 0.0])
    np.testing.assert_allclose(f, np.array([1.0, 2.0]) * 1000.0 ** (5 / 24))
    with pytest.raises(ValueError, match="kind='pressure'"):
        theory.rescale_pulse(x, f, 1000.0, 2.0, "pressure")


def test_table_one_needs_every_alpha_of_the_paper():
    exponents = pd.DataFrame(
        {
            "alpha": [2.0],
            "beta1": [0.1],
            "beta1_err": [0.0],
            "beta2": [0.2],
            "beta2_err": [0.0],
            "beta1_theory": [0.1],
            "beta2_theory": [0.2],
        }
    )
    paper = pd.DataFrame({"alpha": [2.0, 3.0], "beta1": [0.136, 0.167], "beta2": [0.219, 0.189]})
    with pytest.raises(ValueError, match=r"alpha=\[3.0\]"):
        table_one(exponents, paper)
    table = table_one(exponents, paper.iloc[:1])
    assert list(table.columns) == TABLE_COLUMNS
    markdown = table_one_markdown(table)
    assert "| -0.0360 |" in markdown and "| -0.0190 |" in markdown  # deviations from the paper


@pytest.mark.parametrize(
    ("err", "shown"),
    [
        (0.00021, "0.1999 ± 0.0002"),
        (3.27e-05, "0.19995 ± 0.00003"),  # below the fourth digit: shown down to its first digit
        (9.6e-06, "0.19995 ± 0.00001"),  # rounded up to 1e-05, not 0.000010
        (0.0, "0.1999 ± 0"),  # a single fit choice: exactly no spread
    ],
)
def test_table_one_never_prints_a_zero_error_bar(err, shown):
    row = {"alpha": 5.0, "beta1_paper": 0.2, "beta2_paper": 0.202, "beta1_theory": 0.2, "beta2_theory": 0.2}
    row |= {"beta1": 0.199946, "beta1_err": err, "beta2": 0.2030, "beta2_err": 0.0002}
    markdown = table_one_markdown(pd.DataFrame([row])[TABLE_COLUMNS])
    assert f"| {shown} |" in markdown
    assert not re.search(r"± 0\.0+(?!\d)", markdown)  # no ± 0.0000, at any number of digits


@pytest.mark.slow
def test_saved_figures_carry_no_volatile_metadata(tmp_path, monkeypatch):
    from granular_column.plotting import style as plotting

    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    for name in ("a", "b"):
        fig, ax = plotting.figure()
        ax.plot([0, 1], [0, 1])
        plotting.save(fig, tmp_path / f"{name}.png")
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert (tmp_path / "a.pdf").read_bytes() == (tmp_path / "b.pdf").read_bytes()
    assert b"Software" not in (tmp_path / "a.png").read_bytes()
    assert b"CreationDate" not in (tmp_path / "a.pdf").read_bytes()
    assert b"Producer" not in (tmp_path / "a.pdf").read_bytes()
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "946684800")  # 2000-01-01
    fig, ax = plotting.figure()
    plotting.save(fig, tmp_path / "dated.png")
    assert b"D:20000101" in (tmp_path / "dated.pdf").read_bytes()


def test_a_peak_that_jumps_to_another_feature_is_refused():
    z = np.arange(1, 301)
    times = np.array([10.0, 20.0, 30.0, 40.0])
    centres = [50.0, 100.0, 150.0, 200.0]
    w = np.array([np.exp(-(((z - c) / 5.0) ** 2)) for c in centres])
    track = peak_track(times, w, w)
    assert np.allclose(track["z_w"], centres, atol=1e-2)
    # at t = 40 a bump behind the pulse (a reflection, a tail feature) is the largest value
    w[3] += 2 * np.exp(-(((z - 120.0) / 5.0) ** 2))
    with pytest.raises(ValueError, match=r"peak of w does not advance: .* at t = 30, then .* at t = 40"):
        peak_track(times, w, w)


def test_a_peak_may_fall_back_to_a_lobe_behind_within_lobe_jump_pulse_lengths():
    # a nonlinear pulse at depth 3e5 whose peak trades places with a lobe behind it (eps = 30
    # at N = 10^6: 87 grains back, 1.3 pulse lengths), then a fall back of 3 pulse lengths
    alpha, depth = 1.5, 3e5
    length = float(theory.pulse_length(depth, alpha))  # about 66 grains
    z_v = depth + np.array([0.0, 90.0, 90.0 - 1.3 * length, 270.0, 360.0])
    track = pd.DataFrame(
        {"t": 10.0 * np.arange(5), "z_w": depth + 90.0 * np.arange(5), "w_max": 1.0, "z_v": z_v, "v_max": 1.0}
    )
    with pytest.raises(ValueError, match=r"peak of v does not advance: .* at t = 10, then .* at t = 20"):
        check_advancing(track)
    check_advancing(track, lobes=(alpha, LOBE_JUMP))
    track.loc[4, "z_v"] = depth + 270.0 - 3.0 * length
    with pytest.raises(
        ValueError, match=r"peak of v does not advance: .* at t = 30, more than 2 pulse lengths behind"
    ):
        check_advancing(track, lobes=(alpha, LOBE_JUMP))


def test_a_peak_ahead_of_the_front_is_refused():
    alpha = 2.0
    times = np.array([100.0, 110.0])
    z0 = theory.front_position(times, alpha)  # about 370 and 420
    z = np.arange(1, 2001)
    w = np.array([np.exp(-(((z - (c - 10)) / 5.0) ** 2)) for c in z0])
    peak_track(times, w, w, alpha=alpha)
    w[1] = np.exp(-(((z - 1500) / 5.0) ** 2))
    with pytest.raises(ValueError, match=r"at t = 110 lies at z = 1500.*ahead of the front"):
        peak_track(times, w, w, alpha=alpha)


def test_a_track_that_reaches_the_bottom_is_not_fitted():
    times = np.arange(10.0, 1250.0, 10.0)  # alpha = 2: the front reaches 9000 at t = 1231.5
    track = pd.DataFrame({"t": times})
    check_inside(track, 10_000, 2.0)
    with pytest.raises(ValueError, match=r"at t = 1240 the front is at z0 = 9\d+.*n_grains = 9100"):
        check_inside(track, 9100, 2.0)


def test_table_one_deep_adds_the_model_error_in_quadrature():
    table = pd.DataFrame(
        {
            "alpha": [2.0, 3.0],
            "beta1": [0.136, 0.1675],
            "beta1_err": [0.0003, 0.0],
            "beta2": [0.219, 0.19],
            "beta2_err": [0.0004, 0.0005],
            "beta1_paper": [0.136, 0.167],
            "beta2_paper": [0.219, 0.189],
            "beta1_theory": [0.125, 1 / 6],
            "beta2_theory": [0.2083, 1 / 6],
        }
    )
    deep = pd.DataFrame(
        {"alpha": [2.0], "beta1": [0.132], "beta1_err": [0.003], "beta2": [0.215], "beta2_err": [0.0012]}
    )
    out = table_one_deep(table, deep)
    row = out.iloc[0]
    assert row["beta1_bias"] == pytest.approx(0.004)
    assert row["beta1_total_err"] == pytest.approx(np.sqrt(0.0003**2 + 0.004**2 + 0.003**2))
    assert row["beta2_total_err"] == pytest.approx(np.sqrt(0.0004**2 + 0.004**2 + 0.0012**2))
    assert np.isnan(out.iloc[1]["beta1_deep"])  # alpha = 3 has no deep run: said so, not guessed
    text = table_one_deep_markdown(out, 10_000, 1_000_000)
    assert "N = 10⁴" in text and "N = 10⁶" in text
    assert "0.1360 ± 0.0050" in text and "0.1320 ± 0.0030" in text
    assert "0.1675 ± 0 (fit only)" in text  # alpha = 3: a zero spread, shown as exactly zero
    assert "not in deep.alpha" in text and "nan" not in text


def test_both_fields_peaks_in_one_call_are_each_fields_peak():
    rng = np.random.default_rng(11)
    for n in (1, 2, 3, 40):
        w, v = rng.normal(size=n), rng.normal(size=n)
        assert field_peaks(w, v) == (*peak(w), *peak(v))
