"""Dense output of the steppers (solvers.dense): the step grid is the method's own, the outputs
are interpolated between its points, and the interpolation costs no accuracy."""

import numpy as np
import pytest

from granular_column import Column, HertzColumn, simulate, stable_dt
from granular_column.solvers import METHODS, dense
from granular_column.solvers.steppers import STEPPER_VARIANTS

VARIANTS = [pytest.param(m, o, id=f"{m}{'-' + o['corrector'] if o else ''}") for m, o in STEPPER_VARIANTS]


# The kick (a delta on the top grain) excites every mode: over the first steps the method's
# error is still tiny and the interpolant's of the top modes shows (up to 2x); judged after it
AFTER_KICK = 2.5
TOLERANCE = 1.25  # the error mid-step over the larger at the step's ends


def step_triples(dt, t_end):
    """Every 7th grid point k dt from AFTER_KICK on, the middle of its step and its end."""
    k = np.arange(int(AFTER_KICK / dt) + 1, int(t_end / dt) - 2, 7)
    return (np.stack([k, k + 0.5, k + 1], axis=1) * dt).ravel()


def interpolation_excess(run, exact):
    """The largest error at the middle of a step over the larger at its two ends (w and v)."""
    ratios = []
    for field in ("w", "v"):
        err = np.abs(getattr(run, field) - getattr(exact, field)).max(axis=1).reshape(-1, 3)
        ratios.append(np.max(err[:, 1] / np.maximum(err[:, 0], err[:, 2])))
    return max(ratios)


def linear_run(method, extra):
    column = Column(2.0, 300)
    dt = 0.5 * stable_dt(column, method, **extra)
    times = step_triples(dt, 30.0)
    return simulate(column, times, method, dt=dt, **extra), simulate(column, times, "chebyshev")


def hertz_run(method, extra):
    """A Hertz column kicked hard enough that contacts open behind the pulse (in the top
    grains, t < 25), against dop853 at rtol 1e-12."""
    column = HertzColumn(1.5, 120, 1000.0)
    dt = 0.25 * stable_dt(column, method, **extra)
    times = step_triples(dt, 25.0)
    exact = simulate(column, times, "dop853", rtol=1e-12, atol=1e-15, window=False)
    assert (np.array([column.overlap(w) for w in exact.w]) <= 0).any()  # contacts open
    return simulate(column, times, method, dt=dt, window=False, **extra), exact


@pytest.mark.parametrize("method, extra", VARIANTS)
@pytest.mark.parametrize("runs", [linear_run, hertz_run], ids=["linear-chebyshev", "hertz-dop853"])
def test_the_interpolation_costs_no_accuracy(runs, method, extra):
    """At the middle of a step the error (w and v, the largest over the grains) is no larger
    than at the step's ends, the method's own there (measured: at most 1.15, rk4 on the Hertz column)."""
    assert interpolation_excess(*runs(method, extra)) < TOLERANCE


@pytest.mark.parametrize(
    "method, worse, excess",
    [
        ("rkn4", dense.linear_interpolant, 100),  # far worse (> 1e3)
        ("rk4", dense.kick_drift_path, TOLERANCE),  # measured 6.5 (linear column), 2.0 (Hertz)
        ("verlet", dense.hermite5, TOLERANCE),  # 1.8, 1.3: Verlet's velocities do not fit the quintic
    ],
)
@pytest.mark.parametrize("runs", [linear_run, hertz_run], ids=["linear-chebyshev", "hertz-dop853"])
def test_a_worse_interpolant_fails_the_accuracy_test(monkeypatch, runs, method, worse, excess):
    """The test above can fail: with a worse interpolant than the method's."""
    monkeypatch.setattr(METHODS[method], "interpolant", staticmethod(worse))
    assert interpolation_excess(*runs(method, {})) > excess


@pytest.mark.parametrize("runs", [linear_run, hertz_run], ids=["linear-chebyshev", "hertz-dop853"])
def test_gear5_with_a_shorter_taylor_polynomial_fails_the_accuracy_test(monkeypatch, runs):
    """gear5's extension is its whole Nordsieck vector: cut to the first three terms (x, x', x''
    scaled), the middle of a step is far worse than its ends."""
    full = dense.nordsieck

    def quadratic(r, dt, back):
        return full(np.concatenate([r[:3], np.zeros_like(r[3:])]), dt, back)

    monkeypatch.setattr(dense, "nordsieck", quadratic)
    assert interpolation_excess(*runs("gear5", {"corrector": "3/16"})) > 10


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


@pytest.mark.parametrize("method", ["rkn4", "rk4", "verlet"])
def test_an_output_inside_the_last_step_is_on_the_grown_window(method):
    """Outputs 0.3 dt apart: most fall inside the step of the one before, taken before the
    window grew (resize leaves the step's ends on their grains, the interpolation pads them:
    test_interpolate_pads_the_ends_of_a_resized_state). The window never shrinks, and every
    output agrees with the run on the whole column."""
    column = HertzColumn(1.5, 400, 10.0)
    dt = 0.5 * stable_dt(column, method)
    times = np.arange(1, 200) * 0.3 * dt
    windowed = simulate(column, times, method, dt=dt)
    full = simulate(column, times, method, dt=dt, window=False)
    assert np.all(np.diff(windowed.active) >= 0) and windowed.active[-1] > windowed.active[0]
    np.testing.assert_allclose(windowed.w, full.w, rtol=0, atol=1e-12)
    np.testing.assert_allclose(windowed.v, full.v, rtol=0, atol=1e-12)


def test_interpolate_pads_the_ends_of_a_resized_state():
    """resize pads the grid alone; an output inside the step before (its ends on the grains it
    had) is interpolated on the padded ends: on every grain of the grid, the same bits as
    padding the ends first."""
    column = HertzColumn(1.5, 50, 10.0)
    solver = METHODS["rkn4"](column, dt=0.1)
    rng = np.random.default_rng(1)
    ends = (*rng.standard_normal((6, 30)), 0.1)
    grid = (np.zeros(38), np.zeros(38))
    state = dense.DenseState(grid, 0.0, 0.1, 1, np.inf, np.inf, 0.05, (ends[0], ends[1]), ends)
    w, v = solver.interpolate(state, 0.03)
    padded_ends = (*(np.concatenate([x, np.zeros(8)]) for x in ends[:6]), 0.1)
    w_ref, v_ref = dense.hermite5(padded_ends, 0.07)
    assert len(w) == 38 and np.array_equal(w, w_ref) and np.array_equal(v, v_ref)


def test_combine_is_numpys_sum_bit_for_bit():
    """combine's one pass is numpy's expression, a's three terms plus b's, bit for bit."""
    rng = np.random.default_rng(2)
    ends = (*rng.standard_normal((6, 1001)), 0.1)
    to_w, to_v = rng.standard_normal(6), rng.standard_normal(6)
    w, v = dense.combine(ends, tuple(to_w), tuple(to_v))
    for got, c in ((w, to_w), (v, to_v)):
        expected = (c[0] * ends[0] + c[1] * ends[1] + c[2] * ends[2]) + (
            c[3] * ends[3] + c[4] * ends[4] + c[5] * ends[5]
        )
        assert np.array_equal(got, expected)
