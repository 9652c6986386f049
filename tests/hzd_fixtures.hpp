#pragma once
// Virtual constraints used by the HZD tests before shipped gaits are loaded: smooth Bezier
// curves through plausible walking poses, randomised per seed. Not periodic gaits.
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
  s.vc.alpha = bezierBetween(a, b, 5, rng, 0.1);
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
  s.vc.alpha = bezierBetween(a, b, 4, rng, 0.05);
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
  s.vc.alpha = bezierBetween(a, b, 4, rng, 0.05);
  // Leg force drives L, the pitch thruster drives θ; the yaw thruster is free (window).
  s.gains = defaultGains(2, {0, 1});
  return s;
}

}  // namespace primer::test
