// mvn_bench: Google Benchmark micro-benchmarks of the MVN core (docs/performance.md, "MVN").
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
