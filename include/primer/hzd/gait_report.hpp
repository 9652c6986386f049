#pragma once
// Feasibility of a planar HZD gait:
//  * gaitReport: joint torques, GRF, friction ratio, swing-foot clearance and the impact impulse
//    along the fixed orbit, all algebraic on the manifold (Section 4 of the paper).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "primer/hzd/zero_dynamics_map.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// Feasibility of a gait along its zero-dynamics orbit with θ̇⁺ = dtheta_plus.
struct GaitReport {
  Status status = Status::Ok;
  double dtheta_plus = 0, period = 0, step_length = 0, speed = 0;
  double eigenvalue = 0;                 ///< zero-dynamics Poincaré eigenvalue a δ²
  double max_friction_ratio = 0;         ///< stance |F_x| / F_z, max over the step
  double min_normal_force = std::numeric_limits<double>::infinity();
  double max_torque_ratio = 0;           ///< max |u_k| / effort_k over joint actuators
  double max_abs_torque = 0;
  double min_swing_height = std::numeric_limits<double>::infinity();  ///< over s ∈ [s_lo, s_hi]
  double impact_friction_ratio = 0, impact_normal = 0, liftoff_velocity = 0;
  double min_abs_alpha = 0;
  double joint_limit_margin = std::numeric_limits<double>::infinity();  ///< min distance to a range end
  double invariance_error = 0;
  double min_zeta = 0;                   ///< min ½θ̇² along the step
  double effort = 0;                     ///< ∫ |u_act|² dt / step length (N² m s)
};

PRIMER_INLINE GaitReport gaitReport(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                    const Relabeling& rl, const ZeroDynamicsMap& zd, double dtheta_plus,
                                    int samples = 100, double s_lo = 0.0, double s_hi = 0.97);

#if PRIMER_DEFINITIONS

PRIMER_INLINE GaitReport gaitReport(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                    const Relabeling& rl, const ZeroDynamicsMap& zd, double dtheta_plus,
                                    int samples, double s_lo, double s_hi) {
  GaitReport r;
  r.dtheta_plus = dtheta_plus;
  r.status = zd.status;
  r.min_abs_alpha = zd.min_abs_alpha;
  r.eigenvalue = zd.eigenvalue();
  if (zd.status != Status::Ok || !std::isfinite(dtheta_plus)) {
    if (r.status == Status::Ok) r.status = Status::Infeasible;
    return r;
  }
  const ManifoldImpact imp = manifoldImpact(m, vc, rl);
  r.invariance_error = imp.invariance_error;
  r.step_length = imp.step_length;
  r.period = zd.stepTime(dtheta_plus);
  r.speed = r.step_length / r.period;
  const double zp = 0.5 * dtheta_plus * dtheta_plus;
  r.min_zeta = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < zd.a_i.size(); ++i) r.min_zeta = std::min(r.min_zeta, zd.a_i[i] * zp + zd.b_i[i]);
  const double dth_minus = zd.sign * std::sqrt(std::max(0.0, 2 * (zd.a * zp + zd.b)));
  r.impact_normal = imp.impulse(1) * dth_minus;
  r.impact_friction_ratio = std::abs(imp.impulse(0) / imp.impulse(1));
  r.liftoff_velocity = imp.liftoff_velocity * dth_minus;
  HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  Data<double> d(m);
  const Eigen::VectorXd sigma = Eigen::VectorXd::Zero(vc.size()), uf = Eigen::VectorXd::Zero(m.nu());
  double prev_u2 = 0, prev_dth = 0;
  for (int k = 0; k <= samples; ++k) {
    const double s = double(k) / samples;
    const double th = vc.theta_plus + s * vc.phaseSpan();
    const double dth = zd.sign * std::sqrt(std::max(0.0, 2 * zd.zetaAt(s, zp)));
    ManifoldPoint p;
    const Status st = restrictionDynamics(m, vc, g, ws, th, dth, sigma, uf, p);
    if (st != Status::Ok) {
      r.status = st;
      return r;
    }
    const double Fx = ws.zd.F(0), Fz = ws.zd.F(ws.zd.F.size() - 1);
    r.min_normal_force = std::min(r.min_normal_force, Fz);
    r.max_friction_ratio = std::max(r.max_friction_ratio, Fz > 0 ? std::abs(Fx) / Fz : 1e9);
    const double u2 = ws.u.head(int(m.actuators.size())).squaredNorm();
    if (k > 0)  // trapezoid of |u|² over dt = dθ / θ̇
      r.effort += 0.5 * (u2 + prev_u2) * 0.5 * (1 / std::max(1e-6, std::abs(dth)) + 1 / std::max(1e-6, std::abs(prev_dth))) *
                  std::abs(vc.phaseSpan()) / samples;
    prev_u2 = u2;
    prev_dth = dth;
    for (std::size_t a = 0; a < m.actuators.size(); ++a) {
      r.max_abs_torque = std::max(r.max_abs_torque, std::abs(ws.u(int(a))));
      r.max_torque_ratio = std::max(r.max_torque_ratio, std::abs(ws.u(int(a))) / m.actuators[a].effort_limit);
    }
    for (int j = 0; j < m.nq; ++j) {
      if (std::isfinite(m.lower[j])) r.joint_limit_margin = std::min(r.joint_limit_margin, ws.zd.q(j) - m.lower[j]);
      if (std::isfinite(m.upper[j])) r.joint_limit_margin = std::min(r.joint_limit_margin, m.upper[j] - ws.zd.q(j));
    }
    if (s >= s_lo && s <= s_hi) {
      forwardKinematics(m, d, ws.zd.q);
      r.min_swing_height = std::min(r.min_swing_height, pointPosition(d, rl.swing).z());
    }
  }
  r.effort /= std::max(1e-9, std::abs(r.step_length));
  return r;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
