#pragma once
// Step 3 of primerUpdate: the navigation field ρ(σ) (docs/primer.md).
#include <algorithm>
#include <cmath>

#include "primer/governor/primer_data.hpp"

namespace primer {

/// Step 3 of a tick: the navigation field pd.rho at pd.sigma, attraction to σ_r = 0 plus
/// repulsion from each predicted boundary within the influence margin ζ (after predictTick).
/// Sets pd.report.margin, .critical, .violations and .unreachable (a predicted violation of a
/// constraint σ cannot influence); returns whether a violation is predicted (cmin_i < 0).
inline bool navigationField(const PrimerGovernor& gov, PrimerData& pd) {
  const PrimerParams& P = gov.params;
  PrimerReport& rep = pd.report;
  pd.rho = -pd.sigma / std::max(pd.sigma.norm(), P.eta);
  bool violated = false;
  for (int i = 0; i < gov.constraints.size(); ++i) {
    const double gn = pd.dcds.row(i).norm();
    if (pd.cmin(i) < 0) {
      violated = true;
      ++rep.violations;
    }
    if (!(gn > 1e-9)) {  // σ cannot influence this constraint
      if (pd.cmin(i) < 0 && rep.unreachable < 0) rep.unreachable = i;
      continue;
    }
    const double ct = pd.cmin(i) / gn;  // distance to the boundary in σ units
    if (ct < rep.margin) {
      rep.margin = ct;
      rep.critical = i;
    }
    if (ct < P.zeta) pd.rho += ((P.zeta - ct) / (P.zeta - P.delta)) * (pd.dcds.row(i).transpose() / gn);
  }
  return violated;
}

}  // namespace primer
