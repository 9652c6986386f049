#pragma once
// Hybrid invariance, Poincaré maps and feasibility of a planar HZD gait.
//
//  * manifoldImpact / makeImpactInvariant: the impact of the manifold's end point (s = 1) and
//    the standard HZD construction (Westervelt-Grizzle-Koditschek 2003; Westervelt et al. 2007,
//    ch. 6) that picks θ⁺ and the first two Bezier columns α_0, α_1 from the last two so that
//    the post-impact configuration and velocity direction lie on the manifold at s = 0.
//  * ZeroDynamicsMap: the restricted Poincaré map. With ζ = ½θ̇², eq 9 is linear in ζ:
//      dζ/dθ = θ̈ = −(2 β_1 ζ + β_2 − B* B_free u_free) / α,
//    so over a step ζ⁻ = a ζ⁺ + b, and the impact on the manifold gives θ̇⁺ = δ θ̇⁻: the map
//    ζ⁺ ↦ δ² (a ζ⁺ + b) has the fixed point ζ⁻* = b / (1 − a δ²) and eigenvalue a δ².
//  * gaitReport: joint torques, GRF, friction ratio, swing-foot clearance and the impact impulse
//    along the fixed orbit, all algebraic on the manifold (Section 4 of the paper).
//  * FullStatePoincare: the closed loop's map from one post-impact state to the next,
//    simulated with HybridSimulator, its finite-difference Jacobian and fixed point.
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "primer/hzd/closed_loop.hpp"
#include "primer/integrate/hybrid_simulator.hpp"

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

inline ManifoldImpact manifoldImpact(const Model& m, const VirtualConstraints& vc,
                                     const Relabeling& rl) {
  ManifoldImpact r;
  HzdData ws(m, vc.size());
  Data<double>& d = ws.model;
  ws.q.setZero();
  manifoldState(m, vc, ws, vc.theta_minus, 1.0, Eigen::VectorXd::Zero(vc.size()));
  for (int k : m.p1) ws.q(k) = 0.0;
  r.q_minus = ws.q;
  r.nu_minus = ws.nu;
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
    e = std::max(e, std::abs(r.q_plus(k) - vc.alpha(i, 0)));
    e = std::max(e, std::abs(r.dq_plus(k) - ws.dq(k)));
  }
  r.invariance_error = e;
  return r;
}

/// Sets θ⁺, α_0 and α_1 from θ⁻, α_{M−1}, α_M so that the impact maps the end of the manifold
/// into its start (hybrid invariance of the zero dynamics). Requires M ≥ 3 so that α_1 and
/// α_{M−1} are distinct columns.
inline Status makeImpactInvariant(const Model& m, VirtualConstraints& vc, const Relabeling& rl) {
  const int M = int(vc.alpha.cols()) - 1;
  if (M < 3) throw InputError("makeImpactInvariant: Bezier degree must be at least 3");
  HzdData ws(m, vc.size());
  ws.q.setZero();
  manifoldState(m, vc, ws, vc.theta_minus, 1.0, Eigen::VectorXd::Zero(vc.size()));
  for (int k : m.p1) ws.q(k) = 0.0;
  Eigen::VectorXd qm = ws.q, qp, dqp;
  relabel(m, ws.model, rl, qm, Eigen::VectorXd::Zero(m.nq), qp, dqp);
  vc.theta_plus = vc.phase.dot(qp);
  for (int i = 0; i < vc.size(); ++i) vc.alpha(i, 0) = qp(vc.outputs[i]);
  if (!(std::abs(vc.dtheta()) > 1e-9)) return Status::LostTransversality;
  // Tangent at s = 1 with the new Δθ, its impact, and the matching slope at s = 0.
  manifoldState(m, vc, ws, vc.theta_minus, 1.0, Eigen::VectorXd::Zero(vc.size()));
  for (int k : m.p1) ws.q(k) = 0.0;
  const Eigen::VectorXd num = ws.nu;
  const ImpactResult imp = impactMap(m, ws.model, rl, qm, num);
  if (imp.status != Status::Ok) return imp.status;
  relabel(m, ws.model, rl, qm, imp.dq_plus, qp, dqp);
  const double dth = vc.phase.dot(dqp);
  if (!(std::abs(dth) > 1e-9)) return Status::LostTransversality;
  for (int i = 0; i < vc.size(); ++i)
    vc.alpha(i, 1) = vc.alpha(i, 0) + vc.dtheta() / M * dqp(vc.outputs[i]) / dth;
  return Status::Ok;
}

/// The restricted Poincaré map (eq 9 over a step, then the impact on the manifold).
struct ZeroDynamicsMap {
  Status status = Status::Ok;
  double delta = 0;              ///< θ̇⁺ = δ θ̇⁻
  double a = 0, b = 0;           ///< ζ⁻ = a ζ⁺ + b
  std::vector<double> theta;     ///< nodes θ⁺ … θ⁻
  std::vector<double> a_i, b_i;  ///< ζ(θ_i) = a_i ζ⁺ + b_i
  double min_abs_alpha = std::numeric_limits<double>::infinity();
  double sign = 1;               ///< sign of θ̇ on the gait (sign of θ⁻ − θ⁺)

  /// ζ⁻* of the fixed point (NaN if none: needs a δ² < 1 and b > 0).
  double zetaMinusStar() const {
    const double z = b / (1 - a * delta * delta);
    return (status == Status::Ok && a * delta * delta < 1 && z > 0) ? z : std::nan("");
  }
  /// θ̇⁺ at the fixed point, NaN if none or if the fixed orbit stalls inside the step.
  double fixedPoint() const {
    const double zm = zetaMinusStar();
    if (!std::isfinite(zm)) return zm;
    const double zp = delta * delta * zm;
    for (std::size_t i = 0; i < a_i.size(); ++i)
      if (!(a_i[i] * zp + b_i[i] > 0)) return std::nan("");
    return sign * std::sqrt(2 * zp);
  }
  double eigenvalue() const { return a * delta * delta; }  ///< dP/dθ̇⁺ = dP/dζ⁺
  /// Next post-impact θ̇⁺ from θ̇⁺ (NaN if the step is not completed: θ̇ reaches 0).
  double operator()(double dtheta_plus) const {
    const double zp = 0.5 * dtheta_plus * dtheta_plus;
    for (std::size_t i = 0; i < a_i.size(); ++i)
      if (!(a_i[i] * zp + b_i[i] > 0)) return std::nan("");
    return delta * sign * std::sqrt(2 * (a * zp + b));
  }
  /// Duration of the step started with θ̇⁺ (trapezoid in θ of 1/|θ̇|).
  double stepTime(double dtheta_plus) const {
    const double zp = 0.5 * dtheta_plus * dtheta_plus;
    double T = 0;
    for (std::size_t i = 1; i < theta.size(); ++i) {  // clamped so a stalling orbit stays finite
      const double v0 = std::sqrt(std::max(1e-12, 2 * (a_i[i - 1] * zp + b_i[i - 1])));
      const double v1 = std::sqrt(std::max(1e-12, 2 * (a_i[i] * zp + b_i[i])));
      T += 0.5 * std::abs(theta[i] - theta[i - 1]) * (1 / v0 + 1 / v1);
    }
    return T;
  }
};

/// Builds the restricted Poincaré map by RK4 in θ on `steps` intervals (free inputs held).
inline ZeroDynamicsMap zeroDynamicsMap(const Model& m, const VirtualConstraints& vc,
                                       const ControllerGains& g, const Relabeling& rl,
                                       int steps = 400,
                                       const Eigen::VectorXd& u_free = Eigen::VectorXd()) {
  ZeroDynamicsMap z;
  const ManifoldImpact imp = manifoldImpact(m, vc, rl);
  z.status = imp.status;
  if (imp.status != Status::Ok) return z;
  z.delta = imp.delta;
  z.sign = vc.dtheta() > 0 ? 1 : -1;
  HzdData ws(m, vc.size());
  ws.q.setZero();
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
  const double hth = vc.dtheta() / steps;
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

inline GaitReport gaitReport(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                             const Relabeling& rl, const ZeroDynamicsMap& zd, double dtheta_plus,
                             int samples = 100, double s_lo = 0.0, double s_hi = 0.97) {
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
  ws.q.setZero();
  Data<double> d(m);
  const Eigen::VectorXd sigma = Eigen::VectorXd::Zero(vc.size()), uf = Eigen::VectorXd::Zero(m.nu());
  const int nodes = int(zd.theta.size());
  double prev_u2 = 0, prev_dth = 0;
  for (int k = 0; k <= samples; ++k) {
    const double s = double(k) / samples;
    const double th = vc.theta_plus + s * vc.dtheta();
    // ζ at θ by linear interpolation between the map's nodes.
    const double f = s * (nodes - 1);
    const int i0 = std::min(nodes - 2, int(f));
    const double w = f - i0;
    const double zeta = (1 - w) * (zd.a_i[i0] * zp + zd.b_i[i0]) + w * (zd.a_i[i0 + 1] * zp + zd.b_i[i0 + 1]);
    const double dth = zd.sign * std::sqrt(std::max(0.0, 2 * zeta));
    ManifoldPoint p;
    const Status st = restrictionDynamics(m, vc, g, ws, th, dth, sigma, uf, p);
    if (st != Status::Ok) {
      r.status = st;
      return r;
    }
    const double Fx = ws.F(0), Fz = ws.F(ws.F.size() - 1);
    r.min_normal_force = std::min(r.min_normal_force, Fz);
    r.max_friction_ratio = std::max(r.max_friction_ratio, Fz > 0 ? std::abs(Fx) / Fz : 1e9);
    const double u2 = ws.u.head(int(m.actuators.size())).squaredNorm();
    if (k > 0)  // trapezoid of |u|² over dt = dθ / θ̇
      r.effort += 0.5 * (u2 + prev_u2) * 0.5 * (1 / std::max(1e-6, std::abs(dth)) + 1 / std::max(1e-6, std::abs(prev_dth))) *
                  std::abs(vc.dtheta()) / samples;
    prev_u2 = u2;
    prev_dth = dth;
    for (std::size_t a = 0; a < m.actuators.size(); ++a) {
      r.max_abs_torque = std::max(r.max_abs_torque, std::abs(ws.u(int(a))));
      r.max_torque_ratio = std::max(r.max_torque_ratio, std::abs(ws.u(int(a))) / m.actuators[a].effort_limit);
    }
    for (int j = 0; j < m.nq; ++j) {
      if (std::isfinite(m.lower[j])) r.joint_limit_margin = std::min(r.joint_limit_margin, ws.q(j) - m.lower[j]);
      if (std::isfinite(m.upper[j])) r.joint_limit_margin = std::min(r.joint_limit_margin, m.upper[j] - ws.q(j));
    }
    if (s >= s_lo && s <= s_hi) {
      forwardKinematics(m, d, ws.q);
      r.min_swing_height = std::min(r.min_swing_height, pointPosition(d, rl.swing).z());
    }
  }
  r.effort /= std::max(1e-9, std::abs(r.step_length));
  return r;
}

/// Eigenvalues of a small real matrix. Householder reduction to Hessenberg form here, then
/// Eigen's real Schur iteration: Eigen's own HessenbergDecomposition instantiates a block
/// Householder product that GCC 12 flags with a false -Wmaybe-uninitialized (fatal under -Werror).
inline Eigen::VectorXcd eigenvaluesOf(const Eigen::MatrixXd& J) {
  const int n = int(J.rows());
  Eigen::MatrixXd H = J;
  for (int k = 0; k + 2 < n; ++k) {
    Eigen::VectorXd v = H.col(k).tail(n - k - 1);
    double a = v.norm();
    if (a == 0) continue;
    if (v(0) > 0) a = -a;
    v(0) -= a;
    v.normalize();
    H.bottomRows(n - k - 1) -= 2.0 * v * (v.transpose() * H.bottomRows(n - k - 1));
    H.rightCols(n - k - 1) -= 2.0 * (H.rightCols(n - k - 1) * v) * v.transpose();
  }
  Eigen::RealSchur<Eigen::MatrixXd> rs(n);
  rs.computeFromHessenberg(H, Eigen::MatrixXd::Identity(n, n), false);
  const Eigen::MatrixXd& T = rs.matrixT();
  Eigen::VectorXcd ev(n);
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n && T(i + 1, i) != 0) {  // 2x2 block: complex pair
      const double p = 0.5 * (T(i, i) + T(i + 1, i + 1));
      const double det = T(i, i) * T(i + 1, i + 1) - T(i, i + 1) * T(i + 1, i);
      const std::complex<double> d = std::sqrt(std::complex<double>(p * p - det));
      ev(i) = p + d;
      ev(i + 1) = p - d;
      ++i;
    } else {
      ev(i) = T(i, i);
    }
  }
  return ev;
}

/// The closed loop's Poincaré map on the post-impact section, in the coordinates
/// z = [q_P; q̇_P] of the pinned coordinates (p_1 only translates the robot and ṗ_1 = 0).
class FullStatePoincare {
 public:
  FullStatePoincare(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                    const Relabeling& rl, double h = 1e-3)
      : m_(m), sys_(m, vc, g, rl), sim_(2 * m.nq), h_(h) {
    Data<double> d(m);
    pinned_ = d.pinned;
  }

  int size() const { return 2 * int(pinned_.size()); }
  Eigen::VectorXd fromState(const Eigen::VectorXd& x) const {
    Eigen::VectorXd z(size());
    const int np = int(pinned_.size());
    for (int i = 0; i < np; ++i) {
      z(i) = x(pinned_[i]);
      z(np + i) = x(m_.nq + pinned_[i]);
    }
    return z;
  }
  Eigen::VectorXd toState(const Eigen::VectorXd& z) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * m_.nq);
    const int np = int(pinned_.size());
    for (int i = 0; i < np; ++i) {
      x(pinned_[i]) = z(i);
      x(m_.nq + pinned_[i]) = z(np + i);
    }
    return x;
  }

  /// One step: from post-impact z to the next post-impact z (and the step's duration).
  Status map(const Eigen::VectorXd& z, Eigen::VectorXd& z_next, double* period = nullptr) {
    sys_.restart(0.0);
    SimOptions o;
    o.max_events = 1;
    const SimResult r = sim_.run(sys_, toState(z), 0.0, max_step_time, h_, o);
    message = r.message;
    if (r.status != Status::Ok) return r.status;
    if (r.event_times.empty()) {
      message = "no impact within " + std::to_string(max_step_time) + " s";
      return Status::Diverged;
    }
    z_next = fromState(r.x);
    if (period) *period = r.event_times.front();
    return Status::Ok;
  }

  /// Central-difference Jacobian of the map at z.
  Status jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, double eps = 1e-6) {
    const int n = size();
    J.resize(n, n);
    Eigen::VectorXd zp, zm;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd a = z, b = z;
      a(i) += eps;
      b(i) -= eps;
      Status st = map(a, zp);
      if (st != Status::Ok) return st;
      st = map(b, zm);
      if (st != Status::Ok) return st;
      J.col(i) = (zp - zm) / (2 * eps);
    }
    return Status::Ok;
  }

  /// Newton's method on P(z) − z = 0, starting from z. The map's image lies in the
  /// post-impact section, so DP has one zero eigenvalue and DP − I stays invertible.
  Status fixedPoint(Eigen::VectorXd& z, int iterations = 8, double tol = 1e-10) {
    Eigen::VectorXd pz;
    Eigen::MatrixXd J;
    for (int it = 0; it < iterations; ++it) {
      Status st = map(z, pz);
      if (st != Status::Ok) return st;
      const Eigen::VectorXd res = pz - z;
      residual = res.norm();
      if (residual < tol) return Status::Ok;
      st = jacobian(z, J);
      if (st != Status::Ok) return st;
      z -= (J - Eigen::MatrixXd::Identity(size(), size())).fullPivLu().solve(res);
    }
    Status st = map(z, pz);
    if (st != Status::Ok) return st;
    residual = (pz - z).norm();
    return residual < 1e3 * tol ? Status::Ok : Status::Diverged;
  }

  static Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& J) { return eigenvaluesOf(J); }

  HzdClosedLoop& system() { return sys_; }
  double max_step_time = 5.0;  ///< a step longer than this counts as a failure
  double residual = 0;         ///< |P(z) − z| at the last fixedPoint iterate
  std::string message;

 private:
  const Model& m_;
  HzdClosedLoop sys_;
  HybridSimulator sim_;
  double h_;
  std::vector<int> pinned_;
};

}  // namespace primer
