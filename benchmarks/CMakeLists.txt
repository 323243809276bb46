# Benchmarks are added by the layers that need them.
