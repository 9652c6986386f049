// libFuzzer target: the control tick (control/primed_controller.hpp's controlTick) on a shipped
// model, tick after tick (tools/fuzz.sh). Built three times from this file, one model each:
// fuzz_tick_five_link, fuzz_tick_three_link, fuzz_tick_vlip (PRIMER_FUZZ_TICK_MODEL, fuzz/CMakeLists.txt).
//
// The input chooses one of the model's three controllers (its scenario's or the builder's
// defaults; with the thruster window, the exact prediction and round-robin sensitivities; unprimed)
// and drives a sequence of ticks: states on the (deformed) manifold perturbed, far off, NaN/Inf
// or huge, dt including <= 0, NaN, tiny and huge, and the run-time values the tick reads (μ, the
// stack's offsets, σ, a post-impact transition). After every tick the harness (tick_harness.cpp)
// checks the tick's contract; a broken invariant aborts with its message (docs/reliability.md,
// "Fuzzing the control tick"). tests/test_tick_corpus.cpp replays the committed corpus.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tick_harness.hpp"

#ifndef PRIMER_FUZZ_TICK_MODEL
#error "define PRIMER_FUZZ_TICK_MODEL as FiveLink, ThreeLink or Vlip (fuzz/CMakeLists.txt)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string broken =
      primer_fuzz::runTickInput(primer_fuzz::TickModel::PRIMER_FUZZ_TICK_MODEL, data, size);
  if (!broken.empty()) {
    std::fprintf(stderr, "fuzz_tick: the tick's contract is broken: %s\n", broken.c_str());
    std::abort();
  }
  return 0;
}
