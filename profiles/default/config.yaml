# Local defaults: Snakemake reads this profile by itself (profiles/default beside the
# Snakefile) unless another --workflow-profile is given.
#
# The machine is 1000 units of machine_share. Every job holds one (default-resources); the
# timing studies (work_precision, stability_map, stability_run_length,
# nonlinear_work_precision) ask for all 1000, so each runs alone: it waits until the running
# jobs end, and nothing starts beside it. Their wall times then mean something.
cores: all  # `snakemake paper` with no --cores uses every core
resources:
  - machine_share=1000
default-resources:
  - machine_share=1
# A run killed partway (SIGKILL, a lost terminal) leaves its lock (`snakemake --unlock` clears
# it) and may leave a job with some of its outputs written (each file is complete: every
# script writes through granular_column.pipeline.io, to a temporary file renamed into place),
# which Snakemake still marks incomplete. The next run reruns such a job instead of stopping
# on it; every finished job is kept (tests/test_fault.py).
rerun-incomplete: true
