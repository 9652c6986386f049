#pragma once
// The tick's contact guard. The governor keeps the contact-force bounds (the least normal force)
// along the deformed manifold, where the output error is zero. At a measured state the output
// error is not zero: the IO-linearising law's feedback passes the sensor's noise to the inputs
// (through K_d ẏ), and for a tick the demand can pull the normal force below its bound although
// the manifold keeps it well above.
//
// At the measured state the contact force is affine in the inputs, F = F0 + Λ u, so a linear
// bound on F alone, c = a·F + b ≥ 0, is affine in u: c(u) = c + (Λᵀa)·Δu. Where c is below the
// guard's margin, the guard moves u the least, each input measured in its own range (upper −
// lower), onto c = margin: a closed form per bound, no optimiser. Bounds on u alone (the input
// limits) are the plant's saturation's business, and constraints on q, q̇ do not move with u
// within a tick, so neither is guarded.
#include <algorithm>
#include <cmath>

#include "primer/governor/constraints.hpp"
#include "primer/model/config.hpp"
#include "primer/model/data.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

struct ContactGuard {
  bool enabled = true;
  /// The guard lifts a bound to this fraction of its own scale |b| (the normal force's bound:
  /// 0.05 × 20 N = 1 N): the measurement's error in F0 and Λ stays inside it.
  double margin = 0.05;
};

/// What the guard did in a tick.
enum class GuardState {
  Off,     ///< every guarded bound held at the demand (or the guard is off)
  Acting,  ///< the demand moved onto a bound's margin
};

/// True when constraint k of the stack is linear in the contact force F alone (a guarded bound).
inline bool isContactForceBound(const Constraint& k, const ConstraintLayout& L) {
  if (k.kind != Constraint::Kind::Linear || k.terms.empty()) return false;
  for (const auto& [index, coeff] : k.terms)
    if (index < L.F(0) || index >= L.F(0) + L.nc) return false;
  return true;
}

/// After the law's demand u at the measured state (d holds its stance dynamics F0, Λ): moves u
/// onto every contact-force bound's margin where it is below it (the bounds' offsets from values).
/// No allocation.
inline GuardState contactGuard(const Model& m, const ConstraintStack& cs, const ConstraintValues& values,
                               const ContactGuard& guard, const Data<double>& d, Eigen::VectorXd& u) {
  if (!guard.enabled) return GuardState::Off;
  const ConstraintLayout& L = cs.layout();
  GuardState state = GuardState::Off;
  for (int i = 0; i < cs.size(); ++i) {
    const Constraint& k = cs[i];
    if (!isContactForceBound(k, L)) continue;
    const double b = values.offset(i);
    // c and its gradient in u, g_j = Σ a_r Λ_rj, at the current demand.
    const auto grad = [&](int j) {
      double g = 0;
      for (const auto& [index, coeff] : k.terms) g += coeff * d.Lambda(index - L.F(0), j);
      return g;
    };
    double c = b;
    for (const auto& [index, coeff] : k.terms) c += coeff * (d.F0(index - L.F(0)) + d.Lambda.row(index - L.F(0)).dot(u));
    const double target = guard.margin * std::abs(b);
    if (!(c < target)) continue;
    double gwg = 0;  // gᵀ W g with W the inputs' squared ranges
    for (int j = 0; j < m.nu(); ++j) {
      const double r = inputUpper(m, j) - inputLower(m, j), g = grad(j);
      gwg += r * r * g * g;
    }
    if (!(gwg > 1e-12)) continue;
    const double step = (target - c) / gwg;
    for (int j = 0; j < m.nu(); ++j) {
      const double r = inputUpper(m, j) - inputLower(m, j);
      u(j) += step * r * r * grad(j);
    }
    state = GuardState::Acting;
  }
  return state;
}

}  // namespace primer
