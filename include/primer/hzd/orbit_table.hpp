#pragma once
// The target periodic orbit θ̇*(θ) of a gait's undeformed zero dynamics, tabulated: what the
// thruster window drives (θ, θ̇) back to, the step time the parameter rule scales the horizon by,
// the phases of a ZeroDynamicsTable's nodes, and θ̇⁻ for the impact velocity ratio.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// θ̇*(θ) of the undeformed orbit, tabulated on a uniform θ grid from θ⁺ to θ⁻.
/// Built from ξ = θ̇²/2, which obeys the linear ODE dξ/dθ = −(2β_1/α) ξ − β_2/α along eq 10 (eq:rest-dyn).
struct OrbitTable {
  double theta0 = 0, step = 1;
  std::vector<double> xi;  ///< θ̇²/2 at the grid points

  template <class D>
  static OrbitTable build(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                          double dtheta_plus, const Eigen::MatrixBase<D>& u_free, int points = 400) {
    OrbitTable t;
    t.theta0 = vc.theta_plus;
    t.step = vc.phaseSpan() / (points - 1);
    t.xi.resize(points);
    HzdData ws(m, vc.size());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(vc.size());
    auto f = [&](double th, double xi) {
      ManifoldPoint p;
      const Status st = restrictionDynamics(m, vc, g, ws, th, 1.0, zero, u_free, p);
      if (st != Status::Ok) throw Error(std::string("orbit table: ") + toString(st) + " at theta = " + std::to_string(th));
      return (-2.0 * p.beta1 * xi - p.beta2) / p.alpha;
    };
    double xi = 0.5 * dtheta_plus * dtheta_plus;
    for (int k = 0; k < points; ++k) {
      t.xi[k] = xi;
      const double th = t.theta0 + k * t.step, h = t.step;
      const double k1 = f(th, xi), k2 = f(th + h / 2, xi + h / 2 * k1), k3 = f(th + h / 2, xi + h / 2 * k2),
                   k4 = f(th + h, xi + h * k3);
      xi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (xi <= 0) throw Error("orbit table: the target orbit stalls (theta_dot reaches 0) at theta = " + std::to_string(th));
    }
    return t;
  }
  /// θ̇* and dθ̇*/dθ at θ (clamped to the table), with the sign of the step direction.
  PRIMER_INLINE void at(double theta, double& dtheta, double& slope) const;
  /// Time along the orbit at each grid point, t = ∫ dθ / θ̇* (trapezoidal); back() is the step time.
  PRIMER_INLINE std::vector<double> times() const;
  /// The step time of the undeformed orbit, s.
  double stepTime() const { return times().back(); }
  /// count phases s ∈ [0, 1] equally spaced in τ = (s + t(s)/T)/2, the mean of the phase and of
  /// the time along the orbit (t = ∫ dθ / θ̇*, trapezoidal on the table's grid; T the step time),
  /// continued with the end spacings `extension` past either end: node phases of a
  /// ZeroDynamicsTable dense where θ̇ is slow (where the coefficients change fastest in s, e.g.
  /// the VLIP's step ends) without leaving the fast part of the step sparse.
  PRIMER_INLINE std::vector<double> tablePhases(int count, double extension = 0.1) const;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE void OrbitTable::at(double theta, double& dtheta, double& slope) const {
  if (xi.size() < 2) throw InputError("OrbitTable: empty table (build it with OrbitTable::build)");
  const double x = std::clamp((theta - theta0) / step, 0.0, double(xi.size() - 1));
  const int k = std::min(int(x), int(xi.size()) - 2);
  const double a = x - k;
  const double e = (1 - a) * xi[k] + a * xi[k + 1];
  const double dir = step > 0 ? 1.0 : -1.0;
  dtheta = dir * std::sqrt(2.0 * std::max(e, 0.0));
  slope = (xi[k + 1] - xi[k]) / step / std::max(std::abs(dtheta), 1e-6) * dir;
}

PRIMER_INLINE std::vector<double> OrbitTable::times() const {
  if (xi.size() < 2) throw InputError("OrbitTable: empty table (build it with OrbitTable::build)");
  std::vector<double> t(xi.size(), 0.0);
  for (std::size_t k = 1; k < xi.size(); ++k)
    t[k] = t[k - 1] + 0.5 * std::abs(step) * (1 / std::sqrt(2 * xi[k - 1]) + 1 / std::sqrt(2 * xi[k]));
  return t;
}

PRIMER_INLINE std::vector<double> OrbitTable::tablePhases(int count, double extension) const {
  if (xi.size() < 2) throw InputError("OrbitTable: empty table (build it with OrbitTable::build)");
  count = std::max(count, 4);
  const std::size_t N = xi.size();
  std::vector<double> t = times();
  const double T = t.back();
  for (std::size_t k = 0; k < N; ++k) t[k] = 0.5 * (double(k) / double(N - 1) + t[k] / T);  // τ
  std::vector<double> s;
  std::size_t k = 0;
  for (int j = 0; j < count; ++j) {
    const double tj = double(j) / (count - 1);
    while (k + 2 < N && t[k + 1] < tj) ++k;
    const double a = std::clamp((tj - t[k]) / (t[k + 1] - t[k]), 0.0, 1.0);
    s.push_back((double(k) + a) / double(N - 1));
  }
  const double h0 = s[1] - s[0], h1 = s[s.size() - 1] - s[s.size() - 2];
  std::vector<double> out;
  for (int e = int(std::ceil(extension / h0 - 1e-9)); e > 0; --e) out.push_back(-e * h0);
  out.insert(out.end(), s.begin(), s.end());
  for (int e = 1; e <= int(std::ceil(extension / h1 - 1e-9)); ++e) out.push_back(1.0 + e * h1);
  return out;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
