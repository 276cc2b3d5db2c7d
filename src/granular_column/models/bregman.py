"""The contact potential of the Hertz column, B(d, s) = Phi(d) - Phi(s) - s^alpha (d - s), the
Bregman divergence of Phi(d) = [d]_+^(alpha+1) / (alpha+1) (:func:`bregman`; the energy of
:mod:`granular_column.models.hertz`), and the excursion bound, its root in the overlap
(:func:`excursion_bound`: the largest overlap an energy allows, the step bound's)."""

import numpy as np
from numba import njit
from numba.extending import register_jitable
from scipy.special import binom

# |x/s| below this: the Bregman term from its Taylor series (no cancellation)
_SERIES_RADIUS = 0.05
_SERIES_TERMS = 16


def excursion_bound(s, target, alpha):
    """The root x > 0 of B(s + x, s) = target, elementwise (0 where target = 0), to 1e-13
    relative.

    B is increasing and convex in x > 0 with B'(x) = (s + x)^alpha - s^alpha, and for
    alpha >= 1 it lies above x^(alpha+1) / (alpha+1) and above alpha s^(alpha-1) x^2 / 2
    (superadditivity and convexity of y^alpha). Their roots bound the root from above, so
    Newton from the smaller of them falls monotonically onto it (a few steps, every element
    the same number, until all have converged)."""
    s = np.asarray(s, dtype=float)
    if target == 0:
        return np.zeros_like(s)
    p = alpha + 1
    start = (p * target) ** (1 / p)
    return _excursion_newton(
        s.reshape(-1), float(target), float(alpha), start, bregman_series(alpha)
    ).reshape(s.shape)


@register_jitable
def _power(x, y):
    """x ** y as numpy computes an array to a scalar power: its exact cases (y = 0.5 as sqrt,
    y = 2 as a square, ...) included, so that the kernel below matches numpy bit for bit."""
    if y == 0.5:
        return np.sqrt(x)
    if y == 2.0:
        return x * x
    if y == 1.0:
        return x
    if y == 0.0:
        return 1.0
    if y == -1.0:
        return 1.0 / x
    return x**y


@register_jitable
def _bregman_scalar(x, s, s_power, alpha, series):
    """:func:`bregman` of one contact (``s_power``: s^(alpha+1)), with the same operations in
    the same order."""
    p = alpha + 1
    if not s > 0:
        return _power(np.maximum(x, 0.0), p) / p
    r = x / s
    if abs(r) < _SERIES_RADIUS:
        total = 0.0
        for k in range(series.shape[0] - 1, -1, -1):
            total = total * r
            total = total + series[k]
        b = total * r * r
    else:
        b = (_power(np.maximum(1 + r, 0.0), p) - 1) / p - r
    return s_power * b


@njit(cache=True, nogil=True, error_model="numpy")
def _excursion_newton(s, target, alpha, start, series):
    """excursion_bound's Newton iteration, one pass over the contacts per step: numpy's
    arithmetic (the same bounds, steps and stopping), without its temporaries."""
    n = s.shape[0]
    x, s_alpha, s_power = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        x[i] = np.minimum(start, np.sqrt(2 * target / (alpha * _power(s[i], alpha - 1))))
        s_alpha[i], s_power[i] = _power(s[i], alpha), _power(s[i], alpha + 1)
    for _ in range(100):
        converged = True
        for i in range(n):
            slope = _power(s[i] + x[i], alpha) - s_alpha[i]
            step = (_bregman_scalar(x[i], s[i], s_power[i], alpha, series) - target) / slope
            x[i] = x[i] - step
            if not abs(step) <= 1e-13 * x[i]:
                converged = False
        if converged:
            break
    return x


def bregman_series(alpha):
    """Coefficients C(alpha+1, k) / (alpha+1), k = 2, 3, ...: b(r) = sum_k c_k r^k."""
    return binom(alpha + 1, np.arange(2, 2 + _SERIES_TERMS)) / (alpha + 1)


def bregman(x, s, alpha):
    """B(s + x, s), elementwise with broadcasting (s >= 0): the contact potential of a
    contact of static overlap s moved by x, in units of Delta_1^(alpha+1).

    With r = x / s, B = s^(alpha+1) b(r), b(r) = ((1 + r)_+^(alpha+1) - 1) / (alpha+1) - r;
    for |r| < 0.05 b is summed from its Taylor series sum_{k>=2} C(alpha+1, k) r^k / (alpha+1),
    which has no cancellation (the direct formula loses digits like 1/r).
    """
    x, s = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(s, dtype=float))
    p = alpha + 1
    loaded = s > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(loaded, x / np.where(loaded, s, 1.0), 0.0)
    total = np.zeros_like(r)
    for c in bregman_series(alpha)[::-1]:  # Horner in r, then times r^2
        total *= r
        total += c
    series = total * r * r
    direct = (np.maximum(1 + r, 0.0) ** p - 1) / p - r
    b = np.where(np.abs(r) < _SERIES_RADIUS, series, direct)
    return np.where(loaded, s**p * b, np.maximum(x, 0.0) ** p / p)
