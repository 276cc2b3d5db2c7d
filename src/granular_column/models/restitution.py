"""The coefficient of restitution of two identical viscoelastic beads, and its inverse.

Contact law (Kuwabara and Kono; Brilliantov et al.): the force is the elastic force plus A
times its rate of change, never attractive,

    F = [K delta^alpha + A d/dt (K delta^alpha)]_+ = [K delta^alpha + alpha A K delta^(alpha-1) delta']_+,

A (s) is the dissipative constant. A head-on collision of two beads of mass m at relative
speed v is the motion of the overlap delta (reduced mass m_eff = m / 2 for identical beads):

    m_eff delta'' = -F,   delta(0) = 0,   delta'(0) = v.

It ends where F returns to 0 with delta' < 0: the clamp at 0 makes the beads separate there,
while delta > 0 still (their surfaces relax more slowly than they fly apart), and
e = -delta'(end) / v.

Scaling. With the peak compression of the elastic collision delta_m = ((alpha+1) m_eff v^2 /
(2 K))^(1/(alpha+1)) as the length and delta_m / v as the time (delta = delta_m x, t =
delta_m s / v),

    x'' = -(alpha+1)/2 (x^alpha + alpha gamma x^(alpha-1) x'),   x(0) = 0,   x'(0) = 1,

so e depends on alpha and one damping number only, gamma = A v / delta_m = A / (compression
time), proportional to A (K / m_eff)^(1/(alpha+1)) v^((alpha-1)/(alpha+1)): A v^(1/5) for
Hertz beads. :func:`scaled_restitution` solves this once per gamma; :func:`restitution` maps
(v, A, K, m_eff) onto it and :func:`damping_for_restitution` inverts it (brentq: e falls
monotonically from 1 at gamma = 0 to 0 as gamma -> infinity). The damping term x^(alpha-1) x'
~ s^(alpha-1) is not smooth at s = 0; in q = sqrt(s) it is (for alpha = 3/2), so the solve
runs in q (DOP853 near scipy's floor: e to about 1e-15).

The series of Ramirez, Poschel, Brilliantov and Schwager, Phys. Rev. E 60, 4465 (1999), for
alpha = 3/2: e = 1 - C1 X + C2 X^2 - ..., X = (3/2) A (K / m_eff)^(2/5) v^(1/5) = (3/2)
(5/4)^(2/5) gamma, C1 = sqrt(pi) Gamma(3/5) / (2^(1/5) 5^(2/5) Gamma(21/10)) = 1.15344,
C2 = (3/5) C1^2 = 0.79826. It ends the collision at delta = 0, i.e. it keeps the attractive
force near the end (no clamp): ``clamp=False`` reproduces it, its two-term residual scaling
as X^3 (tests/test_beads.py). The clamp raises e by 0.2665 X^(5/2) + ..., measured here: the
delayed recovery of Schwager and Poschel, Phys. Rev. E 78, 051304 (2008).
"""

from functools import lru_cache

import numpy as np

from granular_column.errors import ConfigError, IntegrationFailedError

# The damping numbers searched by the inverse: e(GAMMA_MAX) = 5.7e-6 for alpha = 3/2
GAMMA_MAX = 1e3
# The tabulated inverse: gamma = 10^(k / TABLE_STEPS), k in TABLE_RANGE (1e-7 .. GAMMA_MAX)
TABLE_STEPS = 20
TABLE_RANGE = (-140, 60)
# DOP853 near scipy's floor (100 x machine epsilon); rtol 1e-13 changes e by ~1e-16
_RTOL = 2.5e-14
_ATOL = 1e-16
_Q_MAX = 100.0  # sqrt of the longest scaled contact time integrated


def check_number(key, value, low, *, strict_low=True, high=None, strict_high=True):
    """``value`` as a float; ConfigError naming ``key`` unless it is a finite real number above
    ``low`` (and below ``high``), the bounds strict unless ``strict_low`` / ``strict_high`` is False."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if ok:
        value = float(value)
        ok = np.isfinite(value) and (value > low if strict_low else value >= low)
        if ok and high is not None:
            ok = value < high if strict_high else value <= high
    if not ok:
        lo = f"{'>' if strict_low else '>='} {low:g}"
        hi = "" if high is None else f" and {'<' if strict_high else '<='} {high:g}"
        raise ConfigError(f"{key} must be a finite number {lo}{hi}, got {key}={value!r}")
    return value


def peak_compression(speed, stiffness, reduced_mass, alpha=1.5) -> float:
    """delta_m (m): the largest overlap of the elastic collision at relative ``speed`` (m/s)."""
    alpha = check_number("alpha", alpha, 1.0)
    speed = check_number("speed", speed, 0.0)
    stiffness = check_number("stiffness", stiffness, 0.0)
    reduced_mass = check_number("reduced_mass", reduced_mass, 0.0)
    return ((alpha + 1) * reduced_mass * speed**2 / (2 * stiffness)) ** (1 / (alpha + 1))


def damping_number(speed, damping, stiffness, reduced_mass, alpha=1.5) -> float:
    """gamma = A v / delta_m: the dissipative constant ``damping`` (A, s) over the compression time."""
    damping = check_number("damping", damping, 0.0, strict_low=False)
    return damping * speed / peak_compression(speed, stiffness, reduced_mass, alpha)


@lru_cache(maxsize=4096)
def _solve(gamma: float, alpha: float, clamp: bool) -> float:
    from scipy.integrate import solve_ivp  # here: importing scipy.integrate costs ~0.5 s

    half = 0.5 * (alpha + 1)

    def rhs(q, y):  # q = sqrt(s): d/dq = 2 q d/ds
        x, v = y
        x = max(x, 0.0)
        return [2 * q * v, -2 * q * half * (x**alpha + alpha * gamma * x ** (alpha - 1) * v)]

    def force_vanishes(q, y):  # F / (K x^(alpha-1)) in the scaled units
        return y[0] + alpha * gamma * y[1]

    def surfaces_part(q, y):
        return y[0]

    end = force_vanishes if clamp else surfaces_part
    end.terminal, end.direction = True, -1
    sol = solve_ivp(rhs, (0.0, _Q_MAX), [0.0, 1.0], method="DOP853", rtol=_RTOL, atol=_ATOL, events=end)
    if not sol.t_events[0].size:
        raise IntegrationFailedError(
            f"the collision at damping number gamma={gamma!r} (alpha={alpha}, clamp={clamp}) did not end "
            f"by the scaled time {_Q_MAX**2:g}: {sol.message}"
        )
    return float(-sol.y_events[0][0][1])


def scaled_restitution(gamma, alpha=1.5, clamp=True) -> float:
    """e of the scaled collision at damping number ``gamma`` (>= 0); ``clamp=False`` lets the
    force turn attractive and ends the collision at zero overlap (as Ramirez et al.)."""
    gamma = check_number("gamma", gamma, 0.0, strict_low=False)
    alpha = check_number("alpha", alpha, 1.0)
    if not isinstance(clamp, bool):
        raise ConfigError(f"clamp must be True or False, got clamp={clamp!r}")
    return 1.0 if gamma == 0.0 else _solve(gamma, alpha, clamp)


def restitution(speed, damping, stiffness, reduced_mass, alpha=1.5, clamp=True) -> float:
    """e of a head-on collision of two beads at relative ``speed`` (m/s), dissipative constant
    ``damping`` (A, s), contact stiffness ``stiffness`` (K, N/m^alpha) and reduced mass
    ``reduced_mass`` (m_eff, kg; m / 2 for two identical beads of mass m)."""
    gamma = damping_number(speed, damping, stiffness, reduced_mass, alpha)
    return scaled_restitution(gamma, alpha, clamp)


def lowest_restitution(alpha=1.5) -> float:
    """The smallest e the inverse reaches: e at the damping number GAMMA_MAX."""
    return scaled_restitution(GAMMA_MAX, alpha)


def table_gammas(alpha=1.5):
    """The damping numbers of the tabulated inverse (:data:`restitution_table.RESTITUTION`):
    10^(k / TABLE_STEPS) for k = TABLE_RANGE[0] .. TABLE_RANGE[1] (alpha = 3/2 only)."""
    if alpha != 1.5:
        raise ConfigError(f"alpha={alpha!r}: the restitution table is tabulated for alpha = 1.5")
    return 10.0 ** (np.arange(TABLE_RANGE[0], TABLE_RANGE[1] + 1) / TABLE_STEPS)


def tabulate(alpha=1.5):
    """e at each of :func:`table_gammas`: what ``restitution_table.py`` holds (regenerate it
    with ``python -m granular_column.models.restitution``; tests/test_beads.py compares)."""
    return [scaled_restitution(float(g), alpha) for g in table_gammas(alpha)]


def tabulated_damping_number(restitution):
    """gamma of the clamped law at alpha = 3/2 for ``restitution``, from the table: cubic
    Lagrange interpolation of ln gamma against ln((1 - e) / e), without an ODE solve (nor
    scipy's import; within 2e-7 of the exact inverse, tests/test_beads.py); None outside it."""
    from granular_column.models.restitution_table import RESTITUTION

    e = np.asarray(RESTITUTION)
    if not e[-1] < restitution < e[0]:
        return None
    u = np.log((1 - e) / e)
    y = np.log(table_gammas())
    x = np.log((1 - restitution) / restitution)
    i = min(max(int(np.searchsorted(u, x)) - 2, 0), len(u) - 4)
    nodes, values = u[i : i + 4], y[i : i + 4]
    weights = [
        np.prod([(x - nodes[b]) / (nodes[a] - nodes[b]) for b in range(4) if b != a]) for a in range(4)
    ]
    return float(np.exp(np.dot(weights, values)))


def damping_for_restitution(restitution, speed, stiffness, reduced_mass, alpha=1.5, exact=True):
    """The dissipative constant A (s) for which two beads colliding at ``speed`` (m/s) part with
    the coefficient of restitution ``restitution`` (the clamped law; the other arguments as
    :func:`restitution`). ConfigError if e is outside (0, 1) or below :func:`lowest_restitution`.
    ``exact=False``: from the table (:func:`tabulated_damping_number`) where it reaches, for an
    answer without scipy in well under a second; the exact inverse elsewhere."""
    e = check_number("restitution", restitution, 0.0, high=1.0)
    length = peak_compression(speed, stiffness, reduced_mass, alpha)
    gamma = None if exact or alpha != 1.5 else tabulated_damping_number(e)
    if gamma is None:
        from scipy.optimize import brentq

        floor = lowest_restitution(alpha)
        if e <= floor:
            raise ConfigError(
                f"restitution={restitution!r} is not reachable: the clamped viscoelastic law gives e > "
                f"{floor:.3g} for damping numbers up to {GAMMA_MAX:g} (alpha={alpha})"
            )
        gamma = brentq(lambda g: scaled_restitution(g, alpha) - e, 0.0, GAMMA_MAX, xtol=1e-300)
    return gamma * length / speed


if __name__ == "__main__":  # regenerate restitution_table.py
    from pathlib import Path

    rows = "\n".join(f"    {e!r}," for e in tabulate())
    Path(__file__).with_name("restitution_table.py").write_text(
        '"""e of the clamped Kuwabara-Kono collision (alpha = 3/2) at the damping numbers of\n'
        "restitution.table_gammas: restitution.tabulate(), written by `python -m\n"
        'granular_column.models.restitution` (tests/test_beads.py checks it)."""\n\n'
        f"RESTITUTION = (\n{rows}\n)\n"
    )
