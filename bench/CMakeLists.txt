# Google Benchmark programs, one per module: speed and memory targets live here, never in tests.
