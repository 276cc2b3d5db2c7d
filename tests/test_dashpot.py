"""The Hertz column with a dashpot on the relative velocity (DashpotColumn, law hertz_dashpot) and
its calibration from a coefficient of restitution (granular_column.models.dashpot).

References independent of the code under test: the conservative HertzColumn run (gamma = 0
must be it bit for bit), the force written out here in SI units, scipy's solve_ivp on the
collision in SI units and plain time (the module solves it scaled, in sqrt(time)), a pure-numpy
damped column by solve_ivp, and finite differences of its acceleration for Gear's start.
"""

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from conftest import STEPPERS
from granular_column import HertzColumn, simulate, stable_dt
from granular_column.errors import ConfigError
from granular_column.models import dashpot
from granular_column.models.beads import STEEL_10MM, bead_units
from granular_column.models.dashpot import DashpotColumn, dashpot_restitution, eta_for_restitution, gamma_for
from granular_column.models.restitution import damping_for_restitution, peak_compression, restitution
from granular_column.solvers.laws import force_law

STEEL = bead_units(**STEEL_10MM)
K, M_EFF = STEEL.stiffness, STEEL.mass / 2
# the config's steel: e = 0.85 at 1 m/s
ETA = eta_for_restitution(0.85, 1.0, K, M_EFF)
GAMMA = gamma_for(ETA, STEEL)


# --- gamma = 0 is the conservative column, bit for bit ---------------------------------------
@dataclass(frozen=True)
class ForcedDashpot(DashpotColumn):
    """A column that runs the dashpot law whatever its damping (here 0)."""

    force_laws: ClassVar[dict] = {False: "hertz_dashpot", True: "hertz_dashpot"}


BITWISE = [("rk4", {}), ("rkn4", {}), ("verlet", {}), ("gear5", {"corrector": "3/16"})]


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", [1.0, 100.0])
@pytest.mark.parametrize(("method", "options"), BITWISE, ids=[m for m, _ in BITWISE])
def test_zero_gamma_is_the_conservative_column_bitwise(method, options, epsilon):
    """The dashpot law's kernels at rate = 0 do the elastic law's arithmetic (rate times the
    velocity difference adds +-0 inside the clamp; an open contact is 0 in both), and its Gear
    start is the elastic chain rule; damping=0 runs the law "hertz" itself."""
    elastic = HertzColumn(1.5, 200, epsilon)
    forced = ForcedDashpot(1.5, 200, epsilon)
    assert force_law(forced).name == "hertz_dashpot" and force_law(forced).damping == 0.0
    twin = replace(DashpotColumn(1.5, 200, epsilon, damping=GAMMA), damping=0.0)
    assert force_law(DashpotColumn(1.5, 200, epsilon, damping=GAMMA)).name == "hertz_dashpot"
    assert twin.force_law == "hertz"
    times = [5.0, 15.0]
    ref = simulate(elastic, times, method, dt=0.01, window=False, **options)
    if epsilon > 10:
        assert np.any(elastic.overlap(ref.w) < 0)  # contacts open
    for column in (forced, twin):
        run = simulate(column, times, method, dt=0.01, window=False, **options)
        assert np.array_equal(run.w, ref.w) and np.array_equal(run.v, ref.v)


# --- the force -------------------------------------------------------------------------------
def test_gamma_is_the_si_dashpot_in_the_papers_units():
    """F = K delta^alpha + eta delta' at delta = Delta_1 d, delta' = (Delta_1 / T) r is m g
    (d^alpha + gamma r) with gamma = alpha eta T / m; m g = K Delta_1^alpha."""
    d, r = np.array([0.3, 1.0, 7.0]), np.array([-2.0, 0.5, 40.0])
    si = K * (STEEL.overlap * d) ** 1.5 + ETA * STEEL.overlap / STEEL.time * r
    np.testing.assert_allclose(si / (STEEL.mass * 9.81), d**1.5 + GAMMA * r, rtol=1e-12)
    assert GAMMA == pytest.approx(1.5 * ETA * STEEL.time / STEEL.mass, rel=1e-15)


def si_acceleration(column, w, v):
    """w'' of the column, written out from the law in units of m g, contact by contact."""
    n, eps, alpha, g = column.n_grains, column.epsilon, column.alpha, column.damping
    s = np.arange(1, n + 1) ** (1 / alpha) if column.gravity else np.zeros(n)
    f = np.zeros(n)
    for i in range(n):
        below_w, below_v = (w[i + 1], v[i + 1]) if i + 1 < n else (0.0, 0.0)
        d = s[i] + eps * (w[i] - below_w)
        if d > 0:
            f[i] = max(d**alpha + g * eps * (v[i] - below_v), 0.0)
    above = np.concatenate([[0.0], f[:-1]])
    return (above - f + (1.0 if column.gravity else 0.0)) / (alpha * eps)


@pytest.mark.parametrize("alpha", [1.5, 2.0])
@pytest.mark.parametrize("gravity", [True, False])
def test_kernel_force_matches_the_formula(alpha, gravity):
    column = DashpotColumn(alpha, 40, 3.0, gravity=gravity, damping=0.4)
    rng = np.random.default_rng(3)
    w, v = rng.standard_normal(40) * 0.4, rng.standard_normal(40) * 10.0
    d, rate = column.overlap(w), column.overlap_change(v)
    assert np.any(d < 0) and np.any((d > 0) & (np.maximum(d, 0) ** alpha + 0.4 * rate < 0))  # open, clamped
    out = np.empty(40)
    force_law(column).acceleration(w, out, v)
    expected = si_acceleration(column, w, v)
    np.testing.assert_allclose(out, expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(column.acceleration(w, v), expected, rtol=1e-12, atol=1e-12)


def test_static_state_feels_no_force():
    column = DashpotColumn(1.5, 100, 2.0, damping=GAMMA)
    out = np.empty(100)
    force_law(column).acceleration(np.zeros(100), out, np.zeros(100))
    assert np.all(out == 0.0)


def test_bad_damping_is_named():
    with pytest.raises(ConfigError, match=r"damping must be .*gamma.*got damping=-0.1"):
        DashpotColumn(1.5, 10, 1.0, damping=-0.1)
    with pytest.raises(ConfigError, match=r"eta must be .*got eta=-1"):
        gamma_for(-1.0, STEEL)


# --- the collision ---------------------------------------------------------------------------
def si_collision(speed, eta, stiffness, reduced_mass, alpha=1.5):
    """e of m_eff delta'' = -[K delta^alpha + eta delta']_+ in SI units and plain time, ended
    where the force returns to 0."""

    def force(y):
        return stiffness * max(y[0], 0.0) ** alpha + eta * y[1]

    def rhs(_, y):
        return [y[1], -max(force(y), 0.0) / reduced_mass]

    def ends(_, y):
        return force(y)

    ends.terminal, ends.direction = True, -1
    length = peak_compression(speed, stiffness, reduced_mass, alpha)
    atol = [1e-15 * length, 1e-15 * speed]
    sol = solve_ivp(rhs, (0, 20 * length / speed), [0.0, speed], "DOP853", rtol=1e-12, atol=atol, events=ends)
    assert sol.t_events[0].size == 1
    return -sol.y_events[0][0][1] / speed


@pytest.mark.parametrize("speed", [1e-3, 0.1, 1.0, 3.0])
def test_restitution_matches_an_independent_si_solve(speed):
    assert dashpot_restitution(speed, ETA, K, M_EFF) == pytest.approx(
        si_collision(speed, ETA, K, M_EFF), abs=1e-10
    )


@pytest.mark.parametrize(("alpha", "eta"), [(2.0, 100.0), (1.5, 200.0), (1.5, 2.0)])
def test_restitution_matches_at_other_exponents_and_dashpots(alpha, eta):
    stiffness = 1e13 if alpha == 2.0 else K  # N/m^2: delta_m ~ 1 um at 1 m/s
    expected = si_collision(1.0, eta, stiffness, M_EFF, alpha)
    assert 0.01 < expected < 0.999
    assert dashpot_restitution(1.0, eta, stiffness, M_EFF, alpha) == pytest.approx(expected, abs=1e-10)


def test_one_minus_e_falls_with_speed_for_the_dashpot_and_rises_for_kuwabara_kono():
    speeds = [1e-3, 1e-2, 0.1, 1.0, 3.0]
    dash = np.array([1 - dashpot_restitution(v, ETA, K, M_EFF) for v in speeds])
    kk_damping = damping_for_restitution(0.85, 1.0, K, M_EFF)
    kk = np.array([1 - restitution(v, kk_damping, K, M_EFF) for v in speeds])
    assert np.all(np.diff(dash) < 0) and np.all(np.diff(kk) > 0)
    assert dash[3] == pytest.approx(0.15, abs=1e-12) and kk[3] == pytest.approx(0.15, abs=1e-12)
    # b ~ eta v^(-1/5): twice the dashpot at 32 times the speed is the same collision
    assert dashpot_restitution(32.0, 2 * ETA, K, M_EFF) == pytest.approx(
        dashpot_restitution(1.0, ETA, K, M_EFF), abs=1e-13
    )


@pytest.mark.parametrize("e", [0.05, 0.5, 0.85, 0.999])
@pytest.mark.parametrize("speed", [1e-2, 1.0])
def test_the_inverse_round_trips(e, speed):
    eta = eta_for_restitution(e, speed, K, M_EFF)
    assert dashpot_restitution(speed, eta, K, M_EFF) == pytest.approx(e, abs=1e-12)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((0.0, 1.0), r"restitution must be .*> 0 and < 1, got restitution=0.0"),
        ((-0.2, 1.0), r"restitution=-0.2"),
        ((1.0, 1.0), r"restitution must be .*< 1, got restitution=1.0"),
        ((1.3, 1.0), r"restitution=1.3"),
        ((0.5, 0.0), r"speed must be .*> 0, got speed=0.0"),
        ((0.5, -1.0), r"speed=-1.0"),
        ((float("nan"), 1.0), r"restitution=nan"),
        ((1e-6, 1.0), r"restitution=1e-06 is not reachable: .*e > 1.2\de-05"),
    ],
)
def test_bad_input_is_refused_naming_key_and_value(args, match):
    with pytest.raises(ConfigError, match=match):
        eta_for_restitution(*args, K, M_EFF)


def test_bad_collision_input_is_refused():
    with pytest.raises(ConfigError, match=r"eta=-3.0"):
        dashpot_restitution(1.0, -3.0, K, M_EFF)
    with pytest.raises(ConfigError, match=r"speed=-1"):
        dashpot_restitution(-1, ETA, K, M_EFF)
    with pytest.raises(ConfigError, match=r"reduced_mass=0"):
        dashpot_restitution(1.0, ETA, K, 0)


def test_a_material_gets_the_gamma_of_its_restitution():
    steel = {**STEEL_10MM, "restitution": 0.85, "impact_speed": 1.0}
    assert dashpot.material_gamma(steel) == pytest.approx(GAMMA, rel=1e-12)


# --- a damped column -------------------------------------------------------------------------
def damped_ivp(n, epsilon, gamma, times):
    """The dashpot column from the law in numpy, by solve_ivp (DOP853): fields (times x grains)."""
    s = np.arange(1, n + 1, dtype=float) ** (1 / 1.5)

    def rhs(_, y):
        w, v = y[:n], y[n:]
        d = s + epsilon * (w - np.append(w[1:], 0.0))
        rate = epsilon * (v - np.append(v[1:], 0.0))
        f = np.where(d > 0, np.maximum(np.maximum(d, 0) ** 1.5 + gamma * rate, 0.0), 0.0)
        return np.concatenate([v, (np.append(0.0, f[:-1]) - f + 1.0) / (1.5 * epsilon)])

    y0 = np.zeros(2 * n)
    y0[n] = 1.0
    sol = solve_ivp(rhs, (0, times[-1]), y0, "DOP853", t_eval=times, rtol=1e-11, atol=1e-13)
    return sol.y[:n].T, sol.y[n:].T, rhs


@pytest.mark.parametrize(("method", "dt", "tolerance"), [("rk4", 0.001, 1e-6), ("dop853", None, 1e-9)])
def test_a_damped_column_matches_an_independent_ode_and_loses_energy(method, dt, tolerance):
    """Contacts open and clamp here (where rk4 loses its order), and the energy falls by what
    the dissipation takes."""
    n, epsilon = 60, 100.0
    times = np.arange(0.05, 20.0, 0.05)
    column = DashpotColumn(1.5, n, epsilon, damping=GAMMA)
    options = {"dt": dt} if dt else {"rtol": 1e-11, "atol": 1e-13}
    run = simulate(column, times, method, window=False, **options)
    w, v, _ = damped_ivp(n, epsilon, GAMMA, times)
    assert np.abs(run.v - v).max() <= tolerance and np.abs(run.w - w).max() <= tolerance
    d, rate = column.overlap(run.w), column.overlap_change(run.v)
    assert np.any(d < 0) and np.any((d > 0) & (np.maximum(d, 0) ** 1.5 + GAMMA * rate < 0))  # open, clamped
    energy = column.energy(run.w, run.v)
    assert np.all(np.diff(energy) < 0) and energy[-1] < 0.5 * energy[0]
    # what it loses is the dissipation, integrated (Simpson, on the outputs)
    loss = column.dissipation(run.w, run.v)
    assert np.all(loss >= 0)
    integrated = (loss[:-2:2] + 4 * loss[1:-1:2] + loss[2::2]).sum() * 0.05 / 3
    assert integrated == pytest.approx(energy[0] - energy[2 * ((len(times) - 1) // 2)], rel=1e-3)


def test_gears_start_is_the_time_derivatives_of_the_acceleration():
    """Law.derivatives against central differences of the acceleration along the numpy ODE's
    solution, forwards and backwards from the kick (every contact closed, none clamped)."""
    n, epsilon, h = 12, 2.0, 1e-3
    column = DashpotColumn(1.5, n, epsilon, damping=0.6)
    w0, v0 = column.initial_state()
    _, _, rhs = damped_ivp(n, epsilon, 0.6, [1.0])
    y0 = np.concatenate([w0, v0])
    points = []
    for k in (-2, -1, 0, 1, 2):
        y = y0 if k == 0 else solve_ivp(rhs, (0, k * h), y0, "DOP853", rtol=1e-13, atol=1e-15).y[:, -1]
        points.append(rhs(0.0, y)[n:])
    am2, am1, a0, ap1, ap2 = points
    fd = [(ap1 - am1) / (2 * h), (ap1 - 2 * a0 + am1) / h**2, (ap2 - 2 * ap1 + 2 * am1 - am2) / (2 * h**3)]
    derivatives, _ = force_law(column).derivatives(w0, v0)
    np.testing.assert_allclose(derivatives[2], a0, rtol=1e-13, atol=1e-13)
    for ours, theirs, tol in zip(derivatives[3:], fd, (1e-6, 1e-5, 1e-3), strict=True):
        np.testing.assert_allclose(ours, theirs, rtol=tol, atol=tol * np.abs(theirs).max())
    assert np.abs(derivatives[5]).max() > 1.0  # the damped chain rule matters at this order


def test_gear5_converges_on_a_damped_column():
    column = DashpotColumn(1.5, 60, 10.0, damping=GAMMA)
    times = [2.0, 6.0]
    ref = simulate(column, times, "dop853", window=False, rtol=1e-12, atol=1e-14)
    errors = [
        np.abs(simulate(column, times, "gear5", dt=dt, window=False).v - ref.v).max() for dt in (0.004, 0.002)
    ]
    assert errors[1] < 1e-6 and errors[0] / errors[1] > 3  # at least second order through the kinks


@pytest.mark.parametrize("gamma", [GAMMA, 10.0], ids=["steel", "gamma-10"])
@pytest.mark.parametrize(("method", "options"), STEPPERS, ids=[f"{m}{o}" for m, o in STEPPERS])
def test_runs_just_below_the_bound_are_stable(method, options, gamma):
    """The law's tau for the steppers' bound is gamma / alpha under gravity (its module
    docstring); runs at 0.97 of the bound stay finite and lose energy."""
    column = DashpotColumn(1.5, 200, 30.0, damping=gamma)
    assert force_law(column).damping == pytest.approx(gamma / 1.5, rel=1e-15)
    dt = 0.97 * stable_dt(column, method, **options)
    run = simulate(column, [300 * dt, 600 * dt], method, dt=dt, window=False, **options)
    energy = column.energy(run.w, run.v)
    assert np.all(np.isfinite(run.w)) and energy[1] < energy[0] < 0.5
