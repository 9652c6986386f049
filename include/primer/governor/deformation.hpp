#pragma once
// The primer's deformation of the zero-dynamics manifold (Section 3, eqs 6–8, 12 (eq:output-dyn,
// eq:deformed-manifold, eq:ss_sol, eq:ss-rep-set) and Section 3's control law).
//
// The primer ω enters the output dynamics like a disturbance (eq 6 (eq:output-dyn)): the PD part of the
// IO-linearising law (Section 3's control law, unnumbered) acts on ẏ + ω, so the closed-loop outputs obey
//     ÿ = −K_p y − K_d (ẏ + ω).
// For constant ω the unique equilibrium is y_ω = −K_p⁻¹ K_d ω with ẏ_ω = 0: the manifold is shifted,
//     Γ_ω = {q_out = r(s) + σ, q̇_out = r' ṡ},  σ = −K_p⁻¹ K_d ω
//                                                            (eq 7 (eq:deformed-manifold))
// This is the self-consistent reading of eqs 7, 8 (eq:deformed-manifold, eq:ss_sol)
// (docs/theory.md): the true output velocity
// settles at zero (otherwise y could not be constant); the paper's second row "ẏ_ω = −ω" holds
// for the primed velocity z₂ = −(ẏ + ω). The locus of steady states is the
// (n−1)-dimensional subspace {(σ, 0)} of (y, ẏ) space; in the paper's primed coordinates
// z = (y, −(ẏ + ω)) it is eq 12 (eq:ss-rep-set)'s Y_ω = {z : [I, −K_p⁻¹K_d] z = 0}.
// The governor works with the offset σ directly (its units are the outputs'), and hands the
// controller ω = −K_d⁻¹ K_p σ.
#include <Eigen/Dense>

#include "primer/model/config.hpp"

namespace primer {

/// Maps between the primer ω of eq 6 (eq:output-dyn) and the manifold offset σ of eq 7 (eq:deformed-manifold)
/// for given PD gains.
struct Deformation {
  Eigen::MatrixXd Kp, Kd;
  Eigen::MatrixXd sigma_of_omega;  ///< −K_p⁻¹ K_d   (eqs 7, 8 (eq:deformed-manifold, eq:ss_sol))
  Eigen::MatrixXd omega_of_sigma;  ///< −K_d⁻¹ K_p

  Deformation() = default;
  PRIMER_INLINE Deformation(const Eigen::MatrixXd& kp, const Eigen::MatrixXd& kd);

  /// Steady state (y_ω, ẏ_ω) of eq 8 (eq:ss_sol) under constant ω: (−K_p⁻¹K_d ω, 0).
  PRIMER_INLINE Eigen::VectorXd steadyOutput(const Eigen::VectorXd& omega) const;

  /// Residual of eq 12 (eq:ss-rep-set) for the primed coordinates z = (y, −(ẏ + ω)); zero on the steady-state
  /// locus.
  PRIMER_INLINE Eigen::VectorXd locusResidual(const Eigen::VectorXd& y, const Eigen::VectorXd& dy,
                                              const Eigen::VectorXd& omega) const;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE Deformation::Deformation(const Eigen::MatrixXd& kp, const Eigen::MatrixXd& kd)
    : Kp(kp), Kd(kd), sigma_of_omega(-kp.fullPivLu().solve(kd)), omega_of_sigma(-kd.fullPivLu().solve(kp)) {}

PRIMER_INLINE Eigen::VectorXd Deformation::steadyOutput(const Eigen::VectorXd& omega) const {
  return sigma_of_omega * omega;
}

PRIMER_INLINE Eigen::VectorXd Deformation::locusResidual(const Eigen::VectorXd& y, const Eigen::VectorXd& dy,
                                                         const Eigen::VectorXd& omega) const {
  return y - sigma_of_omega * (dy + omega);  // y − K_p⁻¹K_d z₂ with z₂ = −(ẏ + ω)
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
