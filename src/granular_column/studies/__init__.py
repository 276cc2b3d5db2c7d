"""Studies beyond the paper: speed against accuracy, and where the explicit methods break.

Two studies, each a set of plain functions (usable from a notebook; no Snakemake here):

* **Work-precision.** Every method is run on one task (the decay scene at one alpha) over a
  sweep of its accuracy setting: the time step of a fixed-step method, from its stability
  bound down; the tolerance of the others. Each point records the wall time and the error
  against an exact solution (the field, and the exponents beta1 and beta2 that the
  pipeline fits). :func:`work_precision` returns the table, :func:`pareto_front` marks the
  points no other point beats on both time and error.

* **Stability map.** The largest time step at which an explicit method stays stable is
  found by bisection on actual runs (:func:`stability_limit`), for columns of many sizes
  (:func:`stability_map`). A run starts from a random state filtered towards the fast modes
  (:func:`high_mode_state`; the paper's kick leaves them unexcited) and counts as stable if
  its energy stays below ``energy_growth`` times the initial one for ``periods`` periods
  of the column's fastest mode. Weak instabilities (Gear's, a narrow band of the
  fourth-order splitting) need long runs to show; :func:`predicted_limit` gives the step
  that a run of a given length can detect, from the method's one-step matrix.

Modules: ``variants`` (methods with fixed options, from the config), ``work_precision``
(the sweep), ``pareto`` (fronts), ``stability`` (bisection on runs), ``step_matrix``
(predictions from the one-step matrices).
"""
