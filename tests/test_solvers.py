"""Numerical tests of every method behind simulate(), against exact references.

The reference is the dense eigendecomposition of A (tests/conftest.py). The exact methods
(chebyshev, modal) are checked against it and against each other; the steppers for their
order of convergence, energy behaviour and stability bounds; the kernels against the
analytic step matrices that the stability bounds come from.
"""

import re
import warnings

import numpy as np
import pytest
from scipy.linalg import eigh_tridiagonal

from conftest import STEPPERS, ids, rel_error
from granular_column import Column, UnstableIntegrationError, simulate, stable_dt
from granular_column.solvers import METHODS, gear, kernels, steppers
from granular_column.solvers.base import SimulationResult
from granular_column.solvers.laws import linear
from granular_column.solvers.run import observe

ALL_METHODS = [("chebyshev", {}), ("modal", {}), ("dop853", {})] + STEPPERS


def test_registry():
    assert sorted(METHODS) == ["chebyshev", "dop853", "gear5", "modal", "rk4", "rkn4", "verlet"]


# --- exact methods ----------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [1.5, 2.0, 5.0])
def test_modal_and_chebyshev_agree(alpha):
    column = Column(alpha, 1000)
    times = np.arange(10.0, 201.0, 10.0)
    modal = simulate(column, times, "modal")
    cheb = simulate(column, times, "chebyshev")
    assert rel_error(cheb.w, modal.w) <= 1e-9
    assert rel_error(cheb.v, modal.v) <= 1e-9


@pytest.mark.parametrize("method", ["modal", "chebyshev"])
@pytest.mark.parametrize("alpha", [1.5, 2.0, 5.0])
def test_exact_methods_match_dense_eigh(method, alpha, exact):
    column = Column(alpha, 200)
    times = np.array([0.0, 3.0, 17.3, 50.0, 120.0, 400.0])  # the last ones after reflections
    w_ref, v_ref = exact(column, times)
    result = simulate(column, times, method)
    assert rel_error(result.w, w_ref) <= 1e-10
    assert rel_error(result.v, v_ref) <= 1e-10


@pytest.mark.parametrize("method", ["modal", "chebyshev"])
def test_exact_methods_from_a_general_state(method, exact):
    column = Column(3.0, 150)
    rng = np.random.default_rng(1)
    w0, v0 = rng.standard_normal(150), rng.standard_normal(150)
    times = np.array([0.5, 7.0, 60.0])
    w_ref, v_ref = exact(column, times, w0, v0)
    result = simulate(column, times, method, w0=w0, v0=v0)
    assert rel_error(result.w, w_ref) <= 1e-10
    assert rel_error(result.v, v_ref) <= 1e-10


def test_chebyshev_keeps_its_accuracy_over_thousands_of_intervals(exact):
    column = Column(2.0, 200)  # the wave reflects from the bottom many times
    times = np.arange(1.0, 3001.0, 1.0)  # 3000 output intervals
    result = simulate(column, times, "chebyshev")
    w_ref, v_ref = exact(column, times[-5:])
    assert rel_error(result.w[-5:], w_ref) <= 1e-9
    assert rel_error(result.v[-5:], v_ref) <= 1e-9


def test_chebyshev_tolerance_is_honoured(exact):
    column = Column(2.0, 200)
    times = np.arange(10.0, 101.0, 10.0)
    w_ref, _ = exact(column, times)
    loose = simulate(column, times, "chebyshev", tol=1e-6)
    assert 1e-12 < rel_error(loose.w, w_ref) <= 1e-6
    assert loose.work["degree_max"] < simulate(column, times, "chebyshev").work["degree_max"]


# --- steppers: order of convergence ---------------------------------------------------------
# dt values divide the output interval 5 exactly, so every run takes steps of exactly dt.
# omega_max = 6.19 for this column: all of them lie inside the stability intervals, in the
# asymptotic regime and well above roundoff (errors 1e-4 .. 1e-11).
ORDERS = [
    ("verlet", {}, [0.02, 0.01, 0.005], 2),
    ("rkn4", {}, [0.2, 0.1, 0.05], 4),
    ("rk4", {}, [0.1, 0.05, 0.025], 4),
    # Gear with exact starting derivatives. The 6-value method with c0 = 3/16 is fifth
    # order; c0 = 3/20, Gear's value for x'' = f(x), cancels the leading error term of
    # the corrector for such equations and is sixth order (measured: 5.0 and 6.0).
    ("gear5", {"corrector": "3/16"}, [0.04, 0.02, 0.01], 5),
    ("gear5", {"corrector": "3/20"}, [0.04, 0.02, 0.01], 6),
]


@pytest.mark.parametrize("method, options, dts, order", ORDERS, ids=ids([c[:2] for c in ORDERS]))
def test_convergence_order(method, options, dts, order, exact):
    column = Column(2.0, 100)
    times = np.array([5.0, 10.0, 15.0, 20.0])
    w_ref, _ = exact(column, times)
    errors = [
        rel_error(simulate(column, times, method, dt=dt, window=False, **options).w, w_ref) for dt in dts
    ]
    slope = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert abs(slope - order) <= 0.3, (errors, slope)


# --- energy -----------------------------------------------------------------------------------
def energy_error(column, result):
    return column.energy(result.w, result.v) / column.energy(*column.initial_state()) - 1


@pytest.mark.parametrize("method", ["chebyshev", "modal"])
def test_exact_methods_conserve_energy(method):
    column = Column(2.0, 200)
    result = simulate(column, np.arange(0.0, 4001.0, 10.0), method)
    assert np.abs(energy_error(column, result)).max() <= 1e-10


LONG_RUN = np.arange(0.0, 4001.0, 10.0)  # ~15 crossings of the column, 2e4 .. 3e5 steps


def drift_and_scatter(times, error):
    """Change of a straight-line fit over the run, and the largest deviation from it."""
    fit = np.polyfit(times, error, 1)
    return fit[0] * (times[-1] - times[0]), np.abs(error - np.polyval(fit, times)).max()


@pytest.mark.parametrize("method", ["verlet", "rkn4"])
def test_symplectic_energy_is_bounded(method):
    column = Column(2.0, 200)
    result = simulate(column, LONG_RUN, method, dt=0.4 * stable_dt(column, method), window=False)
    error = energy_error(column, result)
    drift, scatter = drift_and_scatter(LONG_RUN, error)
    quarter = len(error) // 4
    assert abs(drift) < 0.05 * scatter  # an oscillation, no secular trend
    assert np.abs(error[3 * quarter :]).max() < 1.5 * np.abs(error[quarter : 2 * quarter]).max()


@pytest.mark.parametrize(
    "method, options, sign",
    [
        ("rk4", {}, -1),  # |R(i h)| < 1 for every mode: strictly decaying
        ("gear5", {"corrector": "3/16"}, -1),
        ("gear5", {"corrector": "3/20"}, +1),  # principal root just outside the unit circle
    ],
    ids=["rk4", "gear5-3/16", "gear5-3/20"],
)
def test_non_symplectic_energy_drifts(method, options, sign):
    column = Column(2.0, 200)
    dt = 0.4 * stable_dt(column, method, **options)
    result = simulate(column, LONG_RUN, method, dt=dt, window=False, **options)
    error = energy_error(column, result)
    drift, scatter = drift_and_scatter(LONG_RUN, error)
    assert np.sign(drift) == sign
    assert abs(drift) > 10 * scatter  # a trend, far above the oscillation around it
    assert abs(error[-1]) > 1e-10  # and far above roundoff
    if method == "rk4":
        assert np.all(np.diff(error) < 0)


# --- stability ------------------------------------------------------------------------------
def test_stability_intervals():
    """The analytic bounds, and each interval being where the step matrix first grows."""
    assert steppers.Verlet.stability_interval() == pytest.approx(2.0, rel=1e-9)
    assert steppers.RK4.stability_interval() == pytest.approx(2 * np.sqrt(2), rel=1e-6)
    assert steppers.RKN4.stability_interval() == pytest.approx(3.1635, abs=1e-4)
    assert gear.Gear5.stability_interval(corrector="3/16") == pytest.approx(0.3274, abs=1e-4)
    assert gear.Gear5.stability_interval(corrector="3/20") == pytest.approx(0.2483, abs=1e-4)
    for method, options in STEPPERS:
        cls = METHODS[method]
        h_max = cls.stability_interval(**options)
        growth = [cls.spectral_radius(h, **options) - 1 for h in np.linspace(1e-3, h_max * (1 - 1e-9), 400)]
        assert max(growth) <= steppers.STEP_GROWTH * (1 + 1e-6)
        assert cls.spectral_radius(1.001 * h_max, **options) - 1 > steppers.STEP_GROWTH
    column = Column(2.0, 300)
    assert stable_dt(column, "verlet") == pytest.approx(2.0 / column.omega_max, rel=1e-9)


@pytest.mark.parametrize("damping", [0.0, 0.5, 4.0])
@pytest.mark.parametrize("method, options", STEPPERS, ids=ids(STEPPERS))
def test_the_interval_scan_in_stacks_finds_the_one_by_one_scans_root(method, options, damping):
    """The interval's scan takes the grid of h as stacks of step matrices (blocks); a stack has
    its matrices' own radii, and the root is the one a scan of one matrix at a time brackets."""
    from scipy.optimize import brentq

    cls, shape = METHODS[method], {**options, **({"damping": damping} if damping else {})}
    spacing, hs = 1e-3, np.linspace(0.01, 2.5, 50)
    stacked = np.abs(np.linalg.eigvals(cls.step_matrix(hs, **shape))).max(axis=-1)
    assert stacked == pytest.approx([cls.spectral_radius(h, **shape) for h in hs], rel=1e-12)

    def excess(h):
        return cls.spectral_radius(h, **shape) - 1 - steppers.STEP_GROWTH

    first = next(i for i in range(1, 100_000) if excess(i * spacing) > 0)
    one_by_one = brentq(excess, (first - 1) * spacing, first * spacing, xtol=1e-13) if first > 1 else 0.0
    steppers._stability_interval.cache_clear()
    assert cls.stability_interval(**shape) == one_by_one  # bit for bit


@pytest.mark.parametrize("method, options", STEPPERS, ids=ids(STEPPERS))
def test_stable_just_below_the_bound(method, options):
    column = Column(2.0, 200)
    dt = 0.98 * stable_dt(column, method, **options)
    times = np.linspace(0, 5000 * dt, 11)[1:]  # 5000 steps, the energy checked ten times
    result = simulate(column, times, method, dt=dt, window=False, **options)
    assert np.all(np.isfinite(result.w))
    assert energy_error(column, result).max() < 0.05  # no growth (rk4 loses ~25% here)


@pytest.mark.parametrize(
    "method, factor",
    [
        ("verlet", 1.05),
        ("rk4", 1.05),
        # rkn4's bound is a narrow unstable band, h = 3.1635 .. ~3.169, growth up to 2.4e-3
        # per step; at 1.05x it is stable again (up to 5.03), so probe the middle of the band.
        ("rkn4", 3.166 / 3.1635),
    ],
)
def test_unstable_just_above_the_bound(method, factor):
    column = Column(2.0, 200)
    dt = factor * stable_dt(column, method)
    times = np.linspace(0, 40000 * dt, 41)[1:]
    with pytest.raises(UnstableIntegrationError):
        simulate(column, times, method, dt=dt, window=False)


@pytest.mark.parametrize("corrector", ["3/16", "3/20"])
def test_gear_top_mode_growth_matches_the_bound(corrector):
    """Gear has no sharp bound: above it the top mode grows slowly, below it by at most
    STEP_GROWTH per step. Measure that growth on a run started on the top mode."""
    column = Column(2.0, 50)
    top_mode = eigh_tridiagonal(*column.tridiagonal())[1][:, -1]
    growth = {}
    for factor in (0.98, 1.05):
        dt = factor * stable_dt(column, "gear5", corrector=corrector)
        times = np.linspace(0, 1e5 * dt, 101)[1:]
        result = simulate(
            column,
            times,
            "gear5",
            dt=dt,
            corrector=corrector,
            w0=top_mode,
            v0=np.zeros(50),
            window=False,
            max_energy_growth=10.0,
        )
        log_energy = np.log(column.energy(result.w, result.v))
        growth[factor] = np.polyfit(times[10:] / dt, log_energy[10:], 1)[0] / 2
        predicted = gear.Gear5.spectral_radius(column.omega_max * dt, corrector=corrector) - 1
        assert growth[factor] == pytest.approx(predicted, rel=1e-2)
    assert 0 < growth[0.98] <= steppers.STEP_GROWTH < growth[1.05]


def test_an_overflow_is_reported_as_the_instability_without_a_warning():
    # one output after 500 steps at 1.5 times the bound: the fields reach ~1e200, and the
    # overflow of numpy's energy (a linear law's) is the check's failure, not a RuntimeWarning
    column = Column(2.0, 200)
    dt = 1.5 * stable_dt(column, "verlet")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UnstableIntegrationError, match="energy inf"):
            simulate(column, [500 * dt], "verlet", dt=dt, window=False)


def test_unstable_error_message():
    column = Column(2.0, 200)
    dt = 1.5 * stable_dt(column, "verlet")
    with pytest.raises(UnstableIntegrationError) as info:
        simulate(column, np.arange(1.0, 101.0), "verlet", dt=dt, window=False)
    message = str(info.value)
    assert "'verlet'" in message
    assert f"dt={dt:g}" in message
    assert f"omega_max={column.omega_max:.6g}" in message
    assert "omega_max*dt < 2 " in message  # the bound


# --- kernels against the step matrices ------------------------------------------------------
def run_kernel(method, options, state, h, n_steps):
    """n_steps of a method's kernel with dt = h on one grain on a unit spring (x'' = -x)."""
    law = (np.array([1.0]),)  # the linear law's arguments: the springs
    cls = METHODS[method]
    if method == "gear5":
        r = state.reshape(6, 1).copy()
        linear.KERNELS.gear5(r, law, h, n_steps, gear.GEAR_CORRECTORS[options["corrector"]])
        return r.ravel()
    w, v = state[:1].copy(), state[1:].copy()
    if method == "rk4":
        linear.KERNELS.rk4(w, v, law, h, n_steps)
    else:
        linear.KERNELS.kick_drift(w, v, law, h, n_steps, cls.kicks, cls.drifts)
    return np.concatenate([w, v])


@pytest.mark.parametrize("method, options", STEPPERS, ids=ids(STEPPERS))
@pytest.mark.parametrize("h", [0.1, 0.9])
def test_step_matrix_matches_kernel_on_one_grain(method, options, h):
    matrix = METHODS[method].step_matrix(h, **options)
    for n_steps in (0, 1, 3):  # 3 steps: the merged kicks of consecutive steps too
        expected = np.linalg.matrix_power(matrix, n_steps)
        got = np.column_stack([run_kernel(method, options, e, h, n_steps) for e in np.eye(len(matrix))])
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-13)


@pytest.mark.parametrize("method, options", STEPPERS, ids=ids(STEPPERS))
def test_step_matrix_describes_a_small_column(method, options):
    """Started on a normal mode, every method is the one-oscillator map with h = omega dt."""
    column = Column(2.0, 6)
    lam, modes = eigh_tridiagonal(*column.tridiagonal())
    cls, dt, n_steps = METHODS[method], 0.05, 7
    for omega, mode in zip(np.sqrt(lam), modes.T, strict=True):
        h = omega * dt
        power = np.linalg.matrix_power(cls.step_matrix(h, **options), n_steps)
        for w_amp, v_amp in [(1.0, 0.0), (0.0, 1.0)]:
            result = simulate(
                column,
                [n_steps * dt],
                method,
                dt=dt,
                w0=w_amp * mode,
                v0=v_amp * omega * mode,
                window=False,
                **options,
            )
            if method == "gear5":  # exact derivatives, scaled: h^j x^(j) / j! in tau = omega t
                x = np.array([w_amp, v_amp])
                start = np.array(
                    [
                        x[0],
                        h * x[1],
                        -(h**2) / 2 * x[0],
                        -(h**3) / 6 * x[1],
                        h**4 / 24 * x[0],
                        h**5 / 120 * x[1],
                    ]
                )
                end = power @ start
                w_end, v_end = end[0], end[1] / h
            else:
                w_end, v_end = power @ np.array([w_amp, v_amp])
            np.testing.assert_allclose(result.w[-1], w_end * mode, atol=1e-12)
            np.testing.assert_allclose(result.v[-1], v_end * omega * mode, atol=1e-12)


def test_force_kernel_is_minus_a(dense):
    column = Column(2.5, 40)
    x = np.random.default_rng(2).standard_normal(40)
    out = np.empty(40)
    linear.KERNELS.force(x, (column.springs,), out)
    np.testing.assert_allclose(out, -dense(column) @ x, rtol=0, atol=1e-13)


@pytest.mark.parametrize("method, options", STEPPERS + [("chebyshev", {})], ids=ids(STEPPERS) + ["chebyshev"])
def test_no_subnormal_numbers_ahead_of_the_wave(method, options):
    """Subnormals (100x slower arithmetic) would fill the tail ahead of the front."""
    column = Column(2.0, 3000)
    if method != "chebyshev":
        options = {**options, "dt": 0.5 * stable_dt(column, method, **options)}
    result = simulate(column, [50.0, 100.0], method, window=False, **options)
    for x in (result.w, result.v):
        assert not np.any((x != 0) & (np.abs(x) < np.finfo(float).tiny))
        assert np.any(x == 0)  # the tail was flushed to zero, not cut at the window
    x = np.array([1e-300, -1e-240, 0.0, 1.0, -3e-251, 5e-324])
    kernels.flush(x)
    assert list(x) == [0.0, -1e-240, 0.0, 1.0, 0.0, 0.0]


# --- the active window ----------------------------------------------------------------------
WINDOW_TOLERANCE = {"dop853": 1e-6}  # adaptive steps: the error norm depends on the window


@pytest.mark.slow
@pytest.mark.parametrize("method, options", ALL_METHODS, ids=ids(ALL_METHODS))
def test_window_matches_full_column(method, options):
    column = Column(2.0, 2000)
    times = np.arange(10.0, 151.0, 10.0)  # the front reaches grain ~550 by t = 150
    if method in ("verlet", "rkn4", "rk4", "gear5"):
        options = {**options, "dt": 0.9 * stable_dt(column, method, **options)}
    windowed = simulate(column, times, method, **options)
    full = simulate(column, times, method, window=False, **options)
    assert rel_error(windowed.w, full.w) <= WINDOW_TOLERANCE.get(method, 1e-10)
    assert rel_error(windowed.v, full.v) <= WINDOW_TOLERANCE.get(method, 1e-10)
    assert windowed.active[-1] < 2000 and np.all(np.diff(windowed.active) >= 0)
    assert np.all(full.active == 2000)
    if method != "modal":  # modal sets one window, for the last output
        assert windowed.active[0] < windowed.active[-1]


@pytest.mark.parametrize("airy", [None, 0.0, 2.0])
def test_a_window_of_one_query_is_sized_as_many_are(airy):
    # the run loop's path (plain numbers, math) against the cost models' (arrays, numpy)
    from granular_column import HertzColumn
    from granular_column.solvers.window import window_size

    rng = np.random.default_rng(3)
    edges, spans = rng.uniform(1.0, 2500.0, 300), rng.uniform(0.0, 40.0, 300)
    for column, energy in ((Column(1.5, 2000), None), (HertzColumn(1.5, 2000, 100.0), 0.5)):
        many = window_size(column, edges, spans, energy, airy=airy, widen=2.0)
        pairs = zip(edges, spans, strict=True)
        one = [window_size(column, e, s, energy, airy=airy, widen=2.0) for e, s in pairs]
        assert isinstance(one[0], float) and one == list(many) and many.max() == 2000


def test_a_padded_copy_is_numpys():
    from granular_column.solvers.base import pad_fields

    x = np.random.default_rng(2).normal(size=7)
    for m in (3, 7, 10):
        copy = pad_fields(x, m)
        assert np.array_equal(copy, np.concatenate([x, np.zeros(3)])[:m]) and copy.base is not x
    stacked = np.arange(12.0).reshape(2, 6)
    assert np.array_equal(pad_fields(stacked, 8), np.pad(stacked, ((0, 0), (0, 2))))


# --- results, determinism, work -------------------------------------------------------------
def test_result_and_determinism():
    column = Column(2.0, 300)
    times = [5.0, 10.0]
    first = simulate(column, times, "verlet", dt=0.05)
    second = simulate(column, times, "verlet", dt=0.05)
    assert isinstance(first, SimulationResult)
    assert first.w.shape == first.v.shape == (2, 300)
    assert np.array_equal(first.w, second.w) and np.array_equal(first.v, second.v)
    assert first.work["steps"] == 200
    assert first.work["matvecs"] == 200 + 2  # a force per step plus one per output interval
    assert first.work["grain_steps"] == 100 * first.active[0] + 100 * first.active[1]


# --- observers: what one run measures while it goes -----------------------------------------
class Recorder:
    """A test observer: full-column copies of the fields at its times; asks the run to stop
    once it has seen ``stop_after`` of them."""

    def __init__(self, n_grains, times=None, stop_after=None):
        self.n_grains, self.times, self.stop_after, self.seen = n_grains, times, stop_after, []

    def observe(self, t, first, w, v):
        fields = np.zeros((2, self.n_grains))
        fields[0, first : first + len(w)] = w
        fields[1, first : first + len(v)] = v
        self.seen.append((t, fields))
        return self.stop_after is not None and len(self.seen) >= self.stop_after

    def result(self):
        return self.seen


@pytest.mark.parametrize(
    "method, options",
    [("verlet", {"dt": 0.05}), ("chebyshev", {}), ("chebyshev", {"window": "moving"}), ("modal", {})],
    ids=["verlet", "chebyshev", "chebyshev-moving", "modal"],
)
def test_two_observers_of_one_run_see_the_fields_of_simulate(method, options):
    column = Column(2.0, 400)
    times = np.arange(5.0, 61.0, 5.0)
    reference = simulate(column, times, method, **options)
    every, some = Recorder(400), Recorder(400, times=times[1::3])
    run = observe(column, times, [every, some], method, **options)
    assert run.results[0] is every.seen and run.results[1] is some.seen
    assert [t for t, _ in every.seen] == list(times) and [t for t, _ in some.seen] == list(times[1::3])
    for recorder in (every, some):
        for t, fields in recorder.seen:
            i = int(np.flatnonzero(times == t)[0])
            np.testing.assert_array_equal(fields, [reference.w[i], reference.v[i]])
    np.testing.assert_array_equal(run.times, times)
    assert run.work == reference.work and run.options == reference.options


def test_an_observer_that_stops_the_run_stops_it():
    column = Column(2.0, 2000)
    times = np.arange(10.0, 201.0, 10.0)
    stopper, watcher = Recorder(2000, times=times[::2], stop_after=3), Recorder(2000)
    run = observe(column, times, [stopper, watcher], "verlet", dt=0.05)
    np.testing.assert_array_equal(run.times, times[:5])  # the stopper's third time is times[4]
    assert [t for t, _ in watcher.seen] == list(times[:5])  # every observer saw that time
    assert run.work["steps"] == 5 * 200  # and nothing was computed beyond it


def test_an_observer_must_look_at_times_of_the_run():
    with pytest.raises(ValueError, match=r"Recorder: .* not in them: \[1.5\]"):
        observe(COLUMN, [1.0, 2.0], [Recorder(10, times=[1.5])])


# --- bad arguments --------------------------------------------------------------------------
COLUMN = Column(2.0, 10)
BAD_CALLS = [
    (lambda: Column(0.999, 10), "alpha"),  # alpha = 1 (the uniform chain) is allowed
    (lambda: Column(0.5, 10), "alpha"),
    (lambda: Column(float("nan"), 10), "alpha"),
    (lambda: Column(2.0, 1), "n_grains"),
    (lambda: Column(2.0, 2.5), "n_grains"),
    (lambda: Column(2.0, float("inf")), "n_grains"),
    (lambda: simulate(COLUMN, [1.0], "verlet", dt=0.0), "dt"),
    (lambda: simulate(COLUMN, [1.0], "verlet", dt=-0.1), "dt"),
    (lambda: simulate(COLUMN, [1.0], "rk4", dt=float("nan")), "dt"),
    (lambda: simulate(COLUMN, [-1.0, 2.0]), "times"),
    (lambda: simulate(COLUMN, [2.0, 1.0]), "times"),
    (lambda: simulate(COLUMN, [1.0, float("inf")]), "times"),
    (lambda: simulate(COLUMN, [float("nan")]), "times"),
    (lambda: simulate(COLUMN, []), "times"),
    (lambda: simulate(COLUMN, [[1.0, 2.0]]), "times"),
    (lambda: simulate(COLUMN, [1.0], "euler"), "method"),
    (lambda: simulate(COLUMN, [1.0], "chebyshev", tol=0.0), "tol"),
    (lambda: simulate(COLUMN, [1.0], "modal", tol=-1e-9), "tol"),
    (lambda: simulate(COLUMN, [1.0], "modal", omega_cut=0.0), "omega_cut"),
    (lambda: simulate(COLUMN, [1.0], "dop853", rtol=0.0), "rtol"),
    (lambda: simulate(COLUMN, [1.0], w0=np.zeros(9)), "w0"),
    (lambda: simulate(COLUMN, [1.0], v0=np.zeros((10, 1))), "v0"),
    (lambda: simulate(COLUMN, [1.0], w0=np.full(10, np.nan)), "w0"),
    (lambda: simulate(COLUMN, [1.0], "verlet", dtt=0.1), "dtt"),
    (lambda: simulate(COLUMN, [1.0], "chebyshev", dt=0.1), "dt"),
    (lambda: simulate(COLUMN, [1.0], "gear5", corrector="1/2"), "corrector"),
    (lambda: simulate(COLUMN, [1.0], window_tol=0.0), "window_tol"),
    (lambda: simulate(COLUMN, [1.0], "verlet", max_energy_growth=0.0), "max_energy_growth"),
    (lambda: stable_dt(COLUMN, "chebyshev"), "method"),
    (lambda: stable_dt(COLUMN, "gear5", corector="3/20"), "corector"),
    (lambda: stable_dt(COLUMN, "gear5", corrector="1/2"), "corrector"),
]


@pytest.mark.parametrize("call, name", BAD_CALLS, ids=[f"{i}-{n}" for i, (_, n) in enumerate(BAD_CALLS)])
def test_bad_arguments_raise_value_error_naming_them(call, name):
    with pytest.raises(ValueError, match=re.escape(name)):
        call()


def test_unknown_method_lists_the_known_ones():
    with pytest.raises(ValueError) as info:
        simulate(COLUMN, [1.0], "euler")
    for method in METHODS:
        assert method in str(info.value)


def test_the_library_observers_are_observers():
    from granular_column.measure.observers import BottomAtRest, MinOverlap, PeakTrack, Snapshots
    from granular_column.measure.sensors import Sensors
    from granular_column.models.hertz import HertzColumn
    from granular_column.solvers.run import Fields, Observer

    column, times = HertzColumn(1.5, 100, 1.0), np.array([1.0, 2.0, 3.0])
    observers = [
        PeakTrack(times),
        Snapshots(times),
        MinOverlap(column),
        BottomAtRest(column),
        Sensors(column, [10], times),
        Fields(100, 3),
    ]
    assert all(isinstance(obs, Observer) for obs in observers)
    assert not isinstance(object(), Observer)  # the protocol asks for observe, result and times
