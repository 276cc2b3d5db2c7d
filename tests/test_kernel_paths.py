"""The kick-drift kernels' two loops (laws.stepping.make_kernels): the blocked loop, which a
Hertz law takes above kernels.COMPUTE_BLOCK_ABOVE grains, gives the plain loop's results bit
for bit (their arithmetic is the same, in the same order), and both follow the splitting
written out in numpy on the model's equations of motion (HertzColumn.acceleration: pow and
the unsubtracted static load, so to rounding only)."""

import numpy as np
import pytest

from granular_column import HertzColumn
from granular_column.models.dashpot import DashpotColumn
from granular_column.solvers.laws import force_law, hertz, hertz_damped, hertz_dashpot
from granular_column.solvers.laws.stepping import make_kernels
from granular_column.solvers.steppers import SRKN6B_DRIFTS, SRKN6B_KICKS, VERLET_DRIFTS, VERLET_KICKS

N = 300  # grains: several chunks of CHUNK_SMALL, the last one partial
CHUNK_SMALL = 64
BLOCK_ABOVE = 200  # the dispatching kernels: plain on 150 grains, blocked on 300
LAWS = {
    "hertz": (hertz, lambda n: HertzColumn(1.5, n, 3.0)),
    "hertz_damped": (hertz_damped, lambda n: HertzColumn(1.5, n, 3.0, damping=0.2)),
    "hertz_dashpot": (hertz_dashpot, lambda n: DashpotColumn(1.5, n, 3.0, damping=0.3)),
}
METHODS = {"verlet": (VERLET_KICKS, VERLET_DRIFTS, 40), "rkn4": (SRKN6B_KICKS, SRKN6B_DRIFTS, 7)}
_KERNELS = {}


def kernels(name, variant):
    """The law's kick_drift compiled as ``variant``: plain, blocked (every size) or dispatching."""
    key = (name, variant)
    if key not in _KERNELS:
        module, _ = LAWS[name]
        options = {
            "plain": {"blocked": False},
            "blocked": {"chunk": CHUNK_SMALL},
            "dispatching": {"chunk": CHUNK_SMALL, "block_above": BLOCK_ABOVE},
        }[variant]
        velocity = module is not hertz
        _KERNELS[key] = make_kernels(
            f"test_paths_{name}_{variant}",
            module.contact_three_halves,
            module.scale,
            velocity=velocity,
            **options,
        ).kick_drift
    return _KERNELS[key]


def state(column, n):
    """A large random state: many contacts open, the damped ones clamped."""
    rng = np.random.default_rng(5)
    w, v = 2.0 * rng.standard_normal(n), 0.5 * rng.standard_normal(n)
    assert np.any(column.overlap(w) < 0) and np.any(column.overlap(w) > 0)
    return w, v


def run(kernel, column, n, method):
    kicks, drifts, steps = METHODS[method]
    w, v = state(column, n)
    kernel(w, v, force_law(column).arguments(n), 0.01, steps, kicks, drifts)
    return w, v


def splitting(column, w, v, dt, n_steps, kicks, drifts):
    """The kernels' splitting in numpy: each kick sees the velocities before it, the closing
    kick of a step merged with the opening one of the next."""
    stages = len(drifts)
    for step in range(n_steps):
        for k in range(stages):
            kick = kicks[k] + (kicks[stages] if k == 0 and step > 0 else 0.0)
            v = v + kick * dt * column.acceleration(w, v)
            w = w + drifts[k] * dt * v
    return w, v + kicks[stages] * dt * column.acceleration(w, v)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", LAWS)
def test_the_blocked_loop_gives_the_plain_loops_results_bit_for_bit(name, method):
    column = LAWS[name][1](N)
    plain = run(kernels(name, "plain"), column, N, method)
    for variant in ("blocked", "dispatching"):
        w, v = run(kernels(name, variant), column, N, method)
        assert np.array_equal(w, plain[0]) and np.array_equal(v, plain[1]), variant


@pytest.mark.parametrize("name", LAWS)
def test_the_dispatching_kernel_is_plain_up_to_its_size(name):
    column = LAWS[name][1](150)
    plain = run(kernels(name, "plain"), column, 150, "rkn4")
    w, v = run(kernels(name, "dispatching"), column, 150, "rkn4")
    assert np.array_equal(w, plain[0]) and np.array_equal(v, plain[1])


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", LAWS)
def test_both_loops_follow_the_splitting_in_numpy(name, method):
    column = LAWS[name][1](N)
    kicks, drifts, steps = METHODS[method]
    w_ref, v_ref = splitting(column, *state(column, N), 0.01, steps, kicks, drifts)
    for variant in ("plain", "blocked"):
        w, v = run(kernels(name, variant), column, N, method)
        assert np.abs(w - w_ref).max() <= 1e-12 * np.abs(w_ref).max(), variant
        assert np.abs(v - v_ref).max() <= 1e-12 * np.abs(v_ref).max(), variant
