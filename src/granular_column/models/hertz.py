"""The nonlinear column: the Hertz chain under gravity, in the paper's units.

The position of grain n (n = 1..N from the top) is its static position plus V T w_n. The
overlap of contact n (below grain n; contact N is the wall), in units of the static overlap
of the top contact Delta_1 = (m g / K)^(1/alpha), is

    d_n = s_n + x_n,   s_n = n^(1/alpha),   x_n = epsilon (w_n - w_{n+1}),   w_{N+1} = 0,

and no contact lies above grain 1. With epsilon = V T / Delta_1 the equations of motion are

    w_n'' = ( [d_{n-1}]_+^alpha - [d_n]_+^alpha + 1 ) / (alpha epsilon),   [d_0]_+ = 0,

started from w = 0, w_1' = 1. In the static state s_n^alpha = n and the bracket vanishes; to
first order in epsilon it is the paper's Eq. (3) (contact stiffness n^gamma). Contacts open
where d_n < 0 (no force, no tension).

Contact losses (``damping=tau``, Kuwabara and Kono; :mod:`granular_column.models.beads`). The
contact force gains tau times its rate of change, never attractive (tau = A / T):

    f_n = [ [d_n]_+^alpha + tau alpha [d_n]_+^(alpha-1) x_n' ]_+,   x_n' = epsilon (v_n - v_{n+1}),

(v_{N+1} = 0: the wall does not move), and w_n'' = (f_{n-1} - f_n + 1) / (alpha epsilon). The
outer clamp lets a contact part while d_n > 0 still, when the surfaces relax more slowly than
the grains fly apart (:mod:`granular_column.models.restitution`). tau = 0 is the elastic column
(its own force law, bit for bit: the solvers then run the law "hertz", not "hertz_damped").

Energy. With Phi(d) = [d]_+^(alpha+1) / (alpha+1), the conserved energy is

    E = sum_n v_n^2 / 2 + (1 / (alpha epsilon^2)) sum_n B(d_n, s_n),
    B(d, s) = Phi(d) - Phi(s) - s^alpha (d - s) >= 0,

kinetic plus contact potential plus gravity: the linear term s^alpha (d - s) summed over the
contacts is epsilon sum_n w_n, the gravitational energy. B is the Bregman divergence of the
convex Phi, so every term is >= 0 and E = 0 only at rest. With damping E is the same function
of the state, and it can only decrease: dE/dt = -(1 / (alpha epsilon^2)) sum_n (f_n - [d_n]_+^alpha)
x_n' (:meth:`HertzColumn.dissipation`), and each term is >= 0: where the clamp is off,
f_n - d^alpha = tau alpha d^(alpha-1) x_n' has the sign of x_n'; where it is on, f_n = 0 and
x_n' < 0. So the explicit methods' check, E <= E_0 (1 + max_energy_growth), stays valid and
so does the step bound below, which holds for every energy up to that. As epsilon -> 0, B -> alpha
s^(alpha-1) x^2 / 2 and E becomes the linear energy sum v^2/2 + sum n^gamma (w_n - w_{n+1})^2/2.
The kick has E = 1/2.

Without gravity (``gravity=False``: Nesterenko's chain with no precompression) s_n = 0, the
"+ 1" is dropped, B(d, 0) = Phi(d), and epsilon is the kick in the overlap unit: with
u = epsilon w, u'' = ([u_{n-1} - u_n]_+^alpha - [u_n - u_{n+1}]_+^alpha) / alpha, u_1'(0) = epsilon.

Stiffness and the step bound. The force on grain n depends on w through d^alpha / (alpha
epsilon), so contact n has the stiffness d w''/d w = [d_n]_+^(alpha-1), which is n^gamma at
rest and grows with the dynamic overlap. A chain of springs k_n <= k_max has its highest
linear frequency below 2 sqrt(k_max) (Gershgorin). The overlap a contact reaches is bounded
by the energy: B(d_n, s_n) <= alpha epsilon^2 E, since every other term of E is >= 0; its
root d_max(n) > s_n bounds d_n for the whole run. So :meth:`HertzColumn.omega_bound`
returns 2 max_n d_max(n)^((alpha-1)/2), an upper bound on the frequency of every linearised
state the run can reach, and the steppers refuse a dt above their stability interval over
it. Damping adds the damping matrix tau times the same stiffness matrix (linearised, f_n
gains tau d f_n / d t): a mode of frequency omega is the oscillator x'' + tau omega^2 x' +
omega^2 x = 0, whose explicit stability interval shrinks with tau omega (see
:mod:`granular_column.solvers.steppers`). The linearisation about a moving state also has
tau alpha (alpha-1) d^(alpha-2) x' eps, a stiffness that grows like x' / sqrt(d) while a contact
closes (alpha = 3/2): unbounded, but only while d is below about tau x', where the force it
acts through is small (tau alpha sqrt(d) x'); runs at 0.97 of the bound stay stable with
tau up to 0.2 (tests/test_damping.py). For a kick at large epsilon,
d_max(1) = (alpha (alpha+1) epsilon^2 E)^(1/(alpha+1)), so
the top's frequency bound grows as epsilon^((alpha-1)/(alpha+1)) (not epsilon^((alpha-1)/2):
the peak overlap grows as epsilon^(2/(alpha+1)), the energy being fixed). The maximum over n
sits at the bottom contact (its static overlap N^(1/alpha) plus the excursion the energy
allows), so the growth shows only once that excursion dominates: for N = 10^4, alpha = 3/2,
over epsilon = 1e-3 .. 1e3 the stable dt falls by 9 % (``python -m benchmarks.bench_hertz
--tables bounds``).
The bound is rigorous (for energies up to E_0 (1 + max_energy_growth), which the driver checks
at every output) but pessimistic deep down, where the pulse has decayed: it lets the whole
energy sit in any one contact.
"""

from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
from numba import njit
from numba.extending import register_jitable

from granular_column.errors import ConfigError
from granular_column.models.bregman import bregman, excursion_bound
from granular_column.models.column import NUMBER, is_real
from granular_column.models.travel import reach, travel_reach


@dataclass(frozen=True)
class HertzColumn:
    """Nonlinear column of ``n_grains`` grains, force law F = K delta^alpha, kick ``epsilon``
    = V T / Delta_1 (see the module docstring). ``gravity=False``: no static load.
    ``damping``: tau = A / T of the viscoelastic contact losses (0: elastic contacts)."""

    alpha: float
    n_grains: int
    epsilon: float
    gravity: bool = True
    damping: float = 0.0

    force_laws: ClassVar[dict] = {False: "hertz", True: "hertz_damped"}  # keys of solvers.laws.LAWS

    @property
    def force_law(self) -> str:
        """Its force law for the solvers: "hertz", or "hertz_damped" if damping > 0."""
        return self.force_laws[self.damping > 0]

    def __post_init__(self):
        if not (is_real(self.alpha) and np.isfinite(self.alpha) and self.alpha > 1):
            raise ValueError(f"alpha must be a finite number > 1, got alpha={self.alpha!r}")
        if not (is_real(self.n_grains) and float(self.n_grains).is_integer() and self.n_grains >= 2):
            raise ValueError(f"n_grains must be an integer >= 2, got n_grains={self.n_grains!r}")
        if not (is_real(self.epsilon) and np.isfinite(self.epsilon) and self.epsilon > 0):
            raise ValueError(f"epsilon must be a finite number > 0, got epsilon={self.epsilon!r}")
        if not isinstance(self.gravity, (bool, np.bool_)):
            raise ValueError(f"gravity must be True or False, got gravity={self.gravity!r}")
        if not (is_real(self.damping) and np.isfinite(self.damping) and self.damping >= 0):
            raise ConfigError(
                f"damping must be a finite number >= 0 (tau = A / T), got damping={self.damping!r}"
            )
        object.__setattr__(self, "alpha", float(self.alpha))
        object.__setattr__(self, "n_grains", int(self.n_grains))
        object.__setattr__(self, "epsilon", float(self.epsilon))
        object.__setattr__(self, "gravity", bool(self.gravity))
        object.__setattr__(self, "damping", float(self.damping))

    @property
    def gamma(self) -> float:
        return (self.alpha - 1) / self.alpha

    @property
    def three_halves(self) -> bool:
        """alpha = 3/2 exactly: the kernels evaluate d^alpha as d sqrt(d)."""
        return self.alpha == 1.5

    @cached_property
    def static_overlap(self) -> np.ndarray:
        """s_n = n^(1/alpha), n = 1..N (zeros without gravity); the last is the wall's contact."""
        if not self.gravity:
            return np.zeros(self.n_grains)
        return np.arange(1, self.n_grains + 1, dtype=float) ** (1 / self.alpha)

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The kick: every grain at rest in its static place, except w_1' = 1."""
        w = np.zeros(self.n_grains)
        v = np.zeros(self.n_grains)
        v[0] = 1.0
        return w, v

    def overlap_change(self, w: np.ndarray) -> np.ndarray:
        """x_n = epsilon (w_n - w_{n+1}), wall below the last grain of ``w``."""
        w = np.asarray(w, dtype=float)
        x = w.copy()
        x[..., :-1] -= w[..., 1:]
        return self.epsilon * x

    def overlap(self, w: np.ndarray) -> np.ndarray:
        """d_n in units of Delta_1 (negative: the contact is open)."""
        return self.static_overlap[: np.shape(w)[-1]] + self.overlap_change(w)

    def contact_force(self, w: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """f_n in units of m g, straight from the module docstring (``v``: needed with damping;
        leading axes allowed)."""
        d = np.maximum(self.overlap(w), 0.0)
        if not self.damping:
            return d**self.alpha
        rate = self.overlap_change(v)
        return np.maximum(d**self.alpha + self.damping * self.alpha * d ** (self.alpha - 1) * rate, 0.0)

    def acceleration(self, w: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """w'' of the equations of motion, straight from the module docstring (a reference
        for the kernels, which subtract the static load first; leading axes allowed)."""
        f = self.contact_force(w, v)
        above = np.zeros_like(f)
        above[..., 1:] = f[..., :-1]
        return (above - f + (1.0 if self.gravity else 0.0)) / (self.alpha * self.epsilon)

    def dissipation(self, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """-dE/dt >= 0 (module docstring): the power the contact losses take; 0 without damping."""
        elastic = np.maximum(self.overlap(w), 0.0) ** self.alpha
        loss = (self.contact_force(w, v) - elastic) * self.overlap_change(v)
        return np.sum(loss, axis=-1) / (self.alpha * self.epsilon**2)

    def potential(self, w: np.ndarray) -> np.ndarray:
        """Contact potential plus gravity, (1/(alpha eps^2)) sum_n B(d_n, s_n); leading axes allowed."""
        x = self.overlap_change(w)
        s = self.static_overlap[: x.shape[-1]]
        return np.sum(bregman(x, s, self.alpha), axis=-1) / (self.alpha * self.epsilon**2)

    def energy(self, w: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The energy (module docstring: conserved, or decreasing with damping); ``w`` and ``v``
        may carry leading axes."""
        v = np.asarray(v, dtype=float)
        return 0.5 * np.sum(v**2, axis=-1) + self.potential(w)

    def stiffness(self, w: np.ndarray) -> np.ndarray:
        """Contact stiffness d w''/d w = [d_n]_+^(alpha - 1) in the state ``w``."""
        return np.maximum(self.overlap(w), 0.0) ** (self.alpha - 1)

    def sound_speed_ratio(self, w: np.ndarray, first: int = 0) -> np.ndarray:
        """sqrt of :meth:`stiffness` over its static value for the contacts first ..
        first + len(w) - 1, ``w`` (1-D) the displacements of those grains (the grain below at
        rest): the ratio of each contact's sound speed to its value at rest (0 where it is
        open). In numba (a moving window asks at every output): at alpha = 3/2 the power 1/4
        is two square roots (IEEE: the same bits on every CPU), else libm's pow."""
        w = np.asarray(w, dtype=float)
        s = self.static_overlap[first : first + w.shape[-1]]
        if w.ndim != 1 or first < 0 or len(s) != len(w):
            raise ValueError(
                f"sound_speed_ratio needs the displacements of contacts first .. first + len(w) - 1 "
                f"of the {self.n_grains} (1-D), got shape {w.shape} from first={first}"
            )
        return _speed_ratio(w, s, self.epsilon, (self.alpha - 1) / 2, self.three_halves)

    def sound_speed_suffix(self, w: np.ndarray, first: int, count: int) -> np.ndarray:
        """For each of the contacts first .. first + count - 1, the largest of 1 and the
        :meth:`sound_speed_ratio` of every contact from it to the last of them (a suffix
        maximum; [1.0] for count 0), ``w`` (1-D, at least ``count`` grains) the displacements
        of grains first, first + 1, ... (the grain below at rest): the bound a moving window
        puts on a front's speed through the wake (``solvers.window.wake_cone.Wake``). One numba pass:
        bit for bit the suffix maximum of :meth:`sound_speed_ratio`."""
        s = self.static_overlap[first : first + count]
        if w.ndim != 1 or first < 0 or not 0 <= count <= len(w) or len(s) != count:
            raise ValueError(
                f"sound_speed_suffix needs count <= len(w) contacts from first on, within the "
                f"{self.n_grains}, got shape {w.shape}, first={first}, count={count}"
            )
        return _speed_suffix(w, s, self.epsilon, (self.alpha - 1) / 2, self.three_halves, count)

    def max_overlap(self, energy: float) -> np.ndarray:
        """d_max(n): the largest overlap contact n can reach with this energy, the root
        d > s_n of B(d, s_n) = alpha epsilon^2 energy (:func:`.bregman.excursion_bound`)."""
        cache = self.__dict__.setdefault("_overlap_cache", {})
        energy = _checked_energy(energy)
        if energy not in cache:
            s = self.static_overlap
            cache[energy] = s + excursion_bound(s, self.alpha * self.epsilon**2 * energy, self.alpha)
        return cache[energy]

    def omega_bound(self, energy: float = 0.5, depth: int | None = None) -> float:
        """Upper bound 2 sqrt(max_n d_max(n)^(alpha-1)) on the linearised frequencies of every
        state of this energy (module docstring); the kick has energy 1/2. d_max grows with the
        static overlap s (at fixed B, dd/ds = alpha s^(alpha-1) (d - s) / (d^alpha - s^alpha)
        > 0), so the maximum is the root at the largest s alone. ``depth``: the bound of the
        grains 1 .. depth alone (a window ending there, its last contact included), read from
        :meth:`max_overlap` (computed once per energy: a moving window asks at every output)."""
        if depth is not None:
            top = self.max_overlap(energy)[int(depth) - 1]
        else:
            s = self.static_overlap[-1:]  # s_n never decreases with n
            top = (
                s + excursion_bound(s, self.alpha * self.epsilon**2 * _checked_energy(energy), self.alpha)
            )[0]
        return float(2.0 * np.sqrt(top ** (self.alpha - 1)))

    @cached_property
    def omega_max(self) -> float:
        """The nonlinear analogue of Column.omega_max: :meth:`omega_bound` for the kick."""
        return self.omega_bound(0.5)

    def front_reach(self, z, t, energy: float = 0.5):
        """Depth reached after time ``t`` by a wave starting at depth ``z``, travelling at the
        fastest sound speed of each contact, sqrt(d_max(n)^(alpha - 1)) grains per unit time
        (a solitary wave is slower than the sound speed at its peak overlap); beyond the last
        grain at the last contact's speed."""
        travel, grains = self.travel_table(float(energy))
        if isinstance(z, NUMBER) and isinstance(t, NUMBER):  # one query (the windows'): no array plumbing
            return np.float64(reach(float(z), float(t), travel, grains, 0)[0])
        z, t = np.asarray(z, dtype=float), np.asarray(t, dtype=float)
        shape = z.shape
        if t.shape != shape:  # a single value is broadcast in the lookup
            shape = np.broadcast_shapes(z.shape, t.shape)
            if z.size != 1 and t.size != 1:
                z, t = np.broadcast_arrays(z, t)
        if not z.size or not t.size:
            return np.empty(shape)
        out = travel_reach(z.reshape(-1), t.reshape(-1), travel, grains)
        return out.reshape(shape) if shape else out[0]

    def travel_table(self, energy):
        """Travel time from grain 1 to grain n at the sound speed sqrt(d_max(n)^(alpha-1)),
        and n, with one point far beyond the last grain (at its speed: interp extrapolates):
        the table that :meth:`front_reach` reads (:mod:`.travel`)."""
        cache = self.__dict__.setdefault("_travel_cache", {})
        if energy not in cache:
            speed = self.max_overlap(energy) ** ((self.alpha - 1) / 2)
            travel = np.concatenate([[0.0], np.cumsum(1.0 / speed[:-1])])
            far = self.n_grains * 1e6
            travel = np.append(travel, travel[-1] + (far - self.n_grains) / speed[-1])
            cache[energy] = travel, np.append(np.arange(1.0, self.n_grains + 1), far + 0.0)
        return cache[energy]


@register_jitable
def _contact_speed_ratio(w, s, eps, exponent, three_halves, i):
    """([s_i + x_i]_+ / s_i)^exponent, x_i = eps (w_i - w_{i+1}) (w of the grain below the last
    is 0), at exponent 1/4 as sqrt(sqrt(.)) if ``three_halves`` (NaN propagates; s = 0 gives
    inf or NaN, as in numpy, under the callers' error_model)."""
    x = eps * (w[i] - w[i + 1]) if i < w.shape[0] - 1 else eps * w[i]
    r = np.maximum(s[i] + x, 0.0) / s[i]
    return np.sqrt(np.sqrt(r)) if three_halves else r**exponent


@njit(cache=True, nogil=True, error_model="numpy")
def _speed_ratio(w, s, eps, exponent, three_halves):
    """HertzColumn.sound_speed_ratio of every contact of ``w``."""
    out = np.empty(w.shape[0])
    for i in range(w.shape[0]):
        out[i] = _contact_speed_ratio(w, s, eps, exponent, three_halves, i)
    return out


@njit(cache=True, nogil=True, error_model="numpy")
def _speed_suffix(w, s, eps, exponent, three_halves, count):
    """HertzColumn.sound_speed_suffix: wake_cone's suffix_max of the ratios, in the same pass."""
    if count == 0:
        return np.ones(1)
    out = np.empty(count)
    for i in range(count):  # the ratios first: this loop vectorises, the suffix's cannot
        out[i] = np.maximum(_contact_speed_ratio(w, s, eps, exponent, three_halves, i), 1.0)
    for k in range(count - 2, -1, -1):
        out[k] = np.maximum(out[k + 1], out[k])
    return out


def _checked_energy(energy) -> float:
    if not (is_real(energy) and np.isfinite(energy) and energy >= 0):
        raise ValueError(f"energy must be a finite number >= 0, got energy={energy!r}")
    return float(energy)
