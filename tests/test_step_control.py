"""The steppers' step control (solvers/step_control.py, options pulse_steps and forming_steps):
the width it measures, that it is off by default, the forming pulse's steps, and that with it
the scene's step meets its tolerance where the fixed step fails (epsilon = 1000 and 1e4)
against a run at a 10x smaller step."""

import numpy as np
import pytest

from granular_column import HertzColumn, simulate, stable_dt
from granular_column.errors import StepTooCoarseError
from granular_column.scenes.nonlinear import measure_peaks
from granular_column.solvers.step_control import FORMING_DEPTH, controlled_step, forming, pulse_width


def test_the_width_of_a_gaussian_is_its_fwhm():
    z = np.arange(400.0)
    for sigma in (3.0, 10.0, 40.0):
        v = np.exp(-0.5 * ((z - 201.3) / sigma) ** 2)
        fwhm = 2 * np.sqrt(2 * np.log(2)) * sigma
        assert pulse_width(v) == pytest.approx(fwhm, rel=0.1 / sigma**2)  # linear interpolation


def test_the_width_of_the_kick_is_one_grain_and_the_main_lobe_only():
    assert pulse_width(np.array([1.0, 0.0, 0.0])) == 1.0
    v = np.array([0.9, 0.1, 0.0, 0.2, 1.0, 0.2, 0.0])  # a side lobe above half is not counted
    assert pulse_width(v) == pytest.approx(2 * 0.5 / 0.8)  # the half crossings at 3.375 and 4.625


def test_the_width_is_the_half_crossings_searched_with_numpy():
    # the numba pass against the same definition written with numpy's searches, bit for bit
    def numpy_width(v):
        i = int(np.argmax(v))
        half = 0.5 * v[i]
        if not half > 0:
            return 1.0
        left, right = np.flatnonzero(v[:i] < half), np.flatnonzero(v[i:] < half)
        x_left = left[-1] + (half - v[left[-1]]) / (v[left[-1] + 1] - v[left[-1]]) if left.size else -0.5
        hi = i + right[0] if right.size else None
        x_right = hi - 1 + (v[hi - 1] - half) / (v[hi - 1] - v[hi]) if right.size else len(v) - 0.5
        return max(float(x_right - x_left), 1.0)

    rng = np.random.default_rng(5)
    pulses = [rng.normal(size=n) for n in (1, 2, 5, 40, 300)]
    pulses += [np.exp(-0.5 * ((np.arange(60.0) - c) / 4.0) ** 2) for c in (0.0, 29.3, 59.0)]  # at the ends
    pulses += [-np.ones(4), np.array([0.2, np.nan, 1.0])]
    for v in pulses:
        assert pulse_width(v) == numpy_width(v)


def test_the_step_follows_the_pulse_and_never_exceeds_dt():
    column = HertzColumn(1.5, 1000, 1e4)
    narrow, broad = np.zeros(1000), np.zeros(1000)
    narrow[500] = 1.0
    broad[:] = np.exp(-0.5 * ((np.arange(1000) - 500) / 30.0) ** 2)
    short = controlled_step(column, 0, narrow, 0.6, 0.2, 16)
    assert short < 0.2 / 16
    assert controlled_step(column, 0, broad, 0.6, 0.2, 16) == 0.2  # capped at dt
    assert controlled_step(column, 0, narrow, 0.6, 0.2, 0) == 0.2  # off


def test_off_by_default_bitwise():
    column = HertzColumn(1.5, 300, 100.0)
    times = np.arange(5.0, 60.0, 5.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    a = simulate(column, times, "rkn4", dt=dt)
    b = simulate(column, times, "rkn4", dt=dt, pulse_steps=0)
    assert np.array_equal(a.v, b.v)
    c = simulate(column, times, "rkn4", dt=dt, pulse_steps=16)
    assert c.work["steps"] > a.work["steps"]


def test_a_bad_pulse_steps_names_the_option():
    with pytest.raises(ValueError, match="pulse_steps"):
        simulate(HertzColumn(1.5, 50, 1.0), [1.0], "rkn4", dt=0.1, pulse_steps=-1)
    with pytest.raises(ValueError, match=r"forming_steps=-2"):
        simulate(HertzColumn(1.5, 50, 1.0), [1.0], "rkn4", dt=0.1, forming_steps=-2)


def test_forming_steps_take_over_while_the_peak_is_shallow():
    v = np.zeros(300)
    v[FORMING_DEPTH - 2] = 1.0  # grain FORMING_DEPTH - 1, 1-based
    assert forming(0, v, 16, 128) == 128
    assert forming(1, v, 16, 128) == 16  # the window starts one grain deeper: the peak at FORMING_DEPTH
    assert forming(0, v, 16, 8) == 16  # never fewer than pulse_steps
    assert forming(0, v, 16, 0) == 16
    assert forming(FORMING_DEPTH - 2, v[FORMING_DEPTH - 2 :], 16, 128) == 128  # the peak at the window's top
    assert forming(FORMING_DEPTH - 1, v, 16, 128) == 16  # from there on the peak lies deeper


@pytest.mark.slow
def test_forming_steps_remove_the_error_made_where_contacts_open():
    # eps = 1e5: the solitary wave forms in the top grains, where contacts open; at 32 steps
    # per passage the error made there dominates the track (measured 3.5e-6 against 1.8e-7
    # with 256 while forming, N = 3000, to depth 1800)
    column = HertzColumn(1.5, 3000, 1e5)
    times = np.arange(10.0, 240.0, 10.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    cols = ["z_w", "w_max", "z_v", "v_max"]

    def track(**options):
        return measure_peaks(column, times, "rkn4", stop_depth=1800, dt=dt, **options)[0][cols].to_numpy()

    reference = track(pulse_steps=128, forming_steps=1024)
    plain = np.max(np.abs(track(pulse_steps=32) - reference) / np.abs(reference))
    formed = np.max(np.abs(track(pulse_steps=32, forming_steps=256) - reference) / np.abs(reference))
    assert plain > 1e-6 and formed < plain / 5


@pytest.mark.parametrize("epsilon", [1000.0, 1e4])
def test_the_controlled_step_meets_its_tolerance_where_the_fixed_one_fails(epsilon):
    column = HertzColumn(1.5, 2000, epsilon)
    times = np.arange(1.0, 110.001, 1.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    with pytest.raises(StepTooCoarseError):
        measure_peaks(column, times, "rkn4", dt=dt, peak_tol=1e-4)
    passed, _ = measure_peaks(column, times, "rkn4", dt=dt, pulse_steps=16, peak_tol=1e-4)
    assert passed.attrs["step_check"] <= 1e-4
    assert passed.attrs["dt_min"] < dt / 10
    finer, _ = measure_peaks(column, times, "rkn4", dt=dt / 10, pulse_steps=160)
    cols = ["z_w", "w_max", "z_v", "v_max"]
    error = np.abs(passed[cols].to_numpy() - finer[cols].to_numpy()) / np.abs(finer[cols].to_numpy())
    assert error.max() <= 1e-4


def test_the_step_check_takes_a_lobe_tie_for_a_tie_not_a_step_error():
    # eps = 30 at N = 10^6: where two lobes are as high, the run and its rerun at dt/2 may
    # pick different ones (the depth jumps by a lobe, the value does not move)
    from granular_column.measure.peaks import LOBE_TIE
    from granular_column.models import theory
    from granular_column.scenes.track_check import check_step

    column = HertzColumn(1.5, 1500, 100.0)
    times = np.arange(10.0, 150.0, 10.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    track, _ = measure_peaks(column, times, "rkn4", dt=dt, pulse_steps=16)
    assert check_step(column, track, "rkn4", 1e-4, dt=dt, pulse_steps=16).estimate < 1e-4
    row = len(track) // 3
    length = float(theory.pulse_length(track.loc[row, "z_v"], 1.5))
    tied = track.copy()
    tied.loc[row, "z_v"] -= 2 * LOBE_TIE * length  # the peak on the lobe behind
    assert check_step(column, tied, "rkn4", 1e-4, dt=dt, pulse_steps=16).estimate < 1e-4
    for change in ({"z_v": -0.5 * LOBE_TIE * length}, {"v_max": 1e-3 * track.loc[row, "v_max"]}):
        moved = track.copy()
        ((key, delta),) = change.items()
        moved.loc[row, key] += delta
        with pytest.raises(StepTooCoarseError, match=f"{key} at output {row} "):
            check_step(column, moved, "rkn4", 1e-4, dt=dt, pulse_steps=16)
    # a tie is rare (eps = 30: 3 outputs of 10 990); at many outputs it is no tie
    tied.loc[row + 1 : row + 2, "z_v"] -= 2 * LOBE_TIE * length
    with pytest.raises(StepTooCoarseError, match="3 of 14 outputs are not comparable"):
        check_step(column, tied, "rkn4", 1e-4, dt=dt, pulse_steps=16)


def test_refined_options_halve_every_step_the_run_takes():
    from granular_column.solvers.step_control import refined_options

    options = {"dt": 0.2, "pulse_steps": 6, "forming_steps": 0, "window": "moving", "back_margin": 8.0}
    assert refined_options(options) == {**options, "dt": 0.1, "pulse_steps": 12}
    assert refined_options(options, shadow=False)["check_fraction"] == 0.0
    assert refined_options({"dt": 0.2}, factor=4) == {"dt": 0.05}
    assert "check_fraction" not in refined_options({"dt": 0.2, "window": True}, shadow=False)
    moving = {"dt": 0.2, "window": "moving"}  # a step check's companion: the shadow's cut rule
    assert refined_options(moving, shadow=False, cut_stretch=2.0)["cut_stretch"] == 2.0
    assert "cut_stretch" not in refined_options({"dt": 0.2, "window": True}, cut_stretch=2.0)
    assert options["dt"] == 0.2  # the run's own options untouched
