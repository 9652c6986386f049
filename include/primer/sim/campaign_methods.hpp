#pragma once
// Every method of the campaign (primer_campaign --methods, Python's run_case): those of
// governorMethods() and the optimisation-based filters of compare/optim_filters.hpp, the NMPCs and
// the QP filter. Needs NLopt.
#include <string>
#include <vector>

#include "primer/compare/optim_filters.hpp"
#include "primer/sim/campaign.hpp"

namespace primer::campaign {

/// Every method, in the campaign's order.
inline std::vector<Method> allMethods() {
  using compare::OptimFilter;
  compare::OptimParams soft;
  soft.segments = 3;
  std::vector<Method> m = governorMethods();
  const Method oracle = m.back();
  m.pop_back();
  // The optimisers are told the estimate without the primer's friction floor, which makes them fall.
  m.push_back({"nmpc", true, [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::Nmpc, c); },
               false, true, false});
  m.push_back({"nmpc_soft", true,
               [soft](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::NmpcSoft, c, soft); },
               false, false, false});
  m.push_back({"qp", true, [](const PrimedController& c) { return OptimFilter::make(OptimFilter::Kind::Qp, c); },
               false, false, false});
  m.push_back(oracle);
  return m;
}

/// The NMPCs: minutes per case where the others take seconds.
inline bool isNmpc(const std::string& name) { return name == "nmpc" || name == "nmpc_soft"; }

}  // namespace primer::campaign
