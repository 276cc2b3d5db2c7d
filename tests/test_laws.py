"""Force laws as registered plugins (granular_column.solvers.laws).

A law registered here, in the test (an FPU-beta chain: springs with a cubic term), runs with
every method that takes a nonlinear column, against scipy's solve_ivp of the same equations
written out in numpy. The kernels of the built-in laws must keep one numba cache key across
processes (or every job recompiles them) that covers their force's code.
"""

import hashlib
import inspect
import json
import pkgutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest
from numba.core.serialize import dumps
from scipy.integrate import solve_ivp

from granular_column import Column, simulate
from granular_column.errors import ConfigError
from granular_column.pipeline import provenance
from granular_column.solvers import laws
from granular_column.solvers.laws import LAWS, register_law
from granular_column.solvers.laws.base import ForceLaw
from granular_column.solvers.laws.stepping import make_kernels
from granular_column.solvers.steppers import STEPPER_VARIANTS


# --- a law defined here: g(x) = x + beta x^3 on every contact (the last one is the wall) --------
def fpu_contact(law, i, upper, lower):
    x = upper - lower
    return x + law[0] * x * x * x


def unit_scale(law, x):
    return x


FPU_KERNELS = make_kernels("test_fpu", fpu_contact, unit_scale)


def stretch(w):
    """x_i = w_i - w_{i+1}, w_m = 0."""
    x = w.copy()
    x[..., :-1] -= w[..., 1:]
    return x


def difference(f):
    """f_{i-1} - f_i, f_{-1} = 0."""
    out = -f
    out[..., 1:] += f[..., :-1]
    return out


class FPULaw(ForceLaw):
    name = "test_fpu"
    linear = False
    kernels = FPU_KERNELS

    def arguments(self, m):
        return (self.column.beta,)

    def energy(self, w, v):
        x = stretch(w)
        return float(np.sum(v**2 / 2 + x**2 / 2 + self.column.beta * x**4 / 4))

    def derivatives(self, w, v):
        """x'' .. x^(5) by the chain rule on g: g' = 1 + 3 beta x^2, g'' = 6 beta x, g''' = 6 beta."""
        beta = self.column.beta
        x, x1 = stretch(w), stretch(v)
        g1, g2, g3 = 1 + 3 * beta * x**2, 6 * beta * x, 6 * beta
        a = difference(x + beta * x**3)
        a1 = difference(g1 * x1)
        x2 = stretch(a)
        a2 = difference(g2 * x1**2 + g1 * x2)
        x3 = stretch(a1)
        a3 = difference(g3 * x1**3 + 3 * g2 * x1 * x2 + g1 * x3)
        return [w, v, a, a1, a2, a3], 1


@dataclass(frozen=True)
class FPUColumn:
    """The column protocol (laws.ColumnModel) for the FPU law, and nothing more."""

    n_grains: int
    beta: float
    force_law: ClassVar[str] = "test_fpu"

    def initial_state(self):
        return Column(2.0, self.n_grains).initial_state()  # the paper's kick

    def omega_bound(self, energy):
        # x^2 / 2 <= energy on every contact: stiffness 1 + 3 beta x^2 <= 1 + 6 beta energy
        return 2 * np.sqrt(1 + 6 * self.beta * energy)

    def front_reach(self, z, t, energy):
        return float(self.n_grains)  # no bound on the speed used here: the whole column


@pytest.fixture
def fpu(monkeypatch):
    monkeypatch.setitem(LAWS, FPULaw.name, None)  # removed again after the test
    register_law(FPULaw)
    return FPUColumn(24, 2.0)


def reference(column, times, beta):
    """The FPU equations written out in numpy, integrated by solve_ivp (DOP853) to 1e-13."""
    n = column.n_grains
    w0, v0 = column.initial_state()

    def rhs(_t, y):
        x = stretch(y[:n])
        return np.concatenate([y[n:], difference(x + beta * x**3)])

    sol = solve_ivp(rhs, (0, times[-1]), np.concatenate([w0, v0]), "DOP853", times, rtol=1e-13, atol=1e-13)
    return sol.y[:n].T, sol.y[n:].T


# each method's step and the error it must reach with it (measured: about 10x below)
STEPS = {"verlet": (2e-3, 5e-5), "rkn4": (0.02, 4e-9), "rk4": (0.01, 1e-7), "gear5": (0.005, 1e-10)}
CASES = [*STEPPER_VARIANTS, ("dop853", {"rtol": 1e-11, "atol": 1e-13})]
CASE_IDS = [m + "".join(f"-{v}" for v in o.values()) for m, o in CASES]


@pytest.mark.slow
@pytest.mark.parametrize("method, options", CASES, ids=CASE_IDS)
def test_a_registered_law_runs_with_every_method(fpu, method, options):
    times = np.array([2.0, 5.0, 10.0])
    w_ref, v_ref = reference(fpu, times, fpu.beta)
    w_linear, _ = reference(fpu, times, 0.0)
    dt, tol = STEPS.get(method, (None, 2e-10))
    if dt is not None:
        options = {**options, "dt": dt}
    result = simulate(fpu, times, method, **options)
    scale = np.abs(w_ref).max()
    assert np.abs(w_ref - w_linear).max() > 0.1 * scale  # the cubic term matters
    assert np.abs(result.w - w_ref).max() <= tol * scale
    assert np.abs(result.v - v_ref).max() <= tol * np.abs(v_ref).max()


def test_the_exact_methods_refuse_a_nonlinear_law(fpu):
    with pytest.raises(ConfigError, match="'chebyshev'.*FPUColumn"):
        simulate(fpu, [1.0], "chebyshev")


def test_an_unknown_law_is_a_config_error_naming_it():
    @dataclass(frozen=True)
    class Lawless(Column):
        force_law: ClassVar[str] = "no_such_law"

    registered = r"\['hertz', 'hertz_damped', 'hertz_dashpot', 'linear'"
    with pytest.raises(ConfigError, match=r"Lawless has force_law='no_such_law'.*" + registered):
        simulate(Lawless(2.0, 10), [1.0], "verlet")


# --- the built-in laws ---------------------------------------------------------------------
def test_every_law_module_registers_its_law_and_is_imported_statically():
    """A module found at run time would be invisible to the provenance hash (it reads imports).
    Every module but the kernels' (stepping) and the laws' base (base) is a law's."""
    package = Path(laws.__file__).parent
    modules = {f"{laws.__name__}.{m.name}" for m in pkgutil.iter_modules([str(package)])} - {
        f"{laws.__name__}.stepping",
        f"{laws.__name__}.base",
    }
    assert {cls.__module__ for cls in LAWS.values()} == modules
    assert modules <= provenance.imported_modules(package / "__init__.py", laws.__name__)


def cell_digest(kernel):
    """What numba's cache key takes from a closure: its cells, pickled (numba.core.caching)."""
    return hashlib.sha256(dumps(tuple(c.cell_contents for c in kernel.py_func.__closure__))).hexdigest()


DIGESTS_IN_A_FRESH_PROCESS = f"""
import hashlib, json
from numba.core.serialize import dumps
from granular_column.solvers.laws import hertz, hertz_damped, linear
{inspect.getsource(cell_digest)}
sets = {{"linear": linear.KERNELS, "3/2": hertz.THREE_HALVES, "pow": hertz.POW,
         "damped 3/2": hertz_damped.THREE_HALVES, "damped pow": hertz_damped.POW}}
digests = {{f"{{s}}.{{name}}": cell_digest(k) for s, ks in sets.items() for name, k in ks._asdict().items()}}
print(json.dumps(digests))
"""


def fresh_digests():
    run = subprocess.run([sys.executable, "-c", DIGESTS_IN_A_FRESH_PROCESS], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


@pytest.mark.slow
def test_law_kernels_have_one_cache_key_in_every_process():
    """The cells must pickle to the same bytes in every process, else every job recompiles."""
    from granular_column.solvers.laws import linear
    from granular_column.solvers.laws.stepping import Kernels

    first, second = fresh_digests(), fresh_digests()
    assert len(first) == 5 * len(Kernels._fields) and first == second
    assert first["linear.rk4"] == cell_digest(linear.KERNELS.rk4)  # and in this process too


def test_the_cache_key_covers_the_force_code():
    """An edited law must recompile: its contact function is pickled by value, code included."""
    from granular_column.solvers.laws import hertz, linear

    for kernels, contact in ((linear.KERNELS, linear.contact), (hertz.POW, hertz.contact_pow)):
        cells = dumps(tuple(c.cell_contents for c in kernels.force.py_func.__closure__))
        assert contact.__code__.co_code in cells
    doubled = make_kernels("test_doubled", lambda law, i, upper, lower: 2.0 * (upper - lower), unit_scale)
    assert cell_digest(doubled.force) != cell_digest(FPU_KERNELS.force)
