# Google Benchmark programs; results in doc/benchmarks.md.
