# The same CI as every submission's: .ci/run on a fresh clone (install from constraints.txt,
# lint, the SLURM test cluster, pytest with the figure diff against results/).
name: ci
on:
  push:
  pull_request:
jobs:
  ci:
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: bash .ci/run
        # root: the SLURM test installs slurm-wlm and munge with apt and starts the daemons
        run: sudo --preserve-env=PATH,pythonLocation,CI bash .ci/run
      - name: Upload the figure diff (old | new | diff panels)
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: compare-diff
          path: compare-diff/
          if-no-files-found: ignore
