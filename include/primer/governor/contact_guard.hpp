#pragma once
// The tick's contact guard. The governor keeps the contact constraints (the friction cone, the
// least normal force) along the deformed manifold, where the output error is zero. At a measured
// state the output error is not zero: the IO-linearising law's feedback passes the sensor's noise
// to the inputs (through K_p y + K_d ẏ), and for a tick the demand can leave the cone or pull the
// normal force below its bound although the manifold keeps both.
//
// At the measured state the contact force is affine in the inputs, F = F0 + Λ u, so a constraint
// on F alone is a function of u whose gradient is Λᵀ ∂c/∂F (affine for a bound or a pyramid face,
// convex for the circular cone). Where the applied input is below such constraints' margins, the
// guard moves it the least, each input measured in its own range (upper − lower) and within its
// limits, onto all of them at once: a closed form per round of an active set, no optimiser
// (docs/theory.md, "The contact guard"). Constraints on u alone (the input limits) are the
// saturation's business, and constraints on q, q̇ do not move with u within a tick, so neither is
// guarded.
#include <algorithm>
#include <cmath>

#include "primer/governor/constraints.hpp"
#include "primer/model/config.hpp"
#include "primer/model/data.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

struct ContactGuard {
  bool enabled = true;
  /// Each constraint is kept at this fraction of its own scale: a bound on F at margin × |bound|
  /// (the normal force's: 0.05 × 20 N = 1 N), friction within (1 − margin) μ F_n. The
  /// measurement's error in F0 and Λ stays inside it.
  double margin = 0.05;
  /// Also the friction cone (false: the bounds on F alone). In DART it trades falls for slide
  /// (docs/dart.md, "The campaign in DART").
  bool friction = true;
};

/// What the guard did in a tick.
enum class GuardState {
  Off,         ///< every guarded constraint held at the demand (or the guard is off)
  Acting,      ///< the demand moved onto the constraints' margins
  BoundsOnly,  ///< friction and the bounds could not both hold within the limits: the bounds did
  Infeasible,  ///< not even the bounds could: the law's demand is left as it was
};

/// True when constraint k of the stack depends on the contact force F alone: a friction
/// constraint, or a linear one whose terms are all on F (the normal force's bound).
inline bool isContactForceConstraint(const Constraint& k, const ConstraintLayout& L) {
  if (k.kind == Constraint::Kind::Friction || k.kind == Constraint::Kind::FrictionCircle) return true;
  if (k.kind != Constraint::Kind::Linear || k.terms.empty()) return false;
  for (const auto& [index, coeff] : k.terms)
    if (index < L.F(0) || index >= L.F(0) + L.nc) return false;
  return true;
}

namespace detail {
constexpr int kGuardMaxContact = 6;  ///< contact force components the guard handles
using GuardForce = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kGuardMaxContact, 1>;

/// Constraint k at contact force F, narrowed by the guard's margin, and its gradient in F into a.
inline double guardedValue(const Constraint& k, const ConstraintLayout& L, const ConstraintValues& values, int i,
                           double margin, const GuardForce& F, GuardForce& a) {
  a.setZero();
  const int f0 = L.F(0);
  switch (k.kind) {
    case Constraint::Kind::Linear: {
      const double b = values.offset(i);
      double c = b - margin * std::abs(b);
      for (const auto& [index, coeff] : k.terms) {
        c += coeff * F(index - f0);
        a(index - f0) += coeff;
      }
      return c;
    }
    case Constraint::Kind::Friction: {
      const double mu = (1 - margin) * values.friction;
      a(k.normal - f0) = mu;
      a(k.tangent - f0) += k.sign;
      return mu * F(k.normal - f0) + k.sign * F(k.tangent - f0);
    }
    case Constraint::Kind::FrictionCircle: {
      const double mu = (1 - margin) * values.friction;
      const double fx = F(k.tangent - f0), fy = F(k.tangent - f0 + 1), ft = std::sqrt(fx * fx + fy * fy);
      a(k.normal - f0) = mu;
      if (ft > 0) {
        a(k.tangent - f0) = -fx / ft;
        a(k.tangent - f0 + 1) = -fy / ft;
      }
      return mu * F(k.normal - f0) - ft;
    }
    case Constraint::Kind::Custom:
      break;
  }
  return 0;
}
}  // namespace detail

/// Scratch of contactGuard for a model with nu inputs.
struct GuardData {
  Eigen::VectorXd law;    ///< the law's demand
  Eigen::VectorXd v;      ///< the applied input the guard moves (the demand saturated)
  Eigen::VectorXd fixed;  ///< 1 for an input stopped at a limit
  explicit GuardData(int nu) : law(Eigen::VectorXd::Zero(nu)), v(Eigen::VectorXd::Zero(nu)), fixed(Eigen::VectorXd::Zero(nu)) {}
};

/// After the law's demand u at the measured state (d holds its stance dynamics F0, Λ): moves the
/// applied input (u saturated at the limits) onto the margins of the contact-force constraints it
/// is below (μ and the bounds' offsets from values), within the limits, and writes the inputs it
/// moved into u (the others keep the law's demand, also past a limit). Where friction and the
/// bounds cannot all hold within the limits, the bounds alone are held; where they cannot either,
/// u is left as the law gave it. A contact of more than 6 force components is left unguarded; at
/// most 8 constraints are held at once. No allocation.
inline GuardState contactGuard(const Model& m, const ConstraintStack& cs, const ConstraintValues& values,
                               const ContactGuard& guard, const Data<double>& d, Eigen::VectorXd& u, GuardData& gd) {
  constexpr int kMaxActive = 8;
  const ConstraintLayout& L = cs.layout();
  if (!guard.enabled || L.nc > detail::kGuardMaxContact) return GuardState::Off;
  detail::GuardForce F(L.nc), a(L.nc);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, detail::kGuardMaxContact, kMaxActive> A(L.nc, kMaxActive);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxActive, kMaxActive> M;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxActive, 1> c(kMaxActive), lambda;
  const auto range2 = [&](int j) { return std::pow(inputUpper(m, j) - inputLower(m, j), 2); };
  // Active: every guarded constraint at or below its margin at the input gd.v (into A, c);
  // returns how many, and the worst value into worst.
  const auto active = [&](bool bounds_only, double& worst) {
    F = d.F0;
    F.noalias() += d.Lambda * gd.v;
    int na = 0;
    worst = 0;
    for (int i = 0; i < cs.size() && na < kMaxActive; ++i) {
      if (!isContactForceConstraint(cs[i], L) || (bounds_only && cs[i].kind != Constraint::Kind::Linear)) continue;
      const double ci = detail::guardedValue(cs[i], L, values, i, guard.margin, F, a);
      if (!(ci < 1e-12 * (1 + F.norm()))) continue;
      A.col(na) = a;
      c(na++) = ci;
      worst = std::min(worst, ci);
    }
    return na;
  };
  // Each round moves the inputs not stopped at a limit the least, each in its own range, onto
  // all active constraints at once: Δv = W Gᵀ (G W Gᵀ)⁻¹ (−c), G = [Λᵀ a_i]ᵀ (friction and the
  // normal force share F_n, so one at a time would fight). An input that meets a limit stops
  // there; the circular cone is met by linearising it again. Returns whether all hold.
  const auto project = [&](bool bounds_only) {
    gd.v = u;
    saturate(m, gd.v);
    gd.fixed.setZero();
    for (int round = 0; round < 2 * m.nu() + 4; ++round) {
      double worst;
      const int na = active(bounds_only, worst);
      if (!(worst < 0)) return true;
      M.setZero(na, na);
      for (int j = 0; j < m.nu(); ++j) {
        if (gd.fixed(j) != 0) continue;
        const double w = range2(j);
        for (int p = 0; p < na; ++p)
          for (int r = 0; r <= p; ++r) M(p, r) += w * A.col(p).dot(d.Lambda.col(j)) * A.col(r).dot(d.Lambda.col(j));
      }
      for (int p = 0; p < na; ++p) {
        for (int r = 0; r < p; ++r) M(r, p) = M(p, r);
        M(p, p) += 1e-12 * (1 + M(p, p));  // parallel gradients, or too few inputs: the nearest fit
      }
      lambda = M.ldlt().solve(-c.head(na));
      if (!lambda.allFinite()) return false;
      bool moved = false;
      for (int j = 0; j < m.nu(); ++j) {
        if (gd.fixed(j) != 0) continue;
        double dv = 0;
        for (int p = 0; p < na; ++p) dv += lambda(p) * A.col(p).dot(d.Lambda.col(j));
        dv *= range2(j);
        const double lo = inputLower(m, j), hi = inputUpper(m, j), next = gd.v(j) + dv;
        if (next >= hi || next <= lo) gd.fixed(j) = 1;
        const double clamped = std::clamp(next, lo, hi);
        moved = moved || clamped != gd.v(j);
        gd.v(j) = clamped;
      }
      if (!moved && gd.fixed.sum() == 0) return false;
    }
    double worst;
    active(bounds_only, worst);
    return worst >= -1e-9 * (1 + F.norm());
  };
  double worst;
  gd.v = u;
  saturate(m, gd.v);
  if (active(false, worst) == 0 || !(worst < 0)) return GuardState::Off;
  gd.law = u;
  const auto commit = [&] {  // the moved inputs take the guard's value, the others keep the law's
    for (int j = 0; j < m.nu(); ++j)
      if (gd.v(j) != std::clamp(gd.law(j), inputLower(m, j), inputUpper(m, j))) u(j) = gd.v(j);
  };
  if (guard.friction && project(false)) {
    commit();
    return GuardState::Acting;
  }
  if (project(true)) {
    commit();
    return guard.friction ? GuardState::BoundsOnly : GuardState::Acting;
  }
  return GuardState::Infeasible;
}

}  // namespace primer
