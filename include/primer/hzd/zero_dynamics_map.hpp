#pragma once
// The restricted Poincaré map of a planar HZD gait:
//  * ZeroDynamicsMap: the restricted Poincaré map. With ζ = ½θ̇², eq 10 (eq:rest-dyn) is linear in ζ:
//      dζ/dθ = θ̈ = −(2 β_1 ζ + β_2 − B* B_free u_free) / α,
//    so over a step ζ⁻ = a ζ⁺ + b, and the impact on the manifold gives θ̇⁺ = δ θ̇⁻: the map
//    ζ⁺ ↦ δ² (a ζ⁺ + b) has the fixed point ζ⁻* = b / (1 − a δ²) and eigenvalue a δ².
#include <algorithm>
#include <cmath>
#include <limits>

#include "primer/hzd/impact_invariance.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// The restricted Poincaré map (eq 10 (eq:rest-dyn) over a step, then the impact on the manifold).
struct ZeroDynamicsMap {
  Status status = Status::Ok;
  double delta = 0;              ///< θ̇⁺ = δ θ̇⁻
  double a = 0, b = 0;           ///< ζ⁻ = a ζ⁺ + b
  std::vector<double> theta;     ///< nodes θ⁺ … θ⁻
  std::vector<double> a_i, b_i;  ///< ζ(θ_i) = a_i ζ⁺ + b_i
  double min_abs_alpha = std::numeric_limits<double>::infinity();
  double sign = 1;               ///< sign of θ̇ on the gait (sign of θ⁻ − θ⁺)

  /// ζ⁻* of the fixed point (NaN if none: needs a δ² < 1 and b > 0).
  PRIMER_INLINE double zetaMinusStar() const;
  /// θ̇⁺ at the fixed point, NaN if none or if the fixed orbit stalls inside the step.
  PRIMER_INLINE double fixedPoint() const;
  double eigenvalue() const { return a * delta * delta; }  ///< dP/dθ̇⁺ = dP/dζ⁺
  /// Next post-impact θ̇⁺ from θ̇⁺ (NaN if the step is not completed: θ̇ reaches 0).
  PRIMER_INLINE double operator()(double dtheta_plus) const;
  /// Duration of the step started with θ̇⁺ (trapezoid in θ of 1/|θ̇|).
  PRIMER_INLINE double stepTime(double dtheta_plus) const;
  /// ζ = ½θ̇² at the step's fraction s ∈ [0, 1] of the orbit started with ζ⁺, linear between the
  /// nodes (uniform in θ).
  PRIMER_INLINE double zetaAt(double s, double zeta_plus) const;
};

/// Builds the restricted Poincaré map by RK4 in θ on `steps` intervals (free inputs held).
PRIMER_INLINE ZeroDynamicsMap zeroDynamicsMap(const Model& m, const VirtualConstraints& vc,
                                              const ControllerGains& g, const Relabeling& rl,
                                              int steps = 400,
                                              const Eigen::VectorXd& u_free = Eigen::VectorXd());

#if PRIMER_DEFINITIONS

PRIMER_INLINE double ZeroDynamicsMap::zetaMinusStar() const {
  const double z = b / (1 - a * delta * delta);
  return (status == Status::Ok && a * delta * delta < 1 && z > 0) ? z : std::nan("");
}

PRIMER_INLINE double ZeroDynamicsMap::fixedPoint() const {
  const double zm = zetaMinusStar();
  if (!std::isfinite(zm)) return zm;
  const double zp = delta * delta * zm;
  for (std::size_t i = 0; i < a_i.size(); ++i)
    if (!(a_i[i] * zp + b_i[i] > 0)) return std::nan("");
  return sign * std::sqrt(2 * zp);
}

PRIMER_INLINE double ZeroDynamicsMap::operator()(double dtheta_plus) const {
  const double zp = 0.5 * dtheta_plus * dtheta_plus;
  for (std::size_t i = 0; i < a_i.size(); ++i)
    if (!(a_i[i] * zp + b_i[i] > 0)) return std::nan("");
  return delta * sign * std::sqrt(2 * (a * zp + b));
}

PRIMER_INLINE double ZeroDynamicsMap::stepTime(double dtheta_plus) const {
  const double zp = 0.5 * dtheta_plus * dtheta_plus;
  double T = 0;
  for (std::size_t i = 1; i < theta.size(); ++i) {  // clamped so a stalling orbit stays finite
    const double v0 = std::sqrt(std::max(1e-12, 2 * (a_i[i - 1] * zp + b_i[i - 1])));
    const double v1 = std::sqrt(std::max(1e-12, 2 * (a_i[i] * zp + b_i[i])));
    T += 0.5 * std::abs(theta[i] - theta[i - 1]) * (1 / v0 + 1 / v1);
  }
  return T;
}

PRIMER_INLINE double ZeroDynamicsMap::zetaAt(double s, double zeta_plus) const {
  const int nodes = int(theta.size());
  const double f = s * (nodes - 1);
  const int i0 = std::min(nodes - 2, int(f));
  const double w = f - i0;
  return (1 - w) * (a_i[i0] * zeta_plus + b_i[i0]) + w * (a_i[i0 + 1] * zeta_plus + b_i[i0 + 1]);
}

PRIMER_INLINE ZeroDynamicsMap zeroDynamicsMap(const Model& m, const VirtualConstraints& vc,
                                              const ControllerGains& g, const Relabeling& rl,
                                              int steps,
                                              const Eigen::VectorXd& u_free) {
  ZeroDynamicsMap z;
  const ManifoldImpact imp = manifoldImpact(m, vc, rl);
  z.status = imp.status;
  if (imp.status != Status::Ok) return z;
  z.delta = imp.delta;
  z.sign = vc.phaseSpan() > 0 ? 1 : -1;
  HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  const Eigen::VectorXd uf = u_free.size() ? u_free : Eigen::VectorXd::Zero(m.nu());
  const Eigen::VectorXd sigma = Eigen::VectorXd::Zero(vc.size());
  // dζ/dθ = c1(θ) ζ + c0(θ).
  auto coeffs = [&](double th, double& c1, double& c0) {
    ManifoldPoint p;
    const Status st = restrictionDynamics(m, vc, g, ws, th, 0.0, sigma, uf, p);
    z.min_abs_alpha = std::min(z.min_abs_alpha, std::abs(p.alpha));
    if (st != Status::Ok) {
      z.status = st;
      c1 = c0 = 0;
      return;
    }
    c1 = -2 * p.beta1 / p.alpha;
    c0 = (-p.beta2 + p.thrust) / p.alpha;
  };
  const double hth = vc.phaseSpan() / steps;
  double za = 1, zb = 0, c1, c0;
  double th = vc.theta_plus;
  coeffs(th, c1, c0);
  z.theta.push_back(th);
  z.a_i.push_back(za);
  z.b_i.push_back(zb);
  for (int k = 0; k < steps && z.status == Status::Ok; ++k) {
    double m1, m0, e1, e0;
    coeffs(th + 0.5 * hth, m1, m0);
    coeffs(th + hth, e1, e0);
    // RK4 for the homogeneous (a) and particular (b) solutions of the linear ODE.
    const double ka1 = c1 * za, ka2 = m1 * (za + 0.5 * hth * ka1), ka3 = m1 * (za + 0.5 * hth * ka2),
                 ka4 = e1 * (za + hth * ka3);
    const double kb1 = c1 * zb + c0, kb2 = m1 * (zb + 0.5 * hth * kb1) + m0,
                 kb3 = m1 * (zb + 0.5 * hth * kb2) + m0, kb4 = e1 * (zb + hth * kb3) + e0;
    za += hth / 6 * (ka1 + 2 * ka2 + 2 * ka3 + ka4);
    zb += hth / 6 * (kb1 + 2 * kb2 + 2 * kb3 + kb4);
    th += hth;
    c1 = e1;
    c0 = e0;
    z.theta.push_back(th);
    z.a_i.push_back(za);
    z.b_i.push_back(zb);
  }
  z.a = za;
  z.b = zb;
  return z;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
