#pragma once
// The output transient's share of the prediction and of its sensitivities (output_transient.hpp;
// docs/theory.md, "The output transient").
#include <algorithm>

#include "primer/governor/primer_data.hpp"
#include "primer/model/config.hpp"

namespace primer {

namespace detail {
/// The output transient's share of the prediction (PrimerParams::output_transient): for each
/// state constraint i and point 0 < k before the next impact, T(k, i) = g_iᵀ Φ_k z̃ with z̃ =
/// (y − σ, ẏ) measured now and g_i its gradient in z̃ at the current steady state
/// (output_transient.hpp). Point 0 keeps the steady state: with its transient it would be the
/// measured state itself, which no σ changes. After the impact the post-impact transition takes
/// the error over.
PRIMER_INLINE void predictTransient(const VirtualConstraints& vc, const PrimerGovernor& gov, PrimerData& pd,
                                    const HzdData& ctrl, int rows);

/// The transient's share of ∂c_i/∂σ at each minimum: z̃ moves by −σ, so ∂T/∂σ_j = −(Φ_kᵀ g_i)_j
/// (the first n entries; after predictTransient, which left pd.grad_v at the current point).
PRIMER_INLINE void transientSensitivities(const VirtualConstraints& vc, const PrimerGovernor& gov, PrimerData& pd,
                                         int rows);
}  // namespace detail

#if PRIMER_DEFINITIONS

namespace detail {
PRIMER_INLINE void predictTransient(const VirtualConstraints& vc, const PrimerGovernor& gov, PrimerData& pd,
                                    const HzdData& ctrl, int rows) {
  pd.T.setZero();
  if (!gov.params.output_transient) return;
  const int n = vc.size();
  for (int j = 0; j < n; ++j) {
    pd.z(j) = ctrl.outputs.y(j) - pd.sigma(j);
    pd.z(n + j) = ctrl.outputs.dy(j);
  }
  gov.constraints.evaluate(pd.v0, pd.constraint_values, pd.c, &pd.grad_v);
  for (int i = 0; i < gov.constraints.size(); ++i) {
    if (!stateConstraintGradient(gov.constraints.layout(), vc.outputs, pd.grad_v.row(i), pd.gz)) continue;
    for (int k = 1; k < rows; ++k) {
      pd.phiz.noalias() = pd.transient.phi[std::size_t(k)] * pd.z;
      pd.T(k, i) = pd.gz.dot(pd.phiz);
    }
  }
}

PRIMER_INLINE void transientSensitivities(const VirtualConstraints& vc, const PrimerGovernor& gov, PrimerData& pd,
                                         int rows) {
  if (!gov.params.output_transient) return;
  const int n = vc.size();
  for (int i = 0; i < gov.constraints.size(); ++i) {
    const int k = pd.kmin[std::size_t(i)];
    if (k == 0 || k >= rows || !stateConstraintGradient(gov.constraints.layout(), vc.outputs, pd.grad_v.row(i), pd.gz))
      continue;
    pd.phiz.noalias() = pd.transient.phi[std::size_t(k)].transpose() * pd.gz;
    pd.dcds.row(i) -= pd.phiz.head(n).transpose();
  }
}
}  // namespace detail

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
