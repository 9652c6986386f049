#pragma once
// Target gait of the 3D VLIP: the virtual constraints θ = r_θ(φ), L = r_L(φ) of a linear inverted
// pendulum (LIP) walk at constant height z (Kajita et al.), fitted by Bezier polynomials.
// On the LIP the GRF points along the leg, so the target needs no thrust; the mass passes beside
// the foot at lateral distance w (θ is smallest at mid-stance, φ sweeps monotonically from
// φ⁺ = π − φ_e to φ⁻ = φ_e), and the mirrored touchdown (vlipMirroredTouchdown) makes the walk
// periodic for any (z, w, v, T).
#include <cmath>

#include "primer/hzd/virtual_constraints.hpp"
#include "primer/model/config.hpp"

namespace primer {

struct VlipGaitSpec {
  double height = 0.8;      ///< z, m
  double lateral = 0.06;    ///< w: mass-to-foot lateral distance at mid-stance, m
  double speed = 1.0;       ///< forward speed at mid-stance, m/s
  double duration = 0.4;    ///< stance time T, s
  int degree = 16;          ///< Bezier degree M: the fit's error, not the LIP, costs thrust on the
                            ///< manifold (docs/primer.md: at 1 m/s degree 10 needs up to 40 N)
};

struct VlipGait {
  VirtualConstraints vc;
  double dtheta_plus = 0;  ///< φ̇ at the start of the step on the target orbit
  double step_length = 0;  ///< forward distance between successive feet, m
};

/// Fits the LIP walk's (θ(φ), L(φ)) by least squares in the normalised phase s.
PRIMER_INLINE VlipGait designVlipGait(const Model& m, const VlipGaitSpec& g);

#if PRIMER_DEFINITIONS

PRIMER_INLINE VlipGait designVlipGait(const Model& m, const VlipGaitSpec& g) {
  const double om = std::sqrt(-m.gravity.z() / g.height);
  auto at = [&](double t, double& phi, double& theta, double& L, double& dphi) {
    const double x = g.speed / om * std::sinh(om * t), y = g.lateral * std::cosh(om * t);
    const double vx = g.speed * std::cosh(om * t), vy = g.lateral * om * std::sinh(om * t);
    const double d = std::hypot(x, y);
    phi = std::atan2(y, x);
    theta = std::atan2(d, g.height);
    L = std::hypot(d, g.height);
    dphi = (x * vy - y * vx) / (d * d);
  };
  VlipGait out;
  double phi_e, th, L, dphi;
  at(-g.duration / 2, phi_e, th, L, dphi);  // start: behind the foot
  out.dtheta_plus = dphi;
  out.vc.outputs = {m.coordinate("pendulum"), m.coordinate("leg")};
  out.vc.phase = Eigen::VectorXd::Zero(m.nq);
  out.vc.phase(m.qn) = 1.0;
  out.vc.theta_plus = phi_e;
  at(g.duration / 2, phi_e, th, L, dphi);
  out.vc.theta_minus = phi_e;
  out.step_length = 2 * g.speed / om * std::sinh(om * g.duration / 2);
  // Least-squares Bezier fit on samples of the LIP path, endpoints matched (heavily weighted).
  const int N = 200, M = g.degree;
  Eigen::MatrixXd A(N, M + 1);
  Eigen::MatrixXd Y(N, 2);
  for (int k = 0; k < N; ++k) {
    const double t = -g.duration / 2 + g.duration * k / (N - 1);
    double ph, th_k, L_k, dp;
    at(t, ph, th_k, L_k, dp);
    const double s = (ph - out.vc.theta_plus) / out.vc.phaseSpan();
    const double w = (k == 0 || k == N - 1) ? 1e3 : 1.0;
    for (int j = 0; j <= M; ++j) {
      double binom = 1;
      for (int i = 1; i <= j; ++i) binom = binom * (M - j + i) / i;
      A(k, j) = w * binom * std::pow(s, j) * std::pow(1 - s, M - j);
    }
    Y(k, 0) = w * th_k;
    Y(k, 1) = w * L_k;
  }
  out.vc.bezier_coeffs = A.colPivHouseholderQr().solve(Y).transpose();
  return out;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
