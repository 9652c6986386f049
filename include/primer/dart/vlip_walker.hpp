#pragma once
// The template's primed controller walking the two-legged VLIP in DART (dart/vlip_plant.hpp):
// DartWalker (dart/walker.hpp) with the VLIP's push, fall and mirrored frame. The controller
// measures the plant's state in its (mirrored) stance coordinates while the plant's servo swings
// the other leg; a touchdown mirrors the frame. A walk ends in a fall when the body's centre sinks
// below DartVlipOptions::fall_height, when the stance foot slides more than fall_slide within one
// step, or when DART's state is not finite.
#include <string>

#include "primer/dart/vlip_plant.hpp"
#include "primer/dart/walker.hpp"

namespace primer {

/// The VLIP is pushed at its body (DartVlipPlant::push), in the controller's frame of that time.
inline void checkPush(const DartVlipPlant&, const Push& push) {
  if (push.link != "body")
    throw InputError("DartVlipWalker: push.link is '" + push.link + "'; the VLIP is pushed at its 'body'");
}
inline void deliverPush(DartVlipPlant& p, const Push& push) { p.push(push.impulse); }
/// The body's centre sank below fall_height.
inline bool hasFallen(const DartVlipPlant& p, std::string& why) {
  if (p.bodyHeight() >= p.vlipOptions().fall_height) return false;
  why = "the body's centre sank below fall_height";
  return true;
}
/// m, the stance foot sphere above the ground.
inline double stanceFootClearance(const DartVlipPlant& p) {
  return p.footPosition().z() - (p.options().ground_height + p.options().foot_radius);
}
/// The controller's contact force: the world's in the frame of the period's start (a touchdown
/// within the period mirrored the plant's frame since: its force is the old foot's).
template <class Out>
void frameForce(const DartVlipPlant&, int parity, const Eigen::Vector3d& F, Out&& out) {
  out << F.x(), parity * F.y(), F.z();
}
/// The template's massless leg lands without an impulse.
inline double landingRatio(const DartVlipPlant&, const Model&, Data<double>&, const Eigen::VectorXd&,
                           const Eigen::VectorXd&) {
  return -1;
}

using DartVlipWalker = DartWalker<DartVlipPlant>;

}  // namespace primer
