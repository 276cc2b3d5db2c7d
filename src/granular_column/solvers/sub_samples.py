"""Samples inside an output interval, on a few grains: what an observer asks of a stepper's
steps besides the outputs (``scenes.nonlinear_deep``'s sensors at 10^6 grains, where an output
of the moving window costs ~1 ms and the sensors want one every 0.02).

An observer that samples declares, besides ``observe``,

* ``sub_samples(t0, t1) -> (times, grains)``: the times in (t0, t1] (increasing) at which it wants
  the grains ``grains`` (0-based column indices, increasing; w and v of each), asked before
  the run advances from output t0 to output t1, once every observer has seen t0;
* ``observe_sub_samples(times, grains, w, v)``: what it asked, w and v of shape (times, grains),
  given after the run has advanced to t1 and before the output at t1.

The drivers (``Solver.stream``'s growing window, ``window.driver.WindowRun``) ask the
samplers (:class:`Request`), pass the request to the stepper's ``advance`` (``samples=``) and
hand each observer its own. The stepper (``solvers.dense.DenseStepping``) steps exactly as it
would without them: its kick-drift kernel records the requested grains at every step end
(``solvers.taps``: the same arithmetic, the same calls) and :class:`Taps` interpolates them at
the requested times with the method's own interpolant, O(grains) per sample. Only the
kick-drift methods (verlet, rkn4) on a positional law sample (:func:`check_support`).
"""

import math

import numpy as np

from granular_column.errors import ConfigError, MovingWindowError
from granular_column.solvers.kernels import padded
from granular_column.solvers.taps import tap_buffers


def samplers(observers):
    """The observers that ask for sub-samples (they declare ``sub_samples``)."""
    return [obs for obs in observers if hasattr(obs, "sub_samples")]


def keyword(request):
    """The keyword of ``advance`` that asks a stepper for sub-samples (none without a request:
    the other methods take none)."""
    return {} if request is None else {"samples": request}


def check_support(solver):
    """ConfigError unless ``solver`` can sample inside its steps: a kick-drift stepper
    (``samples_inside_steps``) on a law whose forces depend on the positions alone."""
    law = solver.law
    if not getattr(solver, "samples_inside_steps", False) or law.damping or law.linear:
        raise ConfigError(
            f"sub-samples (an observer's sub_samples()): method {solver.name!r} on the {law.name!r} law "
            "cannot record grains inside its steps; they need a kick-drift stepper (verlet, rkn4) on a "
            "nonlinear law without damping"
        )


class Request:
    """The samplers' requests for one output interval: the union of their ``times`` and
    ``grains`` (what the stepper samples), and each one's own (what it is given)."""

    def __init__(self, asks):
        self.asks = asks  # [(observer, times, grains)]
        self.times = np.unique(np.concatenate([t for _, t, _ in asks]))
        self.grains = np.unique(np.concatenate([g for _, _, g in asks])).astype(np.int64)

    @classmethod
    def collect(cls, observers, t0, t1):
        """The request of ``observers`` (:func:`samplers`) for (t0, t1], or None if none asks."""
        asks = []
        for obs in observers:
            times, grains = obs.sub_samples(t0, t1)
            times = np.asarray(times, dtype=float).reshape(-1)
            grains = np.asarray(grains, dtype=np.int64).reshape(-1)
            if times.size and grains.size:
                if times[0] <= t0 or times[-1] > t1:
                    raise ConfigError(
                        f"{type(obs).__name__}.sub_samples({t0:g}, {t1:g}): its times must lie in "
                        f"({t0:g}, {t1:g}], got {times[0]:g} .. {times[-1]:g}"
                    )
                asks.append((obs, times, grains))
        return cls(asks) if asks else None

    def deliver(self, w, v):
        """Give each observer its own times and grains of the sampled (w, v)."""
        for obs, times, grains in self.asks:
            rows = np.searchsorted(self.times, times)
            cols = np.searchsorted(self.grains, grains)
            obs.observe_sub_samples(times, grains, w[np.ix_(rows, cols)], v[np.ix_(rows, cols)])


class Taps:
    """The step ends of one ``advance`` at the requested grains (window indices from the
    window's first grain ``lo``, on its ``m`` grains; those below it are at rest), then the
    samples interpolated between them."""

    def __init__(self, request, lo, m):
        self.request = request
        index = request.grains - lo
        if index[0] < 0:
            raise MovingWindowError(
                f"sub-samples: grain(s) {(request.grains[index < 0] + 1).tolist()} dropped behind the moving "
                f"window (its first grain is {lo + 1}) before the samples at t={request.times[0]:g}"
            )
        self.inside = index < m
        self.index = index[self.inside]
        self.pieces = []  # (t0, h, tw, tv, ta): step ends t0 + j h, j = 0 .. n

    def call(self, t0, h, n_steps):
        """The buffers of a kernel call of ``n_steps`` from ``t0``: (index, tw, tv, ta)."""
        buffers = tap_buffers(n_steps, len(self.index))
        self.pieces.append((t0, h, *buffers))
        return (self.index, *buffers)

    def add_ends(self, ends, t0):
        """The step [t0, t0 + h] of a run state's ``ends`` (w_a, v_a, a_a, w_b, v_b, a_b, h):
        the one holding the last output, which the samples after it may fall in. The ends
        may lie on fewer grains than the window (``resize`` pads the grid alone): the grains
        beyond them are at rest, as the interpolant's padding reads them."""
        m = int(self.index.max(initial=-1)) + 1
        read = [(x if len(x) >= m else padded(x, m))[self.index] for x in ends[:6]]
        at = [np.stack([read[k], read[k + 3]]) for k in range(3)]
        self.pieces.append((t0, ends[6], *at))

    def interpolate(self, interpolant, tol):
        """(w, v) at the request's times, shape (times, grains): ``interpolant(ends, tau)``
        (the method's) in the step that holds each time (a time within ``tol`` steps of a step
        end is in the step before)."""
        times = self.request.times
        w = np.zeros((len(times), len(self.inside)))
        v = np.zeros_like(w)
        starts = np.array([piece[0] for piece in self.pieces])
        for row, t in enumerate(times):
            p = max(int(np.searchsorted(starts, t, side="left")) - 1, 0)
            t0, h, tw, tv, ta = self.pieces[p]
            j = min(max(math.ceil((t - t0) / h - tol), 1), len(tw) - 1)
            ends = (tw[j - 1], tv[j - 1], ta[j - 1], tw[j], tv[j], ta[j], h)
            w[row, self.inside], v[row, self.inside] = interpolant(ends, t - (t0 + (j - 1) * h))
        return w, v
