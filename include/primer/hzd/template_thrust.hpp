#pragma once
// The template's thrust on the full robot: the thrusters carry κ m g straight up (the template
// walks in gravity (1 − κ) g, template_gait.hpp) and add a horizontal force that pulls the centre
// of mass's velocity to the template orbit's at the current heading,
//   F = m k_v (v*(φ) − ċ)_xy + κ m g ẑ,   v*(φ) = templateVelocity,
// split onto the vectored thrusters (thrust_map.hpp). The split's angles are the references of the
// thrusters' pitch outputs and its thrusts' sum a row of the task-space law, so the thrusters act
// on the zero dynamics (the phase's rate), as the paper's thrusters restore hybrid invariance
// (docs/theory.md, "The template's thrust"). What the pair cannot make (the sideways part) is left
// in the split's `unproduced`.
#include "primer/hzd/template_embedding.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/thrust_map.hpp"

namespace primer {

/// F and its split at the state evaluateEmbedding saw (ed; d with that state's kinematics), for a
/// gain k_v (1/s; 0: straight up only). Statuses as splitThrust's. No allocation.
PRIMER_INLINE Status templateThrust(const Model& m, const TemplateGait& g, const ThrustMap& map, const Data<double>& d,
                                    const EmbeddingData& ed, double gain, Eigen::Vector3d& force, ThrustSplit& split);

#if PRIMER_DEFINITIONS

PRIMER_INLINE Status templateThrust(const Model& m, const TemplateGait& g, const ThrustMap& map, const Data<double>& d,
                                    const EmbeddingData& ed, double gain, Eigen::Vector3d& force, ThrustSplit& split) {
  const double mass = m.totalMass();
  const Eigen::Vector3d dv = templateVelocity(g, ed.phi) - ed.dr;  // the stance foot is pinned: ċ = d(c − p)/dt
  force = Eigen::Vector3d(mass * gain * dv.x(), mass * gain * dv.y(), -g.spec.thrust_share * mass * m.gravity.z());
  return splitThrust(m, map, d.R[std::size_t(map.torso)] * map.torso_in_body, force, split);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
