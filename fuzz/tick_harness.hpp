#pragma once
// The control tick's fuzz harness (fuzz/tick_harness.cpp), shared by the libFuzzer targets
// fuzz_tick_five_link, fuzz_tick_three_link and fuzz_tick_vlip (fuzz/fuzz_tick.cpp) and by the
// regression test that replays the committed corpus fuzz/corpus/tick_<model>/ in the normal build
// (tests/test_tick_corpus.cpp). Declarations only: the harness is compiled once per build.
//
// An input is a byte string read front to back (bytes past its end read as 0):
//   byte 0          the controller, % 3: the scenario's (VLIP, five-link) or the builder's defaults
//                   (three-link); the same with the thruster window, the exact prediction and
//                   round-robin sensitivities; unprimed (tick_harness.cpp, Setup)
//   then per tick   flags, the state's base (phase s, θ̇ scale), how q and q̇ depart from it, dt,
//                   and the run-time values the flags ask for (μ, an offset, σ, a transition);
//   at most kMaxTicks ticks, one PrimedControllerData per input.
// After every tick the harness checks the tick's contract (docs/reliability.md, "Fuzzing the
// control tick") and returns the first broken invariant as a message naming the tick:
//   - the status is one of enum Status's values, and d.status holds it;
//   - a NaN/Inf in q, q̇ or dt gives NonFiniteInput, else dt <= 0 InvalidArgument, else bad
//     run-time values (μ < 0 or not finite, offsets not finite or not one per constraint) the
//     status ConstraintValues::check gives;
//   - on a fault (isFault) d.u and σ keep their values bit for bit, and the saturation and held
//     counters do not move;
//   - on Ok, Infeasible, Unreachable and Held d.u is finite and inside the URDF limits
//     (inputLower/inputUpper), σ is finite and inside ±PrimerParams::max_offset, the counters
//     count the tick, and Held leaves σ as it was.
// PRIMER_TICK_TRACE=1 prints every tick's status, u and σ.
#include <cstddef>
#include <cstdint>
#include <string>

namespace primer_fuzz {

enum class TickModel { FiveLink, ThreeLink, Vlip };

/// "five_link", "three_link", "vlip": the corpus folder is fuzz/corpus/tick_<name>/.
const char* tickModelName(TickModel m);

/// Ticks one input drives at most (the rest of the bytes is ignored).
constexpr int kMaxTicks = 48;

/// Runs one input through the model's controller; "" when every tick kept the contract, else what
/// broke, at which tick, with the tick's status. Never throws for any input.
std::string runTickInput(TickModel model, const std::uint8_t* data, std::size_t size);

}  // namespace primer_fuzz
