#pragma once
// A primed controller walking a planar biped in DART (dart/biped_plant.hpp): DartWalker
// (dart/walker.hpp) with the biped's push, fall and landing. A walk ends in a fall when a body
// other than a foot (a hip, a knee) reaches the ground, when the stance foot slides more than
// fall_slide within one step, or when DART's state is not finite.
#include <string>

#include "primer/dart/biped_plant.hpp"
#include "primer/dart/walker.hpp"
#include "primer/hzd/impact.hpp"

namespace primer {

/// A push anywhere on the biped (DartBipedPlant::push).
inline void checkPush(const DartBipedPlant&, const Push&) {}
inline void deliverPush(DartBipedPlant& p, const Push& push) { p.push(push.link, push.point, push.impulse); }
/// A body other than a foot reached the ground.
inline bool hasFallen(const DartBipedPlant& p, std::string&) { return p.lowestBodyHeight() <= 0; }
/// m, the stance foot point above the ground.
inline double stanceFootClearance(const DartBipedPlant& p) { return p.footPosition().z() - p.options().ground_height; }
/// The controller's contact force of a planar biped: (F_x, F_z) of the world's.
template <class Out>
void frameForce(const DartBipedPlant&, int, const Eigen::Vector3d& F, Out&& out) {
  out << F.x(), F.z();
}
/// DartStep::landing_ratio: the rigid impact's |F_t|/F_n at (q, q̇), -1 if it has none.
inline double landingRatio(const DartBipedPlant& p, const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& dq) {
  const ImpactResult landing = impactMap(m, d, p.relabeling(), q, dq);
  return landing.status == Status::Ok ? landing.frictionRatio() : -1;
}

using DartBipedWalker = DartWalker<DartBipedPlant>;

}  // namespace primer
