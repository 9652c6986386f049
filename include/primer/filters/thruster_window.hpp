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

#include "primer/hzd/orbit_table.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// What the window did in a tick.
enum class WindowState {
  Off,        ///< outside the window (or no window thrusters): thrust off
  Acting,     ///< the window thrust drives (θ, θ̇) to the target orbit
  Saturated,  ///< acting, with at least one thruster clamped at its limit
  CannotAct,  ///< inside the window, but the thrusters have no effect on θ here (B* B_T ≈ 0)
};

PRIMER_INLINE const char* toString(WindowState s);

struct ThrusterWindow {
  /// The defaults, the same for every robot: the builder's options and Python's take them from here.
  static constexpr double default_begin = 0.05, default_end = 0.4, default_gain = 15.0;
  double s_begin = default_begin, s_end = default_end;  ///< window in the normalised phase s
  double gain = default_gain;                           ///< k, 1/s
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
