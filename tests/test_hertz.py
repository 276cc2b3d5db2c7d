"""The nonlinear Hertz column: model, energy, limits, orders, solitary waves, bad input.

References are independent of the code under test: the exact linear solver (chebyshev) for
epsilon -> 0, the equations of motion written out here from the issue for the force, a
tight dop853 run for the orders, Nesterenko's scaling for the chain without gravity, and the
numbers of the issue for the units.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from conftest import STEPPERS, ids, rel_error
from granular_column import Column, HertzColumn, UnstableIntegrationError, simulate, stable_dt
from granular_column.models.beads import STEEL_10MM, bead_units
from granular_column.models.bregman import bregman, excursion_bound


def equations_of_motion(alpha, epsilon, w, gravity=True):
    """w'' of the issue, grain by grain in plain Python (a reference for the kernels)."""
    n = len(w)
    out = np.empty(n)
    for i in range(n):  # grain i + 1
        below = (i + 1) ** (1 / alpha) * gravity + epsilon * (w[i] - (w[i + 1] if i + 1 < n else 0.0))
        above = i ** (1 / alpha) * gravity + epsilon * (w[i - 1] - w[i]) if i else 0.0
        bracket = max(above, 0.0) ** alpha - max(below, 0.0) ** alpha + (1.0 if gravity else 0.0)
        out[i] = bracket / (alpha * epsilon)
    return out


# --- model ---------------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [1.5, 2.0, 3.0])
@pytest.mark.parametrize("gravity", [True, False])
def test_kernel_force_matches_the_equations_of_motion(alpha, gravity):
    from granular_column.solvers.laws import force_law

    column = HertzColumn(alpha, 60, 3.0, gravity=gravity)
    w = np.random.default_rng(2).standard_normal(60)  # large: many contacts open
    assert np.any(column.overlap(w) < 0)
    out = np.empty(60)
    force_law(column).acceleration(w, out)
    ref = equations_of_motion(alpha, 3.0, w, gravity)
    assert np.abs(out - ref).max() <= 1e-12 * np.abs(ref).max()


def test_static_state_feels_no_force():
    from granular_column.solvers.laws import force_law

    column = HertzColumn(1.5, 10_000, 1e-4)
    out = np.ones(10_000)
    force_law(column).acceleration(np.zeros(10_000), out)
    assert np.all(out == 0.0)  # exactly: the active window relies on it


def test_energy_tends_to_the_linear_energy():
    rng = np.random.default_rng(3)
    w, v = rng.standard_normal((2, 4, 300))
    linear = Column(1.5, 300).energy(w, v)
    for eps in (1e-2, 1e-4):
        nonlinear = HertzColumn(1.5, 300, eps).energy(w, v)
        assert nonlinear.shape == (4,)
        assert np.abs(nonlinear / linear - 1).max() <= 2 * eps


@pytest.mark.parametrize("alpha", [1.5, 2.0])
@pytest.mark.parametrize("gravity", [True, False])
@pytest.mark.parametrize("eps", [1e-6, 1e-2, 1e3])
def test_driver_energy_kernel_matches_the_model(alpha, gravity, eps):
    """The numba energy the driver checks (a closed form at alpha = 3/2) against the model's
    numpy series/direct formula, with and without open contacts."""
    from granular_column.solvers.laws import force_law

    column = HertzColumn(alpha, 300, eps, gravity=gravity)
    w, v = np.random.default_rng(4).standard_normal((2, 300))
    w[200:] = 0.0  # at rest below
    expected = float(column.energy(w, v))
    assert force_law(column).energy(w, v) == pytest.approx(expected, rel=1e-13)


def test_bregman_series_matches_direct_formula():
    s = np.array([1.0, 3.0, 7.0, 0.0])
    x = np.array([0.04, -0.1, 2.0, 0.5])
    direct = (np.maximum(s + x, 0) ** 2.5 - s**2.5) / 2.5 - s**1.5 * x
    assert np.allclose(bregman(x, s, 1.5), direct, rtol=1e-12, atol=0)
    small = 1e-6  # direct formula loses ~10 digits here; the series must not
    assert bregman(small, 1.0, 1.5) == pytest.approx(0.5 * 1.5 * small**2, rel=1e-5)


@pytest.mark.parametrize("eps", [1e-2, 1e2])
def test_energy_is_conserved_by_a_tight_integration(eps):
    """The energy formula is that of the force: a tight adaptive run conserves it."""
    column = HertzColumn(1.5, 150, eps)
    result = simulate(column, np.arange(10.0, 201.0, 10.0), "dop853", rtol=1e-12, atol=1e-14)
    energy = column.energy(result.w, result.v)
    assert np.abs(energy / 0.5 - 1).max() <= 1e-8
    if eps > 1:
        assert np.any(column.overlap(result.w) < 0)  # contacts opened


# --- the linear limit ---------------------------------------------------------------------
def test_small_epsilon_gives_the_linear_column_to_first_order():
    n = 400
    times = np.arange(5.0, 61.0, 5.0)
    linear = simulate(Column(1.5, n), times, "chebyshev", tol=1e-14)
    epsilons = np.array([1e-4, 1e-3, 1e-2])
    errors = []
    for eps in epsilons:
        result = simulate(HertzColumn(1.5, n, eps), times, "rkn4", dt=0.02)
        errors.append(np.linalg.norm(result.w - linear.w) / np.linalg.norm(linear.w))
    slope = np.polyfit(np.log(epsilons), np.log(errors), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.1)


# --- energy --------------------------------------------------------------------------------
ENERGY_BOUND = {"verlet": 0.05, "rkn4": 0.01}  # at half the stable step


def energy_deviation(method, eps):
    """|E/E_0 - 1| about every 10 time units up to t = 4000 (about 40 wall reflections), N = 100,
    at the grid points of the steps: what the method conserves (between them the dense output,
    solvers.dense, is as accurate as the points but not symplectic: its energy deviates up to
    2x more at eps = 100, where contacts open)."""
    column = HertzColumn(1.5, 100, eps)
    dt = 0.5 * stable_dt(column, method)
    times = np.round(np.arange(10.0, 4001.0, 10.0) / dt) * dt
    result = simulate(column, times, method, dt=dt)
    if eps > 1:
        assert np.any(column.overlap(result.w) < 0)  # contacts open
    return np.abs(column.energy(result.w, result.v) / 0.5 - 1)


@pytest.mark.parametrize("method", ["verlet", "rkn4"])
@pytest.mark.parametrize("eps", [1e-2, 1e2])
def test_symplectic_steppers_keep_the_energy_bounded(method, eps):
    """The error of the second half is at most 1.5 times that of the first (measured 1.0 ..
    1.1: no drift), and small. At eps = 100 contacts open and close; the force is not
    smooth there, so the error jumps at those events instead of oscillating about a modified
    energy, but it does not drift."""
    deviation = energy_deviation(method, eps)
    assert deviation[200:].max() <= 1.5 * deviation[:200].max()
    assert deviation.max() <= ENERGY_BOUND[method]


@pytest.mark.parametrize("eps", [1e-2, 1e2])
def test_rk4_energy_drifts_the_check_can_fail(eps):
    """A negative control: rk4 (not symplectic) loses energy steadily: the largest error of
    each tenth of the run grows, and it leaves the symplectic methods' bounds."""
    deviation = energy_deviation("rk4", eps)
    tenths = deviation.reshape(10, -1).max(axis=1)
    assert np.all(np.diff(tenths) > 0)
    assert deviation.max() > ENERGY_BOUND["verlet"]


# --- orders --------------------------------------------------------------------------------
SMOOTH_ORDERS = {"verlet": 2, "rkn4": 4, "rk4": 4, "gear5-3/16": 5, "gear5-3/20": 6}


def measured_order(column, method, options, fractions, times=(10.0, 20.0, 30.0, 40.0)):
    times = np.array(times)
    reference = simulate(column, times, "dop853", rtol=1e-13, atol=1e-15)
    h0 = stable_dt(column, method, **options)
    dts = h0 * np.asarray(fractions)
    errors = [rel_error(simulate(column, times, method, dt=dt, **options).w, reference.w) for dt in dts]
    return np.polyfit(np.log(dts), np.log(errors), 1)[0], errors


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_order_with_closed_contacts(method, options):
    """eps = 0.01: the force stays smooth and every stepper has its full order."""
    name = ids([(method, options)])[0]
    fractions = [1, 1 / 2, 1 / 4] if method == "gear5" else [1 / 4, 1 / 8, 1 / 16]
    order, errors = measured_order(HertzColumn(1.5, 200, 1e-2), method, options, fractions)
    assert min(errors) > 1e-11  # above the reference's accuracy
    assert order == pytest.approx(SMOOTH_ORDERS[name], abs=0.3)


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_order_with_opening_contacts(method, options):
    """eps = 100: contacts open and close, where the force is only C^(1/2). The error then
    depends erratically on where the steps fall against those events, so the order is fitted
    over nine steps spaced by sqrt(2). Every method converges; verlet keeps its order 2, the
    high-order ones drop to 2.0 .. 3.4 (measured: rkn4 2.0, rk4 3.2, gear5 2.3 with either
    corrector; about alpha + 1 = 2.5, the local error of a step across an opening contact)."""
    column = HertzColumn(1.5, 200, 1e2)
    order, _ = measured_order(column, method, options, 2.0 ** (-np.arange(4, 13) / 2))
    name = ids([(method, options)])[0]
    if method == "verlet":
        assert order == pytest.approx(2.0, abs=0.15)
    else:
        assert 1.7 <= order <= 3.6
        assert order < SMOOTH_ORDERS[name] - 0.5  # the order is lost


# --- without gravity: Nesterenko's solitary wave ------------------------------------------
def solitary_wave(alpha, eps, n=150, spacing=0.05):
    """Speed (grains per time unit, between grains 50 and 120), peak grain velocity (overlap
    units per time unit) and width (contacts above 1e-3 of the peak overlap, median over
    snapshots) of the wave that a kick eps launches into an uncompressed chain."""
    column = HertzColumn(alpha, n, eps, gravity=False)
    speed_guess = (eps * 0.68) ** ((alpha - 1) / (alpha + 1))
    times = np.arange(spacing, 250.0 / speed_guess, spacing)
    result = simulate(column, times, "rkn4", dt=min(0.25 * stable_dt(column, "rkn4"), spacing))
    u = eps * result.v

    def peak(grain):
        i = int(np.argmax(u[:, grain]))
        assert 0 < i < len(times) - 1, "the peak passed the grain outside the run"
        y0, y1, y2 = u[i - 1 : i + 2, grain]
        return times[i] + 0.5 * spacing * (y0 - y2) / (y0 - 2 * y1 + y2), y1

    (t_a, v_a), (t_b, v_b) = peak(50), peak(120)
    snapshots = (times > t_a) & (times < t_b)
    x = column.overlap(result.w[snapshots])
    widths = np.sum(x > 1e-3 * x.max(axis=1, keepdims=True), axis=1)
    return 70.0 / (t_b - t_a), 0.5 * (v_a + v_b), float(np.median(widths)), abs(v_b / v_a - 1)


@pytest.mark.parametrize("alpha", [1.5, 2.0])
def test_kicked_chain_without_gravity_forms_nesterenkos_solitary_wave(alpha):
    """Speed ~ v_max^((alpha-1)/(alpha+1)): 1/5 at alpha = 3/2, 1/3 at alpha = 2.

    The chain without precompression has no length or speed scale, so the exponent holds up
    to the measurement: peak times from a parabola through samples 0.05 apart move the fit
    by < 1e-3; the tolerance 0.01 leaves room for that and for the wave's slow settling
    (its amplitude changes by < 1 % between the two grains). Width: Nesterenko's long-wave
    solution for alpha = 3/2 spans pi sqrt(10) / 2 = 5.0 grains.
    """
    waves = [solitary_wave(alpha, eps) for eps in (0.1, 1.0, 10.0)]
    speeds, peaks, widths, settling = map(np.array, zip(*waves, strict=True))
    exponent = np.polyfit(np.log(peaks), np.log(speeds), 1)[0]
    assert exponent == pytest.approx((alpha - 1) / (alpha + 1), abs=0.01)
    assert np.all(settling < 0.01)
    if alpha == 1.5:
        assert np.all((widths >= 4) & (widths <= 6))


# --- the step bound, the window, reproducibility ----------------------------------------
def test_overlap_stays_below_its_energy_bound():
    column = HertzColumn(1.5, 300, 1e3)
    result = simulate(column, np.arange(1.0, 301.0, 1.0), "rkn4", dt=0.5 * stable_dt(column, "rkn4"))
    bound = column.max_overlap(0.5 * 1.05)
    assert np.all(column.overlap(result.w) <= bound)
    # the kick's top contact: d_max(1) = (alpha (alpha+1) eps^2 E)^(1/(alpha+1)) when s_1 << d
    assert bound[0] == pytest.approx((1.5 * 2.5 * 1e6 * 0.525) ** (1 / 2.5), rel=0.05)
    assert stable_dt(column, "verlet") < stable_dt(HertzColumn(1.5, 300, 1e-2), "verlet")


@pytest.mark.parametrize(("alpha", "gravity"), [(1.5, True), (2.0, True), (3.0, True), (1.5, False)])
@pytest.mark.parametrize("eps", [1e-3, 1.0, 1e3, 1e5])
def test_max_overlap_is_the_root_of_the_energy_bound(alpha, gravity, eps):
    """Against brentq on B(d, s) = alpha eps^2 E, contact by contact; the frequency bound,
    computed at the deepest contact alone, is the largest of them."""
    column = HertzColumn(alpha, 50, eps, gravity=gravity)
    energy = 0.525
    bound = column.max_overlap(energy)
    target = alpha * eps**2 * energy
    for s, d in zip(column.static_overlap, bound, strict=True):
        root = brentq(
            lambda x, s=s: bregman(x, s, alpha) - target, 0.0, 1e3 + 10 * target, xtol=1e-300, rtol=1e-15
        )
        assert d - s == pytest.approx(root, rel=1e-12)
    assert np.all(np.diff(bound) >= 0)
    assert column.omega_bound(energy) == pytest.approx(2 * np.sqrt(bound.max() ** (alpha - 1)), rel=1e-14)


def _numpy_excursion_bound(s, target, alpha):
    """excursion_bound as numpy arrays compute it (the kernel's reference): Newton on every
    contact at once from the same bounds, until all have converged."""
    p = alpha + 1
    with np.errstate(divide="ignore"):
        x = np.minimum((p * target) ** (1 / p), np.sqrt(2 * target / (alpha * s ** (alpha - 1))))
    for _ in range(100):
        step = (bregman(x, s, alpha) - target) / ((s + x) ** alpha - s**alpha)
        x = x - step
        if np.all(np.abs(step) <= 1e-13 * x):
            return x
    raise AssertionError("no convergence")


@pytest.mark.parametrize("alpha", [1.5, 2.0, 2.5, 3.0])
@pytest.mark.parametrize("eps", [1e-3, 30.0, 1e5])
@pytest.mark.parametrize("energy", [1e-9, 0.525, 3.7])
def test_excursion_kernel_is_numpy_bit_for_bit(alpha, eps, energy):
    """The numba kernel repeats numpy's arithmetic (sqrt for a power 1/2, the same Newton
    steps for every contact), so the windows and steps that read max_overlap are unchanged."""
    s = HertzColumn(alpha, 20_000, eps).static_overlap
    target = alpha * eps**2 * energy
    np.testing.assert_array_equal(excursion_bound(s, target, alpha), _numpy_excursion_bound(s, target, alpha))
    assert np.array_equal(excursion_bound(s[:1], 0.0, alpha), [0.0])


@pytest.mark.parametrize("eps", [1e-2, 1e2])
def test_active_window_matches_the_whole_column(eps):
    column = HertzColumn(1.5, 3000, eps)
    times = np.arange(10.0, 101.0, 10.0)
    windowed = simulate(column, times, "verlet", dt=0.1)
    whole = simulate(column, times, "verlet", dt=0.1, window=False)
    assert windowed.active[0] < 500
    assert rel_error(windowed.w, whole.w) <= 1e-12
    assert rel_error(windowed.v, whole.v) <= 1e-12


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_runs_are_bitwise_reproducible(method, options):
    column = HertzColumn(1.5, 200, 50.0)
    dt = 0.5 * stable_dt(column, method, **options)
    runs = [simulate(column, [5.0, 15.0], method, dt=dt, **options) for _ in range(2)]
    assert np.array_equal(runs[0].w, runs[1].w)
    assert np.array_equal(runs[0].v, runs[1].v)


def test_dop853_and_steppers_agree():
    column = HertzColumn(1.5, 200, 10.0)
    times = np.array([10.0, 30.0])
    ref = simulate(column, times, "dop853", rtol=1e-11, atol=1e-13)
    assert ref.w.shape == (2, 200) and ref.v.shape == (2, 200)
    for method, options in STEPPERS:
        result = simulate(column, times, method, dt=0.01, **options)
        assert rel_error(result.w, ref.w) <= 1e-3


# --- units ---------------------------------------------------------------------------------
def test_units_of_10mm_steel_beads():
    units = bead_units(**STEEL_10MM)
    radius = 0.005
    assert units.stiffness == pytest.approx(200e9 * np.sqrt(2 * radius) / (3 * 0.91))
    assert units.overlap == pytest.approx(31e-9, rel=0.02)
    assert units.time == pytest.approx(46e-6, rel=0.02)
    assert units.velocity == pytest.approx(0.68e-3, rel=0.02)
    assert units.epsilon(1.0) == pytest.approx(1.5e3, rel=0.02)
    assert units.speed(units.epsilon(2.5)) == pytest.approx(2.5)
    # the top contact's stiffness over the mass is 1 / T^2
    top = 1.5 * units.stiffness * units.overlap**0.5
    assert units.time == pytest.approx(np.sqrt(units.mass / top))


# --- bad input -----------------------------------------------------------------------------
@pytest.mark.parametrize("eps", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_epsilon(eps):
    with pytest.raises(ValueError, match="epsilon"):
        HertzColumn(1.5, 100, eps)


def test_bad_alpha_n_gravity():
    with pytest.raises(ValueError, match="alpha=1.0"):
        HertzColumn(1.0, 100, 1.0)
    with pytest.raises(ValueError, match="n_grains=1"):
        HertzColumn(1.5, 1, 1.0)
    with pytest.raises(ValueError, match="gravity"):
        HertzColumn(1.5, 10, 1.0, gravity=1)


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_step_above_the_bound_is_refused(method, options):
    column = HertzColumn(1.5, 100, 1e3)
    dt = 1.01 * stable_dt(column, method, **options)
    with pytest.raises(ValueError, match=f"dt={dt:g}"):
        simulate(column, [1.0], method, dt=dt, **options)
    simulate(column, [1.0], method, dt=0.99 * stable_dt(column, method, **options))


@pytest.mark.parametrize("method", ["chebyshev", "modal"])
def test_exact_methods_refuse_a_hertz_column(method):
    with pytest.raises(ValueError, match="nonlinear HertzColumn"):
        simulate(HertzColumn(1.5, 100, 1.0), [1.0], method)


def test_energy_growth_raises():
    column = HertzColumn(1.5, 100, 1e2)
    with pytest.raises(UnstableIntegrationError, match="energy"):
        dt = 0.9 * stable_dt(column, "verlet")
        simulate(column, np.arange(1.0, 50.0), "verlet", dt=dt, max_energy_growth=1e-9)


def test_bad_bead_input():
    with pytest.raises(ValueError, match="density=-1"):
        bead_units(**{**STEEL_10MM, "density": -1.0})
    with pytest.raises(ValueError, match="poisson_ratio=0.6"):
        bead_units(**{**STEEL_10MM, "poisson_ratio": 0.6})
    with pytest.raises(ValueError, match="speed"):
        bead_units(**STEEL_10MM).epsilon(0.0)


# --- resource estimate ---------------------------------------------------------------------
@pytest.mark.parametrize("eps", [1e-2, 1e3])
@pytest.mark.parametrize("method", ["verlet", "gear5"])
def test_work_model_matches_the_driver(eps, method):
    """The estimate's grain-steps against those a run counted (the model bounds the real
    front from above, so it may only overestimate: measured 1.0 .. 1.42)."""
    from granular_column.cost.hertz import window_grain_steps

    column = HertzColumn(1.5, 3000, eps)
    dt = 0.9 * stable_dt(column, method)
    result = simulate(column, np.arange(10.0, 401.0, 10.0), method, dt=dt)
    estimate = window_grain_steps(column, 400.0, 10.0, 1.0 / dt)
    assert 0.95 * result.work["grain_steps"] <= estimate <= 1.5 * result.work["grain_steps"]


def test_resource_estimate_scales_and_checks_input():
    from granular_column.cost.hertz import run_cost

    small = run_cost(1.5, 10_000, 2400.0, 1.0, "verlet", dt=0.19)
    large = run_cost(1.5, 10_000, 2400.0, 1.0, "gear5", dt=0.03)
    assert 0 < small[0] < large[0]
    # w and v at 241 outputs, twice (the result's copy), and 24 state arrays, of 10^4 doubles
    assert small[1] == large[1] == pytest.approx((4 * 241 + 24) * 10_000 * 8 / 1e6)
    assert run_cost(1.5, 10_000, 2400.0, 1.0, "dop853")[0] > small[0]
    with pytest.raises(ValueError, match="dt=None"):
        run_cost(1.5, 10_000, 2400.0, 1.0, "verlet")
    with pytest.raises(ValueError, match="method='chebyshev'"):
        run_cost(1.5, 10_000, 2400.0, 1.0, "chebyshev", dt=0.1)
    with pytest.raises(ValueError, match="epsilon=0"):
        run_cost(1.5, 10_000, 2400.0, 0, "verlet", dt=0.1)


def test_front_reach_is_the_travel_table_read_both_ways():
    # the lookup (numba, one pass) against numpy's: np.interp into the travel table and back,
    # bit for bit, below grain 1, beyond the last grain, backwards in time, for nan and inf
    column = HertzColumn(1.5, 5000, 100.0)
    rng = np.random.default_rng(7)
    z = np.concatenate([rng.uniform(-5.0, 1.2e4, 4000), [1.0, 2.0, 5000.0, 4999.5, np.inf, -np.inf, 1e12]])
    t = rng.uniform(-800.0, 800.0, z.size)
    for energy in (0.0, 0.5 * 1.05):
        travel, grains = column.travel_table(energy)
        expected = np.interp(np.interp(z, grains, travel) + t, travel, grains)
        assert np.array_equal(column.front_reach(z, t, energy), expected)
        assert np.isnan(column.front_reach(np.array([np.nan, 3.0]), np.array([1.0, np.nan]), energy)).all()
        # broadcast, and a scalar for scalars; the flow composes: reach(reach(z, a), b) = reach(z, a + b)
        assert column.front_reach(np.full((2, 3), 40.0), np.arange(3.0), energy).shape == (2, 3)
        assert np.ndim(column.front_reach(40.0, 3.0, energy)) == 0
        # one query (the windows' path, without arrays) reads as the many do
        assert [column.front_reach(a, b, energy) for a, b in zip(z, t, strict=True)] == list(expected)
        assert np.isnan(column.front_reach(np.nan, 1.0, energy))
        inner = z[(z > 1) & (z < 4000)][:50]
        twice = column.front_reach(column.front_reach(inner, 30.0, energy), 20.0, energy)
        assert twice == pytest.approx(column.front_reach(inner, 50.0, energy), rel=1e-12)
        assert column.front_reach(np.array([40.0]), 3.0, energy).shape == (1,)
        assert column.front_reach(np.empty(0), 3.0, energy).shape == (0,)


@pytest.mark.parametrize("alpha", [1.5, 2.0, 1.3])
def test_sound_speed_ratio_is_the_stiffness_ratio_to_rounding(alpha):
    # the numba pass against its formula in numpy, (d/s)^((alpha-1)/2), within two ulps (at
    # alpha = 3/2 two square roots against numpy's power 1/4; else libm's pow against numpy's),
    # and against the stiffness itself; 0 where a contact opens, NaN where a displacement is
    column = HertzColumn(alpha, 2000, 100.0)
    w = np.random.default_rng(5).normal(0.0, 0.05, 700) * np.linspace(0.0, 1.0, 700)
    w[300] = 40.0  # contact 300 closes hard, 299 opens (x = -eps * 40 beyond its overlap)
    first = 900
    s = column.static_overlap[first : first + 700]
    expected = (np.maximum(s + column.overlap_change(w), 0.0) / s) ** ((alpha - 1) / 2)
    ratio = column.sound_speed_ratio(w, first)
    np.testing.assert_allclose(ratio, expected, rtol=4.5e-16, atol=0)
    stiffness = np.concatenate([np.zeros(first), w, np.zeros(2000 - first - 700)])
    stiffness = column.stiffness(stiffness)[first : first + 700] / s ** (alpha - 1)
    np.testing.assert_allclose(ratio**2, stiffness, rtol=1e-14, atol=0)
    assert ratio[299] == 0.0 and ratio[300] > 1.5 and np.all(ratio[:299] > 0.9)
    w[10] = np.nan
    assert np.isnan(column.sound_speed_ratio(w, first)[9:11]).all()
    with pytest.raises(ValueError, match="first=1500"):  # contacts beyond the last
        column.sound_speed_ratio(w, 1500)


@pytest.mark.parametrize("alpha", [1.5, 2.0])
def test_sound_speed_suffix_is_the_suffix_maximum_of_the_ratios_bit_for_bit(alpha):
    # the moving window's one pass against the ratios and wake_cone's suffix_max, for a count
    # short of the window, the whole window (the last contact rests on the grain below), and
    # none; with an open contact and a NaN, which propagates to every contact above it
    from granular_column.solvers.window.cone_tables import suffix_max

    column = HertzColumn(alpha, 2000, 100.0)
    w = np.random.default_rng(6).normal(0.0, 0.05, 700) * np.linspace(1.0, 0.0, 700)
    w[300] = 40.0
    first = 900
    for count in (0, 1, 450, 699, 700):
        expected = suffix_max(column.sound_speed_ratio(w[: count + 1], first)[:count], count)
        assert np.array_equal(column.sound_speed_suffix(w, first, count), expected)
    assert column.sound_speed_suffix(w, first, 700)[0] > 1.5  # contact 300's speed, from above it
    w[10] = np.nan
    suffix = column.sound_speed_suffix(w, first, 450)
    assert np.isnan(suffix[:11]).all() and not np.isnan(suffix[11:]).any()
    with pytest.raises(ValueError, match="count=701"):
        column.sound_speed_suffix(w, first, 701)
    with pytest.raises(ValueError, match="first=1500"):  # contacts beyond the last
        column.sound_speed_suffix(w, 1500, 600)
