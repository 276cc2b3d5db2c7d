"""What chebyshev's ``tol`` promises, on the paper's decay task: the run's max over outputs
and grains of |w - w_exact| / max |w_exact| is below tol (issue 8, section 4)."""

import numpy as np
import pytest

from conftest import rel_error
from granular_column import Column, simulate
from granular_column.models import theory
from granular_column.solvers import exact


@pytest.fixture(scope="module", params=[2.0, 5.0])
def task(request):
    """N = 10^4, outputs every 10 until the front reaches 9000; references: chebyshev at
    tol 1e-14 and modal (independent: eigenvectors, accurate to about 1e-10)."""
    alpha = request.param
    column = Column(alpha, 10_000)
    times = np.arange(10.0, float(theory.front_arrival_time(9000, alpha)) + 1e-9, 10.0)
    fine = simulate(column, times, "chebyshev", tol=1e-14).w
    modal = simulate(column, times, "modal").w
    return column, times, fine, modal


@pytest.mark.slow
@pytest.mark.parametrize("tol", [1e-2, 1e-4, 1e-8, 1e-12])
def test_tol_bounds_the_field_error_of_the_run(task, tol):
    column, times, fine, modal = task
    w = simulate(column, times, "chebyshev", tol=tol).w
    assert rel_error(w, fine) <= tol
    if tol >= 1e-8:
        assert rel_error(w, modal) <= tol + 1e-9  # modal is good to ~1e-10 here
    if tol >= 1e-10:  # and the bound is not loose by orders of magnitude
        assert rel_error(w, fine) >= 1e-3 * tol


@pytest.mark.slow
def test_the_reference_agrees_with_the_modal_solution(task):
    _, _, fine, modal = task
    assert rel_error(fine, modal) <= 1e-9


def test_every_run_pays_for_its_own_series(monkeypatch):
    """No cache outlives a run, so a repeated timing includes the Bessel evaluations."""
    calls = []
    original = exact.propagator_coefficients
    monkeypatch.setattr(exact, "propagator_coefficients", lambda *a: calls.append(a) or original(*a))
    column = Column(2.0, 500)
    times = np.arange(10.0, 200.0, 10.0)
    simulate(column, times, "chebyshev")
    first = len(calls)
    simulate(column, times, "chebyshev")
    assert first > 0 and len(calls) == 2 * first
