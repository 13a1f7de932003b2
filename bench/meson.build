# Benchmarks arrive with the algorithms (issue 3).
