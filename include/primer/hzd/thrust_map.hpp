#pragma once
// The template's thrust mapped to a full robot's vectored thrusters: a force F on the centre of
// mass (world frame) becomes a pitch angle and a thrust per thruster. Each thruster sits on a link
// turned by one revolute joint of the torso, its thrust perpendicular to that joint's axis, so it
// points anywhere in the torso plane perpendicular to the axis (Harpy: the torso's x-z plane).
// The map gives every thruster the same angle and an equal share:
//   F_p = F_t − (F_t·a) a   (F_t = Rᵀ F in the torso frame, a the common axis),
//   δ = atan2((d₀ × F_p)·a, d₀·F_p)   (d₀ the thrust direction at δ = 0),
//   T = F_p·d(δ) / N   with δ clamped to the joints' range and T to the thrusters' bounds.
// A yaw moment M about the world's vertical is added as opposite in-plane forces, thruster k's
// c P_a(ẑ × ρ_k) (ρ_k its offset from the thrusters' centre, P_a the projection off the axis, c so
// that they make M); each thruster then gets its own angle and thrust from its own force.
// What it cannot produce is returned: the part of F along the axis (a pitch-vectored pair pushes
// no sideways force), what the clamps remove (a downward F_p for fans that push one way) and the
// moment thrusters in a line along the vertical cannot make.
// The moments about the centre of mass differ from the template's (the thrusters sit off it);
// the task-space law's thrust columns take care of them (task_space_law.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "primer/model/config.hpp"
#include "primer/model/kinematics.hpp"
#include "primer/model/status.hpp"

namespace primer {

struct VectoredThruster {
  int thruster = -1;  ///< index into Model::thrusters (and u's thrust part)
  int joint = -1;     ///< the coordinate of its pitch joint
  Eigen::Vector3d direction_at_zero = Eigen::Vector3d::UnitZ();  ///< d₀ in the torso frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where it pushes at δ = 0, torso frame
};

struct ThrustMap {
  int torso = -1;  ///< body of the torso link
  Eigen::Matrix3d torso_in_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  ///< the pitch joints' common axis, torso frame
  std::vector<VectoredThruster> thrusters;
};

/// Every thruster of the model, each on a revolute joint whose parent is the torso link; ModelError
/// naming the thruster when its link is not turned that way, when the axes differ, or when a thrust
/// is not perpendicular to its axis.
PRIMER_INLINE ThrustMap makeThrustMap(const Model& m, const std::string& torso);

/// The map's result: angle and thrust per thruster (ThrustMap order), the force they make and
/// what is left of F (F − produced), world frame.
struct ThrustSplit {
  Eigen::VectorXd angle, thrust;
  Eigen::Vector3d produced = Eigen::Vector3d::Zero(), unproduced = Eigen::Vector3d::Zero();
  double moment = 0;  ///< the yaw moment made, about the vertical through the thrusters' centre
  bool clamped = false;  ///< an angle or a thrust met its bound
  explicit ThrustSplit(int n = 0) : angle(Eigen::VectorXd::Zero(n)), thrust(Eigen::VectorXd::Zero(n)) {}
};

/// Splits F (world) and a yaw moment (about the world's vertical) for the torso's orientation
/// R_torso (torso frame -> world): InvalidArgument when `out` is not sized for the map's
/// thrusters, NonFiniteInput for a non-finite F, moment or R_torso (out untouched then). No
/// allocation.
PRIMER_INLINE Status splitThrust(const Model& m, const ThrustMap& map, const Eigen::Matrix3d& R_torso,
                                 const Eigen::Vector3d& F, ThrustSplit& out, double yaw_moment = 0);

#if PRIMER_DEFINITIONS

PRIMER_INLINE ThrustMap makeThrustMap(const Model& m, const std::string& torso) {
  ThrustMap map;
  const Frame& tf = m.frame(torso);
  map.torso = tf.body;
  map.torso_in_body = tf.in_body.R;
  if (m.thrusters.empty()) throw ModelError(m.source + ": the thrust map needs thrusters; the model has none");
  Eigen::VectorXd q = m.closed_configuration.empty()
                          ? Eigen::VectorXd::Zero(m.nq)
                          : Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq).eval();
  for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
    const Thruster& th = m.thrusters[t];
    const Body& b = m.bodies[std::size_t(th.at.body)];
    if (b.joint.type != JointType::Revolute || b.parent != map.torso)
      throw ModelError(m.source + ": thruster '" + th.name + "' is not on a link turned by one revolute joint of '" +
                       torso + "'; the thrust map needs pitch-vectored thrusters on the torso");
    q(b.joint.q_index) = 0;
  }
  Data<double> d(m);
  forwardKinematics(m, d, q);
  const Eigen::Matrix3d Rt = d.R[std::size_t(map.torso)] * map.torso_in_body;
  for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
    const Thruster& th = m.thrusters[t];
    const Body& b = m.bodies[std::size_t(th.at.body)];
    const Eigen::Matrix3d R = Rt.transpose() * d.R[std::size_t(th.at.body)];
    Eigen::Vector3d axis = R * b.S.head<3>();
    const Eigen::Vector3d dir = R * th.direction;
    if (t == 0) map.axis = axis;
    if ((axis - map.axis).norm() > 1e-9)
      throw ModelError(m.source + ": thruster '" + th.name + "' turns about another axis than '" +
                       m.thrusters[0].name + "'; the thrust map needs one common pitch axis");
    if (std::abs(dir.dot(axis)) > 1e-9)
      throw ModelError(m.source + ": thruster '" + th.name + "' does not push perpendicular to its joint's axis");
    const Eigen::Vector3d origin = d.p[std::size_t(map.torso)] + d.R[std::size_t(map.torso)] * tf.in_body.p;
    map.thrusters.push_back({int(t), b.joint.q_index, dir, Rt.transpose() * (pointPosition(d, th.at) - origin)});
  }
  return map;
}

PRIMER_INLINE Status splitThrust(const Model& m, const ThrustMap& map, const Eigen::Matrix3d& R_torso,
                                 const Eigen::Vector3d& F, ThrustSplit& out, double yaw_moment) {
  const int n = int(map.thrusters.size());
  if (out.angle.size() != n || out.thrust.size() != n) return Status::InvalidArgument;
  if (!F.allFinite() || !R_torso.allFinite() || !std::isfinite(yaw_moment)) return Status::NonFiniteInput;
  const Eigen::Vector3d& a = map.axis;
  const auto inPlane = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(a) * a); };
  const Eigen::Vector3d Fp = inPlane(R_torso.transpose() * F) / n, up = R_torso.transpose().col(2);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const VectoredThruster& v : map.thrusters) centre += v.position / n;
  double lever = 0;  // the moment per unit c of the forces c P_a(ẑ × ρ_k)
  for (const VectoredThruster& v : map.thrusters) {
    const Eigen::Vector3d rho = v.position - centre;
    lever += up.dot(rho.cross(inPlane(up.cross(rho))));
  }
  const double c = std::abs(lever) > 1e-9 ? yaw_moment / lever : 0.0;
  out.clamped = false;
  out.moment = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const VectoredThruster& v = map.thrusters[std::size_t(k)];
    const Thruster& th = m.thrusters[std::size_t(v.thruster)];
    const Eigen::Vector3d& d0 = v.direction_at_zero;
    const Eigen::Vector3d rho = v.position - centre, Fk = Fp + c * inPlane(up.cross(rho));
    constexpr double kPi = 3.14159265358979323846;
    double delta = std::atan2(d0.cross(Fk).dot(a), d0.dot(Fk));
    const double lo = m.lower[std::size_t(v.joint)], hi = m.upper[std::size_t(v.joint)];
    if (th.reversible && (delta > hi || delta < lo)) delta += delta > 0 ? -kPi : kPi;  // push the other way
    if (delta > hi || delta < lo) {
      delta = std::clamp(delta, lo, hi);
      out.clamped = true;
    }
    // d(δ) = cos δ d₀ + sin δ (a × d₀): d₀ ⊥ a, turned by δ about a.
    const Eigen::Vector3d dir = std::cos(delta) * d0 + std::sin(delta) * a.cross(d0);
    const double want = Fk.dot(dir), lower = th.reversible ? -th.max_thrust : 0.0;
    const double T = std::clamp(want, lower, th.max_thrust);
    if (T != want) out.clamped = true;
    out.angle(k) = delta;
    out.thrust(k) = T;
    sum += T * dir;
    out.moment += up.dot(rho.cross(T * dir));
  }
  out.produced = R_torso * sum;
  out.unproduced = F - out.produced;
  return Status::Ok;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
