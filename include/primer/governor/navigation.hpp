#pragma once
// Step 3 of primerUpdate: the navigation field ρ(σ) (docs/primer.md).
#include <algorithm>
#include <cmath>

#include "primer/governor/primer_data.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// Step 3 of a tick: the navigation field pd.rho at pd.sigma, attraction to σ_r = 0 plus
/// repulsion from each predicted boundary within the influence margin ζ (after predictTick), and
/// from the step's configuration bounds (step_bounds.hpp).
/// Sets pd.report.margin, .critical, .violations and .unreachable (a predicted violation of a
/// constraint σ cannot influence); returns whether a violation is predicted (cmin_i < 0, or the
/// touchdown's c_I < 0 when the horizon reaches the impact).
PRIMER_INLINE bool navigationField(const PrimerGovernor& gov, PrimerData& pd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE bool navigationField(const PrimerGovernor& gov, PrimerData& pd) {
  const PrimerParams& P = gov.params;
  PrimerReport& rep = pd.report;
  pd.rho = -pd.sigma / std::max(pd.sigma.norm(), P.eta);
  bool violated = false;
  // Constraint i with predicted minimum c and sensitivity ∂c/∂σ.
  const auto repel = [&](int i, double c, const auto& dcds) {
    const double gn = dcds.norm();
    if (c < 0) {
      violated = true;
      ++rep.violations;
    }
    if (!(gn > 1e-9)) {  // σ cannot influence this constraint
      if (c < 0 && rep.unreachable < 0) rep.unreachable = i;
      return;
    }
    const double ct = c / gn;  // distance to the boundary in σ units
    if (ct < rep.margin) {
      rep.margin = ct;
      rep.critical = i;
    }
    if (ct < P.zeta) pd.rho += ((P.zeta - ct) / (P.zeta - P.delta)) * (dcds.transpose() / gn);
  };
  const int nC = gov.constraints.size();
  for (int i = 0; i < nC; ++i) repel(i, pd.cmin(i), pd.dcds.row(i));
  if (rep.impact_ahead) repel(nC, rep.impact_friction, pd.impact_dcds);
  for (const StepBound& b : gov.step_bounds.bounds)
    repel(b.constraint, stepBoundValue(b, pd.constraint_values, pd.sigma), b.slope);
  return violated;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
