"""A force law added from outside the package, as a user would add one: this module alone
defines it and registers it, and the steppers' moving window runs it on the fast path (its
own window energy, no rebuilt column) with no edit anywhere else."""

from typing import ClassVar

import numpy as np
import pytest
from numba import njit

from granular_column import HertzColumn, stable_dt
from granular_column.measure.observers import PeakTrack
from granular_column.models import theory
from granular_column.solvers.laws import LAWS, register_law
from granular_column.solvers.laws.base import ForceLaw
from granular_column.solvers.laws.stepping import make_kernels
from granular_column.solvers.run import observe


def contact(law, i, upper, lower):
    """A Hertz contact at alpha = 3/2: G_i = d^(3/2) - s_i^(3/2), d = [s_i + eps (upper - lower)]_+."""
    s, sp, eps = law
    d = max(s[i] + eps * (upper - lower), 0.0)
    return d * np.sqrt(d) - sp[i]


def scale(law, x):
    return x / (1.5 * law[2])


KERNELS = make_kernels("plugin_hertz", contact, scale, blocked=False)


@njit(cache=True)
def contact_energy(w, v, s, sp, eps):
    """sum v^2/2 + sum_n [(2/5)(d^(5/2) - s^(5/2)) - s^(3/2) x] / (alpha eps^2), d = s + x (x < 0
    beyond an opening contact: d = 0), contact by contact."""
    total = 0.0
    for i in range(w.shape[0]):
        x = eps * (w[i] - (w[i + 1] if i + 1 < w.shape[0] else 0.0))
        d = max(s[i] + x, 0.0)
        total += 0.5 * v[i] * v[i] + (0.4 * (d * d * np.sqrt(d) - s[i] * sp[i]) - sp[i] * x) / (
            1.5 * eps * eps
        )
    return total


class PluginLaw(ForceLaw):
    name = "plugin_hertz"
    linear = False
    energy_warns = False
    kernels = KERNELS
    window_calls: ClassVar[list] = []  # the first grain of every window energy asked for

    def __init__(self, column):
        super().__init__(column)
        self._s = column.static_overlap
        self._sp = self._s * np.sqrt(self._s)

    def arguments(self, m):
        return self._s[:m], self._sp[:m], self.column.epsilon

    def energy(self, w, v):
        m = len(w)
        return contact_energy(w, v, self._s[:m], self._sp[:m], self.column.epsilon)

    def window_energy(self, w, v, lo):
        self.window_calls.append(lo)
        m = len(w)
        return contact_energy(w, v, self._s[lo : lo + m], self._sp[lo : lo + m], self.column.epsilon)


class PluginColumn(HertzColumn):
    force_law = "plugin_hertz"


@pytest.fixture
def plugin_law():
    """The law registered for this test alone (the registry is the package's, shared)."""
    register_law(PluginLaw)
    yield PluginLaw
    del LAWS[PluginLaw.name]


def test_a_law_from_outside_runs_in_the_moving_window_on_its_fast_path(plugin_law):
    n, epsilon = 3000, 1.0
    column, reference = PluginColumn(1.5, n, epsilon), HertzColumn(1.5, n, epsilon)
    times = np.arange(10.0, float(theory.front_arrival_time(1500, 1.5)), 10.0)
    dt = 0.5 * stable_dt(reference, "rkn4")
    PluginLaw.window_calls.clear()
    moving = observe(column, times, [PeakTrack(times)], "rkn4", dt=dt, window="moving")
    track = moving.results[0].to_numpy()
    expected = (
        observe(reference, times, [PeakTrack(times)], "rkn4", dt=dt, window="moving").results[0].to_numpy()
    )
    # the same contacts as the package's Hertz law, in the same arithmetic: the same run
    np.testing.assert_allclose(track, expected, rtol=1e-12, atol=0)
    assert moving.self_check["first_grain_at_end"] > 300  # the window left the top behind...
    assert max(PluginLaw.window_calls) > 300  # ...and its energy came from the law's own pass
