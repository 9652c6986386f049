#pragma once
// The touchdown by θ⁻ (docs/primer.md, "The touchdown by θ⁻"): σ may not delay the swing foot's
// touchdown past the end of the step.
//
// The gait meets the ground at θ⁻. An offset σ moves that touchdown: it can leave the swing foot in
// the air at θ⁻, so the controller runs on past the step on the Bézier polynomials' extrapolation,
// where nothing was designed, and the governor's prediction, which resets the step at θ⁻ (the
// impact map, unnumbered in the paper), no longer describes the robot. The admissible offsets are
// those whose swing foot is no higher at θ⁻ than the gait's own:
//     z_sw(q(θ⁻, σ)) ≤ z_sw(q(θ⁻, 0)),
// a condition on σ alone (on Γ_σ, eq 7 (eq:deformed-manifold), the configuration at θ⁻ depends on σ
// only). The gait sits on its boundary, so a repulsion with the field's margin ζ would push σ off
// zero at every step; the update projects σ onto the set instead, which acts only when σ would
// cross it (docs/theory.md, "The touchdown by θ⁻").
#include <cmath>

#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/kinematics.hpp"
#include "primer/model/world_kinematics.hpp"

namespace primer {

/// The bound on the touchdown: off by default; the builder sets it for planar bipeds.
struct TouchdownBound {
  bool enabled = false;
  BodyPoint swing;    ///< the swing foot's contact point (Relabeling::swing)
  double height = 0;  ///< the swing foot's height at θ⁻ on the gait (σ = 0): the bound
};

/// The swing foot's height above the stance foot on Γ_σ at phase θ, the body poses left in ws.model
/// for pointJacobian (by worldKinematics, the stance dynamics' kinematics). `ws` is
/// restriction-dynamics scratch (its q and dq are overwritten). No allocation.
template <class D1>
double swingHeight(const Model& m, const VirtualConstraints& vc, const BodyPoint& swing, HzdData& ws, double theta,
                   const Eigen::MatrixBase<D1>& sigma) {
  for (int k : m.p1) ws.zd.q(k) = 0.0;
  manifoldState(m, vc, ws, theta, 1.0, sigma);
  worldKinematics(m, ws.model, ws.zd.q);
  return pointPosition(ws.model, swing).z();
}

/// The swing foot's height at θ⁻ on Γ_σ, and ∂z/∂σ into dz (size n_out). `ws` as in swingHeight.
template <class D1>
double swingHeightAtEnd(const Model& m, const VirtualConstraints& vc, const BodyPoint& swing, HzdData& ws,
                        const Eigen::MatrixBase<D1>& sigma, Eigen::RowVectorXd& dz) {
  const double z = swingHeight(m, vc, swing, ws, vc.theta_minus, sigma);
  pointJacobian(m, ws.model, swing, ws.model.J);
  // σ_i moves its output coordinate by one and q_n by −c_k/c_n, at θ = cᵀq held at θ⁻.
  const double cn = vc.phase(m.qn);
  for (int i = 0; i < vc.size(); ++i) {
    const int k = vc.outputs[i];
    dz(i) = ws.model.J(2, k) - ws.model.J(2, m.qn) * vc.phase(k) / cn;
  }
  return z;
}

/// The bound for a gait: its swing foot's height at θ⁻ with σ = 0. Throws ModelError or
/// InputError when vc or the swing foot does not fit the model.
PRIMER_INLINE TouchdownBound touchdownBound(const Model& m, const VirtualConstraints& vc, const BodyPoint& swing);

/// Projects σ onto {z_sw(θ⁻; σ) ≤ height}: minimum-norm Gauss-Newton steps along ∂z/∂σ until the
/// foot is on or below the bound (in the tick σ has left the set by one tick's step at most, and
/// one or two steps reach it; at most eight). Returns whether σ moved. dz is scratch of σ's
/// size. No allocation.
PRIMER_INLINE bool projectTouchdown(const Model& m, const VirtualConstraints& vc, const TouchdownBound& b, HzdData& ws,
                                    Eigen::VectorXd& sigma, Eigen::RowVectorXd& dz);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TouchdownBound touchdownBound(const Model& m, const VirtualConstraints& vc, const BodyPoint& swing) {
  vc.validate(m);
  if (swing.body < 0 || swing.body >= int(m.bodies.size()))
    throw InputError(m.source + ": touchdownBound: the swing foot is not a body of this model (take it from the "
                     "gait's Relabeling)");
  HzdData ws(m, vc.size());
  Eigen::RowVectorXd dz(vc.size());
  return {true, swing, swingHeightAtEnd(m, vc, swing, ws, Eigen::VectorXd::Zero(vc.size()), dz)};
}

PRIMER_INLINE bool projectTouchdown(const Model& m, const VirtualConstraints& vc, const TouchdownBound& b, HzdData& ws,
                                    Eigen::VectorXd& sigma, Eigen::RowVectorXd& dz) {
  bool moved = false;
  for (int it = 0; it < 8; ++it) {
    const double excess = swingHeightAtEnd(m, vc, b.swing, ws, sigma, dz) - b.height;
    const double g2 = dz.squaredNorm();
    if (!(excess > 0) || !(g2 > 0) || !std::isfinite(g2)) break;
    sigma.noalias() -= (excess / g2) * dz.transpose();
    moved = true;
  }
  return moved;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
