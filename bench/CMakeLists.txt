# (benchmarks are added here)
