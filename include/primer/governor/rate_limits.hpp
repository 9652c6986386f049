#pragma once
// Step 4 of primerUpdate: the bounds on σ̇ and σ̈ (the impact taper, the inputs' margin, braking
// before the impact).
#include <algorithm>
#include <cmath>
#include <limits>

#include "primer/governor/primer_data.hpp"
#include "primer/model/config.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

/// σ̇_max at phase θ, tapered linearly to 0 over the last impact_taper of the phase s: the
/// deformed manifold is impact-invariant only if σ does not move through the impact.
PRIMER_INLINE double taperedRate(const VirtualConstraints& vc, const PrimerParams& P, double theta);

/// The largest ‖σ̈‖ whose input demand fits the model's limits: output accelerations stay below
/// ‖σ̈‖ (the outputs follow σ through K_p/(s² + K_d s + K_p)), control input j then moves by at most
/// Σ_i |M_ji| ‖σ̈‖ from its steady-state value u_j (pd.v0), M = (L_gL_fh)⁻¹ at the measured state,
/// and its margin to the nearer limit is min(u_max − u_j, u_j − u_min). 0 when a steady-state
/// input is at or beyond its limit; ∞ without control inputs.
PRIMER_INLINE double inputAccelBound(const Model& m, const ControllerGains& g, PrimerData& pd, const HzdData& ctrl,
                                     const ConstraintLayout& L);

/// The rate from which σ̇ can still brake to zero at acceleration `accel` before the impact
/// (‖σ̇‖ ≤ √(2 accel τ), τ the time to θ⁻ at the current θ̇): with the taper, σ stops moving by
/// the impact also when its acceleration is bounded. ∞ when θ̇ does not advance the phase.
PRIMER_INLINE double brakingRate(const VirtualConstraints& vc, double theta, double dtheta, double accel);

/// The new rate σ̇ may differ from the last tick's pd.sigma_rate by at most accel·dt (in place;
/// pd.sig_tmp as scratch).
PRIMER_INLINE void limitAcceleration(double accel, PrimerData& pd, Eigen::VectorXd& rate, double dt);

#if PRIMER_DEFINITIONS

PRIMER_INLINE double taperedRate(const VirtualConstraints& vc, const PrimerParams& P, double theta) {
  const double s_now = (theta - vc.theta_plus) / vc.phaseSpan();
  return P.impact_taper > 0 ? P.max_rate * std::clamp((1.0 - s_now) / P.impact_taper, 0.0, 1.0) : P.max_rate;
}

PRIMER_INLINE double inputAccelBound(const Model& m, const ControllerGains& g, PrimerData& pd, const HzdData& ctrl,
                                     const ConstraintLayout& L) {
  const int n = int(g.control_inputs.size());
  double bound = std::numeric_limits<double>::infinity();
  pd.gain_col.setZero();  // Σ_i |M_ji| for each control input j
  for (int i = 0; i < n; ++i) {
    pd.unit.setZero();
    pd.unit(i) = 1.0;
    pd.tmp_n = ctrl.io.LgLfh_lu.solve(pd.unit);  // column i of M
    pd.gain_col += pd.tmp_n.cwiseAbs();
  }
  for (int j = 0; j < n; ++j) {
    const int k = g.control_inputs[std::size_t(j)];
    const double u = pd.v0(L.u(k)), margin = std::min(inputUpper(m, k) - u, u - inputLower(m, k));
    if (!(margin > 0)) return 0.0;
    if (pd.gain_col(j) > 0) bound = std::min(bound, margin / pd.gain_col(j));
  }
  return bound;
}

PRIMER_INLINE double brakingRate(const VirtualConstraints& vc, double theta, double dtheta, double accel) {
  const double ds = dtheta / vc.phaseSpan();  // ṡ
  if (!(ds > 0) || !std::isfinite(accel)) return std::numeric_limits<double>::infinity();
  const double tau = std::max(0.0, 1.0 - (theta - vc.theta_plus) / vc.phaseSpan()) / ds;
  return std::sqrt(2.0 * accel * tau);
}

PRIMER_INLINE void limitAcceleration(double accel, PrimerData& pd, Eigen::VectorXd& rate, double dt) {
  pd.sig_tmp = rate - pd.sigma_rate;
  const double jump = pd.sig_tmp.norm(), allowed = accel * dt;
  if (jump > allowed) rate = pd.sigma_rate + (allowed / jump) * pd.sig_tmp;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
