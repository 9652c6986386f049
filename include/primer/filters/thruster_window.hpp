#pragma once
// Thrusters restore hybrid invariance (Section 1, "thruster actions during a small part of a gait
// cycle"): during a window s ∈ [s_begin, s_end] of each step they drive the internal state
// (θ, θ̇) back to the target periodic orbit θ̇*(θ), so that a gait the primer has deformed
// returns to the same step-to-step fixed point.
//
// On the manifold, eq 10 (eq:rest-dyn) with thrust reads α θ̈ = −β_1 θ̇² − β_2 + b_T T,
// b_T = B* B_T. The window law asks θ̈ = θ̈*(θ) + k (θ̇*(θ) − θ̇) and solves for T (least norm over
// the window's thrusters), saturated at the thrust limits.
#include <algorithm>
#include <cmath>
#include <vector>

#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// θ̇*(θ) of the undeformed orbit, tabulated on a uniform θ grid from θ⁺ to θ⁻.
/// Built from ξ = θ̇²/2, which obeys the linear ODE dξ/dθ = −(2β_1/α) ξ − β_2/α along eq 9.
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

/// What the window did in a tick.
enum class WindowState {
  Off,        ///< outside the window (or no window thrusters): thrust off
  Acting,     ///< the window thrust drives (θ, θ̇) to the target orbit
  Saturated,  ///< acting, with at least one thruster clamped at its limit
  CannotAct,  ///< inside the window, but the thrusters have no effect on θ here (B* B_T ≈ 0)
};

PRIMER_INLINE const char* toString(WindowState s);

struct ThrusterWindow {
  double s_begin = 0.05, s_end = 0.4;  ///< window in the normalised phase s
  double gain = 15.0;                  ///< k, 1/s
  std::vector<int> thrusters;          ///< indices into u of the thrusters that act in the window
  OrbitTable orbit;
};

/// Throws InputError when a window input is not a thruster of m, u_free does not have nu
/// entries, or the orbit table was never built while the window has thrusters.
PRIMER_INLINE void checkWindow(const Model& m, const ThrusterWindow& w, Eigen::Index u_free_size);

/// Thrust for the window (written into the thruster entries of u_free, others untouched) and what
/// the window did (*state_out, if given). Outside the window the thrusters are off. Returns the status of the
/// manifold evaluation, or NonFiniteInput for a NaN/Inf state, gain or thrust limit (u_free is
/// then left with the thrust off). Throws InputError for a window checkWindow refuses (the control
/// tick checks it once, when its data is built).
template <class D>
Status windowThrust(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                    const ThrusterWindow& w, HzdData& ws, double theta, double dtheta,
                    const Eigen::MatrixBase<D>& sigma, Eigen::VectorXd& u_free, WindowState* state_out = nullptr) {
  checkWindow(m, w, u_free.size());
  const int na = int(m.actuators.size());
  WindowState dummy;
  WindowState& state = state_out ? *state_out : dummy;
  state = WindowState::Off;
  for (int k : w.thrusters) u_free(k) = 0.0;
  if (!std::isfinite(theta) || !std::isfinite(dtheta)) return Status::NonFiniteInput;
  const double s = (theta - vc.theta_plus) / vc.phaseSpan();
  if (w.thrusters.empty() || s < w.s_begin || s > w.s_end) return Status::Ok;
  for (int k : w.thrusters)
    if (!std::isfinite(m.thrusters[k - na].max_thrust)) return Status::NonFiniteInput;  // a model parameter
  ManifoldPoint p;
  const Status st = restrictionDynamics(m, vc, g, ws, theta, dtheta, sigma, u_free, p);
  if (st != Status::Ok) return st;
  double target, slope;
  w.orbit.at(theta, target, slope);
  const double dd_des = slope * dtheta + w.gain * (target - dtheta);  // θ̈* = (dθ̇*/dθ) θ̇
  const double need = p.alpha * dd_des + p.beta1 * dtheta * dtheta + p.beta2 - p.thrust;
  // b_T for each window thruster: B* B_T (pinned rows), least-norm split.
  const Data<double>& d = ws.model;
  const auto bT = [&](int k) {  // B* B_T over the pinned rows (a loop: no IndexedView index copy)
    double b = 0;
    for (std::size_t r = 0; r < d.pinned.size(); ++r) b += ws.zd.bstar(Eigen::Index(r)) * d.B(d.pinned[r], k);
    return b;
  };
  double bb = 0;
  for (int k : w.thrusters) {
    const double b = bT(k);
    bb += b * b;
  }
  if (!(bb > 1e-12)) {  // the thrusters cannot act on θ here
    state = WindowState::CannotAct;
    return Status::Ok;
  }
  if (!std::isfinite(need) || !std::isfinite(w.gain)) return Status::NonFiniteInput;
  state = WindowState::Acting;
  for (int k : w.thrusters) {
    const double b = bT(k);
    const Thruster& t = m.thrusters[k - na];
    const double want = need * b / bb;
    u_free(k) = std::clamp(want, t.reversible ? -t.max_thrust : 0.0, t.max_thrust);
    if (u_free(k) != want) state = WindowState::Saturated;
  }
  return Status::Ok;
}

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

PRIMER_INLINE const char* toString(WindowState s) {
  switch (s) {
    case WindowState::Off: return "off";
    case WindowState::Acting: return "acting";
    case WindowState::Saturated: return "saturated";
    case WindowState::CannotAct: return "cannot act (the thrusters do not move the phase here)";
  }
  return "unknown";
}

PRIMER_INLINE void checkWindow(const Model& m, const ThrusterWindow& w, Eigen::Index u_free_size) {
  const int na = int(m.actuators.size());
  for (int k : w.thrusters)
    if (k < na || k >= m.nu() || u_free_size != m.nu())
      throw InputError(m.source + ": thruster window: input " + std::to_string(k) + " is not a thruster");
  if (!w.thrusters.empty() && w.orbit.xi.size() < 2)
    throw InputError(m.source + ": thruster window: the target orbit table is empty (build it with OrbitTable::build)");
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
