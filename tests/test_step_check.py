"""The generic step check (solvers/step_check.py): its estimate bounds the true step error on
the linear column (against chebyshev, exact to 1e-12) and on a Hertz column (against a 16
times smaller step), a too-coarse step is refused naming the quantity, the coarse route falls
back to step doubling when 2 dt is unstable, when the coarse run fails and when the order check
fails, and the scenes' checks go through it."""

import numpy as np
import pytest

from granular_column import Column, HertzColumn, stable_dt
from granular_column.errors import StepTooCoarseError, UnstableIntegrationError
from granular_column.measure.observers import PeakTrack, Snapshots
from granular_column.measure.peaks import track_deviation
from granular_column.solvers import step_check
from granular_column.solvers.run import observe
from granular_column.solvers.step_control import refined_options
from granular_column.solvers.window.check import SHADOW_STRETCH

COLUMNS = ["z_w", "w_max", "z_v", "v_max"]
ORDER = {"rkn4": None, "verlet": 2.0}  # verlet's is not in step_check.ORDERS: given here


def peak_run(column, times, method):
    def run(options, count=None):
        head = times if count is None else times[:count]
        return observe(column, head, [PeakTrack(head)], method, **options).results[0]

    return run


def true_error(track, reference, alpha):
    n = min(len(track), len(reference))
    deviation = track_deviation(alpha)(track[COLUMNS].to_numpy()[:n], reference[COLUMNS].to_numpy()[:n])
    return np.nan_to_num(deviation, nan=0.0).max(axis=0)


@pytest.mark.parametrize(
    ("method", "fraction"), [("rkn4", 0.9), ("rkn4", 0.45), ("rkn4", 0.2), ("verlet", 0.2)]
)
def test_the_estimate_bounds_the_true_error_on_the_linear_column(method, fraction):
    column = Column(1.5, 600)
    times = np.arange(5.0, 200.0, 5.0)
    options = {"dt": fraction * stable_dt(column, method)}
    run = peak_run(column, times, method)
    track = run(options)
    exact = observe(column, times, [PeakTrack(times)], "chebyshev").results[0]
    check = step_check.estimate_step_error(
        run, track, options, COLUMNS, method=method, stable_dt=stable_dt(column, method), order=ORDER[method]
    )
    assert check.route == "coarse" and check.order > 1
    true = true_error(track, exact, 1.5)
    estimate = np.array([check.by_quantity[q] for q in COLUMNS])
    assert true.max() > 1e-9  # a step error above chebyshev's
    assert np.all(estimate >= true)
    assert estimate.max() < 20 * true.max()  # and not wildly above it


@pytest.mark.parametrize("epsilon", [1.0, 100.0, 1e4])
def test_the_estimate_bounds_the_true_error_on_a_hertz_column(epsilon):
    column = HertzColumn(1.5, 1500, epsilon)
    times = np.arange(10.0, 160.0, 10.0)
    bound = stable_dt(column, "rkn4")
    options = {"dt": 0.9 * bound, "pulse_steps": 8}
    run = peak_run(column, times, "rkn4")
    track = run(options)
    finer = run(refined_options(options, factor=16))
    check = step_check.estimate_step_error(run, track, options, COLUMNS, method="rkn4", stable_dt=bound)
    assert check.route == "coarse"
    true = true_error(track, finer, 1.5)
    assert true.max() > 1e-9
    assert np.all(np.array([check.by_quantity[q] for q in COLUMNS]) >= true)


def test_a_too_coarse_step_is_refused_naming_the_quantity_the_values_and_the_tolerance():
    column = HertzColumn(1.5, 1500, 100.0)
    times = np.arange(10.0, 160.0, 10.0)
    bound = stable_dt(column, "rkn4")
    options = {"dt": 0.9 * bound}
    run = peak_run(column, times, "rkn4")
    track = run(options)
    with pytest.raises(
        StepTooCoarseError, match=r"(z_w|w_max|z_v|v_max) at output \d+ is .* above the tolerance 1e-09"
    ):
        step_check.check_step(run, track, options, 1e-9, COLUMNS, method="rkn4", stable_dt=bound)
    check = step_check.check_step(run, track, options, 1e-2, COLUMNS, method="rkn4", stable_dt=bound)
    assert check.route == "coarse" and check.estimate < 1e-2


def synthetic(order, calls, fail_above=np.inf):
    """A run whose one quantity is 1 + dt^order at each of 10 outputs (its step error exactly
    dt^order); it records the steps it ran at and fails (unstable) above ``fail_above``."""
    import pandas as pd

    def run(options, count=None):
        calls.append(options["dt"])
        if options["dt"] > fail_above:
            raise UnstableIntegrationError(f"dt={options['dt']} blew up")
        rows = 10 if count is None else count
        return pd.DataFrame({"q": (1.0 + options["dt"] ** order) * (1.0 + np.arange(rows) / 10)})

    return run


@pytest.mark.parametrize("order", [2.0, 4.0])
def test_the_coarse_route_on_an_exact_power_law_is_safety_times_the_true_error(order):
    calls = []
    run = synthetic(order, calls)
    options = {"dt": 0.1}
    values = run(options)
    check = step_check.estimate_step_error(
        run, values, options, ["q"], method="m", order=order, stable_dt=1.0
    )
    assert check.route == "coarse" and check.order == pytest.approx(order, rel=0.02)
    true = 0.1**order / (1 + 0.1**order)  # relative to the exact 1
    assert check.estimate == pytest.approx(step_check.SAFETY * true, rel=0.05)
    assert calls[1:] == [0.05, 0.2]  # the order check at dt / 2, then the coarse companion


def test_the_check_falls_back_to_doubling_when_2_dt_is_unstable():
    calls = []
    run = synthetic(4.0, calls)
    values = run({"dt": 0.1})
    check = step_check.estimate_step_error(
        run, values, {"dt": 0.1}, ["q"], method="rkn4", stable_dt=0.1 * step_check.MIN_RATIO * 0.99
    )
    assert check.route == "doubling" and "unstable" in check.fallback
    assert calls[1:] == [0.05]  # no coarse run was tried
    # a coarse run that blows up: the same fallback, after it
    calls.clear()
    run = synthetic(4.0, calls, fail_above=0.15)
    check = step_check.estimate_step_error(run, values, {"dt": 0.1}, ["q"], method="rkn4", stable_dt=1.0)
    assert check.route == "doubling" and "UnstableIntegrationError" in check.fallback
    assert calls == [0.05, 0.2, 0.05]  # the order check's first tenth, the coarse run, the run at dt / 2
    # and a real column: rkn4 at 0.99 of its bound has no stable coarser step
    column = HertzColumn(1.5, 800, 100.0)
    times = np.arange(10.0, 60.0, 10.0)
    bound = stable_dt(column, "rkn4")
    peaks = peak_run(column, times, "rkn4")
    check = step_check.estimate_step_error(
        peaks, peaks({"dt": 0.99 * bound}), {"dt": 0.99 * bound}, COLUMNS, method="rkn4", stable_dt=bound
    )
    assert check.route == "doubling" and check.ratio == 0.5


def test_the_check_falls_back_to_doubling_outside_the_asymptotic_range():
    # the error falls as dt^0.5: the order check sees 0.5 < MIN_ORDER; Richardson at the
    # method's order 4 would underestimate it 3-fold, doubling measures it
    calls = []
    run = synthetic(0.5, calls)
    values = run({"dt": 0.1})
    check = step_check.estimate_step_error(run, values, {"dt": 0.1}, ["q"], method="rkn4", stable_dt=1.0)
    assert check.route == "doubling" and "observed order" in check.fallback
    with pytest.raises(StepTooCoarseError, match=r"q at output \d+ .* doubling check; the observed order"):
        step_check.check_step(run, values, {"dt": 0.1}, 0.01, ["q"], method="rkn4", stable_dt=1.0)


def test_the_check_falls_back_to_doubling_where_the_coarse_companion_ties_too_often():
    # a compare that takes deviations above 1e-3 for ties (another lobe): the companion at
    # 2 dt deviates by 1.5e-3 at every row (more ties than max_ties), the run at dt / 2 by 9.4e-5
    calls = []
    run = synthetic(4.0, calls)
    values = run({"dt": 0.1})

    def compare(values, companion):
        deviation = step_check.relative_deviation(values, companion)
        return np.where(deviation > 1e-3, np.nan, deviation)

    kwargs = dict(method="rkn4", stable_dt=1.0, compare=compare, max_ties=0.1)
    check = step_check.estimate_step_error(run, values, {"dt": 0.1}, ["q"], **kwargs)
    assert check.route == "doubling" and "not comparable with the run at 2 dt" in check.fallback
    assert check.estimate == pytest.approx(0.1**4 - 0.05**4, rel=1e-4)
    assert calls[-1] == 0.05 and 0.2 in calls


def test_the_scenes_checks_go_through_the_generic_one(monkeypatch):
    from granular_column.scenes import loss_map
    from granular_column.scenes.nonlinear import measure_peaks
    from granular_column.scenes.track_check import STEP_ROUTE
    from test_loss_map import small

    def refuse(*args, **kwargs):
        raise StepTooCoarseError("forced by the test")

    column = HertzColumn(1.5, 800, 1.0)
    times = np.arange(10.0, 60.0, 10.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    assert measure_peaks(column, times, "rkn4", dt=dt, peak_tol=1e-4)[0].attrs["step_route"] == STEP_ROUTE
    monkeypatch.setattr(step_check, "estimate_step_error", refuse)
    with pytest.raises(StepTooCoarseError, match="forced by the test"):
        measure_peaks(column, times, "rkn4", dt=dt, peak_tol=1e-4)
    with pytest.raises(StepTooCoarseError, match="forced by the test"):
        loss_map.measure_cells(small(), 1.0, [3e-2], 300, 250, {}, [0.1], step_tol=0.02)


def vertex(field, j):
    """The closed-form vertex of the parabola through grains j - 1, j, j + 1 (0-based) of
    ``field``, in 1-based depth: a x^2 + b x + c fitted exactly (numpy.polyfit), -b / 2a."""
    x = np.arange(j - 1, j + 2) + 1.0
    a, b, c = np.polyfit(x, field[j - 1 : j + 2], 2)
    return -b / (2 * a), c - b * b / (4 * a)


AHEAD, BEHIND = 2.0, 4.0


def skewed(x, centre):
    """A pulse steeper ahead than behind (a Hertz pulse's asymmetry): a split Gaussian, its
    widths AHEAD and BEHIND; grains i and i + 1 are as high at centre i + BEHIND / (AHEAD + BEHIND)."""
    s = np.where(x > centre, AHEAD, BEHIND)
    return np.exp(-(((x - centre) / s) ** 2))


@pytest.mark.parametrize("offset", [0.45, 0.1, -0.2, -0.28])
def test_the_tie_reading_is_the_runner_up_grains_parabola(offset):
    from granular_column.models.peak import peak, tie_peak

    grains = np.arange(1.0, 41.0)
    field = skewed(grains, 20.0 + offset)  # the largest grain: 20 (1-based), index 19
    z, _ = peak(field)
    assert int(np.argmax(field)) == 19 and z != 20.0
    runner_up = 19 + (1 if z > 20.0 else -1)  # the neighbour on the vertex's side
    tz, tv = tie_peak(field)
    ez, ev = vertex(field, runner_up)
    assert tz == pytest.approx(ez, abs=1e-9) and tv == pytest.approx(ev, rel=1e-9)
    assert vertex(field, 19) == pytest.approx(peak(field), rel=1e-12)  # the reading itself
    # at an end of the field there is no other parabola: the reading itself
    edge = np.linspace(1.0, 0.0, 10)
    assert tie_peak(edge) == peak(edge)


def tie_run(calls, tie_row=7, delta=5e-4, k=10.0):
    """A run of 10 outputs whose w and v are the skewed pulse centred at c + k dt^4: its
    depth's step error is exactly k dt^4. Output ``tie_row`` is centred at a grain midpoint
    less ``delta`` (the true solution left of it), the others 0.2 grains off a grain: at
    dt = 0.1 the run reads the tie row right of the midpoint, from the other parabola."""
    import pandas as pd

    from granular_column.models.peak import TIE_COLUMNS, TRACK_COLUMNS, field_peaks, field_tie_peaks

    grains = np.arange(1.0, 81.0)

    def run(options, count=None):
        calls.append(options["dt"])
        rows = []
        for out in range(10 if count is None else count):
            tie = BEHIND / (AHEAD + BEHIND) - delta  # the true centre, just before the tie
            centre = 20.0 + 4 * out + (tie if out == tie_row else 0.2) + k * options["dt"] ** 4
            field = skewed(grains, centre)
            rows.append((float(out), *field_peaks(field, field), *field_tie_peaks(field, field)))
        return pd.DataFrame(rows, columns=list(TRACK_COLUMNS) + list(TIE_COLUMNS))

    return run


def test_the_coarse_route_counts_the_jump_of_a_peak_read_at_a_tie():
    from granular_column.measure.peaks import tie_jumps

    run = tie_run([])
    options = {"dt": 0.1}
    values = run(options)
    true = step_check.relative_deviation(values[COLUMNS].to_numpy(), run({"dt": 1e-4})[COLUMNS].to_numpy())
    z = values["z_v"].to_numpy()
    assert abs(z[7] - 48.5) < 1e-3 and z[7] > 48.5  # the run right of the midpoint, within its error
    kwargs = dict(method="rkn4", stable_dt=1.0)  # r = 2
    old = step_check.estimate_step_error(run, values, options, COLUMNS, **kwargs)
    new = step_check.estimate_step_error(run, values, options, COLUMNS, jumps=tie_jumps, **kwargs)
    assert old.route == new.route == "coarse" and new.order == pytest.approx(4.0, rel=0.05)
    assert old.estimates[7, 3] < 0.5 * true[7, 3]  # the smooth estimate misses the jump of v_max
    assert np.all(new.estimates >= true)  # the tie's jump added: every row and column bounded
    assert new.ties == (7,) and new.jumps[7, 3] > 0.5 * true[7, 3]
    # above the tolerance the run at dt / 2 decides, and it crosses the midpoint: the jump is real
    with pytest.raises(
        StepTooCoarseError,
        match=r"(w_max|v_max) at output 7 .*doubling check; the coarse estimate .* jump included\) is above",
    ):
        step_check.check_step(run, values, options, 0.5 * new.estimate, COLUMNS, jumps=tie_jumps, **kwargs)


def test_far_from_any_midpoint_the_estimate_is_as_before():
    from granular_column.measure.peaks import tie_jumps

    run = tie_run([], tie_row=None)  # every output 0.2 grains off a grain
    options = {"dt": 0.1}
    values = run(options)
    kwargs = dict(method="rkn4", stable_dt=1.0)
    old = step_check.estimate_step_error(run, values, options, COLUMNS, **kwargs)
    new = step_check.estimate_step_error(run, values, options, COLUMNS, jumps=tie_jumps, **kwargs)
    assert new.ties == () and np.array_equal(new.estimates, old.estimates) and new.estimate == old.estimate


def test_a_measured_track_keeps_its_columns_and_a_check_track_reads_the_ties():
    from granular_column.models.peak import TIE_COLUMNS, TRACK_COLUMNS, tie_peak

    column = HertzColumn(1.5, 400, 1.0)
    times = np.arange(10.0, 60.0, 10.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    plain = observe(column, times, [PeakTrack(times)], "rkn4", dt=dt).results[0]
    ties, snaps = observe(
        column, times, [PeakTrack(times, ties=True), Snapshots(times)], "rkn4", dt=dt
    ).results
    assert list(plain.columns) == list(TRACK_COLUMNS)
    assert list(ties.columns) == list(TRACK_COLUMNS) + list(TIE_COLUMNS)
    assert np.array_equal(plain.to_numpy(), ties[list(TRACK_COLUMNS)].to_numpy())  # the run is the same
    for row, (_, first, w, v) in enumerate(snaps):
        assert (
            ties["z_v_tie"].iloc[row] == tie_peak(v)[0] + first
            and ties["w_max_tie"].iloc[row] == tie_peak(w)[1]
        )


@pytest.mark.slow  # three runs of 2000 grains to t = 110, one at a tenth of the step
def test_a_narrow_pulses_tie_that_no_smaller_step_crosses_is_passed_by_the_run_at_half_the_step():
    """Why the run at dt / 2 decides above peak_tol (solvers.step_check.check_step): at
    eps = 1e4 the displacement peak of output 29 lies 5.7e-5 grains from a grain midpoint,
    within twice the depth error of the outputs beside it, and the coarse route adds the jump
    between its two readings (above peak_tol), while the run at a tenth of the step reads it on
    the run's side; the run at dt / 2 does not cross it either, and the scene's check passes."""
    from granular_column.scenes.nonlinear import measure_peaks
    from granular_column.scenes.track_check import check_step

    column = HertzColumn(1.5, 2000, 1e4)
    times = np.arange(1.0, 110.001, 1.0)
    dt = 0.9 * stable_dt(column, "rkn4")
    track, _ = measure_peaks(column, times, "rkn4", dt=dt, pulse_steps=16, peak_tol=1e-4)
    coarse = check_step(column, track, "rkn4", 1.0, route="coarse", dt=dt, pulse_steps=16)
    finer, _ = measure_peaks(column, times, "rkn4", dt=dt / 10, pulse_steps=160)
    true = true_error(track, finer, 1.5)
    row = coarse.row
    moved = abs(track["z_w"].iloc[row] - finer["z_w"].iloc[row])
    print(
        f"coarse {coarse.estimate:.3g} at output {row} (jump {coarse.jumps[row].max():.3g}), the scene's "
        f"{track.attrs['step_check']:.3g} ({track.attrs['step_route']}), true {true.max():.3g}; "
        f"z_w {track['z_w'].iloc[row]:.7f}, moved {moved:.2g} at dt / 10"
    )
    assert max(true.max(), track.attrs["step_check"]) < 1e-4 < coarse.estimate
    assert track.attrs["step_route"] == "doubling"  # the coarse estimate was above peak_tol
    assert row in coarse.ties and coarse.jumps[row].max() > 1e-4
    assert moved < 0.1 * abs(track["z_w"].iloc[row] % 1 - 0.5)  # far from crossing the midpoint


def test_above_the_tolerance_the_run_at_half_the_step_decides():
    # the exact k dt^4 error, no tie: the coarse route reads SAFETY times it, doubling 15/16
    seen = []
    run = tie_run([], tie_row=None)

    def counted(options, count=None):
        seen.append((options["dt"], count))
        return run(options, count)

    options = {"dt": 0.1}
    values = run(options)
    kwargs = dict(method="rkn4", stable_dt=1.0)
    coarse = step_check.estimate_step_error(counted, values, options, COLUMNS, **kwargs)
    double = step_check.estimate_step_error(counted, values, options, COLUMNS, route="doubling", **kwargs)
    assert double.estimate < 0.5 * coarse.estimate
    seen.clear()
    passed = step_check.check_step(counted, values, options, 1.01 * coarse.estimate, COLUMNS, **kwargs)
    assert passed.route == "coarse" and (0.05, None) not in seen  # dt / 2 ran the order check alone
    seen.clear()
    decided = step_check.check_step(counted, values, options, 0.5 * coarse.estimate, COLUMNS, **kwargs)
    assert decided.route == "doubling" and decided.estimate == double.estimate and (0.05, None) in seen
    assert decided.fallback.startswith(f"the coarse estimate {coarse.estimate:.3g}")
    with pytest.raises(StepTooCoarseError, match=r"doubling check; the coarse estimate .* is above it"):
        step_check.check_step(counted, values, options, 0.5 * double.estimate, COLUMNS, **kwargs)


def cut_run(seen, cut, k=1e-3):
    """A run of 10 outputs whose quantities carry the exact step error k dt^4 and, under a cut
    rule less stretched than the self-check shadow's, a cut error ``cut`` (relative); ``seen``
    collects the options of every run."""
    import pandas as pd

    def run(options, count=None):
        seen.append(options)
        wrong = cut if options.get("cut_stretch", 1.0) < SHADOW_STRETCH else 0.0
        q = (1.0 + k * options["dt"] ** 4) * (1.0 + wrong)
        return pd.DataFrame({c: q * (1.0 + 0.1 * np.arange(10 if count is None else count)) for c in COLUMNS})

    return run


@pytest.mark.parametrize("route", ["coarse", "doubling"])
def test_a_moving_windows_companions_cut_as_its_shadow_and_see_the_cuts_error(route):
    options = step_check.checked_options({"dt": 0.1, "window": "moving"})
    assert options["check_fraction"] == 0.0  # the run itself runs no shadow
    assert step_check.checked_options({**options, "check_fraction": 0.5})["check_fraction"] == 0.5
    assert "check_fraction" not in step_check.checked_options({"dt": 0.1})
    kwargs = dict(method="rkn4", stable_dt=1.0, route=route)
    seen = []
    run = cut_run(seen, cut=0.0)
    passed = step_check.check_step(run, run(options), options, 1e-4, COLUMNS, **kwargs)
    assert passed.route == route and passed.estimate < 1e-6
    assert all(o["check_fraction"] == 0.0 and o["cut_stretch"] == 2.0 for o in seen[1:])
    run = cut_run([], cut=1e-3)  # the run's cuts move its peaks by 1e-3: the companions see it
    with pytest.raises(StepTooCoarseError, match=r"cut the window as its shadow does: the cuts' error"):
        step_check.check_step(run, run(options), options, 1e-4, COLUMNS, **kwargs)
    plain = {"dt": 0.1}  # without a moving window no companion changes its cut: nothing to see
    assert step_check.check_step(run, run(plain), plain, 1e-4, COLUMNS, **kwargs).estimate < 1e-6


def test_a_companion_started_beside_the_run_is_taken_and_one_left_over_is_stopped():
    import threading
    import time

    import pandas as pd

    from granular_column.errors import ConfigError

    calls, stop = [], threading.Event()

    def run(options, count=None):  # a run that watches stop, as the scenes' companion_run
        calls.append((options["dt"], count, threading.current_thread().name))
        for _ in range(200 if options["dt"] > 1 else 1):
            if stop.is_set():
                raise step_check.CompanionStopped("stopped")
            time.sleep(0.01)
        return pd.DataFrame({"q": [options["dt"]] * 3})

    with step_check.Companions(run, workers=2, stop=stop) as companions:
        companions.start({"dt": 0.5})
        companions.start({"dt": 2.0})  # never taken: stopped on leaving
        assert companions({"dt": 0.5}).equals(run({"dt": 0.5}))
        assert companions({"dt": 0.5}, 2)["q"].tolist() == [0.5] * 3  # a part: run again
    assert stop.is_set() and not [t for t in threading.enumerate() if t.name == "step-check companion"]
    ahead = [dt for dt, count, name in calls if name == "step-check companion"]
    assert sorted(ahead) == [0.5, 2.0] and [c[0] for c in calls].count(2.0) == 1  # 2.0 ran once, ahead
    assert [c[:2] for c in calls].count((0.5, None)) == 2  # the started one, and the test's own
    # one worker: nothing starts ahead, every call runs where it is made
    calls.clear()
    stop.clear()
    serial = step_check.Companions(run, workers=1)
    serial.start({"dt": 0.5})
    assert not calls and serial({"dt": 0.5})["q"].tolist() == [0.5] * 3
    with pytest.raises(ConfigError, match="workers=0"):
        step_check.Companions(run, workers=0)


@pytest.mark.parametrize("route", ["coarse", "doubling"])
def test_the_check_with_its_companion_beside_the_run_is_the_check_after_it(route):
    # the deep scene's options on a short column: the same track and estimate, bit for bit
    from granular_column.scenes.nonlinear import measure_scene

    column = HertzColumn(1.5, 6000, 100.0)
    times = np.arange(10.0, 3000.0, 10.0)
    options = dict(window="moving", window_step=True, pulse_steps=16, forming_steps=128, control_every=10)
    dt = 0.9 * stable_dt(column, "rkn4", **options)
    kwargs = dict(stop_depth=2500, peak_tol=1e-4, step_route=route, dt=dt, **options)
    alone, _, _ = measure_scene(column, times, "rkn4", workers=1, **kwargs)
    beside, _, _ = measure_scene(column, times, "rkn4", workers=2, **kwargs)
    assert alone.attrs["step_route"] == route and 0 < alone.attrs["step_check"] < 1e-4
    assert beside.equals(alone) and beside.attrs == alone.attrs


def test_a_scene_companion_stops_at_its_next_output_once_told():
    import threading

    from granular_column.scenes.track_check import companion_run

    column = HertzColumn(1.5, 300, 1.0)
    times = np.arange(10.0, 60.0, 10.0)
    stop = threading.Event()
    run = companion_run(column, times, "rkn4", stop=stop)
    options = {"dt": 0.5 * stable_dt(column, "rkn4")}
    assert len(run(options, None)) == len(times)
    stop.set()
    with pytest.raises(step_check.CompanionStopped, match="t=10"):
        run(options, None)
