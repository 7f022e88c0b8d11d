// The one main() of mvrp_bench; the BM_* benchmarks live in the other files of this folder.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
