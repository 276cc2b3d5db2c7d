"""The linearized column: A, its spectrum, the energy, the long-wave front."""

import dataclasses

import numpy as np
import pytest
from scipy.linalg import eigvalsh

from granular_column import Column


def test_springs_and_gamma():
    column = Column(2.0, 5)
    assert column.gamma == pytest.approx(0.5)
    np.testing.assert_allclose(column.springs, np.sqrt([1, 2, 3, 4, 5]), rtol=1e-15)


@pytest.mark.parametrize("alpha", [1.5, 2.0, 5.0])
def test_tridiagonal_is_the_equations_of_motion(alpha, dense):
    column = Column(alpha, 30)
    diag, off = column.tridiagonal()
    a = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    np.testing.assert_allclose(a, dense(column), rtol=1e-14, atol=0)


def test_leading_block_has_the_wall_below_it(dense):
    diag, off = Column(2.0, 30).tridiagonal(12)
    a = np.diag(diag) + np.diag(off, 1) + np.diag(off, -1)
    np.testing.assert_allclose(a, dense(Column(2.0, 12)), rtol=1e-14, atol=0)


@pytest.mark.parametrize("alpha", [1.5, 2.0, 5.0])
def test_omega_max(alpha, dense):
    column = Column(alpha, 300)
    assert column.omega_max == pytest.approx(np.sqrt(eigvalsh(dense(column))[-1]), rel=1e-12)


@pytest.mark.parametrize("alpha", [1.5, 5.0])
def test_omega_max_scales_as_the_digest_says(alpha):
    column = Column(alpha, 10_000)  # about 2 N^(gamma/2): 9 at alpha = 1.5, 80 at alpha = 5
    assert column.omega_max == pytest.approx(2 * 10_000 ** (column.gamma / 2), rel=0.02)


def test_energy_and_apply(dense):
    column = Column(3.0, 25)
    a = dense(column)
    rng = np.random.default_rng(0)
    w, v = rng.standard_normal((2, 4, 25))  # a leading (time) axis
    np.testing.assert_allclose(column.apply(w), w @ a, rtol=1e-13, atol=1e-13)
    expected = 0.5 * (np.sum(v * v, axis=1) + np.einsum("ti,ij,tj->t", w, a, w))
    np.testing.assert_allclose(column.energy(w, v), expected, rtol=1e-13)
    # on the top m grains: the energy of the leading block (wall below grain m)
    top = dense(Column(3.0, 10))
    assert column.energy(w[0, :10], v[0, :10]) == pytest.approx(
        0.5 * (v[0, :10] @ v[0, :10] + w[0, :10] @ top @ w[0, :10]), rel=1e-13
    )


def test_initial_state_is_the_kick():
    w, v = Column(2.0, 7).initial_state()
    assert np.all(w == 0) and v[0] == 1 and np.all(v[1:] == 0)
    assert Column(2.0, 7).energy(w, v) == 0.5


def test_front_reach_solves_the_long_wave_equation():
    column = Column(2.0, 100)
    z, t, eps = 50.0, 7.0, 1e-6
    assert column.front_reach(z, 0.0) == pytest.approx(z)
    reach = column.front_reach(z, t)
    speed = (column.front_reach(z, t + eps) - column.front_reach(z, t - eps)) / (2 * eps)
    assert speed == pytest.approx(reach ** (column.gamma / 2), rel=1e-6)  # dz/dt = z^(gamma/2)
    assert column.front_reach(column.front_reach(z, 3.0), 4.0) == pytest.approx(reach, rel=1e-12)


def test_column_is_frozen_and_normalised():
    column = Column(2, np.int64(10))
    assert type(column.alpha) is float and type(column.n_grains) is int
    with pytest.raises(dataclasses.FrozenInstanceError):
        column.alpha = 3.0


@pytest.mark.parametrize(
    "alpha, n_grains, name",
    [
        (0.999, 10, "alpha"),
        (0.9, 10, "alpha"),
        (float("-inf"), 10, "alpha"),
        (float("nan"), 10, "alpha"),
        ("2", 10, "alpha"),
        (2.0, 1, "n_grains"),
        (2.0, 3.5, "n_grains"),
        (2.0, float("nan"), "n_grains"),
        (2.0, True, "n_grains"),
    ],
)
def test_bad_columns(alpha, n_grains, name):
    with pytest.raises(ValueError, match=name):
        Column(alpha, n_grains)
