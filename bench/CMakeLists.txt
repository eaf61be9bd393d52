# Benchmark programs (Google Benchmark); figures go into docs/benchmarks.md, never into tests.
