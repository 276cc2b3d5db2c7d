"""The kick-drift kernel that also records a few grains at every step end: what the steppers'
sub-samples (:mod:`granular_column.solvers.sub_samples`) interpolate.

:func:`tap_kernel` is the template that :func:`.stepping.make_kernels` compiles for each law
(its ``kick_drift_taps``), over the law's own ``pair``, ``scale`` and kick-drift ``sweep``. Its
steps are ``kick_drift_plain``'s, statement for statement (the merged kicks, the flush every
DEPTH steps and at the end): the fields it leaves are the same bit for bit
(tests/test_sub_samples.py). After each step, before the closing kick that the next step
merges, it reads the tapped grains: w, the velocity with that kick applied to them alone, and
the acceleration (from the grains beside them), O(taps) per step. A velocity-dependent law's
closing kick would need the kicked neighbours' velocities: :class:`.Stepper` refuses it.
"""

import numpy as np

from granular_column.solvers.kernels import DEPTH, flush_tiny


def tap_kernel(pair, scale, sweep, own):
    """The template of ``kick_drift_taps(w, v, law, dt, n_steps, kicks, drifts, taps, tw, tv, ta)``:
    ``kick_drift_plain``'s ``n_steps`` steps, and at each step end j = 0 .. n_steps (j = 0: the
    start) the tapped grains ``taps`` (0-based, within the leading len(w)) in ``tw``, ``tv``,
    ``ta`` (shape (n_steps + 1, len(taps))): displacement, velocity, acceleration. ``own``
    makes a helper jitable under the law's name (``stepping._law_own``)."""

    @own
    def record(w, v, law, taps, tw, tv, ta, j, kick):
        """Row j of the taps; ``kick``: the closing kick not yet applied (0 at the start)."""
        m = w.shape[0]
        c = scale(law, 1.0)
        c_kick = scale(law, kick)
        for k in range(taps.shape[0]):
            i = taps[k]
            g_above = pair(law, i - 1, w[i - 1], w[i], v[i - 1], v[i]) if i > 0 else 0.0
            if i < m - 1:
                g = pair(law, i, w[i], w[i + 1], v[i], v[i + 1])
            else:  # the last grain rests on the wall
                g = pair(law, i, w[i], 0.0, v[i], 0.0)
            tw[j, k] = w[i]
            tv[j, k] = v[i] + c_kick * (g_above - g)
            ta[j, k] = c * (g_above - g)

    def kick_drift_taps(w, v, law, dt, n_steps, kicks, drifts, taps, tw, tv, ta):
        """``kick_drift_plain``'s steps (the same arithmetic), and the taps at each step end."""
        stages = drifts.shape[0]
        record(w, v, law, taps, tw, tv, ta, 0, 0.0)
        if n_steps == 0:
            return
        m = w.shape[0]
        for step in range(n_steps):
            for stage in range(stages):
                kick = kicks[stage] + (kicks[stages] if stage == 0 and step > 0 else 0.0)
                sweep(w, v, law, 0, m - 1, kick * dt, drifts[stage] * dt, 0.0, True)
            if step % DEPTH == 0:
                flush_tiny(w)
                flush_tiny(v)
            record(w, v, law, taps, tw, tv, ta, step + 1, kicks[stages] * dt)
        sweep(w, v, law, 0, m - 1, kicks[stages] * dt, 0.0, 0.0, True)
        flush_tiny(w)
        flush_tiny(v)

    return kick_drift_taps


def tap_buffers(n_steps, n_taps):
    """The (tw, tv, ta) arrays a call of ``n_steps`` fills."""
    return tuple(np.empty((n_steps + 1, n_taps)) for _ in range(3))
