"""The step check of a fixed-step run, for any stepper: the step error of what the run
measures, estimated from companion runs and refused above a tolerance (StepTooCoarseError).

The caller gives ``run(options, count)``, which measures the first ``count`` outputs of the
run (all with None) under a stepper's ``options`` as a table, the run's own table ``values``,
its ``options``, the columns to check and the tolerance (relative). Two routes:

* ``"coarse"`` (the default here): Richardson against a coarser companion. The run again at
  r dt (r = min(2, STABLE_MARGIN stable_dt / dt), the step control's steps per passage over r:
  ``step_control.refined_options``), and

      error(dt) ~ |q(r dt) - q(dt)| / (r^p - 1),

  p the method's order on these quantities (ORDERS, measured: docs/solvers.md "Step check"),
  times SAFETY. The order is checked on the first ORDER_FRACTION of the outputs, run once
  more at dt / 2: there the ratio of the two differences gives the observed order p_obs
  (:func:`observed_order`), and the estimate divides by r^min(p, p_obs) - 1. The companion
  costs 1 / r of a run and the order check 2 ORDER_FRACTION.
* ``"doubling"``: the run again at dt / 2 (and twice the steps per passage); the estimate is
  |q(dt) - q(dt/2)|, as the scenes checked before (a second run at twice the steps).

A companion at r dt cannot see a jump of the measurement itself between the run's solution
and the true one (a peak read at a grain's midpoint changes grain): dt / 2 may lie on the true
side, r dt lies on the run's. The caller's ``jumps`` adds it: ``jumps(values, companion,
estimate)`` gets the run's values, the coarse companion's whole table (its readings across
the tie, ``measure.peaks.tie_jumps``) and the smooth estimate (rows x columns), and returns
the relative jump to add to each row's and column's estimate (0 where no reading lies within
its error of a tie). The estimate then covers a reference at any smaller step on either side,
and is above some runs' errors: at ties that no smaller step crosses, and by SAFETY.
:func:`check_step` therefore takes a coarse estimate above the tolerance for no verdict: the
doubling route decides there (``scenes.track_check.STEP_ROUTE``; docs/solvers.md "Step check").

The coarse route falls back to doubling, never passes silently, when the coarse step would be
unstable or too close to the run's (r < MIN_RATIO), when the coarse run fails (a RunError:
unstable, a window's check), when more rows than ``max_ties`` are not comparable with it,
when the order cannot be measured or lies below MIN_ORDER, or for a method without a
measured order. :class:`StepCheck` records which route decided and why.

A moving window's cuts are checked by the same companions: each runs under the self-check
shadow's cut rule (:func:`companion_options`: twice the margins, ``window.check``), so that its
difference from the run holds what the cuts change as well as the step. A run so checked needs
no shadow of its own (:func:`checked_options`: check_fraction 0), which was more than half of
its work: the step check's estimate bounds the step's error and the cuts' together.

The companions need only the run's options, so the first (the coarse one, or dt / 2 for the
doubling route) may run beside the run, in a thread: :class:`Companions` wraps ``run``, starts
it and hands its table to the check (the kernels release the GIL). The tables are the same
with one worker or more, as long as ``run(options, None)`` is the whole run as planned, not
cut to the run's table (``scenes.track_check.companion_run``).

Which rows compare is the caller's (``compare``: the run's table and the companion's to an
array of relative deviations, rows x columns, NaN where a row is not comparable, e.g. a peak
that lies on another lobe; ``measure.peaks.track_deviation``); at most ``max_ties`` of the
rows (a fraction; at least one row) may be NaN.
"""

import math
import threading
from dataclasses import dataclass, replace

import numpy as np

from granular_column.errors import ConfigError, RunError, StepTooCoarseError
from granular_column.solvers.step_control import refined_options
from granular_column.solvers.window.check import SHADOW_STRETCH

# The methods' orders on the peak quantities (z_w, w_max, z_v, v_max) of a conservative run,
# measured (benchmarks/bench_step_check.py, docs/solvers.md "Step check"): rkn4's 4, the
# scenes' method. The others take the doubling route unless the caller gives ``order``: verlet's
# and rk4's estimates fell below the true error by more than SAFETY covers (rk4 while its order
# check passed). A damped law drops the kick-drift methods to first order (the steppers' module
# docstring).
ORDERS = {"rkn4": 4.0}
# The factor the estimate is multiplied by: rkn4's measured Richardson estimate / true error
# over the scenes' epsilons, steps and pulse_steps stayed above 1 / SAFETY (docs/solvers.md)
SAFETY = 2.0
# The coarse step's largest fraction of the stable step (rounding must not lift it above)
STABLE_MARGIN = 0.999
# Below this step ratio the coarse companion's difference is too small a multiple of the error
MIN_RATIO = 1.05
# The stretch of outputs (a fraction, at least ORDER_OUTPUTS) that the order check reruns at dt / 2
ORDER_FRACTION = 0.1
ORDER_OUTPUTS = 3
# The least observed order that the coarse route takes (below: outside the asymptotic range)
MIN_ORDER = 1.0
# Differences below this (relative) are rounding, not step error: no order is read from them
NOISE = 1e-12


@dataclass(frozen=True)
class StepCheck:
    """What a step check found: the ``route`` that decided ("coarse" or "doubling"), the
    largest ``estimate`` of the relative step error, the column and row where it lies, the
    run's and the companion's values there, the companion's step ``ratio`` (r, or 1/2), the
    observed ``order`` (coarse route) and why the coarse route was not taken (``fallback``)."""

    route: str
    estimate: float
    quantity: str
    row: int
    value: float
    companion: float
    ratio: float
    order: float | None = None
    fallback: str | None = None
    by_quantity: dict | None = None  # the largest estimate of each column
    estimates: np.ndarray | None = None  # every row's and column's estimate (jumps included)
    label: str = ""  # the row, as the caller's ``label`` names it
    jumps: np.ndarray | None = None  # the tie jumps added to ``estimates`` (coarse route, ``jumps``)
    ties: tuple = ()  # the rows that took a tie's jump


def relative_deviation(values, companion):
    """|values - companion| / |companion|, row by row (the default ``compare``)."""
    values, companion = np.asarray(values, dtype=float), np.asarray(companion, dtype=float)
    return np.abs(values - companion) / np.maximum(np.abs(companion), 1e-300)


def observed_order(coarse, half, ratio):
    """The order p at which a coarse difference |q(r dt) - q(dt)| and a fine one
    |q(dt) - q(dt/2)| stand in the ratio (r^p - 1) / (1 - 2^-p) (increasing in p); None if
    either is rounding (NOISE)."""
    if not (coarse > NOISE and half > NOISE):
        return None
    target = coarse / half
    lo, hi = 1e-3, 16.0
    f = lambda p: (ratio**p - 1) / (1 - 2.0**-p)  # noqa: E731
    if target <= f(lo):
        return 0.0
    if target >= f(hi):
        return hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < target else (lo, mid)
    return 0.5 * (lo + hi)


def estimate_step_error(
    run,
    values,
    options,
    quantities,
    *,
    method,
    stable_dt=None,
    order=None,
    compare=None,
    max_ties=0.0,
    route="coarse",
    label=None,
    jumps=None,
):
    """The step error of the run ``values`` (its table) by ``route`` (module docstring);
    returns a :class:`StepCheck`. ``stable_dt``: the run's stable step (the coarse route needs
    it); ``order``: the method's order on these quantities (default ORDERS[method]);
    ``label(row)``: a row's name in messages (default "output <row>"); ``jumps``: the
    measurement's jumps at ties (module docstring; coarse route)."""
    if "dt" not in options:
        raise ConfigError(f"a step check needs a fixed-step method with a dt option, got method={method!r}")
    if route not in ("coarse", "doubling"):
        raise ConfigError(f"route={route!r}: a step check's route is 'coarse' or 'doubling'")
    compare = relative_deviation if compare is None else compare
    quantities = list(quantities)
    main = np.asarray(values[quantities], dtype=float)
    count = len(main)
    order = ORDERS.get(method) if order is None else order
    reason = _coarse_refusal(route, options, stable_dt, order)
    if reason is None:
        ratio = coarse_ratio(options, stable_dt)
        # the order check first: a coarse companion started ahead (Companions) may still run
        half = _measure(run, companion_options(options), order_check_count(count), quantities)
        try:
            coarse, coarse_table = _measure(
                run, companion_options(options, 1 / ratio), count, quantities, True, True
            )
        except (RunError, ConfigError) as error:  # unstable, or refused as above the bound
            reason = f"the coarse run at {ratio:.4g} dt failed ({type(error).__name__}: {error})"
    if reason is None:
        try:
            fine = _deviations(compare, main[: len(half)], half, max_ties, "dt / 2", options, method)
            deviation = _deviations(compare, coarse, main, max_ties, f"{ratio:.4g} dt", options, method)
        except StepTooCoarseError as error:  # more ties than max_ties: the companion's, or dt / 2's
            reason = f"the coarse route's outputs are not comparable ({error})"
    if reason is None:
        p_obs = observed_order(np.nanmax(deviation[: len(half)]), np.nanmax(fine), ratio)
        if p_obs is None or p_obs < MIN_ORDER:
            reason = f"the observed order {p_obs} on the first {len(half)} outputs is below {MIN_ORDER:g}"
        else:
            estimate = SAFETY * deviation / (ratio ** min(order, p_obs) - 1)
            jump = None
            if jumps is not None:
                jump = np.zeros_like(estimate)
                jump[:] = np.asarray(jumps(main[: len(estimate)], coarse_table, estimate), dtype=float)
                estimate = estimate + jump
            return _result("coarse", estimate, quantities, main, coarse, ratio, p_obs, None, label, jump)
    half = _measure(run, companion_options(options), count, quantities, whole=True)
    deviation = _deviations(compare, main, half, max_ties, "dt / 2", options, method)
    return _result("doubling", deviation, quantities, main, half, 0.5, None, reason, label)


def companion_options(options, factor=2):
    """The options of a companion of the run under ``options`` at ``factor`` times finer steps
    (``step_control.refined_options``); with a moving window no shadow, and the shadow's cut
    rule (SHADOW_STRETCH times the run's ``cut_stretch``): its difference from the run then
    holds what the cuts change besides the step (module docstring)."""
    stretch = SHADOW_STRETCH * options.get("cut_stretch", 1.0)
    return refined_options(options, factor, shadow=False, cut_stretch=stretch)


def checked_options(options):
    """The options of a run that a step check checks: under a moving window, no shadow
    (check_fraction 0) unless ``options`` give one, since the check's companions run the
    shadow's cut rule (:func:`companion_options`)."""
    if options.get("window") == "moving":
        return {"check_fraction": 0.0, **options}
    return dict(options)


def coarse_ratio(options, stable_dt):
    """The coarse companion's step over the run's: r = min(2, STABLE_MARGIN stable_dt / dt)."""
    return min(2.0, STABLE_MARGIN * stable_dt / options["dt"])


def first_companion(options, *, method, route="coarse", stable_dt=None, order=None):
    """The options of the whole-run companion that the check by ``route`` runs first: the
    coarse one at r dt, or the run at dt / 2 where the coarse route cannot be taken. They
    depend on the run's options alone, so the companion may run beside the run
    (:class:`Companions`)."""
    order = ORDERS.get(method) if order is None else order
    if _coarse_refusal(route, options, stable_dt, order) is None:
        return companion_options(options, factor=1 / coarse_ratio(options, stable_dt))
    return companion_options(options)


class CompanionStopped(Exception):
    """A companion run stopped because the run it checks ended without it (Companions)."""


class Companions:
    """A step check's ``run(options, count)`` whose whole-run companions may start before the
    run itself ends: :meth:`start` runs ``run(options, None)`` in a thread of its own (with
    ``workers`` of 2 or more; with 1 it does nothing), and a later call with the same options
    for the whole run takes that table. Every table is the one ``run`` gives, whichever thread
    ran it, so the check is the same with any ``workers`` (the kernels release the GIL).

    ``stop``: an event that ``run`` watches (it raises at its next output once it is set, e.g.
    through ``observe``'s ``progress``). Leaving the ``with`` block sets it, so that a
    companion whose run failed or that no check took does not run on."""

    def __init__(self, run, workers=1, stop=None):
        workers = int(workers)
        if workers < 1:
            raise ConfigError(f"workers must be an integer >= 1, got workers={workers!r}")
        self.run, self.workers = run, workers
        self.stop = threading.Event() if stop is None else stop
        self._started = {}  # options' key -> [thread, table or None, error or None]

    def start(self, options):
        """Start the whole run under ``options`` beside the caller (with ``workers`` >= 2)."""
        if self.workers < 2 or _key(options) in self._started:
            return
        slot = [None, None, None]

        def work():
            try:
                slot[1] = self.run(options, None)
            except BaseException as error:  # noqa: BLE001  (raised where the table is taken)
                slot[2] = error

        slot[0] = threading.Thread(target=work, name="step-check companion", daemon=True)
        self._started[_key(options)] = slot
        slot[0].start()

    def __call__(self, options, count=None):
        slot = self._started.pop(_key(options), None) if count is None else None
        if slot is None:
            return self.run(options, count)
        slot[0].join()
        if slot[2] is not None:
            raise slot[2]
        return slot[1]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop.set()
        for thread, _, _ in self._started.values():
            thread.join()
        self._started.clear()
        return False


def _key(options):
    return repr(sorted(options.items()))


def order_check_count(count):
    """How many of a run's ``count`` outputs the coarse route reruns at dt / 2 to read its
    order: the first ORDER_FRACTION, at least ORDER_OUTPUTS."""
    return min(count, max(ORDER_OUTPUTS, math.ceil(ORDER_FRACTION * count)))


def check_step(run, values, options, tol, quantities, *, method, **kwargs):
    """:func:`estimate_step_error`, and StepTooCoarseError naming the quantity, the values,
    the estimate, the route and the tolerance if the estimate exceeds ``tol``. A coarse
    estimate above ``tol`` is no verdict: the doubling route decides (its ``fallback`` says
    so), since the coarse route's SAFETY reads most runs at twice their error or more."""
    quantities = list(quantities)
    check = estimate_step_error(run, values, options, quantities, method=method, **kwargs)
    if check.estimate > tol and check.route == "coarse":  # what Richardson cannot pass, dt / 2 decides
        jump = "" if check.row not in check.ties else ", a tie's jump included"
        above = (
            f"the coarse estimate {check.estimate:.3g} ({check.quantity} at {check.label}{jump}) is above it"
        )
        doubling = estimate_step_error(
            run, values, options, quantities, method=method, **{**kwargs, "route": "doubling"}
        )
        check = replace(doubling, fallback=above)
    if check.estimate > tol:
        why = "" if check.fallback is None else "; " + check.fallback
        if options.get("window") == "moving":
            why += "; its companions cut the window as its shadow does: the cuts' error included"
        raise StepTooCoarseError(
            f"{method} at dt={options['dt']:g}: {check.quantity} at {check.label} is "
            f"{check.value:.10g}, {check.companion:.10g} at dt/2: an estimated step error of "
            f"{check.estimate:.3g} (relative, {check.route} check{why}), above "
            f"the tolerance {tol:g}; lower the step (dt_fraction)"
        )
    return check


def _coarse_refusal(route, options, stable_dt, order):
    """Why the coarse route cannot be taken (None: it can)."""
    if route != "coarse":
        return "the doubling route was asked for"
    if order is None:
        return "the method has no measured order (ORDERS)"
    if stable_dt is None:
        return "no stable step was given"
    if STABLE_MARGIN * stable_dt / options["dt"] < MIN_RATIO:
        return f"a coarser step is unstable: stable_dt / dt = {stable_dt / options['dt']:.4g}"
    return None


def _measure(run, options, count, quantities, table=False, whole=False):
    """The first ``count`` rows of ``quantities`` of ``run(options, count)``; with ``whole``,
    of the whole run, ``run(options, None)``. With ``table``, also the table, cut to them."""
    values = run(options, None if whole else count)
    measured = np.asarray(values[quantities], dtype=float)[:count]
    return (measured, values.iloc[: len(measured)]) if table else measured


def _deviations(compare, values, companion, max_ties, where, options, method):
    """compare(values, companion) over their common rows; StepTooCoarseError if more rows than
    ``max_ties`` (a fraction, at least one) are not comparable (NaN)."""
    n = min(len(values), len(companion))
    deviation = np.asarray(compare(values[:n], companion[:n]), dtype=float)
    ties = np.isnan(deviation).any(axis=1)
    if ties.sum() > max(1, max_ties * n):
        raise StepTooCoarseError(
            f"{method} at dt={options['dt']:g}: {int(ties.sum())} of {n} outputs are not comparable with "
            f"the run at {where} (first output {int(np.argmax(ties))}), more than max_ties={max_ties:g} "
            f"allows; lower the step (dt_fraction)"
        )
    return np.where(np.isnan(deviation), 0.0, deviation)


def _result(route, estimate, quantities, main, companion, ratio, order, fallback, label, jump=None):
    row, col = np.unravel_index(np.argmax(estimate), estimate.shape)
    name = f"output {row}" if label is None else label(int(row))
    return StepCheck(
        route=route,
        estimate=float(estimate[row, col]),
        quantity=quantities[col],
        row=int(row),
        value=float(main[row, col]),
        companion=float(companion[row, col]),
        ratio=ratio,
        order=order,
        fallback=fallback,
        by_quantity={q: float(e) for q, e in zip(quantities, estimate.max(axis=0), strict=True)},
        estimates=estimate,
        label=name,
        jumps=jump,
        ties=() if jump is None else tuple(int(r) for r in np.flatnonzero((jump > 0).any(axis=1))),
    )
