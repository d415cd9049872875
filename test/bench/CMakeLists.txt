# benchmarks: see transport
