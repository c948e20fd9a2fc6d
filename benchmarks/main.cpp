// The one main() of intentbody_bench; each benchmarks/*.cpp registers its benchmarks.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
