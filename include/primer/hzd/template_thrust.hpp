#pragma once
// The template's thrust on the full robot: the thrusters carry κ m g straight up (the template
// walks in gravity (1 − κ) g, template_gait.hpp), add a horizontal force that pulls the centre of
// mass's velocity to the template orbit's at the current heading and a yaw moment that holds the
// torso's heading (yaw ψ) at the gait's (along x):
//   F = m k_v (v*(φ) − ċ)_xy + κ m g ẑ,   v*(φ) = templateVelocity,
//   M = −I_ψ (k_ψ² ψ + 2 k_ψ ψ̇),          I_ψ the robot's yaw inertia about the stance foot
// (a critically damped heading at rate k_ψ), split onto the vectored thrusters
// (thrust_map.hpp). The split's angles are the references of the thrusters' pitch outputs and its
// thrusts' sum a row of the task-space law, so the thrusters act on the zero dynamics (the phase's
// rate and the free yaw), as the paper's thrusters restore hybrid invariance (docs/theory.md,
// "The template's thrust"). What the pair cannot make (the sideways part) is left in the split's
// `unproduced`.
#include "primer/hzd/template_embedding.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/thrust_map.hpp"

namespace primer {

/// The yaw inertia about the vertical through `point` (world) at d's kinematics.
PRIMER_INLINE double yawInertia(const Model& m, const Data<double>& d, const Eigen::Vector3d& point);

/// F, M and their split at the state evaluateEmbedding saw (ed; d with that state's kinematics and
/// velocities), for rates k_v and k_ψ (1/s; 0: no speed loop, no heading loop). Statuses as
/// splitThrust's. No allocation.
PRIMER_INLINE Status templateThrust(const Model& m, const TemplateGait& g, const ThrustMap& map, const Data<double>& d,
                                    const EmbeddingData& ed, double speed_gain, double heading_gain,
                                    Eigen::Vector3d& force, double& moment, ThrustSplit& split);

#if PRIMER_DEFINITIONS

PRIMER_INLINE double yawInertia(const Model& m, const Data<double>& d, const Eigen::Vector3d& point) {
  double I = 0;
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    const Eigen::Vector3d z = d.R[i].transpose().col(2), c = d.p[i] + d.R[i] * b.com - point;
    I += z.dot(b.inertia_com * z) + b.mass * c.head<2>().squaredNorm();
  }
  return I;
}

PRIMER_INLINE Status templateThrust(const Model& m, const TemplateGait& g, const ThrustMap& map, const Data<double>& d,
                                    const EmbeddingData& ed, double speed_gain, double heading_gain,
                                    Eigen::Vector3d& force, double& moment, ThrustSplit& split) {
  const double mass = m.totalMass();
  const Eigen::Vector3d dv = templateVelocity(g, ed.phi) - ed.dr;  // the stance foot is pinned: ċ = d(c − p)/dt
  force = Eigen::Vector3d(mass * speed_gain * dv.x(), mass * speed_gain * dv.y(),
                          -g.spec.thrust_share * mass * m.gravity.z());
  const std::size_t t = std::size_t(map.torso);
  const Eigen::Matrix3d R = d.R[t] * map.torso_in_body;
  const Eigen::Vector3d angles = zyxAngles(R), w = d.R[t] * d.v[t].head<3>();
  const double yaw_rate = zyxRateMatrix(angles).partialPivLu().solve(w)(2);
  const double k = heading_gain;
  moment = -yawInertia(m, d, pointPosition(d, m.contact)) * k * (k * angles(2) + 2 * yaw_rate);
  return splitThrust(m, map, R, force, split, moment);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
