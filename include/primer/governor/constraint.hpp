#pragma once
// One scalar constraint c(v) ≥ 0 of the stack (constraints.hpp), where its argument
// v = [q; q̇; u; F] keeps each part, and the values the stack reads at run time.
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "primer/model/config.hpp"
#include "primer/model/status.hpp"

namespace primer {

/// Where a custom constraint writes ∂c/∂v (a row of the stack's gradient matrix).
using GradientRef = Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>>;

/// Positions of q, q̇, u and F inside the constraint argument v.
struct ConstraintLayout {
  int nq = 0, nu = 0, nc = 0;
  int q(int i) const { return i; }
  int dq(int i) const { return nq + i; }
  int u(int i) const { return 2 * nq + i; }
  int F(int i) const { return 2 * nq + nu + i; }
  int size() const { return 2 * nq + nu + nc; }
};

/// One scalar constraint c(v) ≥ 0.
struct Constraint {
  enum class Kind { Linear, Friction, FrictionCircle, Custom };
  std::string name;
  Kind kind = Kind::Linear;
  std::vector<std::pair<int, double>> terms;  ///< Linear: c = Σ coeff·v[index] + offset
  double offset = 0;
  int normal = -1, tangent = -1;  ///< Friction: c = μ F_n + sign·F_t (a face of the cone or pyramid)
  double sign = 1;                ///< FrictionCircle: c = μ F_n − ‖(F_tangent, F_tangent+1)‖
  /// Custom: returns c(v) and writes ∂c/∂v into grad (size of v).
  std::function<double(const Eigen::VectorXd& v, GradientRef grad)> custom;
};

/// The stack's run-time values: the friction coefficient μ of the ground under the stance foot and
/// the offset (bound) of every linear constraint. The stack is immutable once built;
/// ConstraintStack::defaults() gives the values it was built with, and the governor reads the ones
/// in its workspace (PrimerData::constraint_values), which a caller may change between ticks.
struct ConstraintValues {
  double friction = 1.0;   ///< μ, finite and ≥ 0
  Eigen::VectorXd offset;  ///< one per constraint, finite (read for linear constraints only)

  /// Ok, NonFiniteInput (NaN or Inf), or InvalidArgument (μ < 0, or not one offset per constraint).
  PRIMER_INLINE Status check(int constraints) const;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE Status ConstraintValues::check(int constraints) const {
  if (offset.size() != constraints) return Status::InvalidArgument;
  if (!std::isfinite(friction) || !offset.allFinite()) return Status::NonFiniteInput;
  return friction >= 0 ? Status::Ok : Status::InvalidArgument;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
