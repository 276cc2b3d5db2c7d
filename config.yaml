# Configuration of the paper pipeline. Every block is one scene: it models only the
# grains, the times and the accuracy that its figures need. Validated against
# workflow/schemas/config.schema.yaml and granular_column.scenes.check_config.

# Where every output goes (CI writes a second run elsewhere and compares).
results_dir: results

# Figs 1-2: the paper's column, N = 10^3, snapshots at the paper's times. With Eq. (3)
# the front reaches the bottom at t ~ 237, so t = 250 and 350 include the reflection;
# the figures and captions say so, the times stay as the paper gives them.
profiles:
  alpha: 2.0
  n_grains: 1000
  times: [50, 150, 250, 350]
  method: chebyshev  # exact; four snapshots cost well under a second
  options: {}  # the defaults: tol = 1e-12 per output interval

# Figs 3-6 and Table I: N = 10^4, the peaks every `interval` until the front reaches
# `stop_depth`, at every alpha of the grid (it includes Table I's 1.5, 2, 3, 4, 5).
decay:
  alpha: [1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0]
  n_grains: 10000
  interval: 10
  stop_depth: 9000
  method: chebyshev  # exact to `tol` per interval, with the active window
  options: {}  # the defaults: tol = 1e-12 per output interval
  figure_alpha: 2.0  # the alpha of Figs 3-4
  fit:
    # The local exponent uses two maxima `lag` apart and is fitted for z >= z_min.
    # The first lag and first z_min give the value; the others give the error bar.
    lags: [10, 20]
    z_min: [1000, 500, 2000]

# Fig 7: snapshots when the front z0(t) is at each depth, rescaled by Section IV.
collapse:
  alpha: [1.5, 3.0, 5.0]
  n_grains: 10000
  depths: [1000, 2000, 3000, 4000, 5000, 6000, 7000, 8000, 9000]
  method: chebyshev
  options: {}  # the defaults: tol = 1e-12 per output interval
  x_range: [-12, 4]  # the part of the rescaled pulse that is kept and plotted

# Table I of the paper, to compare with.
table:
  paper:
    - {alpha: 1.5, beta1: 0.101, beta2: 0.268}
    - {alpha: 2.0, beta1: 0.136, beta2: 0.219}
    - {alpha: 3.0, beta1: 0.167, beta2: 0.189}
    - {alpha: 4.0, beta1: 0.187, beta2: 0.194}
    - {alpha: 5.0, beta1: 0.200, beta2: 0.202}
