# The small config: the whole paper pipeline in about a minute (two alphas, N = 2000).
# It is the quick config for development and the one that the SLURM test of CI
# (.ci/slurm_test.sh) runs through the cluster and locally, then compares:
#
#   snakemake paper --configfile .test/config.yaml --config results_dir=scratch/test
#
# Its numbers are not the paper's: the column is 5x shorter than the paper's N = 10^4, so
# the exponents are extrapolated from shallower depths. Table I is restricted to the two
# alphas of the decay scene (the table rule needs every alpha it lists).

results_dir: scratch/test

profiles:
  alpha: 2.0
  n_grains: 1000
  times: [50, 150, 250, 350]
  method: chebyshev
  options: {}

decay:
  alpha: [2.0, 3.0]
  n_grains: 2000
  interval: 10
  stop_depth: 1800
  method: chebyshev
  options: {}
  figure_alpha: 2.0
  fit:
    lags: [10, 20]
    z_min: [400, 200, 800]

collapse:
  alpha: [2.0, 3.0]
  n_grains: 2000
  depths: [400, 800, 1200, 1600]
  method: chebyshev
  options: {}
  x_range: [-12, 4]

# The deep scene at CI size (tests/test_deep_pipeline.py: N = 10^5, one alpha); the keys not
# given (interval, ahead, options) come from config.yaml. Part of `all`, not of `paper`.
deep:
  alpha: [2.0]
  n_grains: 100000
  stop_depth: 90000
  fit:
    lag: 10
    models: [free, 0.3333333333333333, 0.6666666666666666]
    p_bounds: [0.05, 2.0]
    z_min: [1000, 3000, 10000]
  figure:
    z_range: [100, 100000]

table:
  paper:
    - {alpha: 2.0, beta1: 0.136, beta2: 0.219}
    - {alpha: 3.0, beta1: 0.167, beta2: 0.189}

# Small studies, so that `snakemake all --configfile .test/config.yaml` stays quick too.
studies:
  work_precision:
    alpha: [2.0]
    reference: {method: chebyshev, options: {tol: 1.0e-13}}
    beta_target: 5.0e-4
    sweep:
      repeats: 1
      single_run_above_s: 1.0
      probe: 1.05
      start: 0.95
      ratio: 0.5
      max_points: 6
      target_error: 1.0e-6
      max_run_matvecs: 2.0e+8
    methods:
      - {method: rkn4}
      - {method: chebyshev, setting: tol, values: [1.0e-4, 1.0e-8, 1.0e-12]}
  stability:
    alpha: [3.0]
    n_grains: [100, 1000]
    test:
      periods: 50
      energy_growth: 10.0
      checks: 10
      rel_tol: 0.02
      seed: 0
      power: 4
    run_length:
      alpha: 3.0
      n_grains: 100
      periods: [10, 100]
    methods:
      - {method: verlet}
      - {method: rkn4}
