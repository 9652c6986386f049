#pragma once
// Shared pieces of primer_bench: one cached Setup per model (tests/controller_setups.hpp), the model names and
// the registration helpers. Names follow BM_<Stage>_<model> so that a filter selects a stage
// (--benchmark_filter=Tick: the primer's control ticks; ScalarRG; Optim; KDL) or a model.
#include <benchmark/benchmark.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "controller_setups.hpp"

namespace primer_bench {

inline const std::vector<std::string>& modelNames() {
  static const std::vector<std::string> names{"vlip", "three_link", "five_link"};
  return names;
}

/// The model's setup, built once (gait design and orbit tables are not part of any measurement).
inline Setup& cachedSetup(const std::string& name) {
  static std::map<std::string, Setup> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, makeSetup(name)).first;
  return it->second;
}

/// Registers BM_<stage>_<model> running fn(state, setup).
inline benchmark::internal::Benchmark* add(const std::string& stage, const std::string& model,
                                           std::function<void(benchmark::State&, Setup&)> fn) {
  return benchmark::RegisterBenchmark(("BM_" + stage + "_" + model).c_str(),
                                      [model, fn](benchmark::State& st) { fn(st, cachedSetup(model)); });
}

/// controlTick of c (the setup's controller, or a copy with another governor) on the setup's
/// states, cycling; counter infeasible_fraction. Stops with an error on any other fault.
inline void tickLoop(benchmark::State& st, const Setup& s, primer::PrimedController& c) {
  primer::PrimedControllerData d(c);
  std::size_t k = 0;
  long infeasible = 0, n = 0;
  for (auto _ : st) {
    const TickState& t = prepare(s, c, d, k);
    const primer::Status r = primer::controlTick(c, d, t.q, t.dq, s.control_dt);
    benchmark::DoNotOptimize(d.ctrl.u.data());
    infeasible += r == primer::Status::Infeasible;
    if (r != primer::Status::Ok && r != primer::Status::Infeasible) {
      st.SkipWithError(primer::toString(r));
      break;
    }
    ++n;
    if (++k == s.states.size()) k = 0;
  }
  st.counters["infeasible_fraction"] = n ? double(infeasible) / n : 0.0;
}

void registerDynamics();     // bench_dynamics.cpp: D, H, B, stance dynamics, KDL
void registerTicks();        // bench_tick.cpp: control tick, RK4 step, closed loop, examples
void registerComparators();  // bench_comparators.cpp: scalar RG, NLopt filters, scenarios

}  // namespace primer_bench
