# Local defaults: Snakemake reads this profile by itself (profiles/default beside the
# Snakefile) unless another --workflow-profile is given.
#
# The timing studies (work_precision, stability_map, stability_run_length) each ask for
# timing_lock=1; only one unit exists, so they run one at a time and never beside another
# timing study. Other jobs may still share the machine with them: run `snakemake all
# --cores 1` if the studies' wall times must be clean.
cores: all  # `snakemake paper` with no --cores uses every core
resources:
  - timing_lock=1
