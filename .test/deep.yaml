# The deep scene at CI size (tests/test_deep_pipeline.py): N = 10^5, one alpha, front to 9e4.
# Merged over config.yaml: snakemake deep --configfile .test/deep.yaml --config results_dir=...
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
