"""The moving window of chebyshev against the growing window (which keeps every grain behind
the front), its self-checks, its boundary force, and track_peaks."""

import os

import numpy as np
import pytest
from scipy.linalg import eigh

from granular_column import Column, simulate
from granular_column.cost.moving import deep_job, moving_run_cost, moving_run_work
from granular_column.errors import MovingWindowError
from granular_column.measure.peaks import peak_track
from granular_column.models import theory
from granular_column.scenes.deep import peak_deviation, track_peaks
from granular_column.scenes.grid import interval_times
from granular_column.solvers import kernels
from granular_column.solvers.exact import Chebyshev

N_DEEP = 100_000
# The front's depth at the last output: 3e4 keeps the growing-window references at about 2 s
# each; GC_DEEP_FULL=1 takes it to 0.9 N, the task of benchmarks/bench_deep.py (~25 s each).
DEPTH = 0.9 * N_DEEP if os.environ.get("GC_DEEP_FULL") else 30_000


def decay_times(alpha, depth, interval=10.0):
    return interval_times(interval, depth, alpha)


@pytest.fixture(scope="module")
def growing():
    """The growing-window reference tracks at N = 10^5, one per alpha (computed once)."""
    cache = {}

    def get(alpha):
        if alpha not in cache:
            column = Column(alpha, N_DEEP)
            cache[alpha] = track_peaks(column, decay_times(alpha, DEPTH), method_options={"window": True})
        return cache[alpha]

    return get


@pytest.mark.slow
@pytest.mark.parametrize("alpha", [1.5, 2.0, 3.0, 5.0])
def test_moving_window_peaks_match_the_full_column(growing, alpha):
    column = Column(alpha, N_DEEP)
    reference = growing(alpha)
    run = track_peaks(column, decay_times(alpha, DEPTH))
    assert peak_deviation(run.track, reference.track) <= 1e-8
    check = run.self_check
    # the self-check compared the last tenth of the outputs, and the peaks of its wider window
    # agree to the rounding level (0 .. 5e-14 measured), far below check_tol = 1e-9
    assert check["check_outputs"] == np.ceil(0.1 * len(run.track)) - 1
    assert check["check_max_dev"] < 1e-11
    assert check["cone_worst_gap"] >= 0
    # the window follows the pulse: a few tens of z^(1/3), nowhere near the depth
    assert check["window_max"] < 80 * DEPTH ** (1 / 3) and check["first_grain_at_end"] > 0.9 * DEPTH
    assert run.work["grain_matvecs"] < reference.work["grain_matvecs"] / 10


@pytest.mark.slow
def test_a_short_margin_gives_errors_the_self_check_catches(growing):
    alpha = 2.0
    column = Column(alpha, N_DEEP)
    reference = growing(alpha)
    times = decay_times(alpha, DEPTH)
    unchecked = track_peaks(column, times, method_options={"back_margin": 0.5, "check_fraction": 0})
    assert peak_deviation(unchecked.track, reference.track) > 1e-8  # the comparison can fail
    with pytest.raises(MovingWindowError, match="self-check failed"):
        track_peaks(column, times, method_options={"back_margin": 0.5})


def test_an_underestimated_lag_is_caught_by_the_cone_check():
    column = Column(2.0, 20_000)
    with pytest.raises(MovingWindowError, match="lag_safety"):
        track_peaks(column, decay_times(2.0, 15_000), method_options={"lag_safety": 0.01})


def test_snapshots_keep_the_trailing_span_exactly():
    alpha, n = 3.0, 20_000
    column = Column(alpha, n)
    times = decay_times(alpha, 15_000)
    shots = times[[len(times) // 2, -1]]

    def trail(z0):
        return 12 * theory.pulse_length(z0, alpha)

    run = track_peaks(column, times, snapshot_times=shots, trail=trail)
    full = simulate(column, shots, "chebyshev")
    assert [s[0] for s in run.snapshots] == list(shots)
    for (t, first, w, v), w_ref, v_ref in zip(run.snapshots, full.w, full.v, strict=True):
        z0 = float(theory.front_position(t, alpha))
        assert first + 1 <= z0 - trail(z0)
        depth = np.arange(first + 1, first + 1 + len(w))
        keep = depth >= z0 - trail(z0)
        for x, ref in ((w, w_ref), (v, v_ref)):
            error = np.abs(x[keep] - ref[first : first + len(x)][keep]).max() / np.abs(ref).max()
            assert error <= 1e-8


def test_track_peaks_is_the_peak_track_of_the_fields():
    column = Column(2.0, 3000)
    times = decay_times(2.0, 2000)
    full = simulate(column, times, "chebyshev")
    expected = peak_track(times, full.w, full.v)
    run = track_peaks(column, times, method_options={"window": True})
    assert list(run.track.columns) == ["t", "z_w", "w_max", "z_v", "v_max"]
    np.testing.assert_array_equal(run.track.to_numpy(), expected.to_numpy())
    moving = track_peaks(column, times)
    assert peak_deviation(moving.track, expected) <= 1e-10


def test_the_ghost_force_is_taken_exactly():
    """A force f0 + f1 t on the top grain (the spring to a frozen or coasting ghost) against
    Duhamel's integral over the eigenvectors of the dense matrix."""
    rng = np.random.default_rng(1)
    column = Column(2.0, 120)
    diag, off = column.tridiagonal()
    diag = diag.copy()
    diag[0] += 0.7  # the window's top grain: its spring to the ghost
    a = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    lam, modes = eigh(a)
    w0, v0 = rng.normal(size=120) * np.exp(-np.arange(120) / 10), np.zeros(120)
    f0, f1, span = 0.3, -0.05, 7.5
    solver = Chebyshev(column, tol=1e-14)
    w, v = solver.propagate(w0.copy(), v0.copy(), diag, off, span, ghost=(f0, f1))
    omega = np.sqrt(lam)
    x = omega * span
    e0 = modes[0]  # the top grain in the modal basis
    a0, b0 = modes.T @ w0, modes.T @ v0
    phi, psi = (1 - np.cos(x)) / lam, (span - np.sin(x) / omega) / lam
    w_ref = modes @ (np.cos(x) * a0 + np.sin(x) / omega * b0 + (f0 * phi + f1 * psi) * e0)
    v_ref = modes @ (-omega * np.sin(x) * a0 + np.cos(x) * b0 + (f0 * np.sin(x) / omega + f1 * phi) * e0)
    assert np.abs(w - w_ref).max() <= 1e-11 * np.abs(w_ref).max()
    assert np.abs(v - v_ref).max() <= 1e-11 * np.abs(v_ref).max()


def test_bessel_sequence_against_the_recurrence_sum_rules():
    for a in (0.3, 7.0, 150.0, 900.0):
        j = kernels.bessel_sequence(a, int(a + 12 * np.cbrt(a) + 60))
        k = np.arange(1, len(j) - 1)
        assert abs(j[0] + 2 * j[2::2].sum() - 1) < 1e-14  # sum rule
        assert abs(j[0] ** 2 + 2 * (j[1:] ** 2).sum() - 1) < 1e-13  # an independent one
        resid = j[k - 1] + j[k + 1] - 2 * k / a * j[k]
        assert np.abs(resid).max() < 1e-13 * max(1.0, 2 * len(j) / a)


@pytest.mark.parametrize(
    "options, key",
    [
        ({"window": "sliding"}, "window"),
        ({"window": "moving", "back_bc": "open"}, "back_bc"),
        ({"window": "moving", "back_margin": 0.0}, "back_margin"),
        ({"window": "moving", "check_fraction": 2.0}, "check_fraction"),
        ({"window": "moving", "trail": -3.0}, "trail"),
    ],
)
def test_bad_moving_options_are_refused(options, key):
    with pytest.raises(ValueError, match=key):
        simulate(Column(2.0, 100), [1.0], "chebyshev", **options)


def test_the_moving_window_refuses_a_front_beyond_the_bottom():
    column = Column(5.0, 2000)
    with pytest.raises(ValueError, match="n_grains=2000"):
        track_peaks(column, np.arange(10.0, 200.0, 10.0))


def test_other_methods_refuse_the_moving_window():
    with pytest.raises(ValueError, match="window"):
        simulate(Column(2.0, 100), [1.0], "modal", window="moving")


def test_snapshot_times_must_be_output_times():
    with pytest.raises(ValueError, match="snapshot_times"):
        track_peaks(Column(2.0, 100), [1.0, 2.0], snapshot_times=[1.5])


@pytest.mark.parametrize("alpha", [1.5, 3.0, 5.0])
def test_the_work_model_predicts_the_counted_work(alpha):
    n = 20_000
    run = track_peaks(Column(alpha, n), decay_times(alpha, 0.9 * n))
    predicted, intervals = moving_run_work(alpha, n, 0.9 * n)
    assert intervals == len(run.track)
    assert 0.5 <= predicted / run.work["grain_matvecs"] <= 2.0


def test_resource_estimate_grows_with_the_column_and_refuses_bad_input():
    small = moving_run_cost(2.0, 100_000, 90_000)
    big = moving_run_cost(2.0, 1_000_000, 900_000)
    assert big[0] > 5 * small[0] and big[1] > small[1] > 0
    assert big[1] == pytest.approx(40.0)  # MB_PER_GRAIN: 40 B per grain
    assert deep_job(2.0, 1_000_000, 900_000)["mem_mb"] == 400  # 250 MB + 1.5 x 40 MB, rounded up
    with pytest.raises(ValueError, match="depth"):
        moving_run_cost(2.0, 1000, 2000)
    with pytest.raises(ValueError, match="alpha"):
        moving_run_cost(1.0, 1000, 900)
