"""Sensors that record only the pulse's passage, deciding while the run goes when it passes:
:class:`PassageSensors`, the deep nonlinear scene's (``scenes.nonlinear_deep``).

At 10^6 grains a record every 0.02 throughout (``Sensors`` on the run's outputs) would be
6e5 outputs of the moving window, ~1 ms each. These sensors ask the stepper for samples
inside the output intervals instead (``solvers.sub_samples``: the steps unchanged, O(grains)
per sample), and only around each passage. Before each interval a sensor predicts from the
run's own peak track (a :class:`~.observers.PeakTrack` observed before it) when the velocity
peak passes its grain: from the last peak depth on the linear front's law of motion, at the
pulse's speed over the last TRACK_ROWS outputs relative to the front's there; before the
track has two rows, the linear front. Its duration is the pulse's length over
that speed. It starts recording once the predicted passage is within ``lead`` (an output
interval: the track's resolution) + ``span`` durations of the interval's end, or once the
column's speed bound (``front_reach``: no wave outruns the fastest sound speed) could bring
the pulse's front there by then (a solitary wave at eps >= 3e4 outruns the prediction of the
first outputs: the record of grain 100 began after the passage), on the fixed grid ``fine``
(evenly spaced, so its parabola holds), and stops ``lead`` + ``span`` durations after the
later of its force and velocity maxima.

A moving window keeps each sensor's grain while it may still record (:meth:`protected`, read
again before each interval): until its record's predicted end (the passage + 2 lead + span
durations: the passage may come one output interval late), and once recording until the
end its own maxima set. A protection that grows
after a cut was made (the prediction was early) is checked as every protection is: an output
whose protected grain lies inside an earlier cut's cone is a MovingWindowError (the window's
driver), never a silent change of the record. A longer protection costs a longer window
(each cut must trail the pulse so that its cone stays above the sensor until then).
A record that begins at its maximum, or whose velocity maximum lies below MISSED times the
peak track's at its depth (it started late and saw the wake), or a run that ends before a
record does, is a RunError naming the grain; a grain dropped behind the window all the same is a
MovingWindowError (``sub_samples.Taps``).
"""

import numpy as np
import pandas as pd

from granular_column.errors import RunError
from granular_column.measure.sensors import check_grains, contact_force, record_result
from granular_column.models import theory

# A record: the predicted passage +- lead + PASSAGE_SPAN durations of the pulse
PASSAGE_SPAN = 4.0
# The peak track's last rows that give the pulse's speed
TRACK_ROWS = 4
WAITING, RECORDING, DONE = 0, 1, 2
# A record whose velocity maximum lies below MISSED times the peak track's there missed the
# pulse (it saw the wake behind it)
MISSED = 0.5


def front_speed(z, t, alpha):
    """The linear front's speed at depth ``z``, reached at time ``t``: the derivative of
    ``models.theory.front_position`` (z = c t^p, p = 2 alpha / (alpha + 1), so p z / t)."""
    power = 2.0 if np.isinf(alpha) else 2 * alpha / (alpha + 1)
    return power * np.asarray(z, dtype=float) / t


class PassageSensors:
    """Observer (sampling inside the intervals: ``solvers.sub_samples``): force beyond the
    static load and velocity at ``grains`` (1-based) of ``column`` while the pulse passes each,
    on the evenly spaced times ``fine``, predicted from ``track`` (a PeakTrack of the same
    run, listed before this observer). ``result()``: (maxima, trace) as ``Sensors.result()``
    with ``trace=True``, each grain's record its own times."""

    times = ()  # no output: every sample is a sub-sample
    protection_moves = True  # the moving window reads protected() again before each interval

    def __init__(self, column, grains, track, fine, lead, span=PASSAGE_SPAN):
        self.column, self.track = column, track
        self.grains = check_grains(grains, column.n_grains - 1, "PassageSensors: grains")
        self.fine = np.asarray(fine, dtype=float)
        self.lead, self.span = float(lead), float(span)
        k = len(self.grains)
        self.status = np.full(k, WAITING)
        self.start = np.full(k, np.inf)  # the first time each records
        self.duration, self.half, self.passage = np.zeros(k), np.zeros(k), np.zeros(k)
        self.until = np.zeros(k)  # the protection's end
        self.best = np.full((2, k), -np.inf)  # the largest force, v sample so far, and its time
        self.t_best = np.zeros((2, k))
        self.records = [[] for _ in range(k)]  # chunks (t, force, v)
        self._predict(0.0)

    def _predict(self, t_end):
        """Each waiting sensor's predicted passage and duration (kept once the peak is past
        its grain); those that start before ``t_end`` (their record's start) begin recording."""
        waiting = self.status == WAITING
        if not waiting.any():
            return
        rows = self.track.recent(TRACK_ROWS)
        alpha = self.column.alpha
        if len(rows) >= 2:  # the front's law of motion, at the pulse's own speed now
            t, z = rows[:, 0], np.maximum.accumulate(rows[:, 3])
            ahead = waiting & (self.grains > z[-1])
            n = self.grains[ahead].astype(float)
            arrival = theory.front_arrival_time(np.append(n, z[-1]), alpha)
            front = front_speed(np.append(n, z[-1]), arrival, alpha)
            ratio = max((z[-1] - z[0]) / (t[-1] - t[0]), 1e-300) / front[-1]
            passage, speed = t[-1] + (arrival[:-1] - arrival[-1]) / ratio, ratio * front[:-1]
        else:  # the linear front
            ahead = waiting
            n = self.grains[ahead].astype(float)
            passage = theory.front_arrival_time(n, alpha)
            speed = front_speed(n, passage, alpha)
        self.duration[ahead] = theory.pulse_length(n, alpha) / speed
        self.half[ahead] = self.lead + self.span * self.duration[ahead]
        self.passage[ahead] = passage
        # the record's end, the passage within one output interval (the track's resolution)
        self.until[waiting] = self.passage[waiting] + self.half[waiting] + self.lead
        # the bound: no wave outruns the column's fastest sound speed (front_reach) from the
        # pulse's front (its peak depth plus its length); before t_now it could not have come
        # within half a record of the grain, else it would have started then
        t_now, front = self._front(rows)
        reach = self.column.front_reach(front, t_end - t_now + self.half)
        bound = waiting & (reach >= self.grains)
        predicted = waiting & (self.passage - self.half <= t_end)
        starting = np.flatnonzero(predicted | bound)
        self.status[starting] = RECORDING
        self.start[starting] = np.minimum(self.passage - self.half, np.where(bound, t_now, np.inf))[starting]

    def _front(self, rows):
        """(t, depth) of the pulse's front at the track's last row: its deepest velocity peak
        so far plus the pulse's length there; (0, grain 1) before any row (the kick)."""
        if not len(rows):
            return 0.0, 1.0
        z = float(rows[:, 3].max())
        return float(rows[-1, 0]), z + float(theory.pulse_length(z, self.column.alpha))

    def sub_samples(self, t0, t1):
        """The fine times in (t0, t1] of the recording sensors, and their grains n, n + 1."""
        self._predict(t1)
        # a fine time within roundoff of an output is that output's (the interval before it)
        lo, hi = np.searchsorted(self.fine, [t0 * (1 + 1e-12), t1 * (1 + 1e-12)], side="right")
        block = np.minimum(self.fine[lo:hi], t1)
        recording = np.flatnonzero(self.status == RECORDING)
        if not len(recording) or not len(block):
            return (), ()
        grains = np.concatenate([self.grains[recording] - 1, self.grains[recording]])
        return block[block >= self.start[recording].min()], np.unique(grains)

    def observe_sub_samples(self, times, grains, w, v):
        for k in np.flatnonzero(self.status == RECORDING):
            n = self.grains[k]
            rows = times >= self.start[k]
            if not rows.any():
                continue
            at, below = np.searchsorted(grains, [n - 1, n])
            force = contact_force(self.column, np.full(rows.sum(), n), w[rows, at], w[rows, below])
            chunk = (times[rows], force, v[rows, at])
            self.records[k].append(chunk)
            self._done(k, *chunk)

    def _done(self, k, t, force, v):
        """Keep sensor k's largest samples; it is done ``lead`` + ``span`` durations after the
        later (as long after it as the record began before the predicted passage)."""
        for field, values in enumerate((force, v)):
            j = int(np.argmax(values))
            if values[j] > self.best[field, k]:
                self.best[field, k], self.t_best[field, k] = values[j], t[j]
        end = self.t_best[:, k].max() + self.lead + self.span * self.duration[k]
        self.until[k] = max(self.until[k], end)
        past = self.best[:, k] > np.array([force[-1], v[-1]])
        if t[-1] >= end and past.all():
            self.status[k] = DONE

    def _check_amplitude(self, n, v_max, t):
        """RunError if grain n's velocity maximum lies below MISSED times the peak track's
        where the peak passed it: the record saw the wake, not the pulse."""
        rows = self.track.recent(len(self.track.rows))
        z = np.maximum.accumulate(rows[:, 3])
        if len(rows) < 2 or n > z[-1]:
            return
        expected = float(np.interp(n, z, rows[:, 4]))
        if v_max < MISSED * expected:
            raise RunError(
                f"sensor at grain {n}: its velocity maximum {v_max:.3g} (record from t={t[0]:g} to "
                f"{t[-1]:g}) is below {MISSED:g} times the peak's {expected:.3g} at that depth: the record "
                f"missed the passage (PASSAGE_SPAN={self.span:g})"
            )

    def protected(self, times):
        """The shallowest grain (1-based) of the sensors not done at each of ``times``, up to
        each one's protection's end (inf where none)."""
        times = np.asarray(times, dtype=float)
        protect = np.full(len(times), np.inf)
        for k in np.flatnonzero(self.status != DONE)[::-1]:
            protect = np.where(times <= self.until[k], float(self.grains[k]), protect)
        return protect

    def result(self):
        """(maxima, trace); RunError naming the grain if a record began at its maximum or did
        not reach its end."""
        maxima, traces = [], []
        for k, n in enumerate(self.grains):
            if self.status[k] != DONE or not self.records[k]:
                raise RunError(
                    f"sensor at grain {n}: the run ended before its record did (status "
                    f"{['waiting', 'recording'][min(self.status[k], 1)]}); the pulse has not passed it"
                )
            t, force, v = (np.concatenate(parts) for parts in zip(*self.records[k], strict=True))
            seen = np.stack([force, v])[:, None, :]
            late = seen[:, 0, 0] >= seen[:, 0, :].max(axis=-1)
            if late.any() or len(t) < 3:
                raise RunError(
                    f"sensor at grain {n}: its {' and '.join(np.array(['force', 'velocity'])[late])} record "
                    f"from t={t[0]:g} to {t[-1]:g} begins at its maximum; the pulse passed before the "
                    f"record its peak track predicted (PASSAGE_SPAN={self.span:g})"
                )
            m, tr = record_result(np.array([n]), t, seen, trace=True)
            self._check_amplitude(n, m["v_max"].iloc[0], t)
            maxima.append(m)
            traces.append(tr)
        return pd.concat(maxima, ignore_index=True), pd.concat(traces, ignore_index=True)
