// primer_bench: Google Benchmark suite of primer (docs/benchmarks.md, tools/bench.sh).
#include "bench_common.hpp"

int main(int argc, char** argv) {
  primer_bench::registerDynamics();
  primer_bench::registerTicks();
  primer_bench::registerComparators();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
