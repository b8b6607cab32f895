// mvn_bench and cspace_bench: Google Benchmark micro-benchmarks (docs/performance.md).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
