#pragma once
// Hybrid invariance of a planar HZD gait:
//  * manifoldImpact / makeImpactInvariant: the impact of the manifold's end point (s = 1) and
//    the standard HZD construction (Westervelt-Grizzle-Koditschek 2003; Westervelt et al. 2007,
//    ch. 6) that picks θ⁺ and the first two Bezier columns α_0, α_1 from the last two so that
//    the post-impact configuration and velocity direction lie on the manifold at s = 0.
#include <cmath>
#include <string>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// The impact of the manifold's pre-impact point q⁻ (s = 1) with unit phase rate θ̇⁻ = 1.
struct ManifoldImpact {
  Status status = Status::Ok;
  Eigen::VectorXd q_minus, nu_minus;  ///< q⁻ (p_1 = 0) and q̇⁻ = ν(1)
  Eigen::VectorXd q_plus, dq_plus;    ///< after impact and relabelling (per unit θ̇⁻)
  Eigen::VectorXd impulse;            ///< impulsive GRF per unit θ̇⁻ (N s), world [x, z]
  double delta = 0;                   ///< θ̇⁺ = δ θ̇⁻
  double swing_height = 0;            ///< swing-foot height at q⁻ (0 on a gait)
  double liftoff_velocity = 0;        ///< old stance foot's vertical velocity after impact
  double swing_vz = 0;                ///< swing foot's vertical velocity just before impact
  double step_length = 0;             ///< swing-foot x − stance-foot x at q⁻
  double invariance_error = 0;        ///< distance of (q⁺, q̇⁺) from the manifold at s = 0
};

PRIMER_INLINE ManifoldImpact manifoldImpact(const Model& m, const VirtualConstraints& vc,
                                            const Relabeling& rl);

/// Sets θ⁺, α_0 and α_1 from θ⁻, α_{M−1}, α_M so that the impact maps the end of the manifold
/// into its start (hybrid invariance of the zero dynamics). Requires M ≥ 3 so that α_1 and
/// α_{M−1} are distinct columns.
PRIMER_INLINE Status makeImpactInvariant(const Model& m, VirtualConstraints& vc, const Relabeling& rl);

#if PRIMER_DEFINITIONS

PRIMER_INLINE ManifoldImpact manifoldImpact(const Model& m, const VirtualConstraints& vc,
                                            const Relabeling& rl) {
  ManifoldImpact r;
  HzdData ws(m, vc.size());
  Data<double>& d = ws.model;
  ws.zd.q.setZero();
  manifoldState(m, vc, ws, vc.theta_minus, 1.0, Eigen::VectorXd::Zero(vc.size()));
  for (int k : m.p1) ws.zd.q(k) = 0.0;
  r.q_minus = ws.zd.q;
  r.nu_minus = ws.zd.nu;
  forwardKinematics(m, d, r.q_minus);
  const Eigen::Vector3d p2 = pointPosition(d, rl.swing);
  r.swing_height = p2.z();
  r.step_length = p2.x();
  forwardVelocities(m, d, r.nu_minus);
  r.swing_vz = pointVelocity(d, rl.swing).z();
  const ImpactResult imp = impactMap(m, d, rl, r.q_minus, r.nu_minus);
  r.status = imp.status;
  if (imp.status != Status::Ok) return r;
  r.impulse = imp.impulse;
  forwardKinematics(m, d, r.q_minus);
  forwardVelocities(m, d, imp.dq_plus);
  r.liftoff_velocity = pointVelocity(d, m.contact).z();
  relabel(m, d, rl, r.q_minus, imp.dq_plus, r.q_plus, r.dq_plus);
  r.delta = vc.phase.dot(r.dq_plus);
  // Manifold at s = 0: outputs α_0, phase θ⁺, velocity direction ν(0) θ̇⁺.
  manifoldState(m, vc, ws, vc.theta_plus, r.delta, Eigen::VectorXd::Zero(vc.size()));
  double e = std::abs(vc.phase.dot(r.q_plus) - vc.theta_plus);
  for (int i = 0; i < vc.size(); ++i) {
    const int k = vc.outputs[i];
    e = std::max(e, std::abs(r.q_plus(k) - vc.bezier_coeffs(i, 0)));
    e = std::max(e, std::abs(r.dq_plus(k) - ws.zd.dq(k)));
  }
  r.invariance_error = e;
  return r;
}

PRIMER_INLINE Status makeImpactInvariant(const Model& m, VirtualConstraints& vc, const Relabeling& rl) {
  const int M = int(vc.bezier_coeffs.cols()) - 1;
  if (M < 3) throw InputError("makeImpactInvariant: Bezier degree must be at least 3");
  HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  manifoldState(m, vc, ws, vc.theta_minus, 1.0, Eigen::VectorXd::Zero(vc.size()));
  for (int k : m.p1) ws.zd.q(k) = 0.0;
  Eigen::VectorXd qm = ws.zd.q, qp, dqp;
  relabel(m, ws.model, rl, qm, Eigen::VectorXd::Zero(m.nq), qp, dqp);
  vc.theta_plus = vc.phase.dot(qp);
  for (int i = 0; i < vc.size(); ++i) vc.bezier_coeffs(i, 0) = qp(vc.outputs[i]);
  if (!(std::abs(vc.phaseSpan()) > 1e-9)) return Status::LostTransversality;
  // Tangent at s = 1 with the new Δθ, its impact, and the matching slope at s = 0.
  manifoldState(m, vc, ws, vc.theta_minus, 1.0, Eigen::VectorXd::Zero(vc.size()));
  for (int k : m.p1) ws.zd.q(k) = 0.0;
  const Eigen::VectorXd num = ws.zd.nu;
  const ImpactResult imp = impactMap(m, ws.model, rl, qm, num);
  if (imp.status != Status::Ok) return imp.status;
  relabel(m, ws.model, rl, qm, imp.dq_plus, qp, dqp);
  const double dth = vc.phase.dot(dqp);
  if (!(std::abs(dth) > 1e-9)) return Status::LostTransversality;
  for (int i = 0; i < vc.size(); ++i)
    vc.bezier_coeffs(i, 1) = vc.bezier_coeffs(i, 0) + vc.phaseSpan() / M * dqp(vc.outputs[i]) / dth;
  return Status::Ok;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
