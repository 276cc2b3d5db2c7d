"""Samples inside the output intervals (solvers.sub_samples, solvers.taps) and the sensors that
decide their records while the run goes (measure.passages): what a run saves never changes
how it steps, and the samples are the run's own fields there."""

import numpy as np
import pytest

from granular_column import Column, HertzColumn
from granular_column.errors import ConfigError, RunError
from granular_column.measure.observers import PeakTrack
from granular_column.measure.passages import PassageSensors
from granular_column.measure.sensors import Sensors
from granular_column.scenes.nonlinear import sample_times
from granular_column.solvers import METHODS
from granular_column.solvers.laws import force_law
from granular_column.solvers.run import observe
from granular_column.solvers.taps import tap_buffers

INTERVAL, SENSOR_INTERVAL = 10.0, 0.02
GRAINS = [10, 100, 1000]


def deep_run(n_grains, epsilon=1.0, window="moving", dt=0.02, sensors=True, observers=(), method="rkn4"):
    """The deep scene's run in small (rkn4, window_step under the moving window; "moving-plain":
    without it): the peak track to n_grains / 2, and with ``sensors`` the PassageSensors at GRAINS."""
    column = HertzColumn(1.5, n_grains, epsilon)
    times = INTERVAL * np.arange(1, 200)
    track = PeakTrack(times, n_grains / 2)
    fine = sample_times(times, round(INTERVAL / SENSOR_INTERVAL))
    extra = [PassageSensors(column, GRAINS, track, fine, INTERVAL)] if sensors else []
    opts = {"dt": dt, "window": window, **({"window_step": True} if window == "moving" else {})}
    if window == "moving-plain":  # the moving window without window_step
        opts["window"] = "moving"
    run = observe(column, times, [track, *extra, *observers], method, **opts)
    return run, fine[fine <= run.times[-1]]


class Recorded:
    """Observer: declares the protection another observer declared, call by call (so a run
    without that observer's samples keeps the same grains)."""

    times = ()
    protection_moves = True

    def __init__(self, inner):
        self.inner, self.seen = inner, []

    def protected(self, times):
        self.seen.append(self.inner.protected(times))
        return self.seen[-1]

    def observe(self, t, first, w, v):
        pass

    def result(self):
        return self.seen


class Replayed:
    """Observer: the protection a :class:`Recorded` saw, in the same order."""

    times = ()
    protection_moves = True

    def __init__(self, seen):
        self.seen = iter(seen)

    def protected(self, times):
        return next(self.seen)

    def observe(self, t, first, w, v):
        pass

    def result(self):
        return None


def test_the_recording_kernel_steps_as_kick_drift_bit_for_bit():
    """kick_drift_taps leaves the fields kick_drift leaves, and its taps at step end j are the
    fields after a call of j steps (the closing kick applied), bit for bit."""
    column = HertzColumn(1.5, 300, 10.0)
    law = force_law(column)
    cls = METHODS["rkn4"]
    w0, v0 = column.initial_state()
    law.kick_drift(w0, v0, 0.02, 400, cls.kicks, cls.drifts)  # a pulse at ~grain 30
    taps = np.array([0, 5, 29, 30, 299])
    tw, tv, ta = tap_buffers(37, len(taps))
    w, v = w0.copy(), v0.copy()
    law.kick_drift_taps(w, v, 0.02, 37, cls.kicks, cls.drifts, taps, tw, tv, ta)
    for j in (0, 1, 36, 37):
        w_j, v_j = w0.copy(), v0.copy()
        law.kick_drift(w_j, v_j, 0.02, j, cls.kicks, cls.drifts)
        assert np.array_equal(tw[j], w_j[taps]) and np.array_equal(tv[j], v_j[taps])
        a_j = np.empty(len(w_j))
        law.acceleration(w_j, a_j)
        np.testing.assert_allclose(ta[j], a_j[taps], rtol=1e-13, atol=1e-300)
    assert np.array_equal(w, w_j) and np.array_equal(v, v_j)


def test_sub_samples_never_change_how_the_run_steps():
    """The peak track of a moving-window rkn4 run (window_step) is the same bit for bit with
    the sensors' sub-samples as without them, the protection the same in both."""
    column_n = 20_000
    # the sensors' protection recorded beside them; then the run without them, replayed
    column = HertzColumn(1.5, column_n, 1.0)
    times = INTERVAL * np.arange(1, 200)
    track = PeakTrack(times, column_n / 2)
    fine = sample_times(times, round(INTERVAL / SENSOR_INTERVAL))
    passage = PassageSensors(column, GRAINS, track, fine, INTERVAL)
    spy = Recorded(passage)
    opts = {"dt": 0.02, "window": "moving", "window_step": True}
    with_samples = observe(column, times, [track, passage, spy], "rkn4", **opts)
    recorded = with_samples.results[2]
    without = observe(column, times, [PeakTrack(times, column_n / 2), Replayed(recorded)], "rkn4", **opts)
    assert with_samples.results[0].equals(without.results[0])
    assert with_samples.work["steps"] == without.work["steps"]
    assert len(with_samples.results[1][0]) == len(GRAINS)


@pytest.mark.parametrize("method", ["rkn4", "verlet"])
def test_sub_samples_are_the_fields_of_full_outputs(method):
    """Growing window, where outputs do not change the run: each sensor's maxima and record
    against Sensors on full outputs at the same times (to roundoff); the step, 0.013, puts
    the samples inside the steps (the interpolant's: verlet's is its own kick-drift path)."""
    run, fine = deep_run(3000, window=True, dt=0.013, method=method)
    maxima, trace = run.results[1]
    reference = observe(
        HertzColumn(1.5, 3000, 1.0), fine, [Sensors(HertzColumn(1.5, 3000, 1.0), GRAINS, fine, trace=True)],
        method, dt=0.013,
    ).results[0]  # fmt: skip
    ref_max, ref_trace = reference
    for key in ("force_max", "v_max", "t_force", "t_v"):
        np.testing.assert_allclose(maxima[key], ref_max[key], rtol=1e-11)
    merged = trace.merge(ref_trace, on=["t", "n"], suffixes=("", "_ref"))
    assert len(merged) == len(trace)  # every sample on the fine grid
    np.testing.assert_allclose(merged["force"], merged["force_ref"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(merged["v"], merged["v_ref"], rtol=0, atol=1e-12)


def test_sub_samples_converge_at_the_method_order():
    """The sensors' maxima at dt = 0.04 and 0.02 against dt = 0.02 / 16 (the same sample grid:
    the parabola's error cancels): the error falls by ~2^4 (rkn4 is fourth order; measured
    16.0 and 18.2 for force_max and v_max, epsilon = 1, N = 3000)."""
    maxima = {dt: deep_run(3000, window=True, dt=dt)[0].results[1][0] for dt in (0.04, 0.02, 0.02 / 16)}
    for key in ("force_max", "v_max"):
        coarse, half = (np.abs(maxima[dt][key] - maxima[0.02 / 16][key]).max() for dt in (0.04, 0.02))
        assert 1e-12 < coarse < 1e-7 * maxima[0.04][key].max()
        assert 12 < coarse / half < 24


def test_the_moving_window_sensors_agree_with_full_outputs_of_a_growing_window():
    """The deep scene's sensors (moving window, sub-samples; N = 4000, sensors 10, 100, 1000)
    against Sensors on full outputs of the growing window's run at the same dt: without
    window_step the cut error only (measured 2e-13 at N = 2e4), with it (a longer step where
    the window is shallow) the step error (4e-9; dt / 2 moves the reference by 9e-11)."""
    column = HertzColumn(1.5, 4000, 1.0)
    plain, fine = deep_run(4000, window="moving-plain")
    stepped, _ = deep_run(4000)
    assert plain.self_check["window_max"] < 4000  # the window moved
    reference = observe(column, fine, [Sensors(column, GRAINS, fine)], "rkn4", dt=0.02).results[0][0]
    for run, rtol in ((plain, 1e-11), (stepped, 1e-7)):
        for key in ("force_max", "v_max", "t_force", "t_v"):
            np.testing.assert_allclose(run.results[1][0][key], reference[key], rtol=rtol)


def test_the_moving_window_keeps_a_sensor_until_its_record_ends():
    """Records that go on 60 durations past the passage: the protection the sensors declare
    as they go keeps their grains in the window to the end (without it the cut rule drops
    grain 100 at t ~ 120, a MovingWindowError)."""
    column = HertzColumn(1.5, 20_000, 1.0)
    times = INTERVAL * np.arange(1, 150)
    track = PeakTrack(times, 4000)
    sensors = PassageSensors(column, [100, 1000], track, sample_times(times, 500), INTERVAL, span=60.0)
    run = observe(column, times, [track, sensors], "rkn4", dt=0.02, window="moving")
    maxima, trace = run.results[1]
    last = trace.groupby("n")["t"].max()
    assert (last.to_numpy() > maxima["t_force"].to_numpy() + 100).all()
    assert run.self_check["window_max"] < 5000  # it cut all the same


def test_a_record_that_misses_the_passage_names_the_grain():
    """A record that starts after the pulse passed is a RunError naming the grain: 30 time
    units late it sees the wake (a maximum 0.0044 where the peak had 0.26), 1 late the
    pulse's tail (it begins at its maximum); so is a run that stops before a record ends.
    The records also start on the column's speed bound (front_reach), which no pulse
    outruns: the sensors of the tail's case read a column without it (a bound that never
    reaches the grain), so that the record does start late."""
    column = HertzColumn(1.5, 3000, 1.0)
    times = INTERVAL * np.arange(1, 100)
    fine = sample_times(times, 500)
    track = PeakTrack(times)
    late = PassageSensors(column, [100], track, fine, -30.0, span=0.0)
    with pytest.raises(RunError, match="grain 100: its velocity maximum .* missed the passage"):
        observe(column, times, [track, late], "rkn4", dt=0.02)
    track = PeakTrack(times)

    class Unbounded(HertzColumn):
        def front_reach(self, z, t, energy=0.5):
            return np.zeros(np.shape(t))

    unbounded = Unbounded(1.5, 3000, 1.0)
    tail = PassageSensors(unbounded, [100], track, fine, -1.0, span=0.0)
    with pytest.raises(RunError, match="grain 100: its force and velocity record .* begins at its maximum"):
        observe(column, times, [track, tail], "rkn4", dt=0.02)
    track = PeakTrack(times[:5])
    short = PassageSensors(column, [10, 100], track, fine, INTERVAL)
    with pytest.raises(RunError, match="grain 100: the run ended before its record"):
        observe(column, times[:5], [track, short], "rkn4", dt=0.02)


@pytest.mark.parametrize(
    "method, column",
    [("rk4", HertzColumn(1.5, 500, 1.0)), ("gear5", HertzColumn(1.5, 500, 1.0)),
     ("rkn4", Column(1.5, 500)), ("rkn4", HertzColumn(1.5, 500, 1.0, damping=0.01))],
    ids=["rk4", "gear5", "linear", "damped"],
)  # fmt: skip
def test_sub_samples_refuse_what_cannot_record_inside_its_steps(method, column):
    times = INTERVAL * np.arange(1, 4)
    track = PeakTrack(times)
    sensors = PassageSensors(column, [10], track, sample_times(times, 500), INTERVAL)
    with pytest.raises(ConfigError, match=f"method {method!r}.*kick-drift stepper"):
        observe(column, times, [track, sensors], method, dt=0.01)


def test_the_step_ends_of_a_grown_window_read_its_new_grains_at_rest():
    """``resize`` pads the grid alone (solvers.dense): the step ends kept from the last output
    lie on the window's old grains. A sensor on a grain the window has grown onto reads them
    as at rest, as the interpolant's padding does (this raised IndexError in the deep scene's
    run at eps = 2000, the sensor at grain 1000 beyond the 979 grains of the ends)."""
    from granular_column.solvers.sub_samples import Request, Taps

    class Asks:
        def sub_samples(self, t0, t1):
            return [t1], [2, 7]  # 0-based grains: one on the old ends, one beyond them

    ends_grains, window = 5, 10
    rng = np.random.default_rng(1)
    ends = (*(rng.normal(size=ends_grains) for _ in range(6)), 0.1)
    taps = Taps(Request.collect([Asks()], 0.0, 1.0), lo=0, m=window)
    taps.add_ends(ends, 0.9)
    t0, h, tw, tv, ta = taps.pieces[-1]
    assert (t0, h) == (0.9, 0.1)
    for got, k in ((tw, 0), (tv, 1), (ta, 2)):
        np.testing.assert_array_equal(got[:, 0], [ends[k][2], ends[k + 3][2]])
        np.testing.assert_array_equal(got[:, 1], [0.0, 0.0])


def test_a_fast_solitary_wave_is_recorded_from_before_its_passage():
    """At eps = 1e5 the solitary wave outruns what the first outputs predict (the linear front,
    then the track's speed): the record of grain 100 began after the passage (RunError) until
    the records also start on the column's speed bound (front_reach). The maxima are those of
    Sensors on full outputs of a growing-window run at the same step."""
    from granular_column.scenes.nonlinear import measure_sensors
    from granular_column.solvers import stable_dt

    column = HertzColumn(1.5, 5000, 1.0e5)
    dt = 0.9 * stable_dt(column, "rkn4")
    times = INTERVAL * np.arange(1, 60)
    track = PeakTrack(times, 2500)
    sensors = PassageSensors(
        column, GRAINS, track, sample_times(times, round(INTERVAL / SENSOR_INTERVAL)), INTERVAL
    )
    observe(column, times, [track, sensors], "rkn4", dt=dt, window="moving")
    maxima, _ = sensors.result()
    reference, _ = measure_sensors(column, GRAINS, INTERVAL, SENSOR_INTERVAL, "rkn4", dt=dt)
    np.testing.assert_allclose(maxima.to_numpy(), reference.to_numpy(), rtol=1e-9)
