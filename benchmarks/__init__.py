"""The project's benchmarks: each ``python -m benchmarks.<name>`` prints its tables and appends a
record to ``benchmarks/results/``; ``python -m benchmarks compare`` compares the latest record of
each with the one before it (docs/benchmarks.md)."""
