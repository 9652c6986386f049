// primer_tick_instructions: the machine instructions of the primer tick, a measure the host's load
// does not move (docs/benchmarks.md; tools/bench.sh --instructions runs it under callgrind).
//
//   valgrind --tool=callgrind --instr-atstart=no primer_tick_instructions MODEL [PASSES]
//
// replays BM_TickTabulated_<MODEL>'s ticks (replayStates, bench_setup.hpp: the zero-dynamics
// table with 40 nodes, the governor's σ carried from tick to tick) once to fill the table, then
// PASSES times (default 3) with callgrind's instrumentation on, and prints the ticks counted and
// the node evaluations per tick; callgrind's "Collected" line divided by the ticks is the
// instructions per tick. Run natively it prints the wall time per tick instead of nothing.
#include <chrono>
#include <cstdlib>
#include <iostream>

#include "bench_setup.hpp"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else  // the count needs Debian's valgrind package (tools/bench.sh --instructions installs it)
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#define PRIMER_NO_CALLGRIND
#endif

int main(int argc, char** argv) {
  using namespace primer_bench;
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: primer_tick_instructions vlip|three_link|five_link [passes]\n";
    return 2;
  }
  const std::string name = argv[1];
  if (name != "vlip" && name != "three_link" && name != "five_link") {
    std::cerr << "primer_tick_instructions: unknown model '" << name << "'\n";
    return 2;
  }
  const int passes = argc == 3 ? std::atoi(argv[2]) : 3;
  if (passes < 1) {
    std::cerr << "primer_tick_instructions: passes must be a positive integer\n";
    return 2;
  }
#ifdef PRIMER_NO_CALLGRIND
  std::cerr << "primer_tick_instructions: built without valgrind/callgrind.h; callgrind collects nothing\n";
#endif
  const Setup s = makeSetup(name);
  const std::vector<TickState>& states = replayStates(s);
  primer::PrimedController c = s.c();
  c.governor.params.table_nodes = 40;  // as BM_TickTabulated
  primer::PrimedControllerData d(c);
  const auto run = [&] {
    for (const TickState& t : states) {
      const primer::Status st = replayTick(s, c, d, t);
      if (st != primer::Status::Ok && st != primer::Status::Infeasible) {
        std::cerr << "primer_tick_instructions: " << name << ": control tick failed: " << primer::toString(st) << "\n";
        std::exit(1);
      }
    }
  };
  run();  // fills the table: the count is of a running controller, not of its first step
  const long evaluations0 = d.primer.table.nodeEvaluations();
  const auto t0 = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  for (int p = 0; p < passes; ++p) run();
  CALLGRIND_STOP_INSTRUMENTATION;
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  const long ticks = long(states.size()) * passes;
  std::cout << name << " ticks " << ticks << " node_evaluations_per_tick "
            << double(d.primer.table.nodeEvaluations() - evaluations0) / double(ticks) << " ns_per_tick "
            << ns / double(ticks) << "\n";
  return 0;
}
