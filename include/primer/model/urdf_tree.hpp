#pragma once
// The URDF joint tree walked from one link into the bodies and frames of a Model: moving joints
// become bodies (re-rooted joints traversed backwards), fixed joints are merged into frames.
#include <algorithm>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <tinyxml.h>
#include <urdf_model/model.h>

#include "primer/model/config.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/model.hpp"

namespace primer {
namespace detail {

PRIMER_INLINE Transform toTransform(const urdf::Pose& pose);

/// A moving joint's range and effort, applied once its coordinate index is known.
struct PendingJoint {
  int body;
  double lo, hi, effort;
};

/// urdfdom's joints in document order (urdfdom stores them in a map).
PRIMER_INLINE std::vector<urdf::JointSharedPtr> jointsInDocumentOrder(const urdf::ModelInterface& urdf,
                                                                      const TiXmlElement* robot);

/// Adds a link's <inertial> to a body (the link frame placed at link_in_body), combining masses,
/// centres of mass and rotational inertias.
PRIMER_INLINE void addLinkInertia(Model& m, int body, const Transform& link_in_body, const urdf::Link& link);

/// The body of a moving joint reached from link frame fa: forwards (fwd) as in the URDF, backwards
/// (rev) with pre = fa, the axis negated and post = origin^-1 (Joint, model.hpp).
PRIMER_INLINE Body bodyForJoint(const urdf::Joint& j, const Frame& fa, const std::string& bname, const Transform& T,
                                bool fwd, bool rev);

/// Breadth-first walk of the URDF joint graph from `root`, whose frame m already holds: adds the
/// bodies and frames of every other link and all inertias. Returns the moving joints' ranges.
PRIMER_INLINE std::vector<PendingJoint> addJointTree(Model& m, const urdf::ModelInterface& urdf,
                                                     const TiXmlElement* robot, const std::string& root);

#if PRIMER_DEFINITIONS

PRIMER_INLINE Transform toTransform(const urdf::Pose& pose) {
  Transform T;
  const Eigen::Quaterniond qt(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.R = qt.normalized().toRotationMatrix();
  T.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

PRIMER_INLINE std::vector<urdf::JointSharedPtr> jointsInDocumentOrder(const urdf::ModelInterface& urdf,
                                                                      const TiXmlElement* robot) {
  std::vector<urdf::JointSharedPtr> joints;
  for (const auto& kv : urdf.joints_) joints.push_back(kv.second);
  std::vector<std::string> doc_order;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    doc_order.push_back(j->Attribute("name"));
  std::sort(joints.begin(), joints.end(), [&](const auto& a, const auto& b) {
    return std::find(doc_order.begin(), doc_order.end(), a->name) <
           std::find(doc_order.begin(), doc_order.end(), b->name);
  });
  return joints;
}

PRIMER_INLINE void addLinkInertia(Model& m, int body, const Transform& link_in_body, const urdf::Link& link) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const Transform Tc = link_in_body * toTransform(in.origin);
  Eigen::Matrix3d Il;
  Il << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  Body& b = m.bodies[body];
  const double m1 = b.mass, m2 = in.mass, mt = m1 + m2;
  if (mt <= 0) return;
  const Eigen::Vector3d c2 = Tc.p;
  const Eigen::Vector3d c = (m1 * b.com + m2 * c2) / mt;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  b.inertia_com = b.inertia_com + shift(m1, b.com - c) + Tc.R * Il * Tc.R.transpose() + shift(m2, c2 - c);
  b.com = c;
  b.mass = mt;
}

PRIMER_INLINE Body bodyForJoint(const urdf::Joint& j, const Frame& fa, const std::string& bname, const Transform& T,
                                bool fwd, bool rev) {
  Body b;
  b.name = bname;
  b.parent = fa.body;
  b.joint.name = j.name;
  b.joint.type = j.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
  Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  axis.stableNormalize();  // plain normalize() overflows to a zero axis for entries ~1e200
  b.joint.reversed = rev;
  if (fwd) {
    b.joint.pre = fa.in_body * T;
    b.joint.axis = axis;
  } else {
    b.joint.pre = fa.in_body;
    b.joint.axis = -axis;
    b.joint.post = T.inverse();
  }
  return b;
}

PRIMER_INLINE std::vector<PendingJoint> addJointTree(Model& m, const urdf::ModelInterface& urdf,
                                                     const TiXmlElement* robot, const std::string& root) {
  const std::vector<urdf::JointSharedPtr> joints = jointsInDocumentOrder(urdf, robot);
  addLinkInertia(m, m.frame(root).body, m.frame(root).in_body, *urdf.getLink(root));
  std::vector<std::string> queue{root};
  std::set<std::string> visited{root};
  std::vector<PendingJoint> pending;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::string a = queue[head];
    const Frame fa = m.frame(a);
    for (const auto& j : joints) {
      const bool fwd = j->parent_link_name == a;
      const bool rev = j->child_link_name == a;
      if (!fwd && !rev) continue;
      const std::string bname = fwd ? j->child_link_name : j->parent_link_name;
      if (visited.count(bname)) continue;  // the edge we came through (urdfdom rejects loops)
      visited.insert(bname);
      queue.push_back(bname);
      const Transform T = toTransform(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::FIXED) {
        m.frames.push_back({bname, fa.body, fa.in_body * (fwd ? T : T.inverse())});
        addLinkInertia(m, fa.body, m.frames.back().in_body, *urdf.getLink(bname));
        continue;
      }
      m.bodies.push_back(bodyForJoint(*j, fa, bname, T, fwd, rev));
      m.frames.push_back({bname, int(m.bodies.size()) - 1, Transform{}});
      addLinkInertia(m, int(m.bodies.size()) - 1, Transform{}, *urdf.getLink(bname));
      const bool limited = j->type != urdf::Joint::CONTINUOUS && j->limits;
      pending.push_back({int(m.bodies.size()) - 1,
                         limited ? j->limits->lower : -std::numeric_limits<double>::infinity(),
                         limited ? j->limits->upper : std::numeric_limits<double>::infinity(),
                         j->limits ? j->limits->effort : 0.0});
    }
  }
  if (visited.size() != urdf.links_.size()) {
    std::string loose;
    for (const auto& kv : urdf.links_)
      if (!visited.count(kv.first)) loose = kv.first;
    throw ModelError(m.source + ": link '" + loose + "' is not connected to the stance link '" + root + "'");
  }
  return pending;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace detail
}  // namespace primer
