#pragma once
// The Poincaré map of the full-order closed loop (HzdClosedLoop, closed_loop.hpp) from one
// post-impact state to the next, simulated with HybridSimulator: FullStatePoincare, its
// finite-difference Jacobian, fixed point and eigenvalues (eigenvaluesOf).
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "primer/hzd/closed_loop.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// Eigenvalues of a small real matrix. Householder reduction to Hessenberg form here, then
/// Eigen's real Schur iteration: Eigen's own HessenbergDecomposition instantiates a block
/// Householder product that GCC 12 flags with a false -Wmaybe-uninitialized (fatal under -Werror).
PRIMER_INLINE Eigen::VectorXcd eigenvaluesOf(const Eigen::MatrixXd& J);

/// Central differences of a map z -> z' at z: `map(z, out)` returns a Status (the first not Ok
/// is returned).
template <class Map>
Status mapJacobian(Map&& map, const Eigen::VectorXd& z, Eigen::MatrixXd& J, double eps) {
  const Eigen::Index n = z.size();
  J.resize(n, n);
  Eigen::VectorXd a = z, b = z, fa, fb;
  for (Eigen::Index i = 0; i < n; ++i) {
    a(i) = z(i) + eps;
    b(i) = z(i) - eps;
    Status st = map(a, fa);
    if (st == Status::Ok) st = map(b, fb);
    if (st != Status::Ok) return st;
    J.col(i) = (fa - fb) / (2 * eps);
    a(i) = b(i) = z(i);
  }
  return Status::Ok;
}

/// Newton's method on P(z) − z = 0 from z, with P's Jacobian by `jacobian(z, J)`; residual is
/// |P(z) − z| at the last iterate. Diverged when it ends above 1e3 tol.
template <class Map, class Jacobian>
Status mapFixedPoint(Map&& map, Jacobian&& jacobian, Eigen::VectorXd& z, int iterations, double tol,
                     double& residual) {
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
    z -= (J - Eigen::MatrixXd::Identity(z.size(), z.size())).fullPivLu().solve(res);
  }
  Status st = map(z, pz);
  if (st != Status::Ok) return st;
  residual = (pz - z).norm();
  return residual < 1e3 * tol ? Status::Ok : Status::Diverged;
}

/// The closed loop's Poincaré map on the post-impact section, in the coordinates
/// z = [q_P; q̇_P] of the pinned coordinates (p_1 only translates the robot and ṗ_1 = 0).
class FullStatePoincare {
 public:
  PRIMER_INLINE FullStatePoincare(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                  const Relabeling& rl, double h = 1e-3);

  int size() const { return 2 * int(pinned_.size()); }
  PRIMER_INLINE Eigen::VectorXd fromState(const Eigen::VectorXd& x) const;
  PRIMER_INLINE Eigen::VectorXd toState(const Eigen::VectorXd& z) const;

  /// One step: from post-impact z to the next post-impact z (and the step's duration).
  PRIMER_INLINE Status map(const Eigen::VectorXd& z, Eigen::VectorXd& z_next, double* period = nullptr);

  /// Central-difference Jacobian of the map at z.
  PRIMER_INLINE Status jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, double eps = 1e-6);

  /// Newton's method on P(z) − z = 0, starting from z. The map's image lies in the
  /// post-impact section, so DP has one zero eigenvalue and DP − I stays invertible.
  PRIMER_INLINE Status fixedPoint(Eigen::VectorXd& z, int iterations = 8, double tol = 1e-10);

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

#if PRIMER_DEFINITIONS

PRIMER_INLINE Eigen::VectorXcd eigenvaluesOf(const Eigen::MatrixXd& J) {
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

PRIMER_INLINE FullStatePoincare::FullStatePoincare(const Model& m, const VirtualConstraints& vc,
                                                   const ControllerGains& g, const Relabeling& rl, double h)
    : m_(m), sys_(m, vc, g, rl), sim_(2 * m.nq), h_(h) {
  Data<double> d(m);
  pinned_ = d.pinned;
}

PRIMER_INLINE Eigen::VectorXd FullStatePoincare::fromState(const Eigen::VectorXd& x) const {
  Eigen::VectorXd z(size());
  const int np = int(pinned_.size());
  for (int i = 0; i < np; ++i) {
    z(i) = x(pinned_[i]);
    z(np + i) = x(m_.nq + pinned_[i]);
  }
  return z;
}

PRIMER_INLINE Eigen::VectorXd FullStatePoincare::toState(const Eigen::VectorXd& z) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * m_.nq);
  const int np = int(pinned_.size());
  for (int i = 0; i < np; ++i) {
    x(pinned_[i]) = z(i);
    x(m_.nq + pinned_[i]) = z(np + i);
  }
  return x;
}

PRIMER_INLINE Status FullStatePoincare::map(const Eigen::VectorXd& z, Eigen::VectorXd& z_next, double* period) {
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

PRIMER_INLINE Status FullStatePoincare::jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, double eps) {
  return mapJacobian([&](const Eigen::VectorXd& a, Eigen::VectorXd& out) { return map(a, out); }, z, J, eps);
}

PRIMER_INLINE Status FullStatePoincare::fixedPoint(Eigen::VectorXd& z, int iterations, double tol) {
  return mapFixedPoint([&](const Eigen::VectorXd& a, Eigen::VectorXd& out) { return map(a, out); },
                       [&](const Eigen::VectorXd& a, Eigen::MatrixXd& J) { return jacobian(a, J); }, z, iterations,
                       tol, residual);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
