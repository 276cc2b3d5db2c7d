"""Exact anchors: the uniform chain (alpha = 1) and the chain k_n = n (alpha = inf).

Their closed forms are independent of every solver and of the peak analysis: they test the
solvers' fields, and the peak extraction and local exponents end to end against the Airy
decay n^(-1/3) of the uniform chain, whose approach to 1/3 goes as n^(-2/3).
"""

import math
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

from granular_column import Column, simulate
from granular_column.measure.exponents import local_exponents
from granular_column.models import theory
from granular_column.models.exact_chains import (
    laguerre_chain_velocity,
    uniform_chain_peak,
    uniform_chain_velocity,
)
from granular_column.models.peak import peaks


def test_limits_of_the_column():
    assert Column(1.0, 10).gamma == 0.0 and np.all(Column(1.0, 10).springs == 1.0)
    column = Column(float("inf"), 10)
    assert column.gamma == 1.0 and np.array_equal(column.springs, np.arange(1.0, 11.0))
    # omega_max of the uniform chain: below 2, the band edge of the infinite chain
    assert 1.99 < Column(1.0, 200).omega_max < 2.0


def test_wall_and_stability_code_take_the_limits():
    from granular_column import stable_dt
    from granular_column.measure.pulses import reflection_time

    # the front z0 = t (alpha = 1) and (t/2)^2 (alpha = inf) reaches the bottom at N and 2 sqrt(N)
    assert reflection_time(Column(1.0, 400)) == pytest.approx(400.0)
    assert reflection_time(Column(float("inf"), 400)) == pytest.approx(40.0)
    for alpha in (1.0, float("inf")):
        column = Column(alpha, 200)
        assert stable_dt(column, "verlet") == pytest.approx(2.0 / column.omega_max)
    # k_n = n: omega_max^2 is below the Gershgorin bound 4N - 1 and above the largest diagonal
    assert 2 * 200 - 1 < Column(float("inf"), 200).omega_max ** 2 < 4 * 200


def test_theory_takes_the_limits():
    assert theory.beta1(1.0) == 0.0 and theory.beta2(1.0) == pytest.approx(1 / 3)
    assert theory.beta1(np.inf) == 0.25 and theory.beta2(np.inf) == 0.25
    assert theory.front_position(7.0, 1.0) == pytest.approx(7.0)
    assert theory.front_position(6.0, np.inf) == pytest.approx(9.0)
    assert theory.front_arrival_time(9.0, np.inf) == pytest.approx(6.0)
    assert theory.pulse_length(64.0, np.inf) == pytest.approx(8.0)
    # the limit is continuous: a very large finite alpha is close to inf
    assert theory.front_position(6.0, 1e9) == pytest.approx(9.0, rel=1e-6)
    with pytest.raises(ValueError, match="alpha"):
        theory.beta1(0.5)


@pytest.mark.parametrize("method", ["chebyshev", "modal"])
def test_solvers_match_the_uniform_chain(method):
    times = np.array([0.5, 5.0, 60.0, 250.0])
    column = Column(1.0, 400)  # the front (unit speed) stays 150 grains above the bottom
    result = simulate(column, times, method)
    exact = uniform_chain_velocity(np.arange(1, 401)[None, :], times[:, None])
    tol = 1e-11 if method == "chebyshev" else 1e-9
    assert np.abs(result.v - exact).max() < tol
    assert np.abs(exact).max() > 0.1  # the comparison is not between two zeros


def laguerre_series(m, t):
    """v_m(t) as its power series in t, in exact rational arithmetic (t rational):
    cos(sqrt(l) t) = sum_k (-l)^k t^2k / (2k)!, and int e^-l l^k L_n(l) dl = (-1)^n k! C(k, n)."""
    t = Fraction(t)
    n = m - 1
    total = Fraction(0)
    for k in range(n, n + 120):
        total += (-1) ** (k + n) * t ** (2 * k) * math.factorial(k) * math.comb(k, n) / math.factorial(2 * k)
    return float(total)


@pytest.mark.parametrize("m, t", [(1, 0.0), (1, 3.0), (3, 2.5), (8, 4.0), (20, 6.0), (30, 7.0)])
def test_laguerre_quadrature_is_accurate(m, t):
    assert laguerre_chain_velocity(m, t) == pytest.approx(laguerre_series(m, t), abs=1e-12)


def test_laguerre_quadrature_is_orthogonality_at_t0():
    assert [round(laguerre_chain_velocity(m, 0.0), 12) for m in (1, 2, 5)] == [1.0, 0.0, 0.0]


@pytest.mark.parametrize("method", ["chebyshev", "modal"])
def test_solvers_match_the_laguerre_chain(method):
    times = np.array([1.0, 3.0, 6.0, 7.0])  # front (t/2)^2 <= 12.25, far above the bottom
    column = Column(float("inf"), 300)
    result = simulate(column, times, method)
    grains = [1, 2, 5, 10, 20, 30]
    exact = np.array([[laguerre_chain_velocity(m, t) for m in grains] for t in times])
    tol = 1e-11 if method == "chebyshev" else 1e-9
    assert np.abs(result.v[:, np.array(grains) - 1] - exact).max() < tol
    assert np.abs(exact).max() > 0.1


def airy_exponent_gap(depth, phases=(0.0, 0.3, 0.7, 1.1)):
    """1/3 minus the local exponent of the uniform chain's velocity peak between the depths
    ``depth`` and 3 ``depth``, from peaks and local_exponents on the closed
    form. The parabola's grid error oscillates as the peak passes the grains, so the exponent
    is averaged over a few start times (phases of a grain)."""
    exponents = []
    for phase in phases:
        times = np.array([depth + phase, 3 * depth + phase])
        rows = []
        for t in times:
            n, v = uniform_chain_peak(t)
            z, v_max = peaks(v[None, :])
            rows.append({"t": t, "z_v": z[0] + n[0] - 1, "v_max": v_max[0]})
        track = pd.DataFrame(rows)
        local = local_exponents(track, "v", times[1] - times[0])
        exponents.append(local["exponent"].iloc[0])
    return 1 / 3 - float(np.mean(exponents))


def test_uniform_chain_peak_decays_as_airy():
    """The local exponent tends to 1/3 from below, and the gap shrinks as n^(-2/3)."""
    gaps = [airy_exponent_gap(depth) for depth in (1e3, 1e4, 1e5)]
    assert 0 < gaps[2] < gaps[1] < gaps[0] < 0.01
    for near, deep in zip(gaps, gaps[1:], strict=False):
        assert 0.6 * 10 ** (-2 / 3) < deep / near < 1.6 * 10 ** (-2 / 3)
    assert gaps[2] < 5e-4  # about 0.3332 over n = 1e5...3e5


def test_closed_forms_refuse_bad_grains():
    with pytest.raises(ValueError, match="n must be >= 1"):
        uniform_chain_velocity(0, 1.0)
    with pytest.raises(ValueError, match="m must be >= 1"):
        laguerre_chain_velocity(0, 1.0)
    with pytest.raises(ValueError, match="t must be > 0"):
        uniform_chain_peak(0.0)
