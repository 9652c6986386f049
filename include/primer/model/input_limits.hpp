#pragma once
// The input bounds a model declares, and the saturation a motor or thruster applies:
// |u_k| <= effort for a joint actuator (inputs 0 … na − 1), 0 <= T <= max_thrust for a thruster
// (|T| <= max_thrust when reversible).
#include <algorithm>

#include "primer/model/config.hpp"
#include "primer/model/model.hpp"

namespace primer {

/// Lower bound of input k of m.
PRIMER_INLINE double inputLower(const Model& m, int k);

/// Upper bound of input k of m.
PRIMER_INLINE double inputUpper(const Model& m, int k);

/// Clamps u (size nu) into the model's bounds in place; returns how many entries were clamped.
/// No allocation.
PRIMER_INLINE int saturate(const Model& m, Eigen::Ref<Eigen::VectorXd> u);

#if PRIMER_DEFINITIONS

PRIMER_INLINE double inputLower(const Model& m, int k) {
  const int na = int(m.actuators.size());
  if (k < na) return -m.actuators[std::size_t(k)].effort_limit;
  const Thruster& t = m.thrusters[std::size_t(k - na)];
  return t.reversible ? -t.max_thrust : 0.0;
}

PRIMER_INLINE double inputUpper(const Model& m, int k) {
  const int na = int(m.actuators.size());
  return k < na ? m.actuators[std::size_t(k)].effort_limit : m.thrusters[std::size_t(k - na)].max_thrust;
}

PRIMER_INLINE int saturate(const Model& m, Eigen::Ref<Eigen::VectorXd> u) {
  int clamped = 0;
  for (int k = 0; k < m.nu(); ++k) {
    const double v = std::clamp(u(k), inputLower(m, k), inputUpper(m, k));
    clamped += v != u(k);
    u(k) = v;
  }
  return clamped;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
