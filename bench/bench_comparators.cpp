// Comparators of the primer, in the same binary, on the same states and scenarios:
//   BM_ScalarRG_<model>           controlTick with the classic scalar reference governor
//                                 (compare/scalar_reference_governor.hpp) in place of the primer;
//   BM_ScalarRGRecover_<model>    the same with its recovery extension;
//   BM_Optim_SLSQP_<model>        controlTick with the NLopt SLSQP per-tick safety filter
//                                 (compare/optim_filters.hpp);
//   BM_Optim_NMPC_<model>         controlTick with the short-horizon NMPC (SLSQP);
//   BM_Optim_QP_<model>           controlTick with the QP filter on the primer's prediction and rate
//                                 shaping, margin δ (untuned); BM_Optim_QPTuned_<model> margin
//                                 kTunedQpMargin;
// and whole scenarios (one run per iteration; counters: violation_fraction, max_violation,
// rms_deviation from the target gait, rms_sigma, governor time per tick gov_median_ns /
// gov_mean_ns / gov_p99_ns, sim_s_per_wall_s, steps):
//   BM_Scenario_<Tick|TickExact|TickRoundRobin|ScalarRG|ScalarRGRecover|Optim_SLSQP|Optim_NMPC|Optim_QP|Optim_QPTuned|Unprimed>_<vlip|five_link>
// (Tick: the examples' primer, tabulated zero dynamics; TickExact: the exact prediction;
// TickRoundRobin: tabulated, one sensitivity column per tick).
#include "bench_common.hpp"
#include "bench_scenarios.hpp"
#include "primer/compare/optim_filters.hpp"
#include "primer/compare/scalar_reference_governor.hpp"

namespace primer_bench {
namespace {

using namespace primer;
using namespace primer::compare;

/// Optim_QPTuned's margin (σ units): the smallest of those tried (0.01, 0.02, 0.03, 0.035, 0.04,
/// 0.045, 0.05, 0.06) at which the QP filter's scenario violation fractions reach the primer's in both
/// scenarios (docs/benchmarks.md).
constexpr double kTunedQpMargin = 0.045;

/// The soft NMPC's settings: margin 0.01 σ units, `segments` pieces. No setting tried (margins,
/// 1-3 pieces, 20-100 evaluations, slack weights 1e3-1e5: docs/benchmarks.md lists them) reaches
/// the primer's outcome in both scenarios; 3 pieces is the VLIP's best and 2 the five-link's.
OptimParams softNmpc(int segments) {
  OptimParams p;
  p.qp_margin = 0.01;
  p.segments = segments;
  return p;
}

struct Comparator {
  std::string stage;
  GovernorFactory factory;  ///< empty: the primer
};

std::vector<Comparator> comparators() {
  ScalarRGParams recover;
  recover.recover = true;
  return {
      {"ScalarRG", [](const PrimedController&) { return scalarReferenceGovernor(); }},
      {"ScalarRGRecover", [recover](const PrimedController&) { return scalarReferenceGovernor(recover); }},
      {"Optim_SLSQP",
       [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::Slsqp, c); }},
      {"Optim_NMPC", [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::Nmpc, c); }},
      {"Optim_NMPCSoft", [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::NmpcSoft, c, softNmpc(3)); }},
      {"Optim_NMPCSoft2", [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::NmpcSoft, c, softNmpc(2)); }},
      {"Optim_QP", [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::Qp, c); }},
      {"Optim_QPTuned",
       [](const PrimedController& c) {
         OptimParams p;
         p.qp_margin = kTunedQpMargin;
         return OptimFilter::make(OptimFilter::Kind::Qp, c, p);
       }},
  };
}

/// controlTick with the comparator on the setup's states (as BM_Tick_<model>).
void comparatorTick(benchmark::State& st, Setup& s, const GovernorFactory& factory) {
  PrimedController c = s.c();  // a copy with the override; the setup's controller stays the primer's
  c.governor_override = factory(c);
  tickLoop(st, s, c);
}

void report(benchmark::State& st, const ScenarioOutcome& o) {
  if (o.status != Status::Ok) st.SkipWithError(o.message.c_str());
  st.counters["violation_fraction"] = o.violationFraction();
  st.counters["max_violation"] = o.max_violation;
  st.counters["rms_deviation"] = o.rms_deviation;
  st.counters["rms_sigma"] = o.rms_sigma;
  st.counters["gov_median_ns"] = o.gov_median_ns;
  st.counters["gov_mean_ns"] = o.gov_mean_ns;
  st.counters["gov_p99_ns"] = o.gov_p99_ns;
  st.counters["sim_s_per_wall_s"] = o.wall_s > 0 ? o.simulated_s / o.wall_s : 0.0;
  st.counters["steps"] = o.steps;
}

template <class Run>
void scenario(benchmark::State& st, Run run) {
  ScenarioOutcome o;
  for (auto _ : st) o = run();
  report(st, o);
}

}  // namespace

void registerComparators() {
  for (const std::string& name : modelNames())
    for (const Comparator& cmp : comparators())
      add(cmp.stage, name, [f = cmp.factory](benchmark::State& st, Setup& s) { comparatorTick(st, s, f); });

  // Scenarios: the primer ("Tick", as the examples run it; "TickExact" without the table;
  // "TickRoundRobin" with one sensitivity column per tick), the comparators, and the unprimed
  // target for reference.
  struct Variant {
    std::string stage;
    int table_nodes = -1, sensitivity_outputs = 0;  ///< -1: the scenario's own
  };
  const std::vector<Variant> primers{{"TickExact", 0, 0}, {"TickRoundRobin", -1, 1}};
  const auto vlipConfig = [](const Variant& v) {
    vlip_scenario::Config cfg;
    if (v.table_nodes >= 0) cfg.params.table_nodes = v.table_nodes;
    cfg.params.sensitivity_outputs = v.sensitivity_outputs;
    return cfg;
  };
  const auto fiveLinkConfig = [](const Variant& v) {
    five_link_scenario::Config cfg;
    if (v.table_nodes >= 0) cfg.params.table_nodes = v.table_nodes;
    cfg.params.sensitivity_outputs = v.sensitivity_outputs;
    return cfg;
  };
  for (const Variant& v : primers) {
    add("Scenario_" + v.stage, "vlip",
        [cfg = vlipConfig(v)](benchmark::State& st, Setup&) { scenario(st, [&] { return runVlipScenario({}, true, cfg); }); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    add("Scenario_" + v.stage, "five_link",
        [cfg = fiveLinkConfig(v)](benchmark::State& st, Setup&) {
          scenario(st, [&] { return runFiveLinkScenario({}, true, cfg); });
        })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  std::vector<Comparator> all{{"Tick", {}}};
  for (const Comparator& cmp : comparators()) all.push_back(cmp);
  for (const Comparator& cmp : all)
    add("Scenario_" + cmp.stage, "vlip",
        [f = cmp.factory](benchmark::State& st, Setup&) { scenario(st, [&] { return runVlipScenario(f); }); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  add("Scenario_Unprimed", "vlip",
      [](benchmark::State& st, Setup&) { scenario(st, [] { return runVlipScenario({}, false); }); })
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  for (const Comparator& cmp : all)
    add("Scenario_" + cmp.stage, "five_link",
        [f = cmp.factory](benchmark::State& st, Setup&) { scenario(st, [&] { return runFiveLinkScenario(f); }); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  add("Scenario_Unprimed", "five_link",
      [](benchmark::State& st, Setup&) { scenario(st, [] { return runFiveLinkScenario({}, false); }); })
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
}

}  // namespace primer_bench
