#pragma once
// Virtual constraints used by the HZD tests before shipped gaits are loaded: smooth Bezier
// curves through plausible walking poses, randomised per seed (not periodic gaits); and
// Section 3's scaling deformation of a gait's phase, which makes α (eq 5 (eq:transversality)) vanish.
#include <catch2/catch.hpp>

#include <random>

#include "primer/primer.hpp"

namespace primer::test {

struct Setup {
  Model model;
  VirtualConstraints vc;
  ControllerGains gains;
};

inline ControllerGains defaultGains(int n, std::vector<int> inputs) {
  ControllerGains g;
  g.Kp = 400.0 * Eigen::MatrixXd::Identity(n, n);
  g.Kd = 40.0 * Eigen::MatrixXd::Identity(n, n);
  g.control_inputs = std::move(inputs);
  return g;
}

/// Bezier coefficients interpolating linearly from `start` to `end` plus random bumps.
inline Eigen::MatrixXd bezierBetween(const Eigen::VectorXd& start, const Eigen::VectorXd& end, int M,
                                     std::mt19937& rng, double bump) {
  std::uniform_real_distribution<double> u(-bump, bump);
  Eigen::MatrixXd a(start.size(), M + 1);
  for (int k = 0; k <= M; ++k) {
    const double t = double(k) / M;
    a.col(k) = (1 - t) * start + t * end;
    if (k > 0 && k < M)
      for (int i = 0; i < a.rows(); ++i) a(i, k) += u(rng);
  }
  return a;
}

inline Setup fiveLink(std::mt19937& rng) {
  Setup s{fiveLinkBiped(), {}, {}};
  const Model& m = s.model;
  s.vc.outputs = {m.coordinate("left_knee"), m.coordinate("left_hip"), m.coordinate("right_hip"),
                  m.coordinate("right_knee")};
  s.vc.phase = Eigen::VectorXd::Zero(m.nq);
  s.vc.phase(m.qn) = 1.0;
  s.vc.theta_plus = -0.2;
  s.vc.theta_minus = 0.2;
  // Torso upright: stance hip = q_n − knee − torso_pitch; swing leg swings from behind to front.
  Eigen::VectorXd a(4), b(4);
  a << 0.15, -0.2 - 0.15 - 0.05, -0.3, 0.4;
  b << 0.15, 0.2 - 0.15 - 0.05, 0.25, 0.2;
  s.vc.bezier_coeffs = bezierBetween(a, b, 5, rng, 0.1);
  s.gains = defaultGains(4, {0, 1, 2, 3});
  return s;
}

inline Setup threeLink(std::mt19937& rng) {
  Setup s{threeLinkBiped(), {}, {}};
  const Model& m = s.model;
  s.vc.outputs = {m.coordinate("left_hip"), m.coordinate("right_hip")};
  s.vc.phase = Eigen::VectorXd::Zero(m.nq);
  s.vc.phase(m.qn) = 1.0;
  s.vc.theta_plus = -0.2;
  s.vc.theta_minus = 0.2;
  // Torso pitch = q_n − left_hip; swing leg pitch = torso + right_hip.
  Eigen::VectorXd a(2), b(2);
  a << -0.2 - 0.1, 0.2 - 0.1;
  b << 0.2 - 0.1, -0.2 - 0.1;
  s.vc.bezier_coeffs = bezierBetween(a, b, 4, rng, 0.05);
  s.gains = defaultGains(2, {0, 1});
  return s;
}

inline Setup vlipSetup(std::mt19937& rng) {
  Setup s{vlip(), {}, {}};
  const Model& m = s.model;
  s.vc.outputs = {m.coordinate("pendulum"), m.coordinate("leg")};
  s.vc.phase = Eigen::VectorXd::Zero(m.nq);
  s.vc.phase(m.qn) = 1.0;
  s.vc.theta_plus = -0.6;
  s.vc.theta_minus = 0.6;
  Eigen::VectorXd a(2), b(2);
  a << 0.35, 0.8;
  b << 0.35, 0.8;
  s.vc.bezier_coeffs = bezierBetween(a, b, 4, rng, 0.05);
  // Leg force drives L, the pitch thruster drives θ; the yaw thruster is free (window).
  s.gains = defaultGains(2, {0, 1});
  return s;
}

/// The gait's constraints with phase θ = w q_n + c_outᵀ q_out (coefficient w on q_n) and θ±
/// shifted so that the manifold passes through the configuration q0 at phase s0 (same r, r', D
/// there; only the tangent changes).
inline VirtualConstraints scaledConstraints(const Model& m, const VirtualConstraints& vc, const Eigen::VectorXd& q0,
                                            double s0, double w) {
  double c_out_q = 0;
  for (int i = 0; i < m.nq; ++i)
    if (i != m.qn) c_out_q += vc.phase(i) * q0(i);
  VirtualConstraints v = vc;
  v.phase(m.qn) = w;
  v.theta_plus = w * q0(m.qn) + c_out_q - s0 * vc.phaseSpan();
  v.theta_minus = v.theta_plus + vc.phaseSpan();
  return v;
}

/// Section 3's scaling deformation at phase s0 with the w that makes α (eq 5 (eq:transversality)) vanish there.
struct ScaledPhase {
  VirtualConstraints vc;  ///< the deformed constraints
  Eigen::VectorXd q0;     ///< configuration at s0 (p_1 = 0)
  double theta0 = 0;      ///< θ of the deformed phase at s0
  double w = 0;           ///< w*
  double alpha0 = 0;      ///< α of the designed phase (w = 1) at s0
};

inline ScaledPhase scaledPhase(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, double s0) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(vc.size()), uf = Eigen::VectorXd::Zero(m.nu());
  HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  ManifoldPoint p;
  REQUIRE(restrictionDynamics(m, vc, g, ws, vc.theta_plus + s0 * vc.phaseSpan(), 1.0, zero, uf, p) == Status::Ok);
  ScaledPhase out;
  out.q0 = ws.zd.q;
  out.alpha0 = p.alpha;
  // With θ = w q_n + c_outᵀ q_out the tangent is ν_w = [ν_out; (1 − c_outᵀν_out)/w]:
  // α(w) = A + B/w with A = B* D [ν_out; 0], B = B* D [0; 1 − c_outᵀν_out].
  const auto& P = ws.model.pinned;
  Eigen::VectorXd nu_out = ws.zd.nu, nu_n = Eigen::VectorXd::Zero(m.nq);
  nu_out(m.qn) = 0;
  nu_n(m.qn) = ws.zd.nu(m.qn) * vc.phase(m.qn);
  massMatrix(m, ws.model, ws.zd.q);  // restrictionDynamics does not compute D
  const Eigen::MatrixXd Dpp = ws.model.D(P, P);
  const double A = ws.zd.bstar.dot(Dpp * nu_out(P)), B = ws.zd.bstar.dot(Dpp * nu_n(P));
  REQUIRE(std::abs(A) > 1e-6);
  out.w = -B / A;
  out.vc = scaledConstraints(m, vc, out.q0, s0, out.w);
  out.theta0 = out.vc.theta_plus + s0 * out.vc.phaseSpan();
  return out;
}

}  // namespace primer::test
