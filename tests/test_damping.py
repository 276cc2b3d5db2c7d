"""The damped Hertz column, HertzColumn(..., damping=tau): contact losses (Kuwabara-Kono).

References independent of the code under test: the force written out in numpy
(HertzColumn.contact_force, from the issue's formula), tight dop853 runs for the orders, the
restitution module (its own ODE in scaled units, solved in sqrt(time)) for the two-bead
collision, and the one-oscillator step matrices written out here for the stability bound.
tau = 0 must be the elastic column bit for bit.
"""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from conftest import STEPPERS, ids
from granular_column import Column, HertzColumn, simulate, stable_dt
from granular_column.errors import ConfigError
from granular_column.models.beads import STEEL_10MM, bead_units, material_units
from granular_column.models.restitution import restitution, scaled_restitution
from granular_column.solvers.base import METHODS
from granular_column.solvers.gear import GEAR_CORRECTORS
from granular_column.solvers.laws import LAWS, force_law, register_law
from granular_column.solvers.laws.base import ForceLaw
from granular_column.solvers.laws.stepping import make_kernels
from granular_column.solvers.steppers import MU_CHECKED

CASES = [*STEPPERS, ("dop853", {"rtol": 1e-10, "atol": 1e-12})]


def options_for(method, options, dt=0.01):
    return options if method == "dop853" else {**options, "dt": dt}


# --- tau = 0 is the elastic column, bit for bit ----------------------------------------------
@dataclass(frozen=True)
class ForcedDamped(HertzColumn):
    """A column that runs the damped law whatever its damping (here 0)."""

    force_laws: ClassVar[dict] = {False: "hertz_damped", True: "hertz_damped"}


@pytest.mark.slow
@pytest.mark.parametrize(("method", "options"), CASES, ids=ids(CASES))
def test_zero_damping_is_the_elastic_column_bitwise(method, options):
    """damping=0 runs the elastic law itself; and the damped law's kernels at tau = 0 (the
    velocity form of make_kernels) do the same arithmetic as the elastic ones: rate = 0 adds
    +-0 inside the clamp, and sqrt(d) d is d sqrt(d)."""
    elastic = HertzColumn(1.5, 200, 50.0)
    assert HertzColumn(1.5, 200, 50.0, damping=0.0).force_law == "hertz"
    assert force_law(ForcedDamped(1.5, 200, 50.0)).name == "hertz_damped"
    opts = options_for(method, options)
    ref = simulate(elastic, [5.0, 15.0], method, **opts)
    assert np.any(elastic.overlap(ref.w) < 0)  # contacts open
    columns = [HertzColumn(1.5, 200, 50.0, damping=0.0)]
    if method != "gear5":  # Gear starts from the law's derivatives (the damped chain rule)
        columns.append(ForcedDamped(1.5, 200, 50.0))
    for column in columns:
        run = simulate(column, [5.0, 15.0], method, **opts)
        assert np.array_equal(run.w, ref.w) and np.array_equal(run.v, ref.v)


@pytest.mark.parametrize("corrector", sorted(GEAR_CORRECTORS))
def test_damped_gear_kernel_at_zero_damping_is_the_elastic_one_bitwise(corrector):
    r = np.random.default_rng(5).standard_normal((6, 100)) * 1e-3
    runs = []
    for column in (HertzColumn(1.5, 100, 5.0), ForcedDamped(1.5, 100, 5.0)):
        state = r.copy()
        force_law(column).gear5(state, 0.01, 50, GEAR_CORRECTORS[corrector])
        runs.append(state)
    assert np.array_equal(*runs)


# --- the force ----------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [1.5, 2.0, 3.0])
@pytest.mark.parametrize("gravity", [True, False])
def test_kernel_force_matches_the_formula(alpha, gravity):
    column = HertzColumn(alpha, 60, 3.0, gravity=gravity, damping=0.3)
    w, v = np.random.default_rng(2).standard_normal((2, 60))  # large: contacts open or clamped
    d = column.overlap(w)
    elastic = np.maximum(d, 0) ** alpha
    assert np.any(d < 0)
    assert np.any((d > 0) & (column.contact_force(w, v) == 0) & (elastic > 0))  # clamped
    out = np.empty(60)
    force_law(column).acceleration(w, out, v)
    ref = column.acceleration(w, v)
    assert np.abs(out - ref).max() <= 1e-12 * np.abs(ref).max()
    with pytest.raises(TypeError, match="pass v"):
        force_law(column).acceleration(w, out)


def test_static_state_feels_no_force():
    column = HertzColumn(2.0, 5000, 1e-4, damping=0.05)
    for law_column in (column, HertzColumn(1.5, 5000, 1e-4, damping=0.05)):
        out = np.ones(5000)
        force_law(law_column).acceleration(np.zeros(5000), out, np.zeros(5000))
        assert np.all(out == 0.0)  # exactly: the active window relies on it


def test_bad_damping():
    for bad in (-0.1, float("nan"), float("inf"), "0.1"):
        with pytest.raises(ConfigError, match="damping"):
            HertzColumn(1.5, 10, 1.0, damping=bad)


@pytest.mark.parametrize("eps", [1e-2, 1e2])
def test_active_window_matches_the_whole_column(eps):
    column = HertzColumn(1.5, 3000, eps, damping=0.05)
    times = np.arange(10.0, 101.0, 10.0)
    windowed = simulate(column, times, "verlet", dt=0.1)
    whole = simulate(column, times, "verlet", dt=0.1, window=False)
    assert windowed.active[0] < 500
    for field in ("w", "v"):
        ref = getattr(whole, field)
        assert np.abs(getattr(windowed, field) - ref).max() <= 1e-12 * np.abs(ref).max()


# --- energy -------------------------------------------------------------------------------
@pytest.mark.parametrize("eps", [1.0, 100.0])
def test_energy_only_decreases_and_the_loss_is_the_dissipation(eps):
    """Sampled every 0.05 of a tight dop853 run, E falls monotonically (to rounding) and by a
    lot; what it loses is the integral of HertzColumn.dissipation (Simpson on the samples;
    at eps = 100 contacts open and clamp, where the dissipation has kinks: looser)."""
    column = HertzColumn(1.5, 60, eps, damping=0.05)
    times = np.arange(0.0, 40.0001, 0.05)
    run = simulate(column, times, "dop853", rtol=1e-12, atol=1e-14)
    energy = column.energy(run.w, run.v)
    assert energy[0] == 0.5
    assert np.all(np.diff(energy) <= 1e-13)
    assert energy[-1] < 0.5 * energy[0]
    from scipy.integrate import simpson

    lost = simpson(column.dissipation(run.w, run.v), x=times)
    assert lost == pytest.approx(energy[0] - energy[-1], rel=1e-6 if eps < 10 else 1e-3)
    if eps > 10:
        assert np.any(column.overlap(run.w) < 0)


def test_a_converged_damped_run_passes_the_energy_check_at_any_allowance():
    """The driver's check (E <= E_0 (1 + max_energy_growth), after every output) stays valid:
    a converged damped run never gains energy, so it passes at a growth allowance of 1e-12."""
    column = HertzColumn(1.5, 100, 100.0, damping=0.02)
    simulate(column, np.arange(1.0, 50.0), "rk4", dt=0.01, max_energy_growth=1e-12)


# --- restitution: two beads ------------------------------------------------------------------
MATERIALS = {
    "steel": {**STEEL_10MM, "restitution": 0.85, "impact_speed": 1.0},
    "glass": {"youngs_modulus": 6.9e10, "poisson_ratio": 0.2, "density": 2500.0, "diameter": 0.01}
    | {"restitution": 0.97, "impact_speed": 1.0},
}


def rebound(column, on_the_wall, method="dop853", **options):
    """Two beads, no gravity: grain 1 at 1 hits grain 2 at rest, both far above the wall
    (the wall's contact stays open); or grain 2 at 1 hits the wall, grain 1 far above.
    Returns the rebound ratio."""
    if on_the_wall:
        w0, v0 = np.array([-10.0, 0.0]), np.array([0.0, 1.0])
    else:
        w0, v0 = np.full(2, -10.0), np.array([1.0, 0.0])
    options = options or {"rtol": 1e-12, "atol": 1e-14}
    v = simulate(column, [3.0], method, w0=w0, v0=v0, window=False, **options).v[-1]
    return -v[1] if on_the_wall else v[1] - v[0]


@pytest.mark.parametrize("material", sorted(MATERIALS))
@pytest.mark.parametrize("on_the_wall", [False, True], ids=["two-beads", "on-the-wall"])
def test_a_collision_dissipates_what_the_restitution_predicts(material, on_the_wall):
    """models.beads gives A for the material's e at its impact speed; the 2-grain column at
    epsilon = V T / Delta_1, tau = A / T rebounds with that e (two beads: m_eff = m / 2) or,
    on the wall (m_eff = m), with restitution's e at m_eff = m. Measured to 5e-14 .. 1e-11."""
    entry = MATERIALS[material]
    units = material_units(entry)
    column = HertzColumn(1.5, 2, units.epsilon(entry["impact_speed"]), gravity=False, damping=units.tau)
    mass = units.mass if on_the_wall else units.mass / 2
    expected = restitution(entry["impact_speed"], units.damping, units.stiffness, mass)
    if not on_the_wall:
        assert expected == pytest.approx(entry["restitution"], abs=1e-12)
    assert rebound(column, on_the_wall) == pytest.approx(expected, abs=1e-10)
    assert abs(rebound(column, on_the_wall, "rk4", dt=1e-4) - expected) <= 1e-7


@pytest.mark.parametrize(("alpha", "eps", "tau"), [(1.5, 10.0, 0.1), (2.0, 10.0, 0.1), (2.0, 1e3, 0.003)])
def test_rebound_at_the_same_damping_number(alpha, eps, tau):
    """In the paper's units: the pair's overlap obeys d'' = -2 f / alpha, d'(0) = eps, so the
    elastic peak d_m^(alpha+1) = alpha (alpha+1) eps^2 / 4 and the damping number gamma =
    tau eps / d_m: e = scaled_restitution(gamma, alpha) (any alpha: the pow kernels too)."""
    column = HertzColumn(alpha, 2, eps, gravity=False, damping=tau)
    peak = (alpha * (alpha + 1) * eps**2 / 4) ** (1 / (alpha + 1))
    expected = scaled_restitution(tau * eps / peak, alpha)
    assert expected < 0.99
    assert rebound(column, False) == pytest.approx(expected, abs=1e-9)


def test_units_of_the_damping():
    """tau = A / T, and the steel of the config: tau = 0.0200 (A = 0.917 us)."""
    units = material_units(MATERIALS["steel"])
    assert units.tau == pytest.approx(units.damping / bead_units(**STEEL_10MM).time)
    assert units.damping == pytest.approx(9.17e-7, rel=1e-3)
    assert units.tau == pytest.approx(0.0200, rel=2e-3)


# --- orders ---------------------------------------------------------------------------------
# Measured on HertzColumn(1.5, 200, 0.01, damping=0.05) (closed contacts): the kicks take the
# velocity at their start, so verlet and rkn4 fall to first order (verlet 1.12, rkn4 0.99);
# rk4 keeps 4 (4.03), gear5 has 5 with both correctors (3/16: 5.03; 3/20: 5.16, was 6).
DAMPED_ORDERS = {"verlet": 1, "rkn4": 1, "rk4": 4, "gear5-3/16": 5, "gear5-3/20": 5}


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_order_on_the_damped_column(method, options):
    column = HertzColumn(1.5, 200, 1e-2, damping=0.05)
    times = np.array([10.0, 20.0, 30.0, 40.0])
    reference = simulate(column, times, "dop853", rtol=1e-13, atol=1e-15)
    fractions = [1, 1 / 2, 1 / 4] if method == "gear5" else [1 / 4, 1 / 8, 1 / 16]
    dts = stable_dt(column, method, **options) * np.array(fractions)
    errors = []
    for dt in dts:
        w = simulate(column, times, method, dt=dt, **options).w
        errors.append(np.abs(w - reference.w).max() / np.abs(reference.w).max())
    assert min(errors) > 1e-11  # above the reference's accuracy (3e-12)
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert order == pytest.approx(DAMPED_ORDERS[ids([(method, options)])[0]], abs=0.3)


# --- the stability bound ----------------------------------------------------------------------
def spring_dashpot(law, i, upper, lower, v_upper, v_lower):
    """g = x + mu x' on every contact: one grain on the wall is x'' = -x - mu x'."""
    return (upper - lower) + law[0] * (v_upper - v_lower)


def unit_scale(law, x):
    return x


DASHPOT_KERNELS = make_kernels("test_dashpot", spring_dashpot, unit_scale, velocity=True)


def kick(k, h, mu):
    """A kick of k h at the velocity at its start, on (x, v)."""
    return np.array([[1.0, 0.0], [-k * h, 1.0 - k * h * mu]])


def drift(d, h):
    return np.array([[1.0, d * h], [0.0, 1.0]])


def expected_map(method, options, h, mu, n_steps):
    """n steps of each method on x'' = -x - mu x', written out here (the kick-drift kernels
    merge a step's closing kick with the next one's opening kick)."""
    cls = METHODS[method]
    if method == "rk4":
        z = h * np.array([[0.0, 1.0], [-1.0, -mu]])
        step = sum(np.linalg.matrix_power(z, k) / np.prod(np.arange(1, k + 1)) for k in range(5))
        return np.linalg.matrix_power(step, n_steps)
    if method == "gear5":
        return np.linalg.matrix_power(cls.step_matrix(h, damping=mu, **options), n_steps)
    kicks, drifts = cls.kicks, cls.drifts
    inner = np.eye(2)  # drift(d0) kick(k1) ... drift(d_last), in time order
    for j, d in enumerate(drifts):
        inner = drift(d, h) @ inner
        if j + 1 < len(drifts):
            inner = kick(kicks[j + 1], h, mu) @ inner
    if n_steps == 0:
        return np.eye(2)
    cycle = kick(kicks[-1] + kicks[0], h, mu) @ inner  # what step_matrix(h, damping) is
    if n_steps is None:
        return cycle
    return kick(kicks[-1], h, mu) @ inner @ np.linalg.matrix_power(cycle, n_steps - 1) @ kick(kicks[0], h, mu)


def run_dashpot(method, options, state, h, mu, n_steps):
    law = (mu,)
    if method == "gear5":
        r = state.reshape(6, 1).copy()
        DASHPOT_KERNELS.gear5(r, law, h, n_steps, GEAR_CORRECTORS[options["corrector"]])
        return r.ravel()
    w, v = state[:1].copy(), state[1:].copy()
    if method == "rk4":
        DASHPOT_KERNELS.rk4(w, v, law, h, n_steps)
    else:
        cls = METHODS[method]
        DASHPOT_KERNELS.kick_drift(w, v, law, h, n_steps, cls.kicks, cls.drifts)
    return np.concatenate([w, v])


@pytest.mark.slow
@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
@pytest.mark.parametrize(("h", "mu"), [(0.1, 0.3), (0.3, 1.0)])
def test_damped_kernels_are_the_written_out_maps(method, options, h, mu):
    """The velocity form of the kernels on one grain is the damped oscillator's map; with a
    gear5 or kick-drift run of n steps it is the cycle that step_matrix(h, damping) describes."""
    for n_steps in (0, 1, 4):
        expected = expected_map(method, options, h, mu, n_steps)
        size = len(expected)
        got = np.column_stack([run_dashpot(method, options, e, h, mu, n_steps) for e in np.eye(size)])
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-13)
    if method in ("verlet", "rkn4"):
        cycle = expected_map(method, options, h, mu, None)
        np.testing.assert_allclose(METHODS[method].step_matrix(h, damping=mu), cycle, rtol=0, atol=1e-14)


@pytest.mark.parametrize("mu", [0.05, 0.2, 0.5, 1.0])
def test_verlet_damped_interval_is_analytic(mu):
    """trace 2 - h^2 - h mu, determinant 1 - h mu: stable for h < sqrt(4 + mu^2) - mu (a root
    leaves through -1 at a finite slope, so STEP_GROWTH moves the bound by ~1e-8)."""
    analytic = np.sqrt(4 + mu * mu) - mu
    assert METHODS["verlet"].stability_interval(damping=mu) == pytest.approx(analytic, rel=1e-6)


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_damped_interval_has_no_dip_below_its_ends(method, options):
    """What damped_interval assumes up to MU_CHECKED: the least h_c over 0 .. mu is at an end."""
    cls = METHODS[method]
    mus = np.linspace(0.0, MU_CHECKED, 11)
    h_c = np.array([cls.stability_interval(damping=mu, **options) for mu in mus])
    running = np.minimum.accumulate(h_c)
    assert np.allclose(running, np.minimum(h_c[0], h_c))
    assert np.allclose([cls.damped_interval(mu, **options) for mu in mus], running)


@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
def test_a_step_above_the_damped_bound_is_refused(method, options):
    column = HertzColumn(1.5, 100, 1e3, damping=0.05)
    bound = stable_dt(column, method, **options)
    solver = METHODS[method](column, **options)
    omega = solver.omega_bound(*column.initial_state())
    assert bound == pytest.approx(solver.damped_interval(omega * 0.05, **options) / omega)
    with pytest.raises(ConfigError, match=rf"dt={1.01 * bound:g}.*damping tau=0\.05"):
        simulate(column, [1.0], method, dt=1.01 * bound, **options)
    simulate(column, [1.0], method, dt=0.99 * bound, **options)


@pytest.mark.slow
@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=ids(STEPPERS))
@pytest.mark.parametrize("tau", [0.02, 0.2])
def test_runs_just_below_the_damped_bound_are_stable(method, options, tau):
    """Contacts open and close (eps = 1000); mu = omega_bound tau is 0.17 and 1.7 (beyond
    MU_CHECKED): the energy check at every output, at a growth allowance of 1e-6, never fires."""
    column = HertzColumn(1.5, 300, 1e3, damping=tau)
    dt = 0.97 * stable_dt(column, method, **options)
    run = simulate(column, np.arange(5.0, 301.0, 5.0), method, dt=dt, max_energy_growth=1e-6, **options)
    assert np.any(column.overlap(run.w) < 0)
    assert np.all(np.diff(column.energy(run.w, run.v)) < 0)


# --- a velocity-dependent law registered by a user runs too ------------------------------------
class DashpotLaw(ForceLaw):
    name = "test_dashpot"
    linear = False
    kernels = DASHPOT_KERNELS

    def __init__(self, column):
        super().__init__(column)
        self.damping = column.mu

    def arguments(self, m):
        return (self.column.mu,)

    def energy(self, w, v):
        x = w.copy()
        x[:-1] -= w[1:]
        return float(np.sum(v**2 + x**2) / 2)

    def derivatives(self, w, v):
        raise NotImplementedError


@dataclass(frozen=True)
class DashpotColumn:
    n_grains: int
    mu: float
    force_law: ClassVar[str] = "test_dashpot"

    def initial_state(self):
        return Column(2.0, self.n_grains).initial_state()  # the paper's kick

    def omega_bound(self, energy):
        return 2.0

    def front_reach(self, z, t, energy):
        return float(self.n_grains)


@pytest.mark.slow
def test_a_registered_velocity_law_runs_and_is_bounded(monkeypatch):
    monkeypatch.setitem(LAWS, DashpotLaw.name, None)
    register_law(DashpotLaw)
    column = DashpotColumn(20, 0.2)
    bound = stable_dt(column, "verlet")
    assert bound == pytest.approx((np.sqrt(4 + 0.4**2) - 0.4) / 2)
    run = simulate(column, np.arange(1.0, 30.0), "rk4", dt=0.01)
    energy = [DashpotLaw(column).energy(w, v) for w, v in zip(run.w, run.v, strict=True)]
    assert np.all(np.diff(energy) < 0)
