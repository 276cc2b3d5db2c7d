"""HertzColumn against LAMMPS: the same column of steel beads in an independent code.

LAMMPS (pair_style gran/hertz/history, no damping, no friction; granular_column/models/lammps.py has the
mapping kn = K / sqrt(R_eff) and the placement) runs N = 200 beads of 10 mm steel on a frozen
bead under gravity, the top one kicked down at V = epsilon Delta_1 / T. Its state, converted to
the paper's units, is compared grain by grain at three times with HertzColumn:

- the project's verlet at LAMMPS's step (both are velocity Verlet): they differ by rounding only;
- the project's rkn4 against the Richardson extrapolation (4 y(dt/2) - y(dt)) / 3 of two LAMMPS
  runs, a fourth-order-accurate LAMMPS answer;
- a negative control: LAMMPS with a wrong kn must fail the first comparison.

Measured (LAMMPS 29 Sep 2021 - Update 2, Debian 12), max over grains and times of |difference|
in units of V (velocity) and V T (displacement):

| epsilon | verlet at dt = 0.002 T | rkn4 vs Richardson (0.002 T, 0.001 T) |
|---:|---:|---:|
| 100 | 1.0e-8, 3.2e-9 | 2.8e-8, 1.9e-8 |
| 1000 | 7.2e-9, 7.3e-9 | 2.7e-8, 6.2e-7 |

(velocity, displacement). At epsilon = 1000 the top bead leaves the column early on and flies
free; the displacement it collects in flight carries the error made where its contact opened,
a kink of [d]_+^(3/2) that Richardson extrapolation does not remove: the project's own verlet
extrapolated the same way differs from rkn4 by 6.2e-7 there. LAMMPS alone, against rkn4, is
off by 1.9e-5 (epsilon = 100) and 2.0e-4 (1000) in velocity at 0.002 T, by 4.8e-6 and 5.1e-5 at
0.001 T. With kn x 1.01 the same-step comparison fails by 0.076 in velocity at t = 30
(epsilon = 100), with kn x sqrt(2) (a flat wall's stiffness) by 0.60.

Damped contacts (HertzColumn(..., damping=tau), pair_style granular with hertz/material,
damping viscoelastic and limit_damping: the mapping eta_n0 = 2 A E_eff / m_eff is in
granular_column/models/lammps.py). 10 mm steel with e = 0.85 at 1 m/s: A = 9.17e-7 s, tau = A / T = 0.0200.

- Two beads: a head-on collision at 1 m/s, and a bead falling on the frozen bead (the column's
  wall), in LAMMPS and in the project (its verlet at the same step, a 2-grain column without
  gravity): the rebound ratios agree to rounding (measured 1e-12, 4e-12), and with the restitution
  module's e, 0.85 and 0.883326 (m_eff = m on the wall), to LAMMPS's step error (measured
  -8.7e-7 and -3.8e-7 at dt = 1e-4 T).
- The column (N = 200, as above): the project's verlet at LAMMPS's step agrees to rounding
  (measured 4.0e-9 and 4.4e-9 at epsilon = 100, 1.8e-9 and 2.3e-9 at 1000): both evaluate the
  damping at the velocity of the half step, v(t - dt/2), which makes the method first order
  (LAMMPS's errors halve with dt: 2.7e-4, 1.35e-4, 6.8e-5 at dt = 0.002, 0.001, 0.0005 T).
  So the extrapolation of the elastic test, (4 y(dt/2) - y(dt)) / 3, is off (9.0e-5 at
  epsilon = 100); the first-order one of two runs, 2 y(dt/2) - y(dt), meets 1e-5 at epsilon =
  100 (2.3e-6, 2.2e-6 with dt = 0.002, 0.001) but not at 1000 (2.8e-5, 4.3e-5; the free flight
  of the top bead again). Three runs (dt, dt/2, dt/4), (8 y(dt/4) - 6 y(dt/2) + y(dt)) / 3,
  remove the h and h^2 terms: against the project's dop853 at rtol 1e-12 they agree to 2.7e-8,
  3.5e-8 (epsilon = 100) and 4.7e-7, 2.3e-6 (1000). Contacts open at both epsilons, and the
  clamp (limit_damping) acts on the top contacts during unloading. With A doubled in LAMMPS
  the comparison fails by 0.097 V and 0.12 V T (epsilon = 100, t = 30).

Dashpot contacts (DashpotColumn(..., damping=gamma), granular_column.models.dashpot;
pair_style granular with hertz/material, damping velocity and limit_damping: eta_n0 = eta,
granular_column/models/lammps.py). The same steel, e = 0.85 at 1 m/s (eta from
models.dashpot.eta_for_restitution, gamma = alpha eta T / m).

- The collisions (as above, at dt = 1e-4, 5e-5, 2.5e-5 T) and the column at LAMMPS's step
  agree with the project's verlet to rounding.
- LAMMPS is first order with the dashpot too: its collisions, extrapolated over the three
  steps, give the dashpot module's e; the column, extrapolated so, the project's dop853 at
  epsilon = 100. At 1000 the top bead lands again on the column, and the dashpot's force
  jumps from 0 to gamma x' there: the extrapolation misses by more, so that epsilon is
  compared at the same step only.
- With eta doubled in LAMMPS both comparisons fail.

docs/dashpot.md has the numbers.

Without LAMMPS (``lmp``) the tests skip; with CI=true they fail instead.
"""

import os

import numpy as np
import pytest

from granular_column import HertzColumn, simulate
from granular_column.models.beads import STEEL_10MM, bead_units
from granular_column.models.dashpot import DashpotColumn, dashpot_restitution, eta_for_restitution, gamma_for
from granular_column.models.lammps import LammpsColumn, collision, gran_hertz_kn, lammps_binary, pair_force
from granular_column.models.restitution import damping_for_restitution, restitution

pytestmark = pytest.mark.lammps

N_GRAINS = 200
STEEL = bead_units(**STEEL_10MM)
# A of steel beads with e = 0.85 at 1 m/s (the config's steel): tau = A / T = 0.020
IMPACT_SPEED = 1.0
DAMPING = damping_for_restitution(0.85, IMPACT_SPEED, STEEL.stiffness, STEEL.mass / 2)
EPSILONS = [100.0, 1000.0]
# epsilon = 100: the front reaches the bottom by t = 90; epsilon = 1000: the pulse has
# come back from the bottom and the top bead has left the column
TIMES = np.array([30.0, 60.0, 90.0])
DT = 0.002  # LAMMPS's step (units of T); Richardson with DT and DT / 2
RKN4_DT = 0.00125
TOLERANCE = 1e-6  # in units of V (velocity) and V T (displacement)


@pytest.fixture(scope="module")
def lmp():
    binary = lammps_binary()
    if binary is None:
        reason = "no LAMMPS binary (lmp) on PATH; Debian: apt-get install lammps"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{reason}. CI=true: the LAMMPS comparison must run, not skip")
        pytest.skip(reason)
    return binary


@pytest.fixture(scope="module")
def lammps(lmp, tmp_path_factory):
    """(w, v) of LAMMPS in the paper's units at ``times``; each run once per module."""
    runs = {}

    def run(epsilon, dt, stiffness_factor=1.0, times=tuple(TIMES), damping=0.0):
        key = (epsilon, dt, stiffness_factor, times, damping)
        if key not in runs:
            column = LammpsColumn(N_GRAINS, epsilon, stiffness_factor=stiffness_factor, damping=damping)
            w, v, _ = column.run(dt, np.array(times), tmp_path_factory.mktemp("lammps"), lmp)
            runs[key] = w, v
        return runs[key]

    return run


def project(epsilon, method, dt=None, times=TIMES, damping=0.0, **options):
    """HertzColumn from LAMMPS's initial state (the static state rounded to float64);
    ``damping``: A (s), the column's tau is A / T."""
    column = HertzColumn(1.5, N_GRAINS, epsilon, damping=damping / STEEL.time)
    w0 = LammpsColumn(N_GRAINS, epsilon).initial_w()
    if dt is not None:
        options["dt"] = dt
    result = simulate(column, times, method, window=False, w0=w0, **options)
    return result.w, result.v


def differences(a, b):
    """Max |difference| over grains and times of velocity and displacement."""
    (wa, va), (wb, vb) = a, b
    return float(np.abs(va - vb).max()), float(np.abs(wa - wb).max())


def test_two_beads_press_with_the_projects_stiffness(lmp, tmp_path):
    """kn = K / sqrt(R_eff): two beads at rest give F = K delta^(3/2) (delta of the float64
    positions), for delta = 1, 30, 300 Delta_1; at delta = Delta_1 that is the weight m g."""
    units = bead_units(**STEEL_10MM)
    radius = STEEL_10MM["diameter"] / 2
    kn = gran_hertz_kn(units.stiffness, radius)
    lines = [f"pair_style gran/hertz/history {kn!r} 0.0 0.0 0.0 0.0 0", "pair_coeff * *"]
    force, delta = pair_force(lines, radius, units.overlap * np.array([1.0, 30.0, 300.0]), tmp_path, lmp)
    np.testing.assert_allclose(force, units.stiffness * delta**1.5, rtol=1e-13)
    assert force[0] == pytest.approx(units.mass * 9.81, rel=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", EPSILONS)
def test_verlet_matches_lammps_at_the_same_step(lammps, epsilon):
    theirs = lammps(epsilon, DT)
    assert np.abs(theirs[1]).max(axis=1).min() > 0.1  # the pulse is there at every time
    dv, dw = differences(project(epsilon, "verlet", DT), theirs)
    assert dv <= TOLERANCE, f"velocity differs by {dv:.3g} V"
    assert dw <= TOLERANCE, f"displacement differs by {dw:.3g} V T"


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", EPSILONS)
def test_rkn4_matches_lammps_extrapolated(lammps, epsilon):
    (w1, v1), (w2, v2) = lammps(epsilon, DT), lammps(epsilon, DT / 2)
    richardson = (4 * w2 - w1) / 3, (4 * v2 - v1) / 3
    dv, dw = differences(project(epsilon, "rkn4", RKN4_DT), richardson)
    assert dv <= TOLERANCE, f"velocity differs by {dv:.3g} V"
    assert dw <= TOLERANCE, f"displacement differs by {dw:.3g} V T"
    # ... and LAMMPS alone at DT is far off: the extrapolation is what agrees
    assert differences(project(epsilon, "rkn4", RKN4_DT), (w1, v1))[0] > 10 * TOLERANCE


@pytest.mark.parametrize("stiffness_factor", [1.01, np.sqrt(2)], ids=["K*1.01", "flat-wall-K"])
def test_a_wrong_stiffness_fails(lammps, stiffness_factor):
    """Negative control: kn off by 1 % (or the sqrt(2) of a flat wall's contact), the same
    comparison as test_verlet_matches_lammps_at_the_same_step, at its first time."""
    times = TIMES[:1]
    theirs = lammps(EPSILONS[0], DT, stiffness_factor, tuple(times))
    dv, dw = differences(project(EPSILONS[0], "verlet", DT, times), theirs)
    assert dv > TOLERANCE and dw > TOLERANCE


# --- damped contacts -----------------------------------------------------------------------
COLLISION_DT = 1e-4  # units of T; the collision lasts about 0.7 T


@pytest.mark.parametrize("frozen", [False, True], ids=["two-beads", "on-the-wall-bead"])
def test_a_damped_collision_matches_the_project_and_the_restitution(lmp, tmp_path, frozen):
    """eta_n0 = 2 A E_eff / m_eff with m_eff = m / 2 on both contacts: LAMMPS's rebound equals the
    project's verlet (the same scheme) at the same step to rounding, and the restitution module's
    e (m_eff = m / 2 between beads, m on the project's wall) to LAMMPS's step error."""
    theirs = collision(IMPACT_SPEED, DAMPING, frozen, COLLISION_DT, 3.0, tmp_path, lmp)
    epsilon = STEEL.epsilon(IMPACT_SPEED)
    column = HertzColumn(1.5, 2, epsilon, gravity=False, damping=DAMPING / STEEL.time)
    # far from the wall for two beads (its contact stays open), on the wall for one
    w0, v0 = (np.array([-10.0, 0.0]), np.array([0.0, 1.0])) if frozen else (np.full(2, -10.0), np.eye(2)[0])
    ours = simulate(column, [3.0], "verlet", dt=COLLISION_DT, window=False, w0=w0, v0=v0).v[-1]
    ours = -ours[1] if frozen else ours[1] - ours[0]
    expected = restitution(IMPACT_SPEED, DAMPING, STEEL.stiffness, STEEL.mass if frozen else STEEL.mass / 2)
    assert expected == pytest.approx(0.8833258540718689 if frozen else 0.85, abs=1e-12)
    assert abs(theirs - ours) <= 1e-11
    assert abs(theirs - expected) <= 2e-6


def first_order_extrapolation(lammps, epsilon, damping, times=tuple(TIMES)):
    """(8 y(dt/4) - 6 y(dt/2) + y(dt)) / 3 of three LAMMPS runs: removes the h and h^2 terms of
    its error (first order with damping, see the module docstring)."""
    (w1, v1), (w2, v2), (w3, v3) = (lammps(epsilon, DT / k, 1.0, times, damping) for k in (1, 2, 4))
    return (8 * w3 - 6 * w2 + w1) / 3, (8 * v3 - 6 * v2 + v1) / 3


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", EPSILONS)
def test_damped_verlet_matches_lammps_at_the_same_step(lammps, epsilon):
    theirs = lammps(epsilon, DT, 1.0, tuple(TIMES), DAMPING)
    assert np.abs(theirs[1]).max(axis=1).min() > 0.02  # the (decaying) pulse is there at every time
    dv, dw = differences(project(epsilon, "verlet", DT, damping=DAMPING), theirs)
    assert dv <= TOLERANCE, f"velocity differs by {dv:.3g} V"
    assert dw <= TOLERANCE, f"displacement differs by {dw:.3g} V T"


DAMPED_TOLERANCE = 1e-5  # in units of V and V T
CONVERGED = {"rtol": 1e-12, "atol": 1e-14}  # the project's dop853: 3e-9 from rtol 1e-11


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", EPSILONS)
def test_damped_column_matches_lammps_extrapolated(lammps, epsilon):
    ours = project(epsilon, "dop853", damping=DAMPING, **CONVERGED)
    dv, dw = differences(ours, first_order_extrapolation(lammps, epsilon, DAMPING))
    assert dv <= DAMPED_TOLERANCE, f"velocity differs by {dv:.3g} V"
    assert dw <= DAMPED_TOLERANCE, f"displacement differs by {dw:.3g} V T"
    # LAMMPS alone is far off, and first order: its error halves with its step
    errors = [differences(ours, lammps(epsilon, DT / k, 1.0, tuple(TIMES), DAMPING))[0] for k in (1, 2, 4)]
    assert min(errors) > 5 * DAMPED_TOLERANCE
    assert np.allclose(np.array(errors[:-1]) / errors[1:], 2.0, rtol=0.1)


@pytest.mark.slow
def test_a_wrong_damping_fails(lammps):
    """Negative control: LAMMPS with A doubled, the same comparison at its first time."""
    times = tuple(TIMES[:1])
    ours = project(EPSILONS[0], "dop853", times=TIMES[:1], damping=DAMPING, **CONVERGED)
    dv, dw = differences(ours, first_order_extrapolation(lammps, EPSILONS[0], 2 * DAMPING, times))
    assert dv > 100 * DAMPED_TOLERANCE and dw > 100 * DAMPED_TOLERANCE


# --- dashpot contacts ----------------------------------------------------------------------
# eta of steel beads with e = 0.85 at 1 m/s (kg/s), and gamma = alpha eta T / m
ETA = eta_for_restitution(0.85, IMPACT_SPEED, STEEL.stiffness, STEEL.mass / 2)
GAMMA = gamma_for(ETA, STEEL)
DASHPOT_TOLERANCE = 1e-7  # the extrapolated column, in units of V and V T


@pytest.fixture(scope="module")
def lammps_dashpot(lmp, tmp_path_factory):
    """(w, v) of the dashpot column in LAMMPS, in the paper's units; each run once per module."""
    runs = {}

    def run(epsilon, dt, eta=ETA, times=tuple(TIMES)):
        key = (epsilon, dt, eta, times)
        if key not in runs:
            column = LammpsColumn(N_GRAINS, epsilon, eta=eta)
            w, v, _ = column.run(dt, np.array(times), tmp_path_factory.mktemp("dashpot"), lmp)
            runs[key] = w, v
        return runs[key]

    return run


def dashpot_project(epsilon, method, dt=None, times=TIMES, **options):
    """DashpotColumn (gamma of ETA) from LAMMPS's initial state."""
    column = DashpotColumn(1.5, N_GRAINS, epsilon, damping=GAMMA)
    if dt is not None:
        options["dt"] = dt
    result = simulate(
        column, times, method, window=False, w0=LammpsColumn(N_GRAINS, epsilon).initial_w(), **options
    )
    return result.w, result.v


def extrapolated(runs):
    """(8 y(dt/4) - 6 y(dt/2) + y(dt)) / 3 of three runs at dt, dt/2, dt/4 (first order: the h
    and h^2 terms removed), elementwise over tuples."""
    first, second, third = runs
    return tuple((8 * c - 6 * b + a) / 3 for a, b, c in zip(first, second, third, strict=True))


@pytest.mark.slow
@pytest.mark.parametrize("frozen", [False, True], ids=["two-beads", "on-the-wall-bead"])
def test_a_dashpot_collision_matches_the_project_and_the_restitution(lmp, tmp_path, frozen):
    """A dashpot on both contacts (no mass enters it): LAMMPS's rebound equals the project's
    verlet at the same step to rounding, and, extrapolated over three steps, the dashpot
    module's e (m_eff = m / 2 between beads, m on the project's wall)."""
    epsilon = STEEL.epsilon(IMPACT_SPEED)
    column = DashpotColumn(1.5, 2, epsilon, gravity=False, damping=GAMMA)
    w0, v0 = (np.array([-10.0, 0.0]), np.array([0.0, 1.0])) if frozen else (np.full(2, -10.0), np.eye(2)[0])
    steps = [COLLISION_DT / k for k in (1, 2, 4)]
    theirs = [collision(IMPACT_SPEED, 0.0, frozen, dt, 3.0, tmp_path / str(dt), lmp, eta=ETA) for dt in steps]
    ours = simulate(column, [3.0], "verlet", dt=COLLISION_DT, window=False, w0=w0, v0=v0).v[-1]
    ours = -ours[1] if frozen else ours[1] - ours[0]
    expected = dashpot_restitution(
        IMPACT_SPEED, ETA, STEEL.stiffness, STEEL.mass if frozen else STEEL.mass / 2
    )
    assert expected == pytest.approx(0.8970570376179688 if frozen else 0.85, abs=1e-12)
    assert abs(theirs[0] - ours) <= 1e-11
    assert abs(extrapolated([(e,) for e in theirs])[0] - expected) <= 1e-8
    # ... LAMMPS alone is off by its step error, which halves with the step
    errors = np.abs(np.array(theirs) - expected)
    assert errors.min() > 1e-6 and np.allclose(errors[:-1] / errors[1:], 2.0, rtol=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("epsilon", EPSILONS)
def test_dashpot_verlet_matches_lammps_at_the_same_step(lammps_dashpot, epsilon):
    theirs = lammps_dashpot(epsilon, DT)
    assert np.abs(theirs[1]).max(axis=1).min() > 0.02  # the (decaying) pulse is there at every time
    dv, dw = differences(dashpot_project(epsilon, "verlet", DT), theirs)
    assert dv <= TOLERANCE, f"velocity differs by {dv:.3g} V"
    assert dw <= TOLERANCE, f"displacement differs by {dw:.3g} V T"


@pytest.mark.slow
def test_dashpot_column_matches_lammps_extrapolated(lammps_dashpot):
    """epsilon = 100 (at 1000 see the module docstring): the project's dop853 against three
    LAMMPS runs extrapolated; LAMMPS alone is far off, and first order."""
    epsilon = EPSILONS[0]
    ours = dashpot_project(epsilon, "dop853", **CONVERGED)
    runs = [lammps_dashpot(epsilon, DT / k) for k in (1, 2, 4)]
    dv, dw = differences(ours, extrapolated(runs))
    assert dv <= DASHPOT_TOLERANCE, f"velocity differs by {dv:.3g} V"
    assert dw <= DASHPOT_TOLERANCE, f"displacement differs by {dw:.3g} V T"
    errors = [differences(ours, run)[0] for run in runs]
    assert min(errors) > 100 * DASHPOT_TOLERANCE
    assert np.allclose(np.array(errors[:-1]) / errors[1:], 2.0, rtol=0.1)


@pytest.mark.slow
def test_a_wrong_dashpot_fails(lammps_dashpot):
    """Negative control: LAMMPS with eta doubled, the same-step comparison at its first time,
    and the extrapolated one."""
    times = tuple(TIMES[:1])
    theirs = lammps_dashpot(EPSILONS[0], DT, 2 * ETA, times)
    dv, dw = differences(dashpot_project(EPSILONS[0], "verlet", DT, TIMES[:1]), theirs)
    assert dv > 1e4 * TOLERANCE and dw > 1e4 * TOLERANCE
    ours = dashpot_project(EPSILONS[0], "dop853", times=TIMES[:1], **CONVERGED)
    doubled = extrapolated([lammps_dashpot(EPSILONS[0], DT / k, 2 * ETA, times) for k in (1, 2, 4)])
    dv, dw = differences(ours, doubled)
    assert dv > 1e4 * DASHPOT_TOLERANCE and dw > 1e4 * DASHPOT_TOLERANCE
