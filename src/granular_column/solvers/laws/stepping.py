"""The steppers' kernels, written once over a force law: :func:`make_kernels`.

A force law is its per-contact force ``contact(law, i, upper, lower)``: the force g_i of
contact i (below grain i) when grain i is displaced by ``upper`` and grain i+1 by ``lower``
(0 for the wall below the last grain), from the law's arguments ``law`` (a tuple: arrays
over the contacts and numbers). The acceleration of grain i is c (g_{i-1} - g_i), g_{-1} = 0
(free top), with the factor c = ``scale(law, 1)``; a kick of size h is ``scale(law, h)``
times the same difference. The kernels work in place on the leading ``m`` grains, the last
resting on a wall, and sweep the grains from the top: g_{i-1} is carried over from grain
i-1, so a grain is updated as soon as its force is known, one pass over the arrays per force.

:func:`make_kernels` closes over ``contact`` and ``scale`` and returns the kernels compiled
for them (LLVM inlines both into each loop: one specialised kernel per law; a scale that
returns its argument, as the linear law's does, costs nothing, since x * 1.0 folds to x).
They are cached on disk like every other kernel. numba keys a cached closure on the pickled
contents of its cells (and on the bytecode and the file of its template here): the law's
functions are captured as copies, which pickle by value, so the key is the same in every
process (a jitted function in a cell would pickle with a per-process id and recompile in
every job) and editing a law's force recompiles its kernels. Each law's kernels get their
own cache files (``name``): numba's data files do not record their key, so two jobs that
compiled two laws into one index at the same moment could swap them.

The loops are written so that LLVM vectorises them without ``fastmath`` (no reassociation):
every result is reproducible bit for bit. Values below TINY are flushed to zero every DEPTH
sweeps or steps (see :mod:`granular_column.solvers.kernels`).

A velocity-dependent law (a damped contact) has ``contact(law, i, upper, lower, v_upper,
v_lower)``, the velocities of the same two grains (0 for the wall), and passes
``velocity=True``. The kernels then evaluate each force with velocities:

- ``force`` and ``rk4`` at their stages' velocities (rk4 keeps its order);
- ``gear5`` at the predicted velocity r1 / dt (the 3/16 corrector is Gear's for that case);
- ``kick_drift`` at the velocity at the start of each kick: the standard explicit choice
  (with merged kicks it is LAMMPS's velocity Verlet, which evaluates the force at v(t - dt/2)).
  The kick then no longer is the exact flow of a position-only force: the splitting loses its
  symmetry and order (measured in tests/test_damping.py).

Without it the kernels call the positional ``contact`` through a wrapper that drops the
velocities, so every load of a velocity is dead code and nothing of the velocity form is
computed: when it was added, the assembly of each positional law's kick_drift was the same
instruction for instruction, and force, rk4 and gear5 kept the same vector arithmetic
(they carry one more array argument: reference counting once per call), with the same
results bit for bit and the same speed.
"""

import types
from collections.abc import Callable
from functools import partial
from typing import NamedTuple

import numpy as np
from numba import njit
from numba.extending import register_jitable

from granular_column.solvers.kernels import CHUNK, COMPUTE_BLOCK_ABOVE, COMPUTE_CHUNK, DEPTH, flush_tiny
from granular_column.solvers.taps import tap_kernel

# make_kernels' options for a law whose sweep is compute-bound in cache (the Hertz laws)
COMPUTE_BOUND = {"block_above": COMPUTE_BLOCK_ABOVE, "chunk": COMPUTE_CHUNK}


class Kernels(NamedTuple):
    """One law's compiled kernels (arguments: see :func:`make_kernels`)."""

    force: Callable  # force(x, law, out, v=None): out = x'' at positions x (and velocities v)
    kick_drift: Callable  # kick_drift(w, v, law, dt, n_steps, kicks, drifts)
    rk4: Callable  # rk4(w, v, law, dt, n_steps)
    gear5: Callable  # gear5(r, law, dt, n_steps, corrector)
    kick_drift_taps: Callable  # kick_drift_plain, recording a few grains each step (solvers.taps)


@register_jitable
def _pascal(r0, r1, r2, r3, r4, r5):
    """Gear's predictor: the Taylor shift of the scaled derivatives by one step."""
    return (
        r0 + r1 + r2 + r3 + r4 + r5,
        r1 + 2 * r2 + 3 * r3 + 4 * r4 + 5 * r5,
        r2 + 3 * r3 + 6 * r4 + 10 * r5,
        r3 + 4 * r4 + 10 * r5,
        r4 + 5 * r5,
        r5,
    )


@register_jitable
def _gear_grain(r0, r1, r2, r3, r4, r5, i, mismatch, c, predict):
    """Correct grain i by ``c`` times ``mismatch``, then predict it for the next step."""
    x0, x1, x2, x3, x4, x5 = (
        r0[i] + c[0] * mismatch,
        r1[i] + c[1] * mismatch,
        r2[i] + c[2] * mismatch,
        r3[i] + c[3] * mismatch,
        r4[i] + c[4] * mismatch,
        r5[i] + c[5] * mismatch,
    )
    if predict:
        x0, x1, x2, x3, x4, x5 = _pascal(x0, x1, x2, x3, x4, x5)
    r0[i], r1[i], r2[i], r3[i], r4[i], r5[i] = x0, x1, x2, x3, x4, x5


def _by_value(name, fn):
    """A copy of ``fn`` that the kernels of law ``name`` can call and that pickles by value (see
    the module docstring): the module attribute of its name is the original, not the copy."""
    if not isinstance(fn, types.FunctionType):
        raise TypeError(f"a law's contact and scale must be plain Python functions (not jitted), got {fn!r}")
    copy = types.FunctionType(fn.__code__, fn.__globals__, fn.__name__, fn.__defaults__, fn.__closure__)
    copy.__qualname__ = fn.__qualname__
    return _law_own(name, copy)


def _law_own(name, fn):
    """``fn``, jitable, named after the law ``name``. numba names a compiled function by its
    module, qualified name, argument types and a number that counts up in each process: two
    laws' inner functions of one qualified name, compiled alike in two jobs, get one symbol,
    and a process that loads both laws from the cache links the second to the first's
    function (tests/test_kernel_cache.py)."""
    fn.__qualname__ = f"{name}.{fn.__qualname__}"
    return register_jitable(fn)


def make_kernels(
    name: str,
    contact,
    scale,
    blocked: bool = True,
    velocity: bool = False,
    block_above: int = 0,
    chunk: int = CHUNK,
) -> Kernels:
    """The kernels of the law with per-contact force ``contact`` and factor ``scale`` (see the
    module docstring; plain Python functions that numba can compile, calling nothing jitted);
    ``name`` names their cache files.

    ``blocked``: kick_drift on more than ``block_above`` grains advances DEPTH sweeps together
    over chunks of ``chunk`` grains, which pays where a sweep is memory-bound: the linear law
    everywhere (CHUNK, from 0 grains), a Hertz law once its arrays leave the last-level cache
    (COMPUTE_CHUNK, above COMPUTE_BLOCK_ABOVE grains: in cache its sweep is bound by the
    square root, and the blocked loop is slower; docs/benchmarks.md has the numbers). False,
    or up to ``block_above`` grains: one whole sweep after another. Both do the same
    arithmetic; the flush comes every DEPTH sweeps (blocked) or every DEPTH steps, which
    changes only values below TINY.

    ``velocity``: ``contact`` also takes the two grains' velocities (see the module docstring).
    """
    contact, scale = _by_value(name, contact), _by_value(name, scale)
    own = partial(_law_own, name)
    if velocity:
        pair = contact
    else:

        @own
        def pair(law, i, upper, lower, v_upper, v_lower):
            """A positional contact: the velocities are not read."""
            return contact(law, i, upper, lower)

    @own
    def force(x, y, law, out):
        """out = x'' for the leading len(x) grains at velocities ``y`` (read only by a
        velocity-dependent law)."""
        c = scale(law, 1.0)
        n = x.shape[0] - 1
        g_above = 0.0
        for i in range(n):
            g = pair(law, i, x[i], x[i + 1], y[i], y[i + 1])
            out[i] = c * (g_above - g)
            g_above = g
        out[n] = c * (g_above - pair(law, n, x[n], 0.0, y[n], 0.0))

    @own
    def sweep(w, v, law, lo, hi, kick, drift, g_above, wall):
        """Kick (v += kick * x'') then drift (w += drift * v) grains lo..hi-1, top down; grain
        hi is only their lower neighbour, unless ``wall``: then hi is the last grain, resting
        on the wall, and is updated too. ``g_above`` is the force above grain lo; the one
        above grain hi is returned. A velocity-dependent force sees the velocities before
        this kick (grain i's is read before it is kicked, grain i+1's is not kicked yet)."""
        c = scale(law, kick)
        lo = max(lo, 0)  # it is: saying so lets LLVM drop numba's wraparound of negative indices
        for j in range(hi - lo):  # (and vectorise the loop), which range(lo, hi) hides from it
            i = lo + j
            g = pair(law, i, w[i], w[i + 1], v[i], v[i + 1])
            v[i] += c * (g_above - g)
            w[i] += drift * v[i]
            g_above = g
        if wall:
            v[hi] += c * (g_above - pair(law, hi, w[hi], 0.0, v[hi], 0.0))
            w[hi] += drift * v[hi]
        return g_above

    @own
    def kick_drift_blocked(w, v, law, dt, n_steps, kicks, drifts):
        """``n_steps`` steps of the symmetric splitting kick(kicks[0]) drift(drifts[0])
        kick(kicks[1]) ... drift(drifts[-1]) kick(kicks[-1]), each coefficient times ``dt``.

        The closing kick of a step is merged with the opening kick of the next, so a call costs
        ``n_steps * len(drifts) + 1`` forces. Each kick followed by its drift is one sweep.
        DEPTH consecutive sweeps advance together over chunks of ``chunk`` grains, sweep j
        trailing one grain behind sweep j-1 (it needs w[i+1] after sweep j-1), so each chunk
        comes from memory once per DEPTH sweeps; the arithmetic is exactly that of one sweep
        after another.
        """
        if n_steps == 0:
            return
        m = w.shape[0]
        stages = drifts.shape[0]
        n_sweeps = n_steps * stages + 1
        kick = np.empty(DEPTH)
        drift = np.empty(DEPTH)
        carry = np.empty(DEPTH)
        for q0 in range(0, n_sweeps, DEPTH):
            depth = min(DEPTH, n_sweeps - q0)
            for j in range(depth):
                step, stage = divmod(q0 + j, stages)
                if step == n_steps:  # the closing kick of the last step
                    kick[j], drift[j] = kicks[stages] * dt, 0.0
                else:
                    merged = kicks[stages] if stage == 0 and step > 0 else 0.0
                    kick[j], drift[j] = (kicks[stage] + merged) * dt, drifts[stage] * dt
                carry[j] = 0.0
            for c0 in range(0, m + depth - 1, chunk):
                for j in range(depth):
                    lo, hi = max(c0 - j, 0), c0 + chunk - j  # sweep j's grains: lo..hi-1
                    if hi >= m:
                        if lo < m:
                            sweep(w, v, law, lo, m - 1, kick[j], drift[j], carry[j], True)
                    elif hi > lo:
                        carry[j] = sweep(w, v, law, lo, hi, kick[j], drift[j], carry[j], False)
            flush_tiny(w)
            flush_tiny(v)

    @own
    def kick_drift_plain(w, v, law, dt, n_steps, kicks, drifts):
        """As ``kick_drift_blocked``, one whole sweep after another (the flush every DEPTH steps)."""
        if n_steps == 0:
            return
        m = w.shape[0]
        stages = drifts.shape[0]
        for step in range(n_steps):
            for stage in range(stages):
                kick = kicks[stage] + (kicks[stages] if stage == 0 and step > 0 else 0.0)
                sweep(w, v, law, 0, m - 1, kick * dt, drifts[stage] * dt, 0.0, True)
            if step % DEPTH == 0:
                flush_tiny(w)
                flush_tiny(v)
        sweep(w, v, law, 0, m - 1, kicks[stages] * dt, 0.0, 0.0, True)
        flush_tiny(w)
        flush_tiny(v)

    def kick_drift(w, v, law, dt, n_steps, kicks, drifts):
        """``n_steps`` steps of the symmetric splitting kick(kicks[0]) drift(drifts[0])
        kick(kicks[1]) ... drift(drifts[-1]) kick(kicks[-1]), each coefficient times ``dt``:
        the blocked loop on more than ``block_above`` grains (if ``blocked``), else the plain one."""
        if blocked and w.shape[0] > block_above:
            kick_drift_blocked(w, v, law, dt, n_steps, kicks, drifts)
        else:
            kick_drift_plain(w, v, law, dt, n_steps, kicks, drifts)

    def force_kernel(x, law, out, v=None):
        """out = x'' for the leading len(x) grains, at velocities ``v`` (a velocity-dependent law
        needs them; ``v is None`` is resolved at compile time)."""
        if v is None:
            force(x, x, law, out)
        else:
            force(x, v, law, out)

    def rk4(w, v, law, dt, n_steps):
        """Classical Runge-Kutta on the first-order system (w, v)' = (v, w''(w, v)); the
        velocity stages ``tmp_v`` only for a velocity-dependent law."""
        m = w.shape[0]
        a1 = np.empty(m)
        a2 = np.empty(m)
        a3 = np.empty(m)
        a4 = np.empty(m)
        tmp = np.empty(m)
        tmp_v = np.empty(m if velocity else 0)
        h2 = 0.5 * dt
        for step in range(n_steps):
            if step % DEPTH == 0:
                flush_tiny(w)
                flush_tiny(v)
            force(w, v, law, a1)
            for i in range(m):
                tmp[i] = w[i] + h2 * v[i]
            if velocity:
                for i in range(m):
                    tmp_v[i] = v[i] + h2 * a1[i]
            force(tmp, tmp_v if velocity else tmp, law, a2)
            for i in range(m):
                tmp[i] = w[i] + h2 * v[i] + h2 * h2 * a1[i]
            if velocity:
                for i in range(m):
                    tmp_v[i] = v[i] + h2 * a2[i]
            force(tmp, tmp_v if velocity else tmp, law, a3)
            for i in range(m):
                tmp[i] = w[i] + dt * v[i] + dt * h2 * a2[i]
            if velocity:
                for i in range(m):
                    tmp_v[i] = v[i] + dt * a3[i]
            force(tmp, tmp_v if velocity else tmp, law, a4)
            for i in range(m):
                # k-stages of w are v + (h/2) a_{j-1}; their weighted sum, written out
                w[i] += dt * v[i] + dt * dt / 6.0 * (a1[i] + a2[i] + a3[i])
                v[i] += dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
        flush_tiny(w)
        flush_tiny(v)

    def gear5(r, law, dt, n_steps, corrector):
        """Gear predictor-corrector for x'' = f(x) on the six scaled derivatives.

        ``r[j]`` holds dt^j x^(j) / j!, j = 0..5. The predictor is the Taylor (Pascal) shift;
        the corrector moves every r[j] by ``corrector[j]`` times the mismatch between the
        predicted r[2] and dt^2/2 times the force at the predicted position. Each step: the
        force at the predicted positions (and, for a velocity-dependent law, the predicted
        velocities r1 / dt), then one pass that corrects each grain and predicts it for the
        next step.
        """
        if n_steps == 0:
            return
        r0, r1, r2, r3, r4, r5 = r[0], r[1], r[2], r[3], r[4], r[5]
        m = r.shape[1]
        a = np.empty(m)
        predicted_v = np.empty(m if velocity else 0)
        for i in range(m):
            r0[i], r1[i], r2[i], r3[i], r4[i], r5[i] = _pascal(r0[i], r1[i], r2[i], r3[i], r4[i], r5[i])
        half_dt2 = 0.5 * dt * dt
        inv_dt = 1.0 / dt
        for step in range(n_steps):
            if step % DEPTH == 0:
                for j in range(6):
                    flush_tiny(r[j])
            if velocity:
                for i in range(m):
                    predicted_v[i] = r1[i] * inv_dt
            force(r0, predicted_v if velocity else r0, law, a)
            predict = step < n_steps - 1
            for i in range(m):
                _gear_grain(r0, r1, r2, r3, r4, r5, i, half_dt2 * a[i] - r2[i], corrector, predict)
        for j in range(6):
            flush_tiny(r[j])

    kernels = {"force": force_kernel, "kick_drift": kick_drift, "rk4": rk4, "gear5": gear5}
    taps_plain = own(tap_kernel(pair, scale, sweep, own))

    def kick_drift_taps(w, v, law, dt, n_steps, kicks, drifts, taps, tw, tv, ta):
        """``kick_drift_plain``'s steps, recording the grains ``taps`` (``solvers.taps``); False,
        doing nothing, where ``kick_drift`` runs the blocked loop (its flush is another)."""
        if blocked and w.shape[0] > block_above:
            return False
        taps_plain(w, v, law, dt, n_steps, kicks, drifts, taps, tw, tv, ta)
        return True

    kernels["kick_drift_taps"] = kick_drift_taps
    for kernel in kernels.values():
        kernel.__qualname__ = f"{name}.{kernel.__name__}"  # its own cache files
    return Kernels(**{key: njit(cache=True, nogil=True)(kernel) for key, kernel in kernels.items()})
