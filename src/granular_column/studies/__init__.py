"""Studies beyond the paper: speed against accuracy, and where the explicit methods break.

Three studies, each a set of plain functions (usable from a notebook; no Snakemake here):

* **Work-precision.** Every method is run on one task (the decay scene at one alpha) over a
  sweep of its accuracy setting: the time step of a fixed-step method, from its stability
  bound down; the tolerance of the others. Each point records the wall time and the error
  against an exact solution (the field, and the exponents beta1 and beta2 that the
  pipeline fits). :func:`work_precision` returns the table, :func:`pareto_front` marks the
  points no other point beats on both time and error. Each point's time is the median of
  repeated runs after a warm-up of the method on the task's own column (no JIT compilation
  is timed).

* **Work-precision on the nonlinear scene.** The same sweep on the Hertz column at a few
  kick strengths, with the peak velocity error too; no exact solution exists, so the
  reference is rkn4 extrapolated to a zero step (or, where that is not accurate enough,
  dop853 at its tightest tolerance), with its own error estimated.

* **Stability map.** The largest time step at which an explicit method stays stable is
  found by bisection on actual runs (:func:`stability_limit`), for columns of many sizes
  (:func:`stability_map`). A run starts from a random state filtered towards the fast modes
  (:func:`high_mode_state`; the paper's kick leaves them unexcited) and counts as stable if
  its energy stays below ``energy_growth`` times the initial one for ``periods`` periods
  of the column's fastest mode. Weak instabilities (Gear's, a narrow band of the
  fourth-order splitting) need long runs to show; :func:`predicted_limit` gives the step
  that a run of a given length can detect, from the method's one-step matrix.

Modules: ``variants`` (methods with fixed options, from the config; the warm-up),
``work_precision`` (the sweep, its timing, the decay task), ``nonlinear_precision`` (the
nonlinear task and its reference), ``pareto`` (fronts), ``stability`` (bisection on runs),
``step_matrix`` (predictions from the one-step matrices).
"""
