"""The steppers' moving window (solvers/window/, the wake cone) against the growing window, which
keeps every grain behind the pulse: the same steps, so they differ only by the cut."""

import numpy as np
import pytest

from granular_column import Column, HertzColumn, stable_dt
from granular_column.errors import ConfigError, MovingWindowError
from granular_column.measure.observers import PeakTrack
from granular_column.measure.sensors import Sensors
from granular_column.models import theory
from granular_column.solvers.run import observe


def track(column, times, method, observers=(), **options):
    run = observe(column, times, [PeakTrack(times), *observers], method, **options)
    return run.results[0].to_numpy()[:, 1:], run


def deviation(a, b):
    return float(np.max(np.abs(a - b) / np.abs(b)))


def times_to(front, alpha=1.5):
    return np.arange(10.0, float(theory.front_arrival_time(front, alpha)), 10.0)


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", [1e-3, 1.0, 100.0, 1e4, None], ids=["1e-3", "1", "100", "1e4", "linear"])
def test_moving_window_matches_the_full_column(epsilon):
    n = 10_000
    column = Column(1.5, n) if epsilon is None else HertzColumn(1.5, n, epsilon)
    times = times_to(3000)
    dt = 0.9 * stable_dt(column, "rkn4")
    full, _ = track(column, times, "rkn4", dt=dt)
    moving, run = track(column, times, "rkn4", dt=dt, window="moving")
    assert deviation(moving, full) <= 1e-9
    check = run.self_check
    assert check["check_outputs"] == len(times) - 1 and check["check_max_dev"] <= 1e-9
    assert run.results[0]["z_v"].iloc[-1] > 2000  # the pulse went deep...
    assert check["first_grain_at_end"] > 1000  # ...and the window left the top behind
    assert check["window_at_end"] < 2000  # (at eps = 1e4 the speed bound is far above the pulse)


@pytest.mark.parametrize(
    ("method", "options"), [("verlet", {}), ("rk4", {}), ("gear5", {"corrector": "3/16"})]
)
def test_every_stepper_moves_its_window(method, options):
    column = HertzColumn(1.5, 3000, 1.0)
    times = times_to(1500)
    dt = 0.5 * stable_dt(column, method, **options)
    full, _ = track(column, times, method, dt=dt, **options)
    moving, run = track(column, times, method, dt=dt, window="moving", **options)
    assert deviation(moving, full) <= 1e-9
    assert run.self_check["first_grain_at_end"] > 300


@pytest.mark.slow
def test_the_wake_bound_keeps_the_window_short_where_the_pulse_outruns_the_energy_bound():
    """At eps = 1e4 the energy's sound-speed bound outruns the solitary wave, so a cut under it
    alone must stay far behind; the wake the run measures is near its static speed, slower
    than the pulse. Both windows match the full column; the wake's is several times shorter."""
    n = 20_000
    column = HertzColumn(1.5, n, 1e4)
    times = times_to(0.9 * n)
    dt = 0.9 * stable_dt(column, "rkn4")
    full, _ = track(column, times, "rkn4", [PeakTrack(times, 0.9 * n)], dt=dt)
    wake, run = track(column, times, "rkn4", [PeakTrack(times, 0.9 * n)], dt=dt, window="moving")
    options = {"dt": dt, "window": "moving", "speed_safety": 1e6}  # the energy bound alone
    energy, energy_run = track(column, times, "rkn4", [PeakTrack(times, 0.9 * n)], **options)
    assert len(full) == len(wake) == len(energy) < len(times)  # stopped at depth 0.9 n
    assert deviation(wake, full) <= 1e-9 and deviation(energy, full) <= 1e-9
    assert 1.0 < run.self_check["wake_ratio_max"] < 1.01  # within 1 % of the static speed
    assert run.self_check["window_max"] * 5 < energy_run.self_check["window_max"]


def test_the_cone_check_carries_a_front_through_the_measured_wake():
    """wake_cone.WakeCheck: over each interval a front moves at the static sound speed times
    the largest ratio, at either of its outputs, from just behind it to the measured span
    (here below the energy bound, which at eps = 1e4 is 1.8 times the static speed at depth
    1000), and a cut reaching no further than the window's first grain is retired."""
    from granular_column.solvers.window.wake_cone import Wake, WakeCheck, WakeCone

    column = HertzColumn(1.5, 10_000, 1e4)
    times = np.arange(10.0, 200.0, 10.0)
    cone = WakeCone(column, times, 0.5, 1.0, 1.5, np.full(len(times), np.inf))
    check = WakeCheck(cone)
    check.cut(1000.0, 10.0)
    static = np.ones(3000)
    faster = static.copy()
    faster[1500] = 1.2  # a faster structure ahead of the front, behind the span at depth 2900
    front = column.front_reach(1000.0, 1.2 * 10.0, 0.0)
    assert check.step(0, 10.0, 900, 2900.0, Wake(0, faster, 2900.0)) > 0
    assert check.fronts[0] == pytest.approx(front) and front < column.front_reach(1000.0, 10.0, 0.5)
    check.step(0, 10.0, 900, 2900.0, Wake(0, static, 2900.0))  # still in the previous output's
    front = column.front_reach(front, 1.2 * 10.0, 0.0)
    assert check.fronts[0] == pytest.approx(front)
    check.step(0, 10.0, 900, 2900.0, Wake(0, static, 2900.0))  # gone: the static speed
    assert check.fronts[0] == pytest.approx(column.front_reach(front, 10.0, 0.0))
    assert check.rho_max == pytest.approx(1.2)
    gap = check.step(0, 10.0, 5000, 2900.0, Wake(4999, np.ones(10), 2900.0))
    assert gap > 0 and check.fronts.size == 0  # its reach lies behind grain 5000: retired


def test_the_check_carries_cuts_in_groups_that_bound_each_cuts_own_reach():
    """wake_cone.WakeCheck carries the cuts whose fronts lie within MERGE_WIDTH as one group:
    against every cut carried on its own (here, through wakes whose ratios vary from front to
    front and from output to output), each live cut's front lies inside a group, and the
    farthest reach is never nearer than the cuts' own, and no farther than MERGE_WIDTH plus
    the margin's cube root of it; the groups are far fewer than the cuts. The numpy path
    (no travel tables) carries the same groups bit for bit."""
    from granular_column.solvers.window.wake_cone import MERGE_WIDTH, Wake, WakeCheck, WakeCone

    column = HertzColumn(1.5, 20_000, 1e4)  # its energy bound is 1.8 times the static speed
    times = np.arange(10.0, 600.0, 10.0)
    margin, span = 8.0, 10.0
    cone = WakeCone(column, times, 0.525, margin, 1.5, np.full(len(times), np.inf))
    rng = np.random.default_rng(11)
    checks = [
        WakeCheck(cone),
        WakeCheck(WakeCone(column, times, 0.525, margin, 1.5, np.full(len(times), np.inf))),
    ]
    checks[1].cone.tables = None  # the numpy path
    own_z, own_f = np.empty(0), np.empty(0)
    previous = None
    for j in range(len(times)):
        first = 1000.0 + 25.0 * j
        for _ in range(4):  # four cuts an output, a fraction of a grain apart
            z_b = first + rng.uniform(0.0, 1.5)
            own_z, own_f = np.append(own_z, z_b), np.append(own_f, z_b)
            for check in checks:
                check.cut(z_b)
        # a ratio that falls by 0.5 within a grain or two somewhere among the cuts' fronts: the
        # fronts behind it move faster, and a cut may overtake another
        depth = 801.0 + np.arange(6000)
        drop = rng.uniform(own_f.min(), own_f.max()) - cone.lookback(span)
        ratio = np.where(depth < drop, 1.5, 1.0) + rng.uniform(0.0, 1e-3, depth.size)
        wake = Wake(800, ratio, 6700.0)
        gaps = [check.step(j, span, first, 0.0, wake) for check in checks]
        rho = wake.ratio(own_f - cone.lookback(span))
        rho = rho if previous is None else np.maximum(rho, previous.ratio(own_f - cone.lookback(span)))
        own_f = cone.front(own_f, span, rho)
        reach = cone.reach(own_z, own_f)
        farthest, live = reach.max(), reach >= first
        own_z, own_f, previous = own_z[live], own_f[live], wake
        grouped = checks[0]
        assert farthest <= -gaps[0] <= farthest + MERGE_WIDTH + margin * np.cbrt(MERGE_WIDTH)
        inside = (grouped.backs[:, None] <= own_f) & (own_f <= grouped.fronts[:, None])
        assert inside.any(axis=0).all()
        assert gaps[0] == gaps[1] and all(
            np.array_equal(getattr(grouped, name), getattr(checks[1], name))
            for name in ("backs", "fronts", "origins")
        )
    assert 2 * grouped.fronts.size < own_f.size


@pytest.mark.parametrize("epsilon", [1e-3, 100.0, 1e4])
def test_below_the_speed_floor_the_wakes_flow_alone_gives_the_same_fronts_and_edges(epsilon):
    """cone_tables skips the energy bound's lookup where the wake's ratio lies below the least
    ratio of the two bounds' speeds (Tables.speed_floor): the carry, the flow back and the edge
    come out as when both flows are taken, below the floor and above it."""
    from granular_column.solvers.window.cone_tables import Tables, _back, _edge
    from granular_column.solvers.window.wake_cone import Wake

    column = HertzColumn(1.5, 20_000, epsilon)
    tables = Tables(column, 0.525)
    travel, _, travel_0, _ = tables.tables
    least = np.min(np.diff(travel_0) / np.diff(travel))
    assert tables.speed_floor == pytest.approx(least, rel=2e-6) and tables.speed_floor < least
    rng = np.random.default_rng(8)
    fronts = rng.uniform(100.0, 15_000.0, 300)
    origins = fronts - rng.uniform(0.0, 5000.0, 300)
    target, tau = np.sort(rng.uniform(2000.0, 19_000.0, 40)), rng.uniform(10.0, 3000.0, 40)
    floor = tables.speed_floor
    below = [rho for rho in (1.0, (1.0 + floor) / 2) if rho < floor]
    assert len(below) == (2 if epsilon > 1e-3 else 0)  # at 1e-3 the bounds differ by 2.5e-9
    for rho in (*below, max(floor, 1.0) * 1.001, 1.2):
        wake = Wake(0, np.full(19_000, rho), 19_500.0)
        carried, edges = [], []
        for speed_floor in (floor, 0.0):  # 0: both flows everywhere
            tables.speed_floor = speed_floor
            carried.append(
                tables.carry(fronts, fronts, origins, 10.0, 50.0, wake, wake, 8.0, 0.0, 0.0)
            )  # all live
            starts = [
                _back(z, t, rho, tables.tables, np.zeros(2, np.int64), speed_floor)
                for z, t in zip(target, tau, strict=True)
            ]
            edges.append(
                [*starts, *(_edge(target, tau, r, 8.0, tables.tables, speed_floor) for r in (rho, -1.0))]
            )
        tables.speed_floor = floor
        assert all(np.array_equal(a, b) for a, b in zip(*carried, strict=True)) and edges[0] == edges[1]
        if rho < floor:  # the energy bound alone would have reached farther
            assert np.all(carried[0][0] < column.front_reach(fronts, 10.0, 0.525))


@pytest.mark.parametrize("epsilon", [1.0, 1e4])
def test_the_rule_on_travel_tables_cuts_as_its_numpy_form(epsilon, monkeypatch):
    """cone_tables (numba, query by query) against wake_cone's numpy path on the same run: the
    same cuts, fronts and checks, bit for bit."""
    from granular_column.solvers.window import wake_cone

    column = HertzColumn(1.5, 10_000, epsilon)
    times = times_to(3000)
    dt = 0.9 * stable_dt(column, "rkn4")
    tables, run = track(column, times, "rkn4", dt=dt, window="moving")
    monkeypatch.setattr(wake_cone, "Tables", lambda column, energy: None)
    numpy, numpy_run = track(column, times, "rkn4", dt=dt, window="moving")
    assert np.array_equal(tables, numpy)
    assert run.self_check == numpy_run.self_check and run.work == numpy_run.work
    assert run.self_check["cone_worst_gap"] > 0 and run.self_check["first_grain_at_end"] > 1000


def test_a_wake_reads_one_depth_as_it_reads_many():
    from granular_column.solvers.window.wake_cone import Wake

    wake = Wake(40, np.random.default_rng(3).uniform(0.9, 1.2, 500), 600.0)
    depths = np.concatenate([np.linspace(-50.0, 700.0, 3001), [np.inf, -np.inf]])
    assert [wake.ratio(d) for d in depths] == list(wake.ratio(depths))


def test_a_wake_is_the_suffix_maximum_of_its_ratios():
    from granular_column.solvers.window.wake_cone import Wake

    ratio = np.random.default_rng(4).uniform(0.9, 1.2, 500)
    ratio[[17, 230]] = 0.0, np.nan  # an open contact, and a NaN that propagates as in numpy
    for end in (600.0, 300.0, 41.0, np.inf):
        count = Wake.behind(40, ratio.size, end)
        expected = np.maximum.accumulate(np.maximum(ratio[:count], 1.0)[::-1])[::-1] if count else [1.0]
        assert np.array_equal(Wake(40, ratio, end).suffix, expected, equal_nan=True)


def test_a_measured_wake_is_the_wake_of_the_columns_ratios():
    from granular_column.solvers.window.wake_cone import Wake

    column = HertzColumn(1.5, 2000, 100.0)
    w = np.random.default_rng(7).normal(0.0, 0.05, 600)
    for end in (1300.0, 1001.5, 900.0, np.inf):
        count = Wake.behind(1000, w.size, end)
        ratio = column.sound_speed_ratio(w[: count + 1], 1000)[:count]
        measured = Wake.measured(column, 1000, w, end)
        assert measured.lo == 1000 and np.array_equal(measured.suffix, Wake(1000, ratio, end).suffix)


def test_the_outputs_the_rule_protects():
    from granular_column.solvers.window import LATER_OFFSETS
    from granular_column.solvers.window.cone_tables import later_outputs

    def numpy_form(i, n_out, span_ends):
        idx = i + LATER_OFFSETS[: np.searchsorted(LATER_OFFSETS, n_out - i)]
        ends = span_ends[span_ends >= i]
        return np.concatenate([idx, [n_out - 1], ends]) if ends.size or idx[-1] != n_out - 1 else idx

    cases = ((40, np.empty(0, np.int64)), (5000, np.array([3, 900, 4000])), (33, np.array([32])))
    for n_out, ends in cases:
        for i in range(0, n_out, 7):
            assert np.array_equal(later_outputs(i, n_out, LATER_OFFSETS, ends), numpy_form(i, n_out, ends))


def test_a_margin_too_small_trips_the_self_check():
    column = HertzColumn(1.5, 10_000, 1.0)
    times = times_to(3000)
    dt = 0.9 * stable_dt(column, "rkn4")
    with pytest.raises(MovingWindowError, match="self-check failed"):
        track(column, times, "rkn4", dt=dt, window="moving", back_margin=1e-3)


@pytest.mark.parametrize("margin", [1e-3, 8.0])
def test_a_step_checked_run_has_no_shadow_and_its_check_bounds_the_cuts_error(margin, monkeypatch):
    # the margin above, at a step whose error lies far below the cut's: the check's companions
    # cut as the shadow would, so their difference holds the cut's error; companions that cut
    # as the run does see a tenth of it (pytest -s prints the three)
    from granular_column.scenes.nonlinear import measure_peaks
    from granular_column.solvers import step_check

    column = HertzColumn(1.5, 10_000, 1.0)
    times = times_to(3000)
    dt = 0.2 * stable_dt(column, "rkn4")
    full, _ = track(column, times, "rkn4", dt=dt)
    options = dict(dt=dt, window="moving", back_margin=margin)
    peaks, _ = measure_peaks(column, times, "rkn4", peak_tol=1.0, **options)
    assert peaks.attrs["self_check"] is None  # no shadow ran
    heights = peaks[["w_max", "v_max"]].to_numpy()  # (the track's columns 1 and 3 of z_w, w_max, z_v, v_max)
    true = np.abs(heights / full[: len(peaks), [1, 3]] - 1).max()
    if margin < 1.0:
        assert peaks.attrs["step_check"] >= 0.9 * true > 1e-3
        monkeypatch.setattr(step_check, "SHADOW_STRETCH", 1.0)
        as_run, _ = measure_peaks(column, times, "rkn4", peak_tol=1.0, **options)
        estimates = peaks.attrs["step_check"], as_run.attrs["step_check"]
        print(f"cuts' error {true:.3g}; estimated {estimates[0]:.3g}, cutting as the run {estimates[1]:.3g}")
        assert estimates[1] < 0.2 * true
    else:
        assert true < 1e-12 and peaks.attrs["step_check"] < 1e-7


def test_the_window_options_are_only_in_a_moving_run():
    column = HertzColumn(1.5, 200, 1.0)
    _, plain = track(column, [10.0, 20.0], "verlet", dt=0.01)
    assert "back_margin" not in plain.options and plain.self_check == {}
    _, moving = track(column, [10.0, 20.0], "verlet", dt=0.01, window="moving", back_margin=4.0)
    assert moving.options["back_margin"] == 4.0
    for window in (True, False):  # set without the moving window, they are refused, not ignored
        with pytest.raises(ConfigError, match=r"\['back_margin', 'speed_safety'\].*window=" + str(window)):
            track(column, [10.0, 20.0], "verlet", dt=0.01, window=window, back_margin=4.0, speed_safety=1.0)


def test_sensors_keep_their_grains():
    column = HertzColumn(1.5, 3000, 1.0)
    times = times_to(1500)
    dt = 0.5 * stable_dt(column, "rkn4")
    sensors = [Sensors(column, [50, 200], times), Sensors(column, [50, 200], times)]
    _, run = track(column, times, "rkn4", [sensors[0]], dt=dt)
    _, moving = track(column, times, "rkn4", [sensors[1]], dt=dt, window="moving")
    assert moving.self_check["first_grain_at_end"] <= 50
    np.testing.assert_allclose(sensors[1].samples, sensors[0].samples, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("epsilon", [1000.0, 1e4])
def test_the_step_check_meets_its_tolerance(epsilon):
    from granular_column.errors import StepTooCoarseError
    from granular_column.scenes.nonlinear import measure_peaks

    column = HertzColumn(1.5, 2000, epsilon)
    times = np.arange(1.0, 110.001, 1.0)
    bound = stable_dt(column, "rkn4")
    # off by 6e-3 / 3e-2: beyond peak_tol, or (eps = 1e4) on another lobe at dt/2
    refused = "above the tolerance 0.0001|not comparable with the run at dt / 2"
    with pytest.raises(StepTooCoarseError, match=refused):
        measure_peaks(column, times, "rkn4", dt=0.9 * bound, peak_tol=1e-4)
    passed, _ = measure_peaks(column, times, "rkn4", dt=bound / 10, peak_tol=1e-4)
    finer, _ = measure_peaks(column, times, "rkn4", dt=bound / 90)
    assert deviation(passed.to_numpy()[:, 1:], finer.to_numpy()[:, 1:]) <= 1e-4


@pytest.mark.parametrize("epsilon", [1.0, None], ids=["hertz", "linear"])
def test_the_window_energy_is_the_columns_with_the_dropped_grains_at_rest(epsilon):
    from granular_column.solvers.laws import force_law

    n, lo = 400, 150
    column = Column(1.5, n) if epsilon is None else HertzColumn(1.5, n, epsilon)
    rng = np.random.default_rng(1)
    w, v = 1e-3 * rng.standard_normal(n - lo), 1e-3 * rng.standard_normal(n - lo)
    w[-20:] = v[-20:] = 0.0  # at rest ahead, as in a window
    whole = column.energy(np.concatenate([np.full(lo, w[0]), w]), np.concatenate([np.zeros(lo), v]))
    np.testing.assert_allclose(force_law(column).window(lo).energy(w, v), whole, rtol=1e-12)


class StopAt:
    """An observer that stops the run at time ``t_stop``."""

    times = None

    def __init__(self, t_stop):
        self.t_stop = t_stop

    def observe(self, t, first, w, v):
        return t >= self.t_stop

    def result(self):
        return None


def test_a_lag_too_small_trips_the_cone_check():
    column = HertzColumn(1.5, 3000, 1.0)
    times = times_to(1500)
    dt = 0.5 * stable_dt(column, "rkn4")
    options = {"dt": dt, "window": "moving", "lag_safety": 1e-3, "back_margin": 1.0}
    with pytest.raises(MovingWindowError, match="inside the cone") as error:
        track(column, times, "rkn4", **options)
    t_fail = float(str(error.value).split("t=")[1].split()[0])
    assert t_fail < times[-1] / 2
    # the check runs on blocks of outputs: a run stopped by an observer right there still trips
    with pytest.raises(MovingWindowError, match=f"at t={t_fail:g} "):
        track(column, times, "rkn4", [StopAt(t_fail)], **options)


@pytest.mark.parametrize("epsilon", [100.0, 1000.0])
def test_the_window_sees_the_contacts_that_open(epsilon):
    from granular_column.measure import validity
    from granular_column.measure.observers import MinOverlap

    column = HertzColumn(1.5, 3000, epsilon)
    times = np.arange(0.5, float(theory.front_arrival_time(2000, 1.5)), 0.5)
    dt = 0.9 * stable_dt(column, "rkn4")
    smallest = []
    for window in (True, "moving"):
        run = observe(column, times, [MinOverlap(column)], "rkn4", dt=dt, window=window)
        smallest.append(run.results[0])
    assert run.self_check["first_grain_at_end"] > 100  # the window moved
    opening = validity.opening_depth(smallest[0])
    assert opening >= 3
    assert validity.opening_depth(smallest[1]) == opening
    # every contact down to 3x the opening depth is kept until it reached its smallest overlap,
    # but the top one: its grain flies off, and the window may leave it while it still rises
    assert smallest[1][0] < 0
    np.testing.assert_allclose(smallest[1][1 : 3 * opening], smallest[0][1 : 3 * opening], rtol=1e-9)


# --- window_step: the step of the window's own frequency bound ----------------------------
@pytest.mark.parametrize("method", ["verlet", "rkn4"])
def test_the_window_step_grows_with_the_window_and_stays_stable(method):
    """Shallow windows have softer contacts: their step is longer (fewer steps), the run stays
    stable (the energy check passes at every output) and its shadow takes the same steps
    (self-check to 1e-9)."""
    column = HertzColumn(1.5, 20_000, 100.0)
    times = times_to(15_000)
    dt = 0.9 * stable_dt(column, method)
    _, fixed = track(column, times, method, dt=dt, window="moving")
    _, grown = track(column, times, method, dt=dt, window="moving", window_step=True)
    assert grown.work["steps"] < 0.9 * fixed.work["steps"]
    assert grown.self_check["check_max_dev"] <= 1e-9


@pytest.mark.slow
def test_the_window_step_under_the_step_control_keeps_the_scenes_tolerance():
    """With the scene's step control (the longer steps near the top alone would not resolve
    the young pulse), rkn4's track stays within peak_tol of a run at a tenth of the step
    (measured: 1.2e-5, against 1.0e-5 at the fixed step)."""
    column = HertzColumn(1.5, 20_000, 100.0)
    times = times_to(15_000)
    dt = 0.9 * stable_dt(column, "rkn4")
    fixed, _ = track(column, times, "rkn4", dt=dt, window="moving", pulse_steps=16)
    grown, _ = track(column, times, "rkn4", dt=dt, window="moving", pulse_steps=16, window_step=True)
    fine, _ = track(column, times, "rkn4", dt=dt / 10, window="moving", pulse_steps=160)
    assert deviation(fixed, fine) < deviation(grown, fine) <= 1e-4


def test_the_window_step_is_refused_where_it_has_no_meaning():
    times = times_to(500)
    with pytest.raises(ConfigError, match="window_step needs a nonlinear column"):
        track(Column(1.5, 2000), times, "rkn4", dt=0.1, window="moving", window_step=True)
    with pytest.raises(ConfigError, match="window_step must be true or false, got window_step='yes'"):
        track(HertzColumn(1.5, 2000, 1.0), times, "rkn4", dt=0.1, window="moving", window_step="yes")
