"""Dense output of the steppers (solvers.dense): the step grid is the method's own, the outputs
are interpolated between its points, and the interpolation costs no accuracy."""

import numpy as np
import pytest

from granular_column import Column, HertzColumn, simulate, stable_dt
from granular_column.solvers import dense
from granular_column.solvers.steppers import STEPPER_VARIANTS

VARIANTS = [pytest.param(m, o, id=f"{m}{'-' + o['corrector'] if o else ''}") for m, o in STEPPER_VARIANTS]


def grid_and_between(dt, t_end, phase=0.37):
    """Grid points k dt (every 7th) and times a fraction ``phase`` of a step after each."""
    k = np.arange(7, int(t_end / dt) - 1, 7)
    grid, between = k * dt, (k + phase) * dt
    on_grid = np.arange(2 * len(k)) % 2 == 0
    return np.sort(np.concatenate([grid, between])), on_grid


def interpolation_excess(run, exact, on_grid):
    """The largest error of the outputs between grid points over that of those on them (w, v)."""
    ratios = []
    for field in ("w", "v"):
        err = np.abs(getattr(run, field) - getattr(exact, field)).max(axis=1)
        ratios.append(err[~on_grid].max() / err[on_grid].max())
    return max(ratios)


@pytest.mark.parametrize("method, extra", VARIANTS)
def test_the_interpolation_costs_no_accuracy_on_the_linear_column(method, extra):
    """Against chebyshev (exact to roundoff): the outputs between grid points are no worse than
    those on them (their error the method's own)."""
    column = Column(2.0, 300)
    dt = 0.5 * stable_dt(column, method, **extra)
    times, on_grid = grid_and_between(dt, 30.0)
    exact = simulate(column, times, "chebyshev")
    run = simulate(column, times, method, dt=dt, **extra)
    assert interpolation_excess(run, exact, on_grid) < 1.5


@pytest.mark.parametrize("method, extra", VARIANTS)
def test_the_interpolation_costs_no_accuracy_on_the_hertz_column_where_contacts_open(method, extra):
    """Against dop853 at rtol 1e-12, on a Hertz column kicked hard enough that contacts open
    behind the pulse (in the top grains, t < 30): outputs between grid points no worse."""
    column = HertzColumn(1.5, 120, 1000.0)
    dt = 0.25 * stable_dt(column, method, **extra)
    times, on_grid = grid_and_between(dt, 25.0)
    exact = simulate(column, times, "dop853", rtol=1e-12, atol=1e-15, window=False)
    run = simulate(column, times, method, dt=dt, window=False, **extra)
    assert (np.array([column.overlap(w) for w in exact.w]) <= 0).any()  # contacts open
    assert interpolation_excess(run, exact, on_grid) < 1.5


def test_a_linear_interpolant_fails_the_accuracy_test(monkeypatch):
    """The tests above can fail: with straight lines between the grid points (rkn4)."""
    monkeypatch.setattr(dense, "hermite5", dense.linear_interpolant)
    column = Column(2.0, 300)
    dt = 0.5 * stable_dt(column, "rkn4")
    times, on_grid = grid_and_between(dt, 30.0)
    run = simulate(column, times, "rkn4", dt=dt)
    assert interpolation_excess(run, simulate(column, times, "chebyshev"), on_grid) > 100  # measured 4e3
    column = HertzColumn(1.5, 120, 1000.0)
    dt = 0.25 * stable_dt(column, "rkn4")
    times, on_grid = grid_and_between(dt, 25.0)
    run = simulate(column, times, "rkn4", dt=dt, window=False)
    exact = simulate(column, times, "dop853", rtol=1e-12, atol=1e-15, window=False)
    assert interpolation_excess(run, exact, on_grid) > 10  # measured 140


@pytest.mark.parametrize("method, extra", VARIANTS)
def test_the_step_grid_does_not_depend_on_the_outputs(method, extra):
    """The same run (step control on: pulse_steps) output every 1 and every 0.37 takes the same
    steps, and at their common last time gives the same fields: bitwise for rk4 and gear5 (one
    kernel call whatever the outputs), to roundoff for the kick-drift methods (an output splits
    a kernel call: the merged kick of two steps is then two)."""
    column = HertzColumn(1.5, 600, 100.0)
    dt = 0.9 * stable_dt(column, method, **extra)
    t_end = 37.0
    runs = [
        simulate(
            column,
            np.arange(1, t_end / every + 0.5) * every,
            method,
            dt=dt,
            pulse_steps=20,
            window=False,
            **extra,
        )
        for every in (1.0, 0.37)
    ]
    a, b = runs
    assert a.times[-1] == pytest.approx(b.times[-1], abs=1e-12) and a.work["steps"] == b.work["steps"]
    if method in ("rk4", "gear5"):
        assert np.array_equal(a.w[-1], b.w[-1]) and np.array_equal(a.v[-1], b.v[-1])
    else:
        np.testing.assert_allclose(a.w[-1], b.w[-1], rtol=0, atol=1e-13)
        np.testing.assert_allclose(a.v[-1], b.v[-1], rtol=0, atol=1e-13)


def test_control_every_is_checked():
    with pytest.raises(ValueError, match="control_every=0"):
        simulate(Column(2.0, 50), [1.0], "rkn4", dt=0.1, control_every=0)
