#pragma once
// A designed gait's periodic orbit sampled in the phase: pose, rates, inputs and GRF at each s,
// for plots and tables (all on the zero-dynamics manifold, like gaitReport).
#include <cmath>
#include <vector>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/zero_dynamics_map.hpp"

namespace primer {

struct OrbitSample {
  double s = 0, theta = 0, dtheta = 0;
  Eigen::VectorXd q, dq, u;  ///< p_1 = 0: the stance foot at the origin
  Eigen::Vector2d grf = Eigen::Vector2d::Zero();  ///< stance GRF [F_x, F_z] (N)
  Eigen::Vector3d swing_foot = Eigen::Vector3d::Zero();  ///< world position (m)
};

/// samples + 1 points s = 0 … 1 of the orbit with θ̇⁺ = g.dtheta_plus; empty if it stalls or a
/// point fails (transversality).
inline std::vector<OrbitSample> sampleOrbit(const Model& m, const Gait& g, int samples = 100) {
  const ZeroDynamicsMap zd = zeroDynamicsMap(m, g.vc, g.gains, g.relabeling, 1000);
  std::vector<OrbitSample> out;
  if (zd.status != Status::Ok || !std::isfinite(g.dtheta_plus)) return out;
  HzdData ws(m, g.vc.size());
  ws.zd.q.setZero();
  Data<double> d(m);
  const Eigen::VectorXd sigma = Eigen::VectorXd::Zero(g.vc.size()), uf = Eigen::VectorXd::Zero(m.nu());
  const double zp = 0.5 * g.dtheta_plus * g.dtheta_plus;
  for (int k = 0; k <= samples; ++k) {
    OrbitSample o;
    o.s = double(k) / samples;
    o.theta = g.vc.theta_plus + o.s * g.vc.phaseSpan();
    const double zeta = zd.zetaAt(o.s, zp);
    if (!(zeta > 0)) return {};
    o.dtheta = zd.sign * std::sqrt(2 * zeta);
    ManifoldPoint p;
    if (restrictionDynamics(m, g.vc, g.gains, ws, o.theta, o.dtheta, sigma, uf, p) != Status::Ok) return {};
    o.q = ws.zd.q;
    o.dq = ws.zd.dq;
    o.u = ws.u;
    o.grf = Eigen::Vector2d(ws.zd.F(0), ws.zd.F(ws.zd.F.size() - 1));
    forwardKinematics(m, d, o.q);
    o.swing_foot = pointPosition(d, g.relabeling.swing);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace primer
