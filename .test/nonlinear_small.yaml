# The nonlinear scene at CI size (tests/test_nonlinear_pipeline.py): N = 2000, two epsilons, the
# damped runs of two materials, merged over config.yaml with --configfile. Its outputs are diffed with
# tests/baselines/nonlinear_small/ (regenerate: see that test's docstring).
nonlinear:
  alpha: 1.5
  n_grains: 2000
  epsilon: [1.0, 100.0]
  interval: 10
  stop_depth: 1500
  samples: 10
  sensors: [10, 100, 1000]
  sensor_interval: 0.02
  figure_sensors: [1.0, 100.0]
  method: rkn4
  dt_fraction: 0.9
  options: {pulse_steps: 16}
  peak_tol: 1.0e-4
  linear: {method: chebyshev, options: {}}
  tolerances: [0.01, 0.1]
  axis_material: steel
  speeds: [1.0e-3, 1.0e-2, 0.05]
  # two materials, each at both epsilons (steel's speeds lie between them, PTFE's slowest below)
  losses:
    materials: [steel, ptfe]
    restitution_sweep: {values: [0.9, 0.98], speed: 1.0}
    tolerance: 0.1
    stop_change: 0.15
    interval: 0.02
    growth: 0.002
    method: rk4
    options: {}
    dt_fraction: 0.9
  # the loss map on two epsilons and two taus, in the scene's column
  loss_map:
    epsilon: [1.0, 100.0]
    tau: [3.0e-3, 3.0e-2]
    columns:
      - {min_tau: 1.0e-3, n_grains: 2000, stop_depth: 1500, options: {pulse_steps: 12}}
  # the work-precision study at eps = 1 (its accuracy file is diffed): its reference, dop853 at
  # reference_rtol, is known to 8e-13 there (at eps = 100 to 1e-10: a contact opens), so a move of
  # the reference by up to its own error, on a CPU whose BLAS rounds dop853's steps differently,
  # stays below the diff's atol of 1e-12
  work_precision:
    epsilon: [1.0]
    stop_depth: 600
    reference_fraction: 0.1
    sweep: {repeats: 1, single_run_above_s: 2.0, probe: 0, start: 0.95, ratio: 0.5, max_points: 6, target_error: 1.0e-9, max_run_matvecs: 2.0e+8}
    methods:
      - {method: verlet}
      - {method: rkn4}
# The deep version at CI size: N = 20000 (its linear prediction the deep scene's alpha = 1.5
# run, also at N = 20000), the moving window, both epsilons to depth 17800
deep:
  alpha: [1.5]
  n_grains: 20000
  stop_depth: 18000
  fit: {z_min: [1000, 10000]}
  figure: {z_range: [100, 20000]}
nonlinear_deep:
  n_grains: 20000
  epsilon: [1.0, 100.0]
  stop_depth: 17800
  sensors: [10, 100, 1000, 10000]
  epsilon_options: []  # config.yaml's name epsilons this scene does not run
  speed_runs: [1.0e-2]  # one speed at its own epsilon (14.7964 on steel), a deep-only epsilon
