"""Long-wave theory of Section IV: the k=0 front, the decay exponents, self-similar scalings."""

import numpy as np


def front_position(t, alpha):
    """Depth z0(t) = ((alpha+1) t / (2 alpha))^(2 alpha / (alpha+1)) of the k=0 wave."""
    return ((alpha + 1) * np.asarray(t, dtype=float) / (2 * alpha)) ** (2 * alpha / (alpha + 1))


def front_arrival_time(z, alpha):
    """Time at which the k=0 front reaches depth z (the inverse of :func:`front_position`)."""
    return 2 * alpha / (alpha + 1) * np.asarray(z, dtype=float) ** ((alpha + 1) / (2 * alpha))


def beta1(alpha):
    """Displacement decay exponent (alpha-1)/(4 alpha), for every alpha > 1."""
    alpha = np.asarray(alpha, dtype=float)
    return (alpha - 1) / (4 * alpha)


def beta2(alpha):
    """Velocity decay exponent: (alpha+3)/(12 alpha) below alpha=3, (alpha-1)/(4 alpha) above."""
    alpha = np.asarray(alpha, dtype=float)
    return np.where(alpha < 3, beta2_dispersive(alpha), beta1(alpha))


def beta2_dispersive(alpha):
    """The branch (alpha+3)/(12 alpha) of beta2, which holds for 1 < alpha < 3."""
    return (np.asarray(alpha, dtype=float) + 3) / (12 * np.asarray(alpha, dtype=float))


def pulse_length(z0, alpha):
    """Width L of the self-similar pulse: z0^(1/3) for alpha < 3, z0^((alpha-1)/(2 alpha)) above."""
    exponent = 1 / 3 if alpha < 3 else (alpha - 1) / (2 * alpha)
    return np.asarray(z0, dtype=float) ** exponent


def amplitude_scales(z0, alpha):
    """Factors (displacement, velocity) that make the pulse amplitudes depth-independent."""
    z0 = np.asarray(z0, dtype=float)
    return z0 ** float(beta1(alpha)), z0 ** float(beta2(alpha))


def rescale_pulse(z, field, z0, alpha, kind):
    """Map a pulse at front depth ``z0`` to the self-similar variables x = (z - z0)/L, f."""
    if kind not in ("displacement", "velocity"):
        raise ValueError(f"kind must be 'displacement' or 'velocity', got kind={kind!r}")
    scale = amplitude_scales(z0, alpha)[kind == "velocity"]
    return (np.asarray(z) - z0) / pulse_length(z0, alpha), np.asarray(field) * scale


def exponent_branches(beta: str) -> list[tuple[str, tuple[float, float], object]]:
    """The long-wave theory of ``beta`` ('beta1' or 'beta2') as (label, alpha range, function)
    branches: beta1 has one, beta2 switches from the dispersive branch to beta1 at alpha = 3."""
    if beta == "beta1":
        return [(r"$(\alpha-1)/4\alpha$", (1, 6), beta1)]
    if beta == "beta2":
        return [
            (r"$(\alpha+3)/12\alpha$, $\alpha<3$", (1, 3), beta2_dispersive),
            (r"$(\alpha-1)/4\alpha$, $\alpha>3$", (3, 6), beta1),
        ]
    raise ValueError(f"beta must be 'beta1' or 'beta2', got beta={beta!r}")
