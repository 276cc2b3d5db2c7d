"""What an experiment records: force and velocity sensors in a few grains of the column.

:class:`Sensors` is an observer for :func:`granular_column.solvers.observe`. At each of its
(evenly spaced) times it reads, at grains n (1-based depths),

* the force of contact n (below grain n) beyond its static load, :func:`contact_force`:
  for a ``HertzColumn`` [d_n]_+^alpha - n in units of m g (with gravity the static load
  s_n^alpha is n m g; without gravity [d_n]_+^alpha); for the linear ``Column``
  k_n (w_n - w_{n+1}), the same force in units of alpha epsilon m g, the limit of the
  Hertz force over alpha epsilon as epsilon -> 0;
* the velocity v_n (units of V for both).

It keeps the samples (2 x grains x times floats) and gives each sensor's maximum and its
time, interpolated by the parabola through the largest sample and its two neighbours
(:func:`granular_column.models.peak.peaks` on the time series), and optionally the trace.
Grains below the computed window are at rest (zero). A moving window keeps the sensors'
grains until the observer's last time (:meth:`Sensors.protected`: the record must go on past
the maximum, to show the pulse has passed); a grain dropped behind one all the same is an
error (``MovingWindowError``). A record may cover only the pulse's passage (one observer
per grain, each with its own times; or ``measure.passages.PassageSensors``, deciding them as the run goes).

Sampling. The parabola's error falls as h^4 in the sample interval h over the time the pulse
takes to pass a grain: 2-5 time units in the linear column (n = 10 .. 1000, alpha = 3/2),
0.3 for the solitary wave at epsilon = 1e4. Measured on the Hertz column (N = 10^4, against
the same run sampled at h/2 .. h/5, worst phase of the grid): at h = 0.02 the maxima are
within 4e-7 at epsilon <= 100 and 3e-5 at epsilon = 1e4 (there 1e-3 at h = 0.05; in the
linear limit at n = 10, 6e-2 at h = 1), their times within ~4e-5.
"""

import numpy as np
import pandas as pd

from granular_column.errors import ConfigError, MovingWindowError
from granular_column.models.peak import peaks

# The table of sensor maxima: one row per sensor grain n.
SENSOR_COLUMNS = ("n", "force_max", "t_force", "v_max", "t_v")


def check_grains(grains, deepest, where="grains"):
    """The sensor grains as an int array: integers in 1..deepest, strictly increasing; else
    ConfigError naming ``where``, the value and the allowed range."""
    values = np.asarray(grains, dtype=float).reshape(-1)
    whole = values.size > 0 and bool(np.all(np.isfinite(values) & (values == np.round(values))))
    if not whole or np.any(values < 1) or np.any(values > deepest) or np.any(np.diff(values) <= 0):
        raise ConfigError(
            f"{where}={np.asarray(grains).reshape(-1).tolist()} must be strictly increasing whole "
            f"grain numbers (1-based depths) in 1..{deepest}"
        )
    return values.astype(int)


def contact_force(column, grains, w_n, w_below):
    """Force of contact n beyond its static load (module docstring) from w_n and w_{n+1}."""
    k = getattr(column, "springs", None)
    if k is not None:  # linear column: k_n (w_n - w_{n+1})
        return k[grains - 1] * (w_n - w_below)
    x = column.epsilon * (w_n - w_below)
    if not column.gravity:
        return np.maximum(x, 0.0) ** column.alpha
    load = grains.astype(float)  # the static load s_n^alpha = n
    r = x / column.static_overlap[grains - 1]
    closed = r > -1
    # d^alpha - s^alpha = n ((1 + r)^alpha - 1), without the cancellation of two O(n) terms
    beyond = load * np.expm1(column.alpha * np.log1p(np.where(closed, r, 0.0)))
    return np.where(closed, beyond, -load)  # an open contact carries no force


class Sensors:
    """Observer: force beyond the static load and velocity at grains ``grains`` (1-based) of
    ``column`` at ``times`` (evenly spaced, among the run's). ``result()``: (maxima, trace),
    the table ``SENSOR_COLUMNS`` (one row per grain) and, with ``trace=True``, every sample
    as a table (t, n, force, v), else None."""

    def __init__(self, column, grains, times, trace=False):
        self.column = column
        self.grains = check_grains(grains, column.n_grains, "Sensors: grains")
        self.times = np.asarray(times, dtype=float).reshape(-1)
        if self.times.size < 3:
            raise ConfigError(f"Sensors: times must hold at least 3 samples, got {self.times.size}")
        spacing = np.diff(self.times)
        if not np.allclose(spacing, spacing.mean(), rtol=1e-9, atol=0.0):
            raise ConfigError(
                "Sensors: times must be evenly spaced (the parabola through three samples), "
                f"got spacings from {spacing.min():g} to {spacing.max():g}"
            )
        self.trace = trace
        self.index = self.grains - 1  # 0-based
        self.samples = np.empty((2, len(self.grains), len(self.times)))  # force, v
        self.count = 0

    def protected(self, times):
        """The shallowest grain (1-based) a moving window must keep at each of ``times``: the
        shallowest sensor's (its contact reads the grain below it too) until this observer's
        last time, none after."""
        times = np.asarray(times, dtype=float)
        return np.where(times <= self.times[-1], float(self.grains[0]), np.inf)

    def observe(self, t, first, w, v):
        index = self.index - first
        if index[0] < 0:
            raise MovingWindowError(
                f"Sensors: grain(s) {self.grains[index < 0].tolist()} dropped behind the moving "
                f"window at t={t:g} (its first grain is {first + 1}); sensors need the growing window"
            )
        # grains below the computed ones are at rest: take(clip) then zero them
        w_n = w.take(index, mode="clip") * (index < len(w))
        w_below = w.take(index + 1, mode="clip") * (index + 1 < len(w))
        self.samples[0, :, self.count] = contact_force(self.column, self.grains, w_n, w_below)
        self.samples[1, :, self.count] = v.take(index, mode="clip") * (index < len(v))
        self.count += 1

    def passed(self):
        """Whether each sensor's largest sample lies above its last one: the pulse has passed
        (a maximum at the last sample may still be rising; a grain that never moved has none);
        shape (2, grains): force, velocity."""
        seen = self.samples[..., : self.count]
        return seen.max(axis=-1) > seen[..., -1]

    def arrived(self):
        """Whether each sensor's largest sample lies above its first one: the record began
        before the maximum; shape (2, grains) as :meth:`passed`."""
        seen = self.samples[..., : self.count]
        return seen.max(axis=-1) > seen[..., 0]

    def result(self):
        if self.count < 3:
            raise ConfigError(f"Sensors: the run reached {self.count} of its times; it needs 3")
        return record_result(self.grains, self.times, self.samples[..., : self.count], self.trace)


def record_result(grains, times, seen, trace=False):
    """(maxima, trace) of the records ``seen`` (force, v; shape (2, grains, samples)) of
    ``grains`` taken at the first of the evenly spaced ``times``: the table SENSOR_COLUMNS
    (the parabola through each largest sample and its neighbours) and, with ``trace``, every
    sample as a table (t, n, force, v), else None."""
    count = seen.shape[-1]
    position, value = peaks(seen.reshape(-1, count))  # 1-based sample numbers
    spacing = (times[-1] - times[0]) / (len(times) - 1)
    when = (times[0] + (position - 1) * spacing).reshape(2, -1)
    value = value.reshape(2, -1)
    columns = (grains, value[0], when[0], value[1], when[1])
    maxima = pd.DataFrame(dict(zip(SENSOR_COLUMNS, columns, strict=True)))
    if not trace:
        return maxima, None
    table = pd.DataFrame(
        {
            "t": np.repeat(times[:count], len(grains)),
            "n": np.tile(grains, count),
            "force": seen[0].T.ravel(),
            "v": seen[1].T.ravel(),
        }
    )
    return maxima, table


def passage(trace, maxima, before=2.0, after=4.0, level=0.01, points=200):
    """The part of a trace (``Sensors.result()``) each sensor needs for a figure: the pulse's
    passage, from ``before`` rise times ahead of its force maximum to ``after`` rise times
    behind it (the rise time: from the first sample above ``level`` times the maximum to the
    maximum), thinned evenly to at most ``points`` samples per sensor."""
    kept = []
    for n, t_max, f_max in maxima[["n", "t_force", "force_max"]].itertuples(index=False):
        sensor = trace[trace["n"] == n]
        rise = t_max - sensor["t"][sensor["force"] > level * f_max].iloc[0]
        near = sensor[sensor["t"].between(t_max - before * rise, t_max + after * rise)]
        kept.append(near.iloc[:: max(1, int(np.ceil(len(near) / points)))])
    return pd.concat(kept, ignore_index=True)


def decay_exponents(depths, amplitudes):
    """Decay exponents -d ln A / d ln n of amplitudes at increasing depths: the least-squares
    fit over every depth, and the local one between each pair of neighbours. Returns a table
    (n_from, n_to, points, exponent); NaN where an amplitude is (NaN: not measured there)."""
    n = np.asarray(depths, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    spans = [(0, len(n))] if len(n) >= 2 else []  # the fit over every depth...
    if len(n) > 2:
        spans += [(i, i + 2) for i in range(len(n) - 1)]  # ...and between neighbours
    rows = []
    for lo, hi in spans:
        x, y = np.log(n[lo:hi]), np.log(a[lo:hi])
        exponent = -np.polyfit(x, y, 1)[0] if np.all(np.isfinite(y)) else np.nan
        rows.append({"n_from": n[lo], "n_to": n[hi - 1], "points": hi - lo, "exponent": exponent})
    return pd.DataFrame(rows, columns=["n_from", "n_to", "points", "exponent"])


def sensor_exponents(maxima, track):
    """The decay of one run's sensor maxima with depth (:func:`decay_exponents` of force_max
    and v_max), beside the snapshot maxima's (the peak track's v_max at the same depths,
    interpolated in log-log; NaN at depths the track does not cover). Returns the rows of
    both, with a column ``quantity``: 'sensor force_max', 'sensor v_max', 'track v_max'."""
    n = maxima["n"].to_numpy(dtype=float)
    z, v = track["z_v"].to_numpy(dtype=float), track["v_max"].to_numpy(dtype=float)
    inside = (n >= z[0]) & (n <= z[-1])
    snapshot = np.where(inside, np.exp(np.interp(np.log(n), np.log(z), np.log(v))), np.nan)
    tables = []
    for quantity, amplitude in (
        ("sensor force_max", maxima["force_max"]),
        ("sensor v_max", maxima["v_max"]),
        ("track v_max", snapshot),
    ):
        tables.append(decay_exponents(n, amplitude).assign(quantity=quantity))
    table = pd.concat(tables, ignore_index=True)
    return table[["quantity", "n_from", "n_to", "points", "exponent"]]
