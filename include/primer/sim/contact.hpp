#pragma once
// What a pinned stance foot hides: the GRF a rigid contact could not supply. A walker that pins
// the foot checks it at every control tick and stops when the foot would leave the ground or
// slide.
#include <Eigen/Core>

#include "primer/model/status.hpp"

namespace primer {

/// LiftOff when the normal force F_n (the last entry of F: [x, z] planar, [x, y, z] spatial, on the
/// robot) is below zero, Slip when the tangential force exceeds μ F_n, else Ok. A tolerance of
/// 1e-6 N on both, as the violation counts use.
template <class D>
Status contactStatus(const Eigen::MatrixBase<D>& F, double mu) {
  constexpr double kTolerance = 1e-6;
  const Eigen::Index nc = F.size();
  const double fn = F(nc - 1), ft = F.head(nc - 1).norm();
  if (fn < -kTolerance) return Status::LiftOff;
  if (ft > mu * fn + kTolerance) return Status::Slip;
  return Status::Ok;
}

}  // namespace primer
